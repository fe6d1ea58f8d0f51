// Velocity-Verlet DEM stepping on System::rhs of the inertial mode (equations in explicit_integrator.hpp).
#include "solver/explicit_integrator.hpp"

#include <algorithm>
#include <cmath>

namespace ibond {
namespace {

using Map3 = Eigen::Map<Vec3>;
using CMap3 = Eigen::Map<const Vec3>;

/// g of Rot(theta) R(g): the quaternion product (1, a)(1, g), a = tan(|theta|/2) theta/|theta| (rotation.hpp).
Vec3 composeRotation(const Vec3& theta, const Vec3& g) {
  const double th = theta.norm();
  if (th == 0) return g;
  const Vec3 a = std::tan(0.5 * th) / th * theta;
  return (a + g + a.cross(g)) / (1.0 - a.dot(g));
}

class ExplicitIntegrator final : public Integrator {
 public:
  ExplicitIntegrator(System& sys, Options opt, ExplicitOptions eo, double t0, const double* y0)
      : Integrator(sys.pattern(), Callbacks{}, std::move(opt)), sys_(sys), eo_(eo), y_(n_), yp_(n_), a_(n_),
        a_new_(n_), q_(kNumQuadratures, 0.0), qp_(q_), qd_(q_), qd_new_(q_), g_(sys.numRoots()),
        g_new_(sys.numRoots()), found_(sys.numRoots(), 0) {
    if (sys.mode() != SolverMode::Inertial)
      throw SolverError("the explicit integrator integrates the inertial mode (solver.mode = \"inertial\")");
    if (!(eo_.safety_factor > 0)) throw SolverError("explicit integrator: safety factor must be > 0");
    dirs_ = opt_.root_directions;
    dirs_.resize(g_.size(), 0);
    m_min_ = sys.minMass();
    k_bond_ = m_min_ / std::pow(sys.explicitCriticalStep(), 2);
    damping_factor_ = explicitDampingFactor(sys);
    stats_.damping_factor = damping_factor_;
    stats_.safety_factor = eo_.safety_factor;
    stats_.critical_step_bonds_s = sys.explicitCriticalStep();
    stats_.critical_step_min_s = stats_.critical_step_bonds_s;
    stats_.step_min_s = HUGE_VAL;
    const std::vector<double> q0(q_.size(), 0.0);
    reinit(t0, y0, q0.data(), 0.0);
  }

  Status step(double& t, double* y) override {
    if (t_ >= tstop_) {  // a root reported at the stop time: the stop comes next
      t = t_;
      std::copy(y_.begin(), y_.end(), y);
      return Status::StopTime;
    }
    if (roots_stale_) evalRoots(t_, y_.data(), g_.data()), roots_stale_ = false;
    double h = criticalStep();
    const bool stop = t_ + h >= tstop_ - 1e-9 * h;
    if (stop) h = tstop_ - t_;
    else stats_.step_min_s = std::min(stats_.step_min_s, h), stats_.step_max_s = std::max(stats_.step_max_s, h);
    std::copy(y_.begin(), y_.end(), yp_.begin());
    std::copy(q_.begin(), q_.end(), qp_.begin());
    tp_ = t_;
    drift(h);
    t_ = stop ? tstop_ : t_ + h;
    forces();
    kick(h);
    for (std::size_t k = 0; k < q_.size(); ++k) q_[k] += 0.5 * h * (qd_[k] + qd_new_[k]);
    a_.swap(a_new_);
    qd_.swap(qd_new_);
    h_last_ = h;
    ++steps_;
    evalRoots(t_, y_.data(), g_new_.data(), &pass_roots_);  // breakage and friction roots from forces(): same state
    bool any = false;
    for (std::size_t k = 0; k < g_.size(); ++k) {
      const double g0 = g_[k], g1 = g_new_[k];
      const bool down = g0 > 0 && g1 <= 0, up = g0 < 0 && g1 >= 0;
      found_[k] = (down && dirs_[k] <= 0) ? -1 : (up && dirs_[k] >= 0) ? 1 : 0;
      any = any || found_[k] != 0;
    }
    g_.swap(g_new_);
    t = t_;
    std::copy(y_.begin(), y_.end(), y);
    if (any) {
      roots_stale_ = true;  // the run loop toggles flags: the root functions change their definition
      return Status::Root;
    }
    return stop ? Status::StopTime : Status::Step;
  }

  void setStopTime(double tstop) override { tstop_ = tstop; }

  void reinit(double t, const double* y, const double* q, double h0) override {
    t_ = tp_ = t;
    std::copy(y, y + n_, y_.begin());
    std::copy(y_.begin(), y_.end(), yp_.begin());
    std::copy(q, q + q_.size(), q_.begin());
    std::copy(q_.begin(), q_.end(), qp_.begin());
    const double w0 = wallClock();
    sys_.rhsWithQuadratures(t_, y_.data(), a_.data(), qd_.data());
    timers_.rhs += wallClock() - w0;
    ++rhs_evals_, ++reinits_;
    roots_stale_ = true;
  }

  void interpolate(double t, double* y) const override { lerp(t, yp_, y_, y); }
  void interpolateQuadratures(double t, double* q) const override { lerp(t, qp_, q_, q); }
  std::vector<int> rootsFound() const override { return found_; }
  double lastStep() const override { return h_last_; }
  void applyRoots() override {  // the root functions are the System's: re-size for its new set
    g_.assign(opt_.num_roots, 0.0);
    g_new_.assign(opt_.num_roots, 0.0);
    found_.assign(opt_.num_roots, 0);
    dirs_ = opt_.root_directions;
    dirs_.resize(g_.size(), 0);
    roots_stale_ = true;
  }
  const std::vector<double>& weightedLocalErrors() override {
    weighted_.assign(n_, 0.0);  // no error estimate: the step is set by stability
    return weighted_;
  }
  const ExplicitStats& explicitStats() const { return stats_; }

 protected:
  IntegratorStats current() const override {
    IntegratorStats s;
    s.steps = steps_, s.rhs_evals = rhs_evals_, s.root_evals = root_evals_, s.reinits = reinits_;
    return s;
  }

 private:
  /// h = S sqrt(m_min / max(K_bond, k_contact(y))) (header).
  double criticalStep() {
    const double kc = sys_.maxContactStiffness(t_, y_.data());
    if (kc > k_bond_) ++stats_.contact_limited_steps;
    const double hc = std::sqrt(m_min_ / std::max(k_bond_, kc));
    stats_.critical_step_min_s = std::min(stats_.critical_step_min_s, hc);
    return eo_.safety_factor * damping_factor_ * hc;
  }

  /// Half kick + drift of the particles, forward Euler of the other states; then the velocities predicted to
  /// t_{n+1} for the force pass (v' + h/2 a_n = v_n + h a_n).
  void drift(double h) {
    const int D = sys_.dofs(), np = sys_.numParticles();
    for (int p = 0; p < np; ++p) {
      double* s = y_.data() + Index(p) * D;
      const double* f = a_.data() + Index(p) * D;
      Map3 x(s), g(s + 3), v(s + 6), w(s + 9);
      if (sys_.isPrescribed(p)) {
        const Vec3 gd = CMap3(f + 3);
        const Vec3 omega = 2 * (gd + Vec3(g).cross(gd)) / (1 + g.squaredNorm());
        x += h * CMap3(f);
        g = composeRotation(h * omega, g);
        continue;
      }
      v += 0.5 * h * CMap3(f + 6);
      w += 0.5 * h * CMap3(f + 9);
      x += h * v;
      g = composeRotation(h * Vec3(w), g);
      v += 0.5 * h * CMap3(f + 6);  // predicted v_{n+1} for the dashpots
      w += 0.5 * h * CMap3(f + 9);
    }
    for (Index k = Index(np) * D; k < n_; ++k) y_[k] += h * a_[k];
  }

  /// One load pass at (t_{n+1}, y_{n+1}): accelerations, internal rates and energy rates.
  void forces() {
    const double w0 = wallClock();
    sys_.rhsWithQuadratures(t_, y_.data(), a_new_.data(), qd_new_.data(), &pass_roots_);
    timers_.rhs += wallClock() - w0;
    ++rhs_evals_;
  }

  /// Second half kick from the new accelerations (undoing the prediction of drift()).
  void kick(double h) {
    const int D = sys_.dofs(), np = sys_.numParticles();
    for (int p = 0; p < np; ++p) {
      if (sys_.isPrescribed(p)) continue;
      double* s = y_.data() + Index(p) * D;
      const double *f0 = a_.data() + Index(p) * D, *f1 = a_new_.data() + Index(p) * D;
      Map3(s + 6) += 0.5 * h * (CMap3(f1 + 6) - CMap3(f0 + 6));
      Map3(s + 9) += 0.5 * h * (CMap3(f1 + 9) - CMap3(f0 + 9));
    }
  }

  /// The root functions at (t, y); pass: the roots of the load pass at (t, y), or null.
  void evalRoots(double t, const double* y, double* g, const System::PassRoots* pass = nullptr) {
    if (g_.empty()) return;
    const double w0 = wallClock();
    sys_.roots(t, y, g, pass);
    timers_.roots += wallClock() - w0;
    ++root_evals_;
  }

  void lerp(double t, const std::vector<double>& a, const std::vector<double>& b, double* out) const {
    const double s = t_ > tp_ ? std::clamp((t - tp_) / (t_ - tp_), 0.0, 1.0) : 1.0;
    for (std::size_t k = 0; k < a.size(); ++k) out[k] = a[k] + s * (b[k] - a[k]);
  }

  System& sys_;
  ExplicitOptions eo_;
  std::vector<double> y_, yp_, a_, a_new_, q_, qp_, qd_, qd_new_, g_, g_new_;
  System::PassRoots pass_roots_;  // the roots of the last force pass (System::rhsWithQuadratures)
  std::vector<int> found_, dirs_;
  double t_ = 0, tp_ = 0, tstop_ = HUGE_VAL, h_last_ = 0, m_min_ = 0, k_bond_ = 0, damping_factor_ = 1;
  bool roots_stale_ = true;
  long steps_ = 0, rhs_evals_ = 0, root_evals_ = 0, reinits_ = -1;  // the construction's reinit is not counted
  ExplicitStats stats_;
};

}  // namespace

double explicitDampingFactor(const System& sys) {
  const double zeta = sys.maxDampingRatio();
  return std::sqrt(1 + zeta * zeta) - zeta;
}

std::unique_ptr<Integrator> makeExplicitIntegrator(System& sys, Integrator::Options opt, ExplicitOptions eo, double t0,
                                                   const double* y0) {
  if (opt.atol.empty()) opt.atol.assign(sys.size(), 1.0);  // unused; the base class checks the size
  return std::make_unique<ExplicitIntegrator>(sys, std::move(opt), eo, t0, y0);
}

const ExplicitStats* explicitStats(const Integrator& integ) {
  const auto* e = dynamic_cast<const ExplicitIntegrator*>(&integ);
  return e ? &e->explicitStats() : nullptr;
}

}  // namespace ibond
