// The local phase of the event relaxation (solver.relaxation_local_layers; src/solver/local_block.hpp,
// relaxation.hpp):
//  - dilateComponents on a chain pattern 0-1-2-3-4 (one component per node, rows >= ns not crossed) against the
//    hand count: from {0}, 0 layers {0}, 1 layer {0, 1}, 3 layers {0, 1, 2, 3}; from {2} with ns = 4, 5 layers
//    {0, 1, 2, 3} (component 4 is a Maxwell row);
//  - LocalBlock solves the principal sub-system (I - dtau J)_AA x_A = b_A, x = 0 elsewhere, as a dense LU of the
//    same sub-matrix does (to 1e-12), on a random 8 x 8 pattern;
//  - on the N = 400 scaling-template agglomerate settled under its preload, its most bonded particle displaced by
//    10 nm (9 error weights, WRMS over the fast components): the relaxation with the local phase (1 layer)
//    converges, uses its local phase on under a quarter of the components and moves the state by more than the
//    weights; the global relaxation started from its end converges and moves it by less than the weights, i.e.
//    the local relaxation ended within the weights of an equilibrium. (Not against the start's equilibrium: on
//    the frictionless pin and plate the agglomerate's lateral translation is a free mode, so the displaced
//    particle's relaxation may end at another equilibrium; the global relaxation from the same start ended 3.4
//    weights from it.)
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <vector>

#include "../scaling_template_case.hpp"
#include "io/agglomerate_input.hpp"
#include "io/case.hpp"
#include "io/setup.hpp"
#include "solver/local_block.hpp"
#include "solver/relaxation.hpp"
#include "solver/settle.hpp"
#include "solver/system.hpp"

namespace ibond {
namespace {

SparsePattern chain(int n) {
  SparsePattern p(n);
  for (int k = 0; k + 1 < n; ++k) p.addBlock(k, 2, k, 2);
  p.finalize();
  return p;
}

TEST(LocalRelaxation, DilationFollowsTheMatrixGraph) {
  const SparsePattern p = chain(5);
  EXPECT_EQ(dilateComponents(p, 5, {0}, 0), (std::vector<Index>{0}));
  EXPECT_EQ(dilateComponents(p, 5, {0}, 1), (std::vector<Index>{0, 1}));
  EXPECT_EQ(dilateComponents(p, 5, {0}, 3), (std::vector<Index>{0, 1, 2, 3}));
  EXPECT_EQ(dilateComponents(p, 4, {2}, 5), (std::vector<Index>{0, 1, 2, 3}));  // 4 is beyond ns
  EXPECT_EQ(dilateComponents(p, 5, {1, 3}, 1), (std::vector<Index>{0, 1, 2, 3, 4}));
}

TEST(LocalRelaxation, BlockSolvesThePrincipalSubSystem) {
  const Index n = 8;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  SparsePattern p(n);
  for (Index c = 0; c < n; ++c)
    for (Index r = 0; r < n; ++r)
      if (r == c || u(rng) > 0.2) p.addBlock(r, 1, c, 1);
  p.finalize();
  std::vector<double> jac(p.nnz());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n, n);
  for (Index c = 0; c < n; ++c)
    for (Index k = p.colPtr()[c]; k < p.colPtr()[c + 1]; ++k) J(p.rowIdx()[k], c) = jac[k] = u(rng);
  const std::vector<Index> comps = {1, 2, 5, 6};
  Timers timers;
  ContextPtr ctx = makeContext();
  LocalBlock block(p, comps, ctx.get(), &timers);
  const double dtau = 0.7;
  block.factor(jac.data(), dtau);
  std::vector<double> x(n);
  for (Index k = 0; k < n; ++k) x[k] = u(rng);
  const std::vector<double> b = x;
  block.solve(x.data());
  Eigen::MatrixXd M(4, 4);
  Eigen::VectorXd bA(4);
  for (int a = 0; a < 4; ++a) {
    bA[a] = b[comps[a]];
    for (int c = 0; c < 4; ++c) M(a, c) = (a == c ? 1.0 : 0.0) - dtau * J(comps[a], comps[c]);
  }
  const Eigen::VectorXd xA = M.partialPivLu().solve(bA);
  for (int a = 0; a < 4; ++a) EXPECT_NEAR(x[comps[a]], xA[a], 1e-12 * (1 + std::abs(xA[a])));
  for (Index k : {0, 3, 4, 7}) EXPECT_EQ(x[k], 0.0);
  EXPECT_GT(timers.klu_factorizations, 0);
}

TEST(LocalRelaxation, EndsWithinTheErrorWeightsOfAnEquilibrium) {
  const Case c = scalingTemplateCase(400, "test");
  const Agglomerate a = loadAgglomerate(c);
  const ibond::Setup setup = makeSetup(c, a);
  System sys(a, setup.config);
  const Segment& first = setup.segments.front();
  sys.plate() = {first.t_start, first.d_start, first.v};
  const Index n = sys.size(), ns = sys.fastComponents();
  std::vector<double> y0(n), atol(n);
  sys.initialState(y0.data());
  sys.absoluteTolerances(c.solver, atol.data());
  const SparseLu lu = c.solver.sparseLu(n);
  Relaxer global(sys, c.solver.rtol, atol, lu, true, false, 0);
  Relaxer local(sys, c.solver.rtol, atol, lu, true, false, 1);
  const double t = first.t_start, h_ref = c.solver.max_step_s;
  settleUnderPreload(global, t, y0.data(), h_ref);
  // the particle with the most bonds (an interior one), displaced by 10 nm (1.3e-3 of its radius) along x
  std::vector<int> bonds(sys.numParticles(), 0);
  for (int b = 0; b < sys.numBonds(); ++b) ++bonds[sys.bondEnds(b).first], ++bonds[sys.bondEnds(b).second];
  const int p = int(std::max_element(bonds.begin(), bonds.end()) - bonds.begin());
  std::vector<double> start = y0;
  start[Index(p) * sys.dofs()] += 1e-8;
  const auto wrms = [&](const std::vector<double>& u, const std::vector<double>& v) {  // in the error weights
    double s2 = 0;
    for (Index k = 0; k < ns; ++k) s2 += std::pow((u[k] - v[k]) / (atol[k] + c.solver.rtol * std::abs(v[k])), 2);
    return std::sqrt(s2 / double(ns));
  };
  std::vector<double> yg = start, yl = start;
  const RelaxationStats sg = global.relax(t, yg.data(), h_ref);
  const RelaxationStats sl = local.relax(t, yl.data(), h_ref);
  std::vector<double> yc = yl;  // the global relaxation from the local one's end: already in equilibrium?
  const RelaxationStats sc = global.relax(t, yc.data(), h_ref);
  std::cout << "particle " << p << " (" << bonds[p] << " bonds) displaced by " << wrms(start, y0)
            << " of the error weights (WRMS): global " << sg.iterations << " iterations; local "
            << sl.local_iterations << " local (" << sl.local_components << " components) + " << sl.iterations
            << " global, moving the state by " << wrms(yl, start) << "; then the global relaxation: "
            << sc.iterations << " iterations, moving it by " << wrms(yc, yl) << "\n";
  ASSERT_GT(wrms(start, y0), 1.0);  // the displacement is well beyond the weights: the return means something
  ASSERT_TRUE(sg.converged) << "global: residual " << sg.residual;
  ASSERT_TRUE(sl.converged) << "local: residual " << sl.residual;
  ASSERT_TRUE(sc.converged) << "global after local: residual " << sc.residual;
  EXPECT_GT(sl.local_iterations, 0);
  EXPECT_GT(sl.local_components, 0);
  EXPECT_LT(sl.local_components, ns / 4);
  EXPECT_GT(wrms(yl, start), 1.0);
  EXPECT_LT(wrms(yc, yl), 1.0);  // within the weights of an equilibrium (the step-size test's promise)
}

}  // namespace
}  // namespace ibond
