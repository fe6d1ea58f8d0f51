// Construction of the yade_cohfrict bond law (equations in yade_bond.hpp).
#include "models/yade_bond.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace ibond {

BondLaw makeYadeBondLaw(const ModelParams& p, const std::optional<BondValues>& values, double r_i, double r_j,
                        double Rb, double L0, double m_eff, double I_eff) {
  BondValues v;
  if (p["per_bond_values"] != 0) {
    if (!values)
      throw std::invalid_argument("bond.per_bond_values = 1 needs the bonds.csv columns kn_N_per_m, ks_N_per_m, "
                                  "kr_Nm_per_rad, ktw_Nm_per_rad, normal_strength_N, shear_strength_N");
    v = *values;
  } else {  // Yade's formulas (Ip2_CohFrictMat_CohFrictMat_CohFrictPhys as documented in yade_bond.hpp)
    const double E = p["youngs_modulus_Pa"], rmin = std::min(r_i, r_j);
    v.kn_N_per_m = 2 * E * r_i * r_j / (r_i + r_j);
    v.ks_N_per_m = p["stiffness_ratio"] * v.kn_N_per_m;
    v.kr_Nm_per_rad = p["alpha_kr"] * v.ks_N_per_m * r_i * r_j;
    v.ktw_Nm_per_rad = p["alpha_ktw"] * v.ks_N_per_m * r_i * r_j;
    v.normal_strength_N = p["normal_cohesion_Pa"] * rmin * rmin;
    v.shear_strength_N = p["shear_cohesion_Pa"] * rmin * rmin;
  }
  BondLaw law;
  law.model = BondModel::YadeCohFrict;
  law.nw = 0;
  law.Rb = Rb;
  law.L0 = L0;
  law.A = std::numbers::pi * Rb * Rb;  // nominal section: stresses in events.csv (F / A), not a stiffness
  law.I = law.A * Rb * Rb / 4;
  law.J = 2 * law.I;
  law.K << v.kn_N_per_m, v.ks_N_per_m, v.ks_N_per_m, v.ktw_Nm_per_rad, v.kr_Nm_per_rad, v.kr_Nm_per_rad;
  const double zeta = p["damping_ratio"];
  for (int k = 0; k < 6; ++k) law.C[k] = 2 * zeta * std::sqrt((k < 3 ? m_eff : I_eff) * law.K[k]);
  law.sigma_max = v.normal_strength_N / law.A;
  law.tau_max = v.shear_strength_N / law.A;
  law.tan_phi = std::tan(p["friction_angle_rad"]);
  return law;
}

}  // namespace ibond
