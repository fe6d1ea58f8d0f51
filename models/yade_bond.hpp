// Yade's cohesive-frictional bond (`CohFrictPhys` with Ip2_CohFrictMat_CohFrictMat_CohFrictPhys and
// Law2_ScGeom6D_CohFrictPhys_CohesionMoment, fragile, as run for ../shared/data/peer-yade, Yade 2023.02a) written in
// ibond's total, objective bond measures (bond_kinematics.hpp). Model name `yade_cohfrict`; an elastic law (no
// internal variables), dispatched as BondModel::YadeCohFrict.
//
// Per bond, with radii r_i, r_j (Yade's documented formulas; or the six bonds.csv columns, per_bond_values = 1):
//   kn  = 2 E r_i r_j / (r_i + r_j)    [N/m]       ks  = (ks/kn) kn               [N/m]
//   kr  = alpha_kr  ks r_i r_j         [N m/rad]   ktw = alpha_ktw ks r_i r_j     [N m/rad]
//   F_n,max = sigma_c min(r_i, r_j)^2  [N]         F_s,max = tau_c min(r_i, r_j)^2 [N]
// Modes K = (kn, ks, ks, ktw, kr, kr), f_k = K_k u_k, Q = -B^T f, stored energy 1/2 sum K_k u_k^2, stress-free at
// t = 0 (u = 0 at creation). u_n = L - L0: f_n = kn (L - L0) > 0 in tension is Yade's Fn = kn (un - un0) with the
// sign reversed (Yade: compression positive). Shear arms a = (r_i, r_j) (BondReference::arm_i, arm_j): u_s is the
// relative displacement of Yade's contact point, v_rel = (v_j - v_i)(r_i + r_j)/L + w_j x (-r_j n) - w_i x (r_i n)
// (ScGeom::getIncidentVel, avoidGranularRatcheting), integrated. u_t, u_b: relative twist and bending rotation.
// Optional parallel dashpot c_k = 2 zeta sqrt(m_eff K_k) (inertial mode; Yade's non-viscous local damping has no
// smooth counterpart, README "Peer comparison with Yade").
//
// Breakage (fragile, Law2_ScGeom6D_CohFrictPhys_CohesionMoment), two root functions per bond:
//   tension:  f_n >= F_n,max                               g_t = 1 - f_n / F_n,max
//   shear:    |F_s| >= F_s,max + Fn tan(phi), Fn = -f_n    g_s = 1 - (|F_s| + f_n tan(phi)) / F_s,max
// (F_s = (f_s1, f_s2); the moments do not enter). The roots use bondStresses (maxwell_bond.hpp), which for this law
// returns (f_n / A, (|F_s| + f_n tan(phi)) / A) with the nominal section A = pi R_b^2, and the strengths are stored
// as F_n,max / A and F_s,max / A, so events.csv keeps its stress columns in Pa. F_s,max + Fn tan(phi) stays > 0
// while the bond is intact because F_n,max < F_s,max / tan(phi) for the peer data (sigma_c = tau_c, phi = 30 deg).
// After breakage the pair is a contact of the case's [contact] model (the peer cases: linear_spring_dashpot with
// stiffness_modulus_Pa, frictionless).
//
// Differences from Yade, by design (the measures are total, Yade's shear, bending and twist incremental):
//  * Yade rotates the stored shear force with the contact frame and adds ks du_s; ibond evaluates ks u_s from body-
//    fixed vectors. Both are objective and agree to first order in the rotations; they differ at second order
//    (terms ~ u_s theta with theta the bond rotation, theta ~ 1e-2 rad to the peak here), i.e. ~1 % of the shear force.
//  * Yade's moments are Mb = -kr sum(d theta_b) along the path; ibond's u_b, u_t are sines of the relative rotation
//    (bond_kinematics.hpp): equal to O(theta^3).
//  * After a shear breakage Yade keeps the interaction as a frictional contact at its rest length (Fn = kn (un - un0)
//    with un0 of the bond, Coulomb |Fs| <= Fn tan(phi)) until it separates; ibond switches to the case's contact
//    model at delta = r_i + r_j - L (frictionless), so a gapped shear-broken pair carries no force until it touches.
// Sources: Yade 2023.02a documentation of CohFrictPhys / Law2_ScGeom6D_CohFrictPhys_CohesionMoment and
// ../shared/data/peer-yade/README.md (the formulas as run).
#pragma once
#include "core/types.hpp"
#include "models/maxwell_bond.hpp"

namespace ibond {

/// The law of one yade_cohfrict bond. values: the bond's bonds.csv columns (required when per_bond_values = 1);
/// r_i, r_j the particle radii [m]; Rb the nominal bond radius [m] (bonds.csv radius_m); L0 centre distance [m];
/// m_eff, I_eff as for makeBondLaw. Throws std::invalid_argument when per_bond_values = 1 and values is empty.
BondLaw makeYadeBondLaw(const ModelParams& p, const std::optional<BondValues>& values, double r_i, double r_j,
                        double Rb, double L0, double m_eff, double I_eff);

/// The shear lever arms of the law (bond_kinematics.hpp): (r_i, r_j).
inline void setYadeShearArms(BondReference& ref, double r_i, double r_j) { ref.arm_i = r_i, ref.arm_j = r_j; }

}  // namespace ibond
