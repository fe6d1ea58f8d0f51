// Registry entry of the Hertz–Mindlin contact with Coulomb friction (law: hertz_mindlin_contact.hpp).
// restitution_coefficient (instead of damping_ratio) sets zeta by the normal Hertz impact map (hertz_spec.cpp); the
// tangential dashpot uses the same zeta, and so does the rolling dashpot (rolling_resistance.hpp).
#include "models/model_specs.hpp"
#include "models/registry.hpp"

namespace ibond {

ModelSpec hertzMindlinContactSpec() {
  return {"contact", "hertz_mindlin",
          "Hertz normal contact (as \"hertz\") plus a Mindlin tangential spring k_t = 8 G* sqrt(R* delta) with a "
          "Coulomb limit |f_t| <= mu F_n (Mindlin 1949; regularised slip, stick/slip located as roots), for "
          "sphere-sphere, sphere-plate and the pin's end face",
          {{"damping_ratio", "1", 0.3, 0, 100, false,
            "zeta of the normal and tangential dashpots (inertial mode only; quasi-static mode damps by drag)"},
           hertzDampingParams()[1],
           {"friction_coefficient", "1", 0.5, 0, 10, false, "Coulomb coefficient mu (sphere-sphere and walls)"},
           {"slip_time_s", "s", 1e-8, 0, 1, true,
            "tau_s of the regularised slip dw/dt = s(x) e / (|e| tau_s), x = |e| - mu F_n / k_t the excess over the "
            "cone, s a C^1 ramp (0 for x <= 0, x^2 / 2a below a = 0.01 of the cone radius, x - a/2 above); a sliding "
            "contact carries the overstress k_t tau_s |du/dt| above mu F_n"},
           {"rolling_friction_coefficient", "1", 0.0, 0, 1, false,
            "rolling resistance mu_r, 0 = off (Ai et al. 2011 type C elastic-plastic spring-dashpot: k_r = k_t R*^2, "
            "|M_r| <= mu_r R* F_n, dashpot 2 zeta sqrt(I_r k_r) below the limit; plastic rolling with the slip time)"}},
          {{"damping_ratio", "restitution_coefficient"}}};
}

}  // namespace ibond
