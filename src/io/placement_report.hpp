// placement.json of `ibond run` (written when the agglomerate settles under a plate preload or has an
// [agglomerate.placement]): the transform applied (core/placement.hpp), the pin and plate positions, and every
// contact of a particle with the rig in the settled start state: body (pin_face, pin_rim, pin_side, plate), the
// contact point on the body [m], the outward normal, the overlap [m] and the normal force [N] of the contact law
// (models/hertz_contact.hpp geometry; normal_contact.hpp force with fresh contact states, i.e. the hertz-type
// laws; friction is not included). The net force is the vector sum of these forces on the agglomerate (the bond
// forces are internal and cancel); at equilibrium it vanishes, and net_force_relative_to_preload = |net| / F_plate.
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "core/placement.hpp"
#include "io/case.hpp"
#include "solver/system.hpp"

namespace ibond {

/// state: the settled start state of sys; plate_z_m: the plate face at that time (plate_z0 - d(t0)).
nlohmann::json placementReport(const Case& c, const System& sys, const std::vector<double>& state, double plate_z_m,
                               const std::optional<PlacementRecord>& placement);

/// Writes dir/placement.json (temporary name + rename).
void writePlacementReport(const std::filesystem::path& dir, const nlohmann::json& report);

}  // namespace ibond
