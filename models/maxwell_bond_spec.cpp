// Registry entries of the solid-bond models (Potyondy & Cundall 2004 bonded-particle model as used in MUSEN;
// Maxwell viscoelastic modes after Kozhar et al. 2015, the seed paper). The force law is in maxwell_bond.hpp.
#include "models/registry.hpp"
#include "models/model_specs.hpp"

namespace ibond {

std::vector<ParamSpec> commonBondParams() {
  return {
      {"youngs_modulus_Pa", "Pa", 5e9, 0, 1e13, true, "bond Young's modulus E (K_n = E A / L0, K_b = E I / L0)"},
      {"poisson_ratio", "1", 0.25, -1, 0.5, true, "bond Poisson ratio nu, G = E / (2 (1 + nu))"},
      {"tensile_strength_Pa", "Pa", 5e7, 0, kInf, true,
       "sigma_max: breaks when f_n/A + |M_b| R_b / I >= sigma_max (f_n > 0 in tension)"},
      {"shear_strength_Pa", "Pa", 5e7, 0, kInf, true, "tau_max: breaks when |F_s|/A + |M_t| R_b / J >= tau_max"},
      {"damping_ratio", "1", 0.5, 0, 100, false,
       "parallel dashpot per mode, c_k = 2 zeta sqrt(m_eff K_k) (kelvin_voigt: r_g K_k, its instantaneous spring; "
       "inertial mode only; quasi-static mode damps by drag)"},
      {"strength_weibull_modulus", "1", 0, 0, 1000, false,
       "m of a Weibull scatter of sigma_max and tau_max per bond (median = the given strength); 0 = off "
       "(strength_scatter.hpp)"},
      {"strength_seed", "1", 1, 0, 9007199254740992.0, false,
       "seed (integer) of the strength scatter: same seed, same bond strengths"},
  };
}

std::vector<ParamSpec> maxwellTimeParams() {
  std::vector<ParamSpec> p{{"viscosity_Pa_s", "Pa s", 1e9, 0, kInf, true,
                            "eta: relaxation time tau = eta/E (normal, bending) and eta/G (shear, twist)"}};
  for (const char* mode : {"normal", "shear", "twist", "bending"})
    p.push_back({std::string("tau_") + mode + "_s", "s", 0, 0, kInf, false,
                 std::string("override of the ") + mode + " relaxation time (0 = from viscosity, inf = elastic)"});
  return p;
}

ModelSpec maxwellBondSpec() {
  auto p = commonBondParams();
  for (const ParamSpec& q : maxwellTimeParams()) p.push_back(q);
  return {"bond", "maxwell",
          "Maxwell viscoelastic bond: per mode spring K_k in series with a dashpot, f_k = K_k (u_k - w_k), "
          "dw_k/dt = (u_k - w_k) / tau_k (Kozhar et al. 2015)",
          p};
}

ModelSpec elasticBondSpec() {
  return {"bond", "elastic",
          "linear elastic bond (Potyondy & Cundall 2004, total form): f_k = K_k u_k; the Maxwell bond with eta -> inf",
          commonBondParams()};
}

}  // namespace ibond
