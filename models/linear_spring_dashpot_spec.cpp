// Registry entry of the linear spring–dashpot contact.
// The force law is in linear_spring_dashpot.hpp.
#include "models/model_specs.hpp"

namespace ibond {

ModelSpec linearSpringDashpotContactSpec() {
  return {"contact", "linear_spring_dashpot",
          "linear spring-dashpot (Kelvin-Voigt) normal contact F = k_n delta + c_n d(delta)/dt (Cundall & Strack "
          "1979), c_n = 2 zeta sqrt(m* k_n), zeta = -ln e / sqrt(pi^2 + ln^2 e) (e reached when the overlap returns "
          "to zero)",
          {{"normal_stiffness_N_per_m", "N/m", 1e5, 0, kInf, true, "k_n, the normal spring stiffness"},
           {"restitution_coefficient", "1", 0.5, 0, 1, true,
            "normal restitution e of a binary impact (inertial mode; the dashpot is off in the quasi-static mode)"}}};
}

}  // namespace ibond
