// Registry entry of the DMT adhesive contact . Force law: dmt_contact.hpp.
#include "models/model_specs.hpp"

namespace ibond {

ModelSpec dmtContactSpec() {
  return {"contact", "dmt",
          "DMT adhesive normal contact (Derjaguin, Muller & Toporov 1975): F = 4/3 E* sqrt(R*) delta^(3/2) - 2 pi W R* "
          "in contact, optional van der Waals tail F = -A R*/(6 D^2), D = max(-delta, D0), A = 12 pi W D0^2",
          {{"work_of_adhesion_J_per_m2", "J/m^2", 0.1, 0, 10, false, "W; pull-off force 2 pi W R*"},
           {"vdw_cutoff_distance_m", "m", 0, 0, 1e-6, false,
            "D0, the van der Waals cut-off distance of the tail outside contact (0 = no tail)"},
           {"vdw_range_m", "m", kInf, 0, kInf, true, "the tail is cut (set to zero) beyond a separation of vdw_range_m"},
           {"damping_ratio", "1", 0, 0, 100, false,
            "zeta of an optional Tsuji dashpot 2 zeta sqrt(m* k_H(delta)) d(delta)/dt in contact (k_H = 2 E* sqrt(R* "
            "delta); inertial mode only)"}}};
}

}  // namespace ibond
