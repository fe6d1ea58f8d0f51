// The effects registry (`ibond effects`, `ibond run CASE --effect name=s`): named physical effects, each mapping
// a dimensionless strength s in [0, 1] (0 = the effect is off) to values of named case keys, for a later
// sim-to-real diagnosis (which effect, how strong). One table (effects.cpp) drives the listing, the command line
// and the tests. An effect is applied to a parsed case as overrides of case keys (CaseOverride), which then go
// through the normal case checks (case.cpp); each override names its effect in messages.
#pragma once
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "effects/reference_load.hpp"
#include "io/case.hpp"

namespace ibond {

/// What an effect may read: the parsed case and, computed on first use, its reference load (reference_load.hpp).
class EffectContext {
 public:
  explicit EffectContext(const Case& c) : case_(c) {}
  const Case& base() const { return case_; }
  const ReferenceLoad& reference();
  /// The protocol duration T [s] (the reference's, or from the protocol alone).
  double duration();
  /// The mean primary-particle radius r_mean [m] of the case's agglomerate (loaded on first use).
  double meanRadius();
  void setReference(const ReferenceLoad& r) { ref_ = r, have_ref_ = true; }  ///< tests: a given reference

 private:
  const Case& case_;
  ReferenceLoad ref_;
  bool have_ref_ = false;
  double duration_ = 0;
  double mean_radius_ = 0;
};

struct EffectSpec {
  std::string name;     ///< e.g. "compliance"
  std::string keys;     ///< the case keys it sets
  std::string mapping;  ///< the documented map s -> values (printed by `ibond effects`)
  /// Overrides for strength s (already checked to be in [0, 1]); throws InputError where s or the case does not
  /// fit (e.g. compliance s = 1, viscosity on an elastic_plastic bond).
  std::function<std::vector<CaseOverride>(double s, EffectContext&)> apply;
};

const std::vector<EffectSpec>& effectRegistry();
const EffectSpec* findEffect(std::string_view name);
std::string effectNames();
std::string formatEffectTable();

/// One `--effect name=s` request.
struct EffectRequest {
  std::string name;
  double strength = 0;
};
/// Parses "name=s"; throws InputError for a bad form, an unknown name or s outside [0, 1].
EffectRequest parseEffectRequest(const std::string& text);

/// The overrides of all requests on case c (each effect sees the case as given, not the others' changes); two
/// effects that set one key to different values are an error.
std::vector<CaseOverride> effectOverrides(const std::vector<EffectRequest>& requests, EffectContext& ctx);

/// readCase(file) with the effects applied and checked (readCase(file, effectOverrides(...))).
Case readCaseWithEffects(const std::string& file, const std::vector<EffectRequest>& requests);

}  // namespace ibond
