// Maxwell viscoelastic solid bond (the seed paper's best model: Kozhar et al., Adv. Powder Technol. 2015) on the
// bonded-particle model of Potyondy & Cundall (2004), split into its elastic, viscous and breakage parts.
//
// Modes k = (n, s1, s2, t, b1, b2) with the measures u_k of bond_kinematics.hpp. Cylinder of radius R_b:
//   A = pi R_b^2, I = pi R_b^4 / 4, J = pi R_b^4 / 2, G = E / (2 (1 + nu)), L0 = centre distance at creation
//   K = (E A, G A, G A, G J, E I, E I) / L0
// Elastic part   (spring):   f_k^el = K_k (u_k - w_k)
// Viscous part   (Maxwell):  dw_k/dt = (u_k - w_k) / tau_k,  tau = eta/E (n, b), eta/G (s, t); 1/tau = 0: elastic bond
//                (damping):  f_k^d = c_k du_k/dt, c_k = 2 zeta sqrt(m_eff K_k)  (parallel dashpot, inertial mode)
// Particle loads Q = -B^T (f^el + f^d) (virtual work, see bond_kinematics.hpp).
// Breakage part (Potyondy & Cundall 2004, eq. 14-15, as in MUSEN), on the spring forces:
//   sigma = f_n / A + |M_b| R_b / I  >= sigma_max   (f_n > 0 in tension, M_b = (f_b1, f_b2))
//   tau   = |F_s| / A + |M_t| R_b / J >= tau_max    (F_s = (f_s1, f_s2), M_t = f_t)
#pragma once
#include <array>
#include <cmath>

#include "models/bond_kinematics.hpp"
#include "models/registry.hpp"

namespace ibond {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Vec12 = Eigen::Matrix<double, 12, 1>;
/// Most internal variables of one bond (burgers: two per mode); a bond's w are the first BondLaw::nw entries of a VecW.
constexpr int kMaxInternal = 12;
using VecW = Eigen::Matrix<double, kMaxInternal, 1>;

/// Which force law a bond follows (dispatched per bond in the hot loops, no virtual calls; see bond_law.hpp).
/// Maxwell covers the elastic bond (invTau = 0, no internal variables).
enum class BondModel : unsigned char { Maxwell, Zener, ElasticPlastic, KelvinVoigt, Burgers, YadeCohFrict };

/// Per-bond constants of the law.
struct BondLaw {
  BondModel model = BondModel::Maxwell;
  int nw = 6;                  ///< number of internal variables (integrator states): 0 elastic, 12 burgers, else 6
  Vec6 K = Vec6::Zero();       ///< stiffness per mode [N/m (n, s), N m/rad (t, b)]
  Vec6 Kinf = Vec6::Zero();    ///< zener: relaxed (parallel) spring per mode; 0 otherwise (zener_bond.hpp)
  Vec6 K2 = Vec6::Zero();      ///< kelvin_voigt: instantaneous series spring r_g K; burgers: Kelvin–Voigt spring r K
  Vec6 invTau2 = Vec6::Zero(); ///< burgers: 1 / tau2 of the Kelvin–Voigt element [1/s] (burgers_bond.hpp)
  Vec6 ey = Vec6::Zero();      ///< elastic_plastic: yield displacement f_y / K per mode (elastic_plastic_bond.hpp)
  double invTauP = 0;          ///< elastic_plastic: 1 / tau_p [1/s] (Perzyna regularisation)
  double eps_fail = 0;         ///< elastic_plastic: failure plastic strain (inf = off)
  double L0 = 0;               ///< bond length [m]
  Vec6 C = Vec6::Zero();       ///< parallel dashpot per mode [N s/m, N m s/rad]
  Vec6 invTau = Vec6::Zero();  ///< 1 / tau_k [1/s]; 0 for an elastic mode
  double A = 0, I = 0, J = 0, Rb = 0;  ///< section [m^2], second moments [m^4], radius [m]
  double sigma_max = 0, tau_max = 0;   ///< strengths [Pa]
  double tan_phi = 0;                  ///< yade_cohfrict: tan of the friction angle of the shear criterion
};

/// Builds the law of one bond from the model parameters (maxwell, elastic, zener, elastic_plastic) and its geometry.
/// The strengths are the given ones; the Weibull scatter is applied by the caller (strength_scatter.hpp).
/// m_eff, I_eff: reduced mass [kg] and moment of inertia [kg m^2] of the pair (for the damping ratio).
BondLaw makeBondLaw(const ModelParams& p, double Rb, double L0, double m_eff, double I_eff);

/// Elastic part: spring forces f^el = K (u - w).
template <class S>
Eigen::Matrix<S, 6, 1> springForces(const BondLaw& law, const Eigen::Matrix<S, 6, 1>& u, const VecW& w) {
  Eigen::Matrix<S, 6, 1> f;
  for (int k = 0; k < 6; ++k) f[k] = law.K[k] * (u[k] - w[k]);
  return f;
}

/// Particle loads Q = -B^T (f^el + C B V): (F_i, T_i, F_j, T_j). V = (v_i, w_i, v_j, w_j), or nullptr.
template <class S>
Eigen::Matrix<S, 12, 1> bondLoads(const BondLaw& law, const BondKinematics<S>& kin, const Eigen::Matrix<S, 6, 1>& fel,
                                  const Vec12* V) {
  Eigen::Matrix<S, 6, 1> f = fel;
  if (V) {
    const Eigen::Matrix<S, 6, 1> udot = kin.B * V->template cast<S>();
    for (int k = 0; k < 6; ++k) f[k] += law.C[k] * udot[k];
  }
  return -(kin.B.transpose() * f);
}

/// Viscous part: Maxwell rates dw/dt = (u - w) / tau into r[0..6).
inline void maxwellRates(const BondLaw& law, const Vec6& u, const VecW& w, VecW& r) {
  for (int k = 0; k < 6; ++k) r[k] = law.invTau[k] * (u[k] - w[k]);
}

/// Breakage part: (tensile stress sigma, shear stress tau) [Pa] from the spring forces. yade_cohfrict
/// (yade_bond.hpp): (f_n / A, (|F_s| + f_n tan(phi)) / A), the moments do not enter.
inline std::array<double, 2> bondStresses(const BondLaw& law, const Vec6& fel) {
  if (law.model == BondModel::YadeCohFrict)
    return {fel[0] / law.A, (std::hypot(fel[1], fel[2]) + fel[0] * law.tan_phi) / law.A};
  const double sigma = fel[0] / law.A + std::hypot(fel[4], fel[5]) * law.Rb / law.I;
  const double tau = std::hypot(fel[1], fel[2]) / law.A + std::abs(fel[3]) * law.Rb / law.J;
  return {sigma, tau};
}

/// Stored elastic energy 1/2 sum K (u - w)^2 [J].
inline double bondEnergy(const BondLaw& law, const Vec6& u, const VecW& w) {
  return 0.5 * (law.K.array() * (u - w.head<6>()).array().square()).sum();
}

}  // namespace ibond
