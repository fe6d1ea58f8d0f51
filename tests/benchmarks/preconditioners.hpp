// Iterative solves of the Newton matrix for the kernel benchmarks (issue 5: "CVODE's iterative SPGMR/SPBCG with a
// preconditioner (block-Jacobi per particle, incomplete factorisation, or algebraic multigrid from Debian's hypre)
// for N >= 10^4"): a measurement of what a preconditioner that needs no sparse LU would buy, before any is built
// into the integrator.
//
// The system M x = b (M = J - c_j I, kernels.cpp) is solved in its symmetrically scaled form
//   S z = c,   S = -D^-1/2 M D^-1/2,   c = -D^-1/2 b,   x = D^-1/2 z,   D = |diag M|,
// so that S has a unit diagonal (M_kk = J_kk - c_j < 0) whatever the units of the components (m, rad, the bonds'
// internal variables), by SUNDIALS' SPGMR (restarted GMRES, PreconditionedGmres::kDim, right preconditioning) to
// ||c - S z||_2 <= 1e-8 ||c||_2,
// the tolerance of the event relaxation's GMRES (relaxation.cpp), from z = 0. Preconditioners P ~ S^-1:
//   block_jacobi  the inverse of each particle's D x D diagonal block of S (dense LU), and 1 / S_kk on the other
//                 components (slip states, the bonds' internal variables);
//   boomeramg     one V-cycle of hypre's BoomerAMG on S (HMIS coarsening, extended+i interpolation, at most 4
//                 entries per interpolation row, strength threshold 0.5 as hypre recommends in 3-D, hybrid
//                 Gauss-Seidel smoothing), scalar (every component its own unknown);
//   boomeramg_systems  the same with hypre's "unknown" systems approach: 6 functions (component k of a particle
//                 is function k; the bonds' internal variables, 6 per bond, function k mod 6 of their block), so
//                 that coarsening and interpolation couple only components of the same kind;
//   ilu           SuperLU's threshold incomplete LU (ILUTP, Li & Shao 2011; Debian's libsuperlu, a dependency of
//                 libhypre-dev) of S with its defaults (COLAMD ordering, equilibration, drop tolerance 1e-4,
//                 fill factor 10) but no MC64 row permutation (not in Debian's build): one forward/backward solve
//                 per application; counter lu_nnz = nnz(L) + nnz(U).
// Units: S and c are dimensionless up to the common factor of M (1/s).
#pragma once
#include <Eigen/Dense>

#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <superlu/slu_ddefs.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <new>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "solver/sundials_handles.hpp"

namespace ibond {

/// The scaled system S z = c of M x = b (CSC arrays of M, n x n).
struct ScaledSystem {
  Index n = 0;
  std::vector<Index> cp, ri;
  std::vector<double> v, c;  // S values; the scaled right-hand side

  ScaledSystem(Index n_, const sunindextype* cp_, const sunindextype* ri_, const double* v_, const double* b)
      : n(n_), cp(cp_, cp_ + n_ + 1), ri(ri_, ri_ + cp_[n_]), v(v_, v_ + cp_[n_]), c(n_) {
    std::vector<double> d_inv_sqrt(n, 1.0);  // D^-1/2
    for (Index col = 0; col < n; ++col)
      for (Index k = cp[col]; k < cp[col + 1]; ++k)
        if (ri[k] == col && v[k] != 0) d_inv_sqrt[col] = 1.0 / std::sqrt(std::abs(v[k]));
    for (Index col = 0; col < n; ++col)
      for (Index k = cp[col]; k < cp[col + 1]; ++k) v[k] *= -d_inv_sqrt[ri[k]] * d_inv_sqrt[col];
    for (Index k = 0; k < n; ++k) c[k] = -d_inv_sqrt[k] * b[k];
  }
  void apply(const double* z, double* out) const {  // out = S z
    std::fill(out, out + n, 0.0);
    for (Index col = 0; col < n; ++col)
      for (Index k = cp[col]; k < cp[col + 1]; ++k) out[ri[k]] += v[k] * z[col];
  }
};

/// Block-Jacobi: particle blocks [p D, (p + 1) D) for p < particles, scalar diagonal beyond.
class BlockJacobi {
 public:
  BlockJacobi(const ScaledSystem& S, int particles, int D) : n_(S.n), np_(particles), D_(D) {
    blocks_.resize(np_);
    std::vector<Eigen::MatrixXd> B(np_, Eigen::MatrixXd::Zero(D, D));
    diag_.assign(n_, 1.0);
    for (Index col = 0; col < n_; ++col)
      for (Index k = S.cp[col]; k < S.cp[col + 1]; ++k) {
        const Index r = S.ri[k];
        if (r < Index(np_) * D_ && col < Index(np_) * D_ && r / D_ == col / D_)
          B[col / D_](r % D_, col % D_) = S.v[k];
        else if (r == col)
          diag_[r] = 1.0 / S.v[k];
      }
    for (int p = 0; p < np_; ++p) blocks_[p].compute(B[p]);
  }
  void apply(const double* r, double* z) const {
    for (int p = 0; p < np_; ++p)
      Eigen::Map<Eigen::VectorXd>(z + Index(p) * D_, D_) =
          blocks_[p].solve(Eigen::Map<const Eigen::VectorXd>(r + Index(p) * D_, D_));
    for (Index k = Index(np_) * D_; k < n_; ++k) z[k] = diag_[k] * r[k];
  }

 private:
  Index n_;
  int np_, D_;
  std::vector<Eigen::PartialPivLU<Eigen::MatrixXd>> blocks_;
  std::vector<double> diag_;
};

/// One BoomerAMG V-cycle on S (hypre, on MPI_COMM_WORLD of one process: the caller initialises MPI).
class BoomerAmg {
 public:
  /// functions > 1: the systems approach, dof_func[k] the function of component k.
  explicit BoomerAmg(const ScaledSystem& S, int functions = 1, const std::vector<HYPRE_Int>& dof_func = {})
      : n_(S.n) {
    const HYPRE_BigInt last = HYPRE_BigInt(n_) - 1;
    hypreCheck(HYPRE_IJMatrixCreate(MPI_COMM_WORLD, 0, last, 0, last, &A_), "HYPRE_IJMatrixCreate");
    HYPRE_IJMatrixSetObjectType(A_, HYPRE_PARCSR);
    HYPRE_IJMatrixInitialize(A_);
    // CSC of S -> rows (hypre assembles by rows)
    std::vector<std::vector<std::pair<HYPRE_BigInt, double>>> rows(n_);
    for (Index col = 0; col < n_; ++col)
      for (Index k = S.cp[col]; k < S.cp[col + 1]; ++k) rows[S.ri[k]].emplace_back(col, S.v[k]);
    std::vector<HYPRE_BigInt> cols;
    std::vector<double> vals;
    for (Index r = 0; r < n_; ++r) {
      cols.clear(), vals.clear();
      for (const auto& [c, x] : rows[r]) cols.push_back(c), vals.push_back(x);
      HYPRE_Int nc = HYPRE_Int(cols.size());
      HYPRE_BigInt row = r;
      hypreCheck(HYPRE_IJMatrixSetValues(A_, 1, &nc, &row, cols.data(), vals.data()), "HYPRE_IJMatrixSetValues");
    }
    hypreCheck(HYPRE_IJMatrixAssemble(A_), "HYPRE_IJMatrixAssemble");
    HYPRE_IJMatrixGetObject(A_, reinterpret_cast<void**>(&pA_));
    for (HYPRE_IJVector* w : {&b_, &x_}) {
      HYPRE_IJVectorCreate(MPI_COMM_WORLD, 0, last, w);
      HYPRE_IJVectorSetObjectType(*w, HYPRE_PARCSR);
      HYPRE_IJVectorInitialize(*w);
      HYPRE_IJVectorAssemble(*w);
    }
    HYPRE_IJVectorGetObject(b_, reinterpret_cast<void**>(&pb_));
    HYPRE_IJVectorGetObject(x_, reinterpret_cast<void**>(&px_));
    idx_.resize(n_);
    std::iota(idx_.begin(), idx_.end(), HYPRE_BigInt(0));
    HYPRE_BoomerAMGCreate(&amg_);
    HYPRE_BoomerAMGSetPrintLevel(amg_, 0);
    HYPRE_BoomerAMGSetCoarsenType(amg_, 10);  // HMIS
    HYPRE_BoomerAMGSetInterpType(amg_, 6);    // extended+i
    HYPRE_BoomerAMGSetPMaxElmts(amg_, 4);
    HYPRE_BoomerAMGSetStrongThreshold(amg_, 0.5);
    HYPRE_BoomerAMGSetRelaxType(amg_, 6);  // hybrid symmetric Gauss-Seidel
    HYPRE_BoomerAMGSetMaxIter(amg_, 1);    // one V-cycle per application
    HYPRE_BoomerAMGSetTol(amg_, 0.0);
    if (functions > 1) {
      // hypre takes the array over (BoomerAMGDestroy frees it with its host allocator, malloc/free): a copy.
      auto* f = static_cast<HYPRE_Int*>(std::malloc(sizeof(HYPRE_Int) * dof_func.size()));
      if (!f) throw std::bad_alloc();
      std::copy(dof_func.begin(), dof_func.end(), f);
      HYPRE_BoomerAMGSetNumFunctions(amg_, functions);
      HYPRE_BoomerAMGSetDofFunc(amg_, f);
    }
    hypreCheck(HYPRE_BoomerAMGSetup(amg_, pA_, pb_, px_), "HYPRE_BoomerAMGSetup");
  }
  BoomerAmg(const BoomerAmg&) = delete;
  BoomerAmg& operator=(const BoomerAmg&) = delete;
  ~BoomerAmg() {
    HYPRE_BoomerAMGDestroy(amg_);
    HYPRE_IJVectorDestroy(b_);
    HYPRE_IJVectorDestroy(x_);
    HYPRE_IJMatrixDestroy(A_);
  }
  void apply(const double* r, double* z) const {
    HYPRE_IJVectorSetValues(b_, HYPRE_Int(n_), idx_.data(), r);
    HYPRE_IJVectorSetValues(x_, HYPRE_Int(n_), idx_.data(), zero_.data());
    HYPRE_BoomerAMGSolve(amg_, pA_, pb_, px_);
    HYPRE_IJVectorGetValues(x_, HYPRE_Int(n_), idx_.data(), z);
  }

 private:
  static void hypreCheck(HYPRE_Int e, const char* what) {
    if (e != 0) throw std::runtime_error(std::string(what) + " failed (hypre error " + std::to_string(e) + ")");
  }
  Index n_;
  HYPRE_IJMatrix A_ = nullptr;
  HYPRE_ParCSRMatrix pA_ = nullptr;
  HYPRE_IJVector b_ = nullptr, x_ = nullptr;
  HYPRE_ParVector pb_ = nullptr, px_ = nullptr;
  HYPRE_Solver amg_ = nullptr;
  std::vector<HYPRE_BigInt> idx_;
  std::vector<double> zero_ = std::vector<double>(n_, 0.0);  // the V-cycle's start
};

/// SuperLU's ILUTP of S (dgsisx): factorised at construction, applied by its triangular solves.
class SuperluIlu {
 public:
  explicit SuperluIlu(const ScaledSystem& S)
      : n_(int(S.n)), colptr_(S.cp.begin(), S.cp.end()), rows_(S.ri.begin(), S.ri.end()), vals_(S.v),
        perm_c_(n_), perm_r_(n_), etree_(n_), R_(n_), C_(n_), b_(n_), x_(n_) {
    ilu_set_default_options(&opt_);
    opt_.PrintStat = NO;
    opt_.RowPerm = NOROWPERM;  // Debian's SuperLU has no MC64 (non-free); S has a unit diagonal already
    dCreate_CompCol_Matrix(&A_, n_, n_, int(vals_.size()), vals_.data(), rows_.data(), colptr_.data(), SLU_NC, SLU_D,
                           SLU_GE);
    dCreate_Dense_Matrix(&B_, n_, 0, b_.data(), n_, SLU_DN, SLU_D, SLU_GE);  // no right-hand side: factorise only
    dCreate_Dense_Matrix(&X_, n_, 0, x_.data(), n_, SLU_DN, SLU_D, SLU_GE);
    StatInit(&stat_);
    int info = 0;
    dgsisx(&opt_, &A_, perm_c_.data(), perm_r_.data(), etree_.data(), equed_, R_.data(), C_.data(), &L_, &U_, nullptr,
           0, &B_, &X_, &rpg_, &rcond_, &glu_, &mem_, &stat_, &info);
    if (info != 0 && info != n_ + 1)  // n + 1: rcond below machine precision, still a factorisation
      throw std::runtime_error("SuperLU dgsisx (ILU) failed: info " + std::to_string(info));
    factored_ = true;
    lu_nnz_ = long(static_cast<SCformat*>(L_.Store)->nnz) + long(static_cast<NCformat*>(U_.Store)->nnz);
    opt_.Fact = FACTORED;
    B_.ncol = X_.ncol = 1;
  }
  SuperluIlu(const SuperluIlu&) = delete;
  SuperluIlu& operator=(const SuperluIlu&) = delete;
  ~SuperluIlu() {
    if (factored_) {
      Destroy_SuperNode_Matrix(&L_);
      Destroy_CompCol_Matrix(&U_);
    }
    Destroy_SuperMatrix_Store(&A_);
    Destroy_SuperMatrix_Store(&B_);
    Destroy_SuperMatrix_Store(&X_);
    StatFree(&stat_);
  }
  long luNnz() const { return lu_nnz_; }
  void apply(const double* r, double* z) {
    std::copy(r, r + n_, b_.begin());  // dgsisx scales B in place
    int info = 0;
    dgsisx(&opt_, &A_, perm_c_.data(), perm_r_.data(), etree_.data(), equed_, R_.data(), C_.data(), &L_, &U_, nullptr,
           0, &B_, &X_, &rpg_, &rcond_, &glu_, &mem_, &stat_, &info);
    if (info != 0 && info != n_ + 1) throw std::runtime_error("SuperLU dgsisx (ILU solve) failed: info " + std::to_string(info));
    for (double v : x_)
      if (!std::isfinite(v)) throw std::runtime_error("SuperLU ILU: a non-finite value in its solve (rcond " +
                                                      std::to_string(rcond_) + ", pivot growth " +
                                                      std::to_string(rpg_) + ")");
    std::copy(x_.begin(), x_.end(), z);
  }

 private:
  int n_;
  std::vector<int> colptr_, rows_;
  std::vector<double> vals_;
  std::vector<int> perm_c_, perm_r_, etree_;
  std::vector<double> R_, C_, b_, x_;
  char equed_[1] = {'N'};
  superlu_options_t opt_{};
  SuperMatrix A_{}, L_{}, U_{}, B_{}, X_{};
  SuperLUStat_t stat_{};
  GlobalLU_t glu_{};
  mem_usage_t mem_{};
  double rpg_ = 0, rcond_ = 0;
  bool factored_ = false;
  long lu_nnz_ = 0;
};

/// Right-preconditioned restarted GMRES (SUNDIALS SPGMR) on S z = c from z = 0.
struct KrylovResult {
  long iterations = 0;
  bool converged = false;
  double reported_residual = 0;  ///< SPGMR's ||c - S z||_2 / ||c||_2
  double true_residual = 0;      ///< recomputed from z
  int flag = 0;                  ///< SUNLinSolSolve's return flag
};

class PreconditionedGmres {
 public:
  static constexpr int kDim = 50;       // Krylov dimension
  static constexpr int kRestarts = 19;  // at most 1000 iterations
  static constexpr double kTol = 1e-8;

  PreconditionedGmres(const ScaledSystem& S, std::function<void(const double*, double*)> precond)
      : S_(S), P_(std::move(precond)), ctx_(makeContext()) {
    z_ = makeVector(S.n, ctx_.get());
    c_ = makeVector(S.n, ctx_.get());
    ls_.reset(SUNLinSol_SPGMR(z_.get(), SUN_PREC_RIGHT, kDim, ctx_.get()));
    if (!ls_) throw std::runtime_error("SUNLinSol_SPGMR failed");
    check(SUNLinSol_SPGMRSetMaxRestarts(ls_.get(), kRestarts), "SUNLinSol_SPGMRSetMaxRestarts");
    auto atimes = [](void* p, N_Vector v, N_Vector out) -> int {
      static_cast<PreconditionedGmres*>(p)->S_.apply(N_VGetArrayPointer(v), N_VGetArrayPointer(out));
      return 0;
    };
    auto psolve = [](void* p, N_Vector r, N_Vector z, double, int) -> int {
      try {
        static_cast<PreconditionedGmres*>(p)->P_(N_VGetArrayPointer(r), N_VGetArrayPointer(z));
        return 0;
      } catch (const std::exception& e) {
        static_cast<PreconditionedGmres*>(p)->error_ = e.what();
        return -1;  // no exception into C
      }
    };
    check(SUNLinSolSetATimes(ls_.get(), this, atimes), "SUNLinSolSetATimes");
    check(SUNLinSolSetPreconditioner(ls_.get(), this, nullptr, psolve), "SUNLinSolSetPreconditioner");
    check(SUNLinSolInitialize(ls_.get()), "SUNLinSolInitialize (GMRES)");
    check(SUNLinSolSetup(ls_.get(), nullptr), "SUNLinSolSetup (GMRES)");
  }
  KrylovResult solve() {
    std::copy(S_.c.begin(), S_.c.end(), N_VGetArrayPointer(c_.get()));
    N_VConst(0.0, z_.get());
    const double cn = std::sqrt(N_VDotProd(c_.get(), c_.get()));
    const int flag = SUNLinSolSolve(ls_.get(), nullptr, z_.get(), c_.get(), kTol * cn);
    KrylovResult r;
    r.iterations = SUNLinSolNumIters(ls_.get());
    r.converged = flag == 0;
    r.flag = flag;
    r.reported_residual = SUNLinSolResNorm(ls_.get()) / cn;
    std::vector<double> sz(S_.n);
    S_.apply(N_VGetArrayPointer(z_.get()), sz.data());
    double rr = 0;
    for (Index k = 0; k < S_.n; ++k) rr += (S_.c[k] - sz[k]) * (S_.c[k] - sz[k]);
    r.true_residual = std::sqrt(rr) / cn;
    if (!error_.empty()) throw std::runtime_error(error_);
    return r;
  }

 private:
  const ScaledSystem& S_;
  std::function<void(const double*, double*)> P_;
  std::string error_;  // the preconditioner's exception, if it threw
  ContextPtr ctx_;
  VectorPtr z_, c_;
  LinSolPtr ls_;
};

}  // namespace ibond
