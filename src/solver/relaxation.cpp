// Pseudo-transient relaxation to equilibrium at a quasi-static event (see relaxation.hpp).
#include "solver/relaxation.hpp"

#include "solver/local_block.hpp"

#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace ibond {
namespace {
/// A kept factorisation is used for chord steps while each contracts the residual at least this much.
constexpr double kChordContraction = 0.25;
/// Smallest fraction of a blown-up SER step tried by backtracking (1/2, 1/4, 1/8).
constexpr double kMinBacktrack = 0.125;  // (exact in binary)
/// GMRES of a fresh step: Krylov dimension and relative residual tolerance (2-norm). The tolerance must be tight:
/// the convergence test looks at the residual velocity only, and with 1e-4 the soft modes were left unrelaxed
/// (small force, large remaining displacement), so the cascades of the default case broke 5 bonds instead of the
/// 25 of the direct solves; with 1e-8 they broke 25.
constexpr int kKrylovDim = 40;
constexpr double kKrylovTol = 1e-8;
/// Once GMRES needs more iterations than this on the kept factorisation, the next fresh step factorises (a
/// factorisation costs ~60 KLU solves at N = 1000). Measured on the N = 1000 agglomerate loaded to 2 um (4 breakage
/// events, 16 bonds), Krylov dimension 10 without this rule -> 40 with it (and the integrator keeping its
/// preconditioner, ida_integrator.cpp): event handling 52 s -> 37 s, relaxation factorisations 63 -> 31 (README).
constexpr int kKrylovRefactorIters = 12;
/// Local phase: at most this many iterations, and only while its active set is at most this fraction of the fast
/// components (beyond it the sub-system is no longer cheap).
constexpr int kMaxLocalIterations = 100;
constexpr double kMaxLocalFraction = 0.25;
/// Energy merit: after a fresh step that lowered the potential, dtau grows by at least this factor (relaxation.hpp).
constexpr double kEnergyGrowth = 2.0;
}  // namespace

Relaxer::Relaxer(System& sys, double rtol, std::vector<double> atol, const SparseLu& sparse_lu,
                 bool chord_steps, bool krylov, int local_layers, RelaxationMerit merit)
    : sys_(sys), rtol_(rtol), atol_(std::move(atol)), ns_(sys.fastComponents()), tmax_(sys.fastTimeScales()),
      ctx_(makeContext()), energy_merit_(merit == RelaxationMerit::Energy && sys.hasPotential()),
      chord_steps_(chord_steps), krylov_(krylov), local_layers_(local_layers) {
  const Index n = sys.size();
  // The leading ns_ x ns_ block: the fast components come first in the layout (System).
  std::vector<Index> fast(ns_);
  std::iota(fast.begin(), fast.end(), Index(0));
  fast_pattern_ = sys.pattern().principal(fast, fast_slots_);
  fast_diag_ = fast_pattern_.diagonalSlots();
  x_ = makeVector(ns_, ctx_.get());
  b_ = makeVector(ns_, ctx_.get());
  A_ = makeSparseMatrix(fast_pattern_, ctx_.get());
  ls_ = makeTimedSolver(makeSparseLu(x_.get(), A_.get(), sparse_lu, ctx_.get()), &timers_, ctx_.get());
  check(SUNLinSolInitialize(ls_.get()), "SUNLinSolInitialize (relaxation)");
  jac_.resize(sys.pattern().nnz());
  jfast_.resize(fast_slots_.size());
  f_.resize(n);
  ytry_.resize(n);
  ftry_.resize(n);
  if (krylov_) {
    gx_ = makeVector(ns_, ctx_.get());
    gb_ = makeVector(ns_, ctx_.get());
    gmres_.reset(SUNLinSol_SPGMR(gx_.get(), SUN_PREC_RIGHT, kKrylovDim, ctx_.get()));
    if (!gmres_) throw SolverError("SUNLinSol_SPGMR (relaxation) failed");
    // M v = v - dtau J_ff v on the CSC values of the fast block; P^-1 = the kept factorisation. Pure arithmetic
    // and sparse-LU flags: nothing here throws into C.
    auto atimes = [](void* p, N_Vector v, N_Vector z) -> int {
      Relaxer* r = static_cast<Relaxer*>(p);
      const auto& cp = r->fast_pattern_.colPtr();
      const auto& ri = r->fast_pattern_.rowIdx();
      const double* jv = r->jfast_.data();
      const double* vv = N_VGetArrayPointer(v);
      double* zz = N_VGetArrayPointer(z);
      const double dtau = r->dtau_krylov_;
      std::copy(vv, vv + r->ns_, zz);
      for (Index c = 0; c < r->ns_; ++c) {
        const double s = dtau * vv[c];
        for (Index k = cp[c]; k < cp[c + 1]; ++k) zz[ri[k]] -= jv[k] * s;
      }
      return 0;
    };
    auto psolve = [](void* p, N_Vector rv, N_Vector z, double, int) -> int {
      Relaxer* r = static_cast<Relaxer*>(p);
      return solveWithFactor(r->ls_.get(), r->A_.get(), z, rv);
    };
    check(SUNLinSolSetATimes(gmres_.get(), this, atimes), "SUNLinSolSetATimes (relaxation)");
    check(SUNLinSolSetPreconditioner(gmres_.get(), this, nullptr, psolve), "SUNLinSolSetPreconditioner (relaxation)");
    check(SUNLinSolInitialize(gmres_.get()), "SUNLinSolInitialize (relaxation GMRES)");
  }
}

Relaxer::Relaxer(System& sys, const SolverInput& solver, std::vector<double> atol)
    : Relaxer(sys, solver.rtol, std::move(atol), solver.sparseLu(sys.fastComponents()), solver.relaxation_chord_steps,
              /*krylov=*/false, /*local_layers=*/0, solver.relaxation_merit) {}

bool Relaxer::krylovSolve(double t, const double* y, double dtau, double* x) {
  assembleJacobian(t, y);
  dtau_krylov_ = dtau;
  double bnorm = 0;
  for (Index k = 0; k < ns_; ++k) bnorm += x[k] * x[k];
  std::copy(x, x + ns_, N_VGetArrayPointer(gb_.get()));
  N_VConst(0.0, gx_.get());
  check(SUNLinSolSetup(gmres_.get(), nullptr), "SUNLinSolSetup (relaxation GMRES)");
  const int flag = SUNLinSolSolve(gmres_.get(), nullptr, gx_.get(), gb_.get(), kKrylovTol * std::sqrt(bnorm));
  const int iters = SUNLinSolNumIters(gmres_.get());
  krylov_iterations_ += iters;
  // A factorisation costs about as much as kKrylovRefactorIters KLU solves: once GMRES needs more, the kept one
  // is too stale to be worth keeping (the next fresh step factorises).
  stale_factor_ = iters > kKrylovRefactorIters;
  if (flag != 0) return false;  // not converged (SUNLS_RES_REDUCED, ...) or failed: refactorise instead
  const double* r = N_VGetArrayPointer(gx_.get());
  std::copy(r, r + ns_, x);
  return true;
}

double Relaxer::weighted(Index k, double v, const double* y, double scale) const {
  // A slip state relaxes within its slip time tau_s << h_ref: what it can still move is tau_s |dw/dt|.
  const double sk = k < Index(tmax_.size()) ? std::min(scale, tmax_[k]) : scale;
  return sk * v / errorWeight(k, y);
}

template <class F>
void Relaxer::forEachFast(const std::vector<Index>* comps, F f) const {
  if (comps)
    for (Index k : *comps) f(k);
  else
    for (Index k = 0; k < ns_; ++k) f(k);
}

double Relaxer::norm(const double* v, const double* y, double scale, const std::vector<Index>* comps) const {
  double s = 0;
  forEachFast(comps, [&](Index k) {
    const double e = weighted(k, v[k], y, scale);
    s += e * e;
  });
  return std::sqrt(s / double(ns_));
}

double Relaxer::particleRhs(double t, const double* y, double* f, bool with_flow) {
  double U = 0;
  if (energy_merit_)
    U = sys_.rhsWithPotential(t, y, f);
  else
    sys_.rhs(t, y, f);
  if (!with_flow) sys_.addBackgroundFlow(t, y, f, -1.0);  // the residual of F = 0: F / c
  std::fill(f + ns_, f + sys_.size(), 0.0);  // Maxwell variables are frozen during the relaxation (slip states relax)
  const int D = sys_.dofs();
  for (int p = 0; p < sys_.numParticles(); ++p)  // prescribed particles stay where they are at time t
    if (sys_.isPrescribed(p)) std::fill(f + Index(p) * D, f + Index(p + 1) * D, 0.0);
  return U;
}

void Relaxer::assembleJacobian(double t, const double* y) {
  sys_.jacobian(t, y, jac_.data(), /*freeze_internal=*/true);
  sys_.addBackgroundFlowJacobian(t, jac_.data(), -1.0);  // of the residual F / c (particleRhs)
  for (std::size_t e = 0; e < fast_slots_.size(); ++e) jfast_[e] = jac_[fast_slots_[e]];
}

void Relaxer::factor(double t, const double* y, double dtau, bool jacobian_current) {
  if (!jacobian_current) assembleJacobian(t, y);
  double* a = SUNSparseMatrix_Data(A_.get());
  for (std::size_t e = 0; e < jfast_.size(); ++e) a[e] = -dtau * jfast_[e];
  for (Index d : fast_diag_) a[d] += 1.0;
  const int flag = SUNLinSolSetup(ls_.get(), A_.get());
  if (flag < 0)  // lastSetupFailure describes this setup, so it is read after it
    check(flag, "SUNLinSolSetup (relaxation factorisation, solver.sparse_lu)", lastSetupFailure(ls_.get()));
  dtau_ = dtau;
  have_factor_ = true;
  stale_factor_ = false;
}

void Relaxer::solve(double* x) {
  std::copy(x, x + ns_, N_VGetArrayPointer(b_.get()));
  check(SUNLinSolSolve(ls_.get(), A_.get(), x_.get(), b_.get(), 0.0), "SUNLinSolSolve (relaxation)");
  const double* r = N_VGetArrayPointer(x_.get());
  std::copy(r, r + ns_, x);
}

RelaxationStats Relaxer::relax(double t, double* y, double h_ref, double tol, int max_iter, double dtau0) {
  RelaxationStats st;
  krylov_iterations_ = 0;
  u_ = particleRhs(t, y, f_.data());  // iterate() keeps f_ the residual at y (u_ its potential) from here on
  if (local_layers_ > 0) {
    std::vector<Index> active = activeComponents(y, h_ref, tol);
    if (!active.empty()) {
      LocalBlock block(sys_.pattern(), std::move(active), ctx_.get(), &timers_);
      st.local_components = static_cast<long>(block.components().size());
      iterate(t, y, h_ref, tol, kMaxLocalIterations, st, &block);
      if (st.needs_rebuild || st.interrupted) {
        st.krylov_iterations = krylov_iterations_;
        return st;
      }
    }
  }
  st.converged = iterate(t, y, h_ref, tol, max_iter, st, nullptr, dtau0);
  st.krylov_iterations = krylov_iterations_;
  return st;
}

std::vector<Index> Relaxer::activeComponents(const double* y, double h_ref, double tol) const {
  std::vector<Index> seeds;
  for (Index k = 0; k < ns_; ++k)
    if (std::abs(weighted(k, f_[k], y, h_ref)) > tol) seeds.push_back(k);
  if (seeds.empty() || double(seeds.size()) > kMaxLocalFraction * double(ns_)) return {};
  std::vector<Index> active = dilateComponents(sys_.pattern(), ns_, seeds, local_layers_);
  if (double(active.size()) > kMaxLocalFraction * double(ns_)) return {};
  return active;
}

bool Relaxer::iterate(double t, double* y, double h_ref, double tol, int max_iter, RelaxationStats& st,
                      LocalBlock* block, double dtau0) {
  const Index n = sys_.size();
  const std::vector<Index>* comps = block ? &block->components() : nullptr;
  const double step_tol = local_layers_ > 0 ? tol : 0.0;  // the step-size test comes with the local phase
  double res = norm(f_.data(), y, h_ref, comps);  // f_: the residual at y (relax(); kept so on every update below)
  double dtau = dtau0 > 0 ? dtau0 : h_ref;  // the pseudo-time step of the next factorisation
  bool refactor = true;  // false: keep the factorisation (of an earlier y, at dtau_) for a chord step
  bool converged = false;
  bool small_step = false;  // the last accepted step moved every component by less than step_tol of its weight
  std::vector<double> delta(n);
  int& iterations = block ? st.local_iterations : st.iterations;
  for (int it = 0; it < max_iter; ++it) {
    if (res < tol || small_step) {
      converged = true;
      break;
    }
    if (wallClock() >= deadline_) {
      st.interrupted = true;
      break;
    }
    ++iterations;
    const bool fresh = refactor;
    const bool tried_krylov = !block && fresh && krylov_ && have_factor_ && !stale_factor_;
    bool by_krylov = false;
    if (tried_krylov) {
      for (Index k = 0; k < n; ++k) delta[k] = dtau * f_[k];
      by_krylov = krylovSolve(t, y, dtau, delta.data());  // (I - dtau J(y)) delta = dtau f_s
    }
    if (fresh && !by_krylov) {
      if (block) {
        assembleJacobian(t, y);
        block->factor(jac_.data(), dtau);
        ++st.local_factorizations;
      } else {
        factor(t, y, dtau, /*jacobian_current=*/tried_krylov);
        ++st.factorizations;
      }
    }
    // The pseudo-time step of this iteration's step: GMRES's, or that of the factorisation used (a chord step's is
    // an earlier one).
    const double step_dtau = by_krylov ? dtau : (block ? block->dtau() : dtau_);
    if (!by_krylov) {
      for (Index k = 0; k < n; ++k) delta[k] = step_dtau * f_[k];
      if (block)
        block->solve(delta.data());  // (I - dtau J)_AA delta_A = dtau f_A, delta = 0 elsewhere
      else
        solve(delta.data());  // (I - dtau_ J) delta = dtau_ f_s
    }
    double utry = 0;  // the potential at the trial (energy merit)
    const auto trial = [&](double alpha) {  // residual at y + alpha delta (particle rows), into ytry_ / ftry_
      for (Index k = 0; k < n; ++k) ytry_[k] = y[k] + (k < ns_ ? alpha * delta[k] : 0.0);
      utry = particleRhs(t, ytry_.data(), ftry_.data());
      const double r = norm(ftry_.data(), ytry_.data(), h_ref, comps);
      return std::isfinite(r) ? r : HUGE_VAL;
    };
    // Energy merit: the trial lowered the potential without a blow-up of the residual (relaxation.hpp).
    const auto lowered = [&](double r) { return energy_merit_ && r < 10 * res && utry < u_; };
    double rtry = trial(1.0);
    // Fresh factorisation: switched evolution relaxation (SER), accept unless the residual blows up; the next
    // dtau follows the residual ratio (so a mechanism, a fragment or the whole body rolling into a new contact,
    // is followed in pseudo time). A blown-up step is first backtracked along the same direction to 1/2, 1/4,
    // 1/8 of it (residual evaluations only, no new factorisation; the next dtau is scaled by the fraction taken);
    // only if no fraction lowers the residual is dtau cut x10. While a step contracts the
    // residual by kChordContraction or better, the factorisation is kept for chord (modified-Newton) steps at
    // the same dtau; the first chord step that contracts less is discarded and redone on a fresh factorisation.
    // With the energy merit, a fresh step (or a backtracked fraction of it) is taken when it lowers the potential
    // with the residual below x10 of the last, or lowers the residual; after one that lowered the potential, dtau
    // grows at least x kEnergyGrowth (relaxation.hpp).
    double alpha = 1.0;
    bool accept = !fresh             ? rtry < kChordContraction * res
                  : energy_merit_ ? lowered(rtry) || rtry < res
                                  : rtry < 10 * res;
    while (fresh && !accept && alpha > kMinBacktrack) {
      alpha *= 0.5;
      rtry = trial(alpha);
      accept = lowered(rtry) || rtry < res;
    }
    const bool went_down = fresh && accept && lowered(rtry);
    if (accept && sys_.neighbourRoot(ytry_.data()) < 0) {  // cut back to the list's validity boundary
      double lo = 0, hi = 1;  // fraction of the step alpha delta; the valid set along it is an interval from 0
      for (int bis = 0; bis < 40; ++bis) {
        const double mid = 0.5 * (lo + hi);
        for (Index k = 0; k < ns_; ++k) ytry_[k] = y[k] + mid * alpha * delta[k];
        (sys_.neighbourRoot(ytry_.data()) >= 0 ? lo : hi) = mid;
      }
      rtry = trial(lo * alpha);
      std::copy(ytry_.begin(), ytry_.end(), y);
      std::copy(ftry_.begin(), ftry_.end(), f_.begin());
      res = rtry;
      u_ = utry;
      st.needs_rebuild = true;
      break;
    }
    if (accept) {
      // The step-size test (local_layers > 0, relaxation.hpp): a contracting step at dtau >= h_ref, measured in the
      // error weights of the state it starts from.
      if (step_tol > 0 && rtry < res && step_dtau >= h_ref) {
        double s2 = 0;
        forEachFast(comps, [&](Index k) {
          const double e = alpha * delta[k] / errorWeight(k, y);
          s2 += e * e;
        });
        small_step = std::sqrt(s2 / double(ns_)) < step_tol;
      }
      std::copy(ytry_.begin(), ytry_.end(), y);
      std::copy(ftry_.begin(), ftry_.end(), f_.begin());
      u_ = utry;
      if (fresh) {
        const double ratio = alpha < 1 ? alpha : went_down ? std::max(res / rtry, kEnergyGrowth) : res / rtry;
        dtau = std::clamp(dtau * ratio, dtau / 10, std::min(dtau * 10, 1e12 * h_ref));
      }
      // Chord steps only on a factorisation of this dtau (after a GMRES step the kept one is of an older dtau).
      refactor = by_krylov || !chord_steps_ || !(rtry < kChordContraction * res);
      res = rtry;
      // A candidate without pattern blocks came within range (its Jacobian blocks are missing): the caller
      // rebuilds the pattern and relaxes on (system_neighbours.cpp, "Pattern kept").
      if (sys_.hasUnpatternedContact(y)) {
        st.needs_rebuild = true;
        break;
      }
    } else {
      if (fresh) {
        dtau /= 10;
        if (dtau < 1e-12 * h_ref) break;
      }
      refactor = true;
    }
  }
  st.residual = res;
  if (!block) st.dtau = dtau;
  return converged;
}

bool Relaxer::startOnSlowManifold(double t, double* y, double h_ref) {
  const Index n = sys_.size();
  // b = d/de f_s(t + e, y + e (0, w')) by a central difference (f is linear in w; the plate enters through t).
  std::vector<double> wdot(n), fp(n), fm(n), yp(y, y + n), ym(y, y + n), b(n), z(n), e(n);
  sys_.rhs(t, y, wdot.data());
  const double eps = 1e-4 * h_ref;
  for (Index k = ns_; k < n; ++k) yp[k] += eps * wdot[k], ym[k] -= eps * wdot[k];
  particleRhs(t + eps, yp.data(), fp.data());
  particleRhs(t - eps, ym.data(), fm.data());
  for (Index k = 0; k < n; ++k) b[k] = (fp[k] - fm[k]) / (2 * eps);
  // Solve J z = -r with M = I - dtau J: z <- M^-1 (z + dtau r), two sweeps. Modes with |lambda| dtau >> 1 get
  // -J^-1 r; slow and free modes (singular J) stay bounded (~ dtau r) — CVODE resolves those itself.
  const double dtau = 10 * h_ref;
  factor(t, y, dtau);
  auto solveJ = [&](const std::vector<double>& r, std::vector<double>& out) {
    std::fill(out.begin(), out.end(), 0.0);
    for (int sweep = 0; sweep < 2; ++sweep) {
      for (Index k = 0; k < n; ++k) z[k] = out[k] + dtau * r[k];
      solve(z.data());
      out = z;
    }
  };
  std::vector<double> ydrift(n), shift(n);
  solveJ(b, ydrift);  // J ydrift = -b
  particleRhs(t, y, f_.data(), /*with_flow=*/true);  // the rate dx/dt = v_bg + F / c that is to match the drift
  for (Index k = 0; k < n; ++k) e[k] = k < ns_ ? -(ydrift[k] - f_[k]) : 0.0;
  solveJ(e, shift);  // J shift = ydrift - f_s
  // The shift is O(t_relax * drift), far inside the error weights. A larger one means J was (nearly) singular
  // in a loaded direction (a free fragment): then the state is left as relaxed and CVODE picks its first step.
  if (!(norm(shift.data(), y, 1.0) <= 1.0)) return false;
  for (Index k = 0; k < ns_; ++k) y[k] += shift[k];
  return true;
}

}  // namespace ibond
