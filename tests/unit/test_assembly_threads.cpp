// The Jacobian's bond loop on several threads (solver.assembly_threads; System::jacobian, SystemConfig::
// assembly_threads) against the single-threaded assembly, on the N = 400 scaling-template agglomerate (Maxwell
// bonds, the default case's materials) at its start state with every coordinate displaced at random (positions by
// up to 2e-3 of the mean radius, rotations by up to 2e-3 rad, Maxwell variables by up to 1e-3 of the radius), so
// that every bond is loaded, in both modes, with 2 and 3 threads (3: ranges of unequal bond counts):
//  - the right-hand side at that state is the same (the threads only assemble the Jacobian);
//  - every Jacobian entry agrees to round-off: a bond's blocks are summed into the shared diagonal blocks of its
//    particles in another order, so |J_threads - J_1| <= 1e-12 of the largest entry of the same column within the
//    same three-row block (one vector quantity of one particle, one unit) — an entry missed or counted twice by a
//    thread's range is of the order of that largest entry;
//  - assembly_threads < 1 is refused by the System (the case reader allows 1-8: solver.assembly_threads).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <stdexcept>
#include <vector>

#include "../scaling_template_case.hpp"
#include "io/agglomerate_input.hpp"
#include "io/setup.hpp"
#include "solver/system.hpp"

namespace ibond {
namespace {

struct Assembled {
  std::vector<double> f, jac;
};

Assembled assemble(const std::string& mode, int threads, int* bonds_out = nullptr) {
  const Case base = scalingTemplateCase(400, "test");
  std::vector<CaseOverride> o = base.overrides;
  o.push_back({"solver.mode", mode, "test"});
  const Case c = readCase(base.file, o);
  const Agglomerate a = loadAgglomerate(c);
  ibond::Setup setup = makeSetup(c, a);
  setup.config.assembly_threads = threads;
  System sys(a, setup.config);
  const Segment& first = setup.segments.front();
  sys.plate() = {first.t_start, first.d_start, first.v};
  std::vector<double> y(sys.size());
  sys.initialState(y.data());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  double rmean = 0;
  for (const Particle& p : a.particles) rmean += p.radius / double(a.particles.size());
  const int D = sys.dofs();
  for (int p = 0; p < sys.numParticles(); ++p)
    for (int k = 0; k < 6; ++k) y[Index(p) * D + k] += (k < 3 ? 2e-3 * rmean : 2e-3) * u(rng);
  for (Index k = sys.fastComponents(); k < sys.size(); ++k) y[k] += 1e-3 * rmean * u(rng);
  Assembled r;
  r.f.resize(sys.size());
  r.jac.resize(sys.pattern().nnz());
  sys.rhs(first.t_start, y.data(), r.f.data());
  sys.jacobian(first.t_start, y.data(), r.jac.data());
  if (bonds_out) *bonds_out = int(sys.numBonds());
  return r;
}

void expectSameAssembly(const std::string& mode) {
  const Case base = scalingTemplateCase(400, "test");
  std::vector<CaseOverride> o = base.overrides;
  o.push_back({"solver.mode", mode, "test"});
  const Case c = readCase(base.file, o);
  const Agglomerate a = loadAgglomerate(c);
  const System sys(a, makeSetup(c, a).config);  // the pattern (the same for every thread count)
  int bonds = 0;
  const Assembled one = assemble(mode, 1, &bonds);
  ASSERT_GT(bonds, 300);  // enough for 3 threads (System: from 100 bonds per thread)
  const auto& cp = sys.pattern().colPtr();
  const auto& ri = sys.pattern().rowIdx();
  for (int threads : {2, 3}) {
    const Assembled many = assemble(mode, threads);
    ASSERT_EQ(many.f.size(), one.f.size());
    EXPECT_EQ(many.f, one.f) << threads << " threads";
    ASSERT_EQ(many.jac.size(), one.jac.size());
    double worst = 0;
    long differing = 0;
    for (Index col = 0; col < sys.size(); ++col) {
      for (Index k = cp[col]; k < cp[col + 1]; ++k) {
        double scale = 0;  // largest entry of this column in the same three-row block
        for (Index q = cp[col]; q < cp[col + 1]; ++q)
          if (ri[q] / 3 == ri[k] / 3) scale = std::max(scale, std::abs(one.jac[q]));
        const double d = std::abs(many.jac[k] - one.jac[k]);
        differing += d > 0;
        if (scale > 0) worst = std::max(worst, d / scale);
        EXPECT_LE(d, 1e-12 * scale) << threads << " threads, entry (" << ri[k] << ", " << col << ")";
      }
    }
    std::cout << "[assembly threads] " << mode << ", " << threads << " threads: " << differing << " of "
              << one.jac.size() << " entries differ, by at most " << worst << " of their block's largest\n";
  }
}

TEST(AssemblyThreads, QuasiStaticJacobianAsOnOneThread) { expectSameAssembly("quasi-static"); }

TEST(AssemblyThreads, InertialJacobianAsOnOneThread) { expectSameAssembly("inertial"); }

TEST(AssemblyThreads, AtLeastOneThread) {
  const Case c = scalingTemplateCase(150, "test");
  const Agglomerate a = loadAgglomerate(c);
  ibond::Setup setup = makeSetup(c, a);
  setup.config.assembly_threads = 0;
  EXPECT_THROW(System(a, setup.config), std::invalid_argument);
}

}  // namespace
}  // namespace ibond
