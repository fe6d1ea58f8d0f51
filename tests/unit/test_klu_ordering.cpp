// KLU orderings (solver/sundials_handles.cpp, solver.klu_ordering): every ordering must solve the same system.
// A 3D grid of 8 x 8 x 8 nodes with a 3 x 3 block per node (the shape of the particles' position blocks), the
// matrix M = I + L (x) B with L the grid graph Laplacian (7-point) and B a fixed non-symmetric 3 x 3 block, so M is
// non-symmetric with a symmetric pattern, like the Newton matrices. For amd, colamd, natural and metis (METIS nested
// dissection through CHOLMOD as KLU's user ordering): the solution of M x = b equals the amd solution to 1e-10
// relative, and its residual is below 1e-10 of |b|. The factor sizes (KLU lnz + unz) are printed, not asserted.
#include <gtest/gtest.h>

#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <array>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "solver/sparse_pattern.hpp"
#include "solver/sundials_handles.hpp"

namespace ibond {
namespace {

constexpr int kG = 8, kB = 3;
constexpr Index kN = Index(kG) * kG * kG * kB;

int node(int i, int j, int k) { return (i * kG + j) * kG + k; }

std::vector<std::array<int, 2>> gridEdges() {
  std::vector<std::array<int, 2>> e;
  for (int i = 0; i < kG; ++i)
    for (int j = 0; j < kG; ++j)
      for (int k = 0; k < kG; ++k) {
        if (i + 1 < kG) e.push_back({node(i, j, k), node(i + 1, j, k)});
        if (j + 1 < kG) e.push_back({node(i, j, k), node(i, j + 1, k)});
        if (k + 1 < kG) e.push_back({node(i, j, k), node(i, j, k + 1)});
      }
  return e;
}

struct Solved {
  std::vector<double> x;
  double residual = 0;
  long lu_nnz = 0;
};

Solved solveWith(const std::string& ordering) {
  const auto edges = gridEdges();
  SparsePattern p(kN);
  for (int v = 0; v < kG * kG * kG; ++v) p.addBlock(Index(v) * kB, kB, Index(v) * kB, kB);
  for (const auto& [a, b] : edges) p.addBlock(Index(a) * kB, kB, Index(b) * kB, kB), p.addBlock(Index(b) * kB, kB, Index(a) * kB, kB);
  p.finalize();
  const double B[kB][kB] = {{2.0, 0.3, -0.1}, {0.2, 1.5, 0.4}, {-0.3, 0.1, 1.8}};
  std::vector<double> vals(p.nnz(), 0.0);
  std::vector<int> degree(kG * kG * kG, 0);
  for (const auto& [a, b] : edges) ++degree[a], ++degree[b];
  auto add = [&](int va, int vb, double w) {  // w B into block (va, vb)
    for (int r = 0; r < kB; ++r)
      for (int c = 0; c < kB; ++c) vals[p.slot(Index(va) * kB + r, Index(vb) * kB + c)] += w * B[r][c];
  };
  for (int v = 0; v < kG * kG * kG; ++v) add(v, v, degree[v]);
  for (const auto& [a, b] : edges) add(a, b, -1.0), add(b, a, -1.0);
  for (Index d = 0; d < kN; ++d) vals[p.slot(d, d)] += 1.0;

  ContextPtr ctx = makeContext();
  MatrixPtr A = makeSparseMatrix(p, ctx.get());
  std::copy(vals.begin(), vals.end(), SUNSparseMatrix_Data(A.get()));
  VectorPtr x = makeVector(kN, ctx.get()), b = makeVector(kN, ctx.get());
  double* bb = N_VGetArrayPointer(b.get());
  for (Index k = 0; k < kN; ++k) bb[k] = std::sin(0.37 * double(k)) + 0.1;
  LinSolPtr ls = makeKlu(x.get(), A.get(), ordering, ctx.get());
  check(SUNLinSolInitialize(ls.get()), "SUNLinSolInitialize");
  check(SUNLinSolSetup(ls.get(), A.get()), "SUNLinSolSetup");
  check(SUNLinSolSolve(ls.get(), A.get(), x.get(), b.get(), 0.0), "SUNLinSolSolve");
  Solved s;
  const double* xx = N_VGetArrayPointer(x.get());
  s.x.assign(xx, xx + kN);
  std::vector<double> r(bb, bb + kN);
  double bnorm = 0, rnorm = 0;
  for (Index c = 0; c < kN; ++c)
    for (Index q = p.colPtr()[c]; q < p.colPtr()[c + 1]; ++q) r[p.rowIdx()[q]] -= vals[q] * xx[c];
  for (Index k = 0; k < kN; ++k) bnorm += bb[k] * bb[k], rnorm += r[k] * r[k];
  s.residual = std::sqrt(rnorm / bnorm);
  const sun_klu_numeric* num = SUNLinSol_KLUGetNumeric(ls.get());
  s.lu_nnz = num ? long(num->lnz + num->unz) : -1;
  return s;
}

TEST(KluOrdering, EveryOrderingSolvesTheSameSystem) {
  const Solved ref = solveWith("amd");
  EXPECT_LT(ref.residual, 1e-10);
  for (const std::string o : {"amd", "colamd", "natural", "metis"}) {
    const Solved s = solveWith(o);
    double diff = 0, norm = 0;
    for (Index k = 0; k < kN; ++k) diff += std::pow(s.x[k] - ref.x[k], 2), norm += ref.x[k] * ref.x[k];
    std::cout << "[klu ordering] " << o << ": L+U nnz " << s.lu_nnz << ", residual " << s.residual
              << ", |x - x_amd| / |x_amd| " << std::sqrt(diff / norm) << "\n";
    EXPECT_LT(s.residual, 1e-10) << o;
    EXPECT_LT(std::sqrt(diff / norm), 1e-10) << o;
    EXPECT_GT(s.lu_nnz, 0) << o;
  }
}

}  // namespace
}  // namespace ibond
