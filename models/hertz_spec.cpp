// Registry entry of the frictionless Hertz contact (law: hertz_contact.hpp) and the dashpot parameters it shares
// with hertz_mindlin: the damping ratio zeta, or instead the restitution coefficient e, mapped to zeta by
// hertz_restitution.hpp (e(zeta) of the damped Hertz impact is independent of material, size and speed).
#include "models/hertz_restitution.hpp"
#include "models/model_specs.hpp"

namespace ibond {

std::vector<ParamSpec> hertzDampingParams() {
  ParamSpec e{"restitution_coefficient", "1", kRequired, kHertzMinRestitution, 1, false,
              "normal restitution e of a binary impact (inertial mode), instead of damping_ratio: zeta(e) of the "
              "damped Hertz impact (hertz_restitution.hpp), independent of material, size and impact speed"};
  e.optional = true;
  return {{"damping_ratio", "1", 0.3, 0, 100, false,
           "zeta of the contact dashpot (inertial mode only; quasi-static mode damps by drag)"},
          e};
}

double hertzDampingRatio(const ModelParams& p) {
  return p.has("restitution_coefficient") ? hertzDampingRatioForRestitution(p["restitution_coefficient"])
                                          : p["damping_ratio"];
}

ModelSpec hertzContactSpec() {
  return {"contact", "hertz",
          "frictionless Hertz normal contact F = 4/3 E* sqrt(R*) delta^(3/2) with Tsuji-type damping "
          "F_d = 2 zeta sqrt(m* k(delta)) d(delta)/dt, k = 2 E* sqrt(R* delta) (vanishes at delta = 0)",
          hertzDampingParams(),
          {{"damping_ratio", "restitution_coefficient"}}};
}

}  // namespace ibond
