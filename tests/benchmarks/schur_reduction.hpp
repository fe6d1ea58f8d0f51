// The Newton matrix reduced to its particle block (issue 5: "reducing the Newton system to the position/rotation
// block (velocities and per-bond Maxwell variables eliminated)"), for the kernel benchmarks only: a measurement of
// what the reduction would buy the sparse LU before it is built into the integrator.
// With the state split into the fast components x (particle coordinates, slip states: System::fastComponents) and
// the internal variables w of the bonds, the Newton matrix and its solve are
//   M = [A B; C W],   S = A - B W^-1 C,   x = S^-1 (r_x - B W^-1 r_w),   w = W^-1 (r_w - C x).
// W is block diagonal (each bond's internal variables depend on that bond's kinematics and its own variables only;
// the blocks are found from the pattern), so W^-1 is exact and cheap, and S has the pattern of A (a bond couples
// particles i and j, already coupled in A). The Schur complement is formed with Eigen's general sparse product,
// an upper bound on the cost of a per-bond assembly. Units: those of M (1/s on the Newton matrix J - c_j I).
#pragma once
#include <Eigen/Dense>
#include <Eigen/Sparse>

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace ibond {

struct SchurReduction {
  using Sparse = Eigen::SparseMatrix<double, Eigen::ColMajor, std::int64_t>;
  Sparse A, B, C, Winv, S;

  /// From the CSC arrays of the n x n matrix M (column pointers cp, row indices ri, values v), eliminating the
  /// rows and columns [ns, n). Throws if the w-w block is not block diagonal with invertible blocks.
  SchurReduction(std::int64_t n, std::int64_t ns, const std::int64_t* cp, const std::int64_t* ri, const double* v) {
    const std::int64_t nw = n - ns;
    using T = Eigen::Triplet<double, std::int64_t>;
    std::vector<T> ta, tb, tc, tw;
    std::vector<std::int64_t> reach(nw);  // per w index k: the largest w index coupled to it from below
    for (std::int64_t k = 0; k < nw; ++k) reach[k] = k;
    for (std::int64_t c = 0; c < n; ++c)
      for (std::int64_t k = cp[c]; k < cp[c + 1]; ++k) {
        const std::int64_t r = ri[k];
        if (r < ns && c < ns) ta.emplace_back(r, c, v[k]);
        else if (r < ns) tb.emplace_back(r, c - ns, v[k]);
        else if (c < ns) tc.emplace_back(r - ns, c, v[k]);
        else {
          tw.emplace_back(r - ns, c - ns, v[k]);
          const std::int64_t lo = std::min(r, c) - ns, hi = std::max(r, c) - ns;
          reach[lo] = std::max(reach[lo], hi);
        }
      }
    A.resize(ns, ns), B.resize(ns, nw), C.resize(nw, ns);
    A.setFromTriplets(ta.begin(), ta.end());
    B.setFromTriplets(tb.begin(), tb.end());
    C.setFromTriplets(tc.begin(), tc.end());
    Sparse W(nw, nw);
    W.setFromTriplets(tw.begin(), tw.end());
    std::vector<T> ti;
    for (std::int64_t s = 0; s < nw;) {  // blocks [s, e]: no entry couples across a block boundary
      std::int64_t e = reach[s];
      for (std::int64_t k = s; k <= e; ++k) e = std::max(e, reach[k]);
      const std::int64_t m = e - s + 1;
      if (m > 64) throw std::runtime_error("SchurReduction: internal-variable block larger than 64");
      const Eigen::MatrixXd blk = Eigen::MatrixXd(W.block(s, s, m, m));
      const Eigen::FullPivLU<Eigen::MatrixXd> lu(blk);
      if (!lu.isInvertible()) throw std::runtime_error("SchurReduction: singular internal-variable block");
      const Eigen::MatrixXd inv = lu.inverse();
      for (std::int64_t j = 0; j < m; ++j)
        for (std::int64_t i = 0; i < m; ++i)
          if (inv(i, j) != 0.0) ti.emplace_back(s + i, s + j, inv(i, j));
      s = e + 1;
    }
    Winv.resize(nw, nw);
    Winv.setFromTriplets(ti.begin(), ti.end());
    assemble();
  }

  /// S = A - B W^-1 C (the per-factorisation cost of the reduction).
  void assemble() {
    const Sparse WC = Winv * C;
    S = A - B * WC;
    S.makeCompressed();
  }

  /// Splits the full right-hand side b into the reduced one r = b_x - B W^-1 b_w (rx, size ns) and keeps
  /// W^-1 b_w in tw for back(); back() completes x_w = W^-1 b_w - W^-1 C x_x.
  void forward(const double* b, double* rx) {
    const std::int64_t ns = A.rows(), nw = Winv.rows();
    const Eigen::Map<const Eigen::VectorXd> bx(b, ns), bw(b + ns, nw);
    tw = Winv * bw;
    Eigen::Map<Eigen::VectorXd>(rx, ns) = bx - B * tw;
  }
  void back(double* x) const {
    const std::int64_t ns = A.rows(), nw = Winv.rows();
    const Eigen::Map<const Eigen::VectorXd> xx(x, ns);
    Eigen::Map<Eigen::VectorXd>(x + ns, nw) = tw - Winv * (C * xx);
  }

 private:
  Eigen::VectorXd tw;
};

}  // namespace ibond
