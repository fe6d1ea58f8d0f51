// Explicit DEM integrator on the System's inertial mode (solver.integrator = "explicit"): the forces, torques and
// internal-variable rates are System::rhs of the inertial mode (dv/dt = F/m, domega/dt = T/I, dw/dt), so the
// physics is the one the implicit integrators see; only the time stepping differs. One step of size h:
//   kick-drift      v' = v_n + h/2 a_n,  omega' = omega_n + h/2 alpha_n        (velocity Verlet, translation)
//                   x_{n+1} = x_n + h v'
//                   R_{n+1} = Rot(h omega') R_n  as Gibbs vectors: a = tan(|theta|/2) theta/|theta|, theta = h omega',
//                   g_{n+1} = (a + g + a x g) / (1 - a.g)   (quaternion product (1, a)(1, g), rotation.hpp; world
//                   frame omega; spheres: no gyroscopic term); a prescribed particle moves with its rates
//                   (x: dx/dt; omega = 2 (g' + g x g') / (1 + g.g) from g' = dg/dt), without kicks
//   internal vars   w_{n+1} = w_n + h dw/dt(y_n)        forward Euler (Maxwell w, slip states; h << tau)
//   force pass      a_{n+1} = f(t_{n+1}, y_{n+1}) with the velocities predicted as v_n + h a_n (second order for
//                   the velocity-dependent dashpot forces; the same pass gives the energy rates)
//   kick            v_{n+1} = v' + h/2 a_{n+1},  omega_{n+1} = omega' + h/2 alpha_{n+1}
//   quadratures     q_{n+1} = q_n + h/2 (qdot_n + qdot_{n+1})   (trapezoid: plate work, dashpot and Maxwell losses)
// Step size: h_n = S (sqrt(1 + zeta^2) - zeta) sqrt(m_min / K_n), K_n = max(K_bond,max, k_contact,max(y_n)),
// S = solver.explicit_safety_factor, zeta the largest dashpot damping ratio (System::maxDampingRatio; the factor is
// the central-difference stability limit of a damped oscillator, omega h <= 2 (sqrt(1 + zeta^2) - zeta), Belytschko
// & Hughes 1983: measured, S = 0.2 without it rang up the 5-sphere pyramid at zeta = 1), recomputed at every step: K_bond,max is the largest normal/shear bond stiffness (System::explicitCriticalStep),
// k_contact,max the largest normal stiffness dF/d(delta) of the contacts at their current overlaps
// (System::maxContactStiffness): contacts stiffen with overlap, so the bound follows them instead of assuming a
// maximal overlap. h is cut to land on the stop time.
// Events at step granularity, as explicit DEM codes do: the root functions System::roots are evaluated after every
// step, the bond breakage and friction stick/slip roots taken from the step's own force pass
// (System::rhsWithQuadratures with System::PassRoots: from the spring forces and tangential springs it computes
// anyway, as explicit codes check breakage in their force loop; they depend on positions, orientations, internal
// and slip states, which the second half kick leaves as they are, so the values are those a separate evaluation
// gives, bit for bit); a sign change between y_n and y_{n+1} (honouring the root directions) is reported as a root
// at t_{n+1}
// with the state y_{n+1} (Status::Root), so the run loop (simulation.cpp) breaks the bond / toggles the contact at
// that step with the same event log. interpolate() is linear between y_n and y_{n+1} (samples of the curve).
// reinit() (after a breakage, rebase, segment end) re-evaluates the forces at the given state.
#pragma once
#include <memory>

#include "solver/integrator.hpp"
#include "solver/system.hpp"

namespace ibond {

struct ExplicitOptions {
  double safety_factor = 0.1;  ///< S of the step h = S sqrt(m_min / K_max) (solver.explicit_safety_factor)
};

/// Step statistics of an explicit run (solver_stats.json "explicit").
struct ExplicitStats {
  double safety_factor = 0;
  double damping_factor = 1;                ///< sqrt(1 + zeta^2) - zeta
  double step_min_s = 0, step_max_s = 0;    ///< over the run (stop-time cuts excluded)
  double critical_step_bonds_s = 0;         ///< sqrt(m_min / K_bond,max)
  double critical_step_min_s = 0;           ///< smallest sqrt(m_min / K_n) met (contacts included)
  long contact_limited_steps = 0;           ///< steps where a contact was stiffer than every bond
};

/// The damping factor sqrt(1 + zeta^2) - zeta of the explicit step (header), zeta the largest dashpot damping ratio
/// of `sys`; the step is h = S factor sqrt(m_min / K_max). `ibond check` reports the step with it.
double explicitDampingFactor(const System& sys);
/// The explicit integrator over `sys` (inertial mode). opt: num_roots, root_directions, num_quadratures; the
/// tolerances and linear-solver options are unused; the quadratures are always the kNumQuadratures energy rates of
/// System. Throws SolverError for a quasi-static system.
std::unique_ptr<Integrator> makeExplicitIntegrator(System& sys, Integrator::Options opt, ExplicitOptions eo, double t0,
                                                   const double* y0);
/// The step statistics of an integrator made by makeExplicitIntegrator (nullptr for any other).
const ExplicitStats* explicitStats(const Integrator& integ);

}  // namespace ibond
