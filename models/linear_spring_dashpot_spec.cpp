// Registry entry of the linear spring–dashpot contact.
// The force law is in linear_spring_dashpot.hpp.
#include "models/model_specs.hpp"

namespace ibond {

ModelSpec linearSpringDashpotContactSpec() {
  return {"contact", "linear_spring_dashpot",
          "linear spring-dashpot (Kelvin-Voigt) normal contact F = k_n delta + c_n d(delta)/dt (Cundall & Strack "
          "1979), c_n = 2 zeta sqrt(m* k_n), zeta = -ln e / sqrt(pi^2 + ln^2 e) (e reached when the overlap returns "
          "to zero)",
          {{"normal_stiffness_N_per_m", "N/m", 1e5, 0, kInf, true, "k_n, the normal spring stiffness of every contact"},
           {"restitution_coefficient", "1", 0.5, 0, 1, true,
            "normal restitution e of a binary impact (inertial mode; the dashpot is off in the quasi-static mode)"},
           {"stiffness_modulus_Pa", "Pa", kRequired, 0, kInf, true,
            "instead of normal_stiffness_N_per_m: k_n = E_L 2 r_a r_b / (r_a + r_b) per contact, a wall counting as "
            "r_b = r_a (k_n = E_L r on a pin or plate; Yade's Ip2_FrictMat_FrictMat_FrictPhys harmonic mean)",
            false, true},
           {"friction_coefficient", "1", 0, 0, 10, false,
            "Coulomb mu of a linear tangential spring k_t = r_t k_n (sphere-sphere and walls; the linear variant of "
            "hertz_mindlin's friction, hertz_mindlin_contact.hpp); 0 = frictionless"},
           {"tangential_stiffness_ratio", "1", 0.3, 0, 100, true, "r_t = k_t / k_n of the friction spring"},
           {"slip_time_s", "s", 1e-8, 0, 1, true, "tau_s of the regularised slip (as hertz_mindlin)"}},
          {{"normal_stiffness_N_per_m", "stiffness_modulus_Pa"}}};
}

}  // namespace ibond
