// Construction of the bond law constants: Maxwell / elastic (equations in maxwell_bond.hpp), Zener (zener_bond.hpp),
// elastic–perfectly-plastic (elastic_plastic_bond.hpp), Kelvin–Voigt (kelvin_voigt_bond.hpp), Burgers (burgers_bond.hpp).
#include "models/maxwell_bond.hpp"

#include <numbers>

namespace ibond {

BondLaw makeBondLaw(const ModelParams& p, double Rb, double L0, double m_eff, double I_eff) {
  const double E = p["youngs_modulus_Pa"], nu = p["poisson_ratio"], G = E / (2 * (1 + nu));
  BondLaw law;
  law.Rb = Rb;
  law.L0 = L0;
  law.A = std::numbers::pi * Rb * Rb;
  law.I = std::numbers::pi * std::pow(Rb, 4) / 4;
  law.J = 2 * law.I;
  law.K << E * law.A, G * law.A, G * law.A, G * law.J, E * law.I, E * law.I;
  law.K /= L0;
  const double zeta = p["damping_ratio"];
  for (int k = 0; k < 6; ++k) law.C[k] = 2 * zeta * std::sqrt((k < 3 ? m_eff : I_eff) * law.K[k]);
  law.sigma_max = p["tensile_strength_Pa"];
  law.tau_max = p["shear_strength_Pa"];
  law.nw = p.model == "elastic" ? 0 : p.model == "burgers" ? 12 : 6;
  if (p.model == "maxwell" || p.model == "zener" || p.model == "kelvin_voigt" || p.model == "burgers") {
    const double eta = p["viscosity_Pa_s"];
    auto rate = [&](const char* key, double modulus) {
      const double tau = p[key];
      if (tau > 0) return std::isinf(tau) ? 0.0 : 1.0 / tau;  // explicit override (inf = elastic)
      return std::isinf(eta) ? 0.0 : modulus / eta;           // tau = eta / E or eta / G
    };
    const double rn = rate("tau_normal_s", E), rs = rate("tau_shear_s", G), rt = rate("tau_twist_s", G),
                 rb = rate("tau_bending_s", E);
    law.invTau << rn, rs, rs, rt, rb, rb;
  }
  if (p.model == "zener") {
    law.model = BondModel::Zener;
    law.Kinf = p["relaxed_modulus_ratio"] * law.K;
  } else if (p.model == "kelvin_voigt") {
    law.model = BondModel::KelvinVoigt;
    law.K2 = p["instantaneous_stiffness_ratio"] * law.K;
    // the parallel dashpot damps the ringing of the spring the particles see, the instantaneous one
    for (int k = 0; k < 6; ++k) law.C[k] = 2 * zeta * std::sqrt((k < 3 ? m_eff : I_eff) * law.K2[k]);
  } else if (p.model == "burgers") {
    law.model = BondModel::Burgers;
    const double r = p["kelvin_modulus_ratio"], eta2 = p["kelvin_viscosity_Pa_s"];
    law.K2 = r * law.K;
    // tau2 = eta2 / (r E) (normal, bending), eta2 / (r G) (shear, twist); eta2 = inf: the element never moves
    const double rn = std::isinf(eta2) ? 0.0 : r * E / eta2, rs = std::isinf(eta2) ? 0.0 : r * G / eta2;
    law.invTau2 << rn, rs, rs, rs, rn, rn;
  } else if (p.model == "elastic_plastic") {
    law.model = BondModel::ElasticPlastic;
    const double sy = p["yield_stress_Pa"], ty = p["shear_yield_stress_Pa"];
    // yield forces: sigma_y A, tau_y A, tau_y J / R_b, sigma_y I / R_b (first yield of the extreme fibre)
    Vec6 fy;
    fy << sy * law.A, ty * law.A, ty * law.A, ty * law.J / Rb, sy * law.I / Rb, sy * law.I / Rb;
    law.ey = fy.cwiseQuotient(law.K);
    law.invTauP = 1.0 / p["plastic_regularisation_time_s"];
    law.eps_fail = p["failure_plastic_strain"];
  }
  return law;
}

}  // namespace ibond
