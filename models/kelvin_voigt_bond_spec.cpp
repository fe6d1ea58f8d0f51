// Registry entry of the Kelvin–Voigt bond with an instantaneous series spring (Findley, Lai & Onaran 1976, ch. 5;
// equations and the reason for the series spring in kelvin_voigt_bond.hpp).
#include "models/model_specs.hpp"
#include "models/registry.hpp"

namespace ibond {

ModelSpec kelvinVoigtBondSpec() {
  auto p = commonBondParams();
  for (const ParamSpec& q : maxwellTimeParams()) p.push_back(q);
  ParamSpec rg{"instantaneous_stiffness_ratio", "1", 100.0, 0, kInf, true,
               "r_g: instantaneous spring r_g K in series with the Kelvin-Voigt element (spring K from youngs_modulus_Pa, "
               "retardation time tau from viscosity); a pure Kelvin-Voigt bond as r_g -> inf (stiffer system)"};
  rg.max_exclusive = true;
  p.push_back(rg);
  return {"bond", "kelvin_voigt",
          "Kelvin-Voigt bond with an instantaneous series spring: per mode f_k = r_g K_k (u_k - w_k), dw_k/dt = "
          "(f_k - K_k w_k) / (K_k tau_k); creep u = F/(r_g K) + F/K (1 - e^(-t/tau)) (Findley, Lai & Onaran 1976)",
          p};
}

}  // namespace ibond
