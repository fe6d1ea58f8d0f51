// Registry entry of the Burgers (four-parameter) bond (Findley, Lai & Onaran 1976, ch. 5; equations in burgers_bond.hpp).
#include "models/model_specs.hpp"
#include "models/registry.hpp"

namespace ibond {

ModelSpec burgersBondSpec() {
  auto p = commonBondParams();
  for (const ParamSpec& q : maxwellTimeParams()) p.push_back(q);
  ParamSpec r{"kelvin_modulus_ratio", "1", 1.0, 0, kInf, true,
              "r = K2 / K1: spring of the Kelvin-Voigt element (K1 from youngs_modulus_Pa, the Maxwell spring)"};
  r.max_exclusive = true;
  p.push_back(r);
  p.push_back({"kelvin_viscosity_Pa_s", "Pa s", 1e8, 0, kInf, true,
               "eta2 of the Kelvin-Voigt element: tau2 = eta2 / (r E) (normal, bending), eta2 / (r G) (shear, twist); "
               "inf = a Maxwell bond"});
  return {"bond", "burgers",
          "Burgers bond: per mode a Maxwell element (K1, tau1) in series with a Kelvin-Voigt element (K2 = r K1, tau2), "
          "f = K1 (u - w1 - w2), dw1/dt = f / (K1 tau1), dw2/dt = (f - K2 w2) / (K2 tau2) (Findley, Lai & Onaran 1976)",
          p};
}

}  // namespace ibond
