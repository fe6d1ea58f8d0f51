// Vectorised reductions for SUNDIALS' serial N_Vector: the dot product and the WRMS norms (plain and masked).
//   dot(x, y) = sum x_i y_i,   ||x||_WRMS(w) = sqrt(sum (x_i w_i)^2 / n),   masked: the sum over id_i > 0, still / n
// SUNDIALS' serial kernels accumulate each sum in one dependent chain, which a compiler may not reassociate
// without -ffast-math, so they run at one element per floating-point add latency (~4 cycles). GMRES's modified
// Gram-Schmidt calls the dot product k times at its k-th iteration: in a `perf` profile of the default case
// N_VDotProd_Serial took 15.7 % of the run (8.9 % at N = 1 000). These kernels go through Eigen's packet
// reductions (SIMD partial sums combined at the end), which sum in another order: the results agree with the
// serial ones to round-off (test_fast_reductions.cpp), not bit for bit.
#pragma once
#include <sundials/sundials_nvector.h>

namespace ibond {

/// Replaces the reduction operations in v's operation table (vectors cloned from v inherit them). v must be a
/// serial N_Vector.
void useFastReductions(N_Vector v);

}  // namespace ibond
