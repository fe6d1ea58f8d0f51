// Settled start of a preloaded inertial run (see settle.hpp).
#include "solver/settle.hpp"

#include <string>

#include "core/errors.hpp"
#include "solver/relaxation.hpp"

namespace ibond {

RelaxationStats settleOnce(Relaxer& relaxer, double t, double* y, double h_ref, double dtau0) {
  return relaxer.relax(t, y, h_ref, kRelaxationTolerance, kSettleMaxIterations, dtau0);
}

void checkSettled(const RelaxationStats& rs) {
  if (rs.interrupted)
    throw SolverError("the wall-time budget (--wall-time-limit-s) was spent while settling under the preload, "
                      "before t = 0: no results (residual " + std::to_string(rs.residual) + " after " +
                      std::to_string(rs.iterations) + " iterations)");
  if (rs.needs_rebuild)
    throw SolverError("settling under the preload moved a particle by half the neighbour-list skin " +
                      std::string("(solver.neighbour_skin_ratio) more often than the list can be rebuilt; residual ") +
                      std::to_string(rs.residual) + " after " + std::to_string(rs.iterations) + " iterations");
  // Not converged to 1e-2 but below 1: what still moves is a slow mechanism (e.g. a frictional contact creeping at
  // its cone, or a spin about the line of two point contacts) that moves no component by one error weight within
  // h_ref — the integrator resolves it like any slow drift.
  if (!rs.converged && !(rs.residual < 1.0))
    throw SolverError("settling under the preload did not converge (residual " + std::to_string(rs.residual) +
                      " after " + std::to_string(rs.iterations) +
                      " iterations): the agglomerate found no rest on the pin under [plate] "
                      "preload_displacement_m; try a contact model with friction, another [agglomerate.placement] "
                      "or a larger preload");
}

long settleUnderPreload(Relaxer& relaxer, double t, double* y, double h_ref) {
  const RelaxationStats rs = settleOnce(relaxer, t, y, h_ref);
  checkSettled(rs);
  return rs.factorizations;
}

std::vector<double> settledInertialStart(const Agglomerate& agglomerate, const SystemConfig& inertial_config,
                                         const System& target, const SolverInput& solver, const Segment& first) {
  SystemConfig qc = inertial_config;
  qc.mode = SolverMode::QuasiStatic;
  System twin(agglomerate, qc);
  twin.plate() = {first.t_start, first.d_start, first.v};
  std::vector<double> yq(twin.size()), atol(twin.size()), y(target.size());
  twin.initialState(yq.data());
  if (solver.remove_loose_particles)  // as the run does
    removeLooseParticles(twin, first.t_start, yq.data(), solver.loose_fragment_max_particles);
  target.initialState(y.data());
  twin.absoluteTolerances(solver, atol.data());
  Relaxer relaxer(twin, solver, atol);
  settleUnderPreload(relaxer, first.t_start, yq.data(), solver.max_step_s);
  const int Dq = twin.dofs(), Dt = target.dofs();
  for (int p = 0; p < twin.numParticles(); ++p)
    for (int k = 0; k < Dq; ++k) y[Index(p) * Dt + k] = yq[Index(p) * Dq + k];  // x, g; velocities stay 0
  const Index qs0 = Index(twin.numParticles()) * Dq, in0 = Index(target.numParticles()) * Dt;
  for (Index k = 0; k < twin.fastComponents() - qs0; ++k) y[in0 + k] = yq[qs0 + k];  // contact slip states
  for (int b = 0; b < twin.numBonds(); ++b)
    for (int k = 0; k < twin.internalCount(b); ++k) y[target.internalOffset(b) + k] = yq[twin.internalOffset(b) + k];
  return y;
}

}  // namespace ibond
