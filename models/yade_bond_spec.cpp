// Registry entry of the yade_cohfrict bond (Yade's CohFrictPhys, fragile; the law is in yade_bond.hpp).
#include "models/model_specs.hpp"

namespace ibond {

ModelSpec yadeBondSpec() {
  const std::vector<ParamSpec> common = commonBondParams();
  std::vector<ParamSpec> p{
      {"youngs_modulus_Pa", "Pa", 1e9, 0, 1e13, true, "E of Yade's CohFrictMat: kn = 2 E r_i r_j / (r_i + r_j)"},
      {"stiffness_ratio", "1", 0.3, 0, 100, true, "ks / kn (Yade's CohFrictMat poisson)"},
      {"alpha_kr", "1", 2, 0, kInf, false, "alphaKr: bending stiffness kr = alpha_kr ks r_i r_j"},
      {"alpha_ktw", "1", 2, 0, kInf, false, "alphaKtw: twisting stiffness ktw = alpha_ktw ks r_i r_j"},
      {"normal_cohesion_Pa", "Pa", 1e7, 0, kInf, true,
       "sigma_c: normal strength F_n,max = sigma_c min(r_i, r_j)^2; breaks when f_n >= F_n,max (tension)"},
      {"shear_cohesion_Pa", "Pa", 1e7, 0, kInf, true,
       "tau_c: shear strength F_s,max = tau_c min(r_i, r_j)^2; breaks when |F_s| >= F_s,max + F_n tan(phi) "
       "(F_n compression positive)"},
      {"friction_angle_rad", "rad", 0.5235987755982988, 0, 1.5, false,
       "phi of the shear criterion (Yade's frictionAngle; 30 deg = 0.5236)"},
      {"per_bond_values", "1", 0, 0, 1, false,
       "1: kn, ks, kr, ktw and the strengths per bond from the bonds.csv columns kn_N_per_m, ks_N_per_m, "
       "kr_Nm_per_rad, ktw_Nm_per_rad, normal_strength_N, shear_strength_N (required then; E, the ratios and "
       "cohesions are unused); 0: from the formulas"},
  };
  for (int k = 4; k < 7; ++k) p.push_back(common[k]);  // damping_ratio, strength_weibull_modulus, strength_seed
  return {"bond", "yade_cohfrict",
          "Yade's CohFrictPhys bond (fragile): linear springs f = (kn, ks, ks, ktw, kr, kr) u on ibond's total "
          "measures, breaks in tension at F_n,max or in shear at F_s,max + F_n tan(phi), then a contact (Yade 2023.02a "
          "Law2_ScGeom6D_CohFrictPhys_CohesionMoment)",
          p};
}

}  // namespace ibond
