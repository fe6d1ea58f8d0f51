// Registry entry of the JKR adhesive contact . Force law: jkr_contact.hpp.
#include "models/model_specs.hpp"

namespace ibond {

ModelSpec jkrContactSpec() {
  return {"contact", "jkr",
          "JKR adhesive elastic normal contact (Johnson, Kendall & Roberts 1971): delta = a^2/R* - sqrt(2 pi W a/E*), "
          "F = 4 E* a^3/(3 R*) - sqrt(8 pi W E* a^3) on the stable branch, detachment at delta_c = -(3/4) "
          "(pi^2 W^2 R*/E*^2)^(1/3), pull-off force 3/2 pi W R*",
          {{"work_of_adhesion_J_per_m2", "J/m^2", 0.1, 0, 10, false,
            "W = 2 x surface energy for like surfaces (0 = Hertz)"},
           {"damping_ratio", "1", 0, 0, 100, false,
            "zeta of an optional Tsuji dashpot 2 zeta sqrt(m* k_H(delta)) d(delta)/dt in contact (k_H = 2 E* sqrt(R* "
            "delta); inertial mode only)"}}};
}

}  // namespace ibond
