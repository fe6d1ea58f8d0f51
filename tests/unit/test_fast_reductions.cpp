// The vectorised N_Vector reductions (solver/fast_reductions.hpp) against SUNDIALS' own serial kernels on the same
// data, and against sums in long double: equal to round-off (they sum in another order), for lengths that leave
// every SIMD remainder (1..9) and for the sizes of the default case (3 456 equations) and of the N = 1 000 template
// (23 820), with a mask of about half the components; and vectors cloned from one made by makeVector (as the
// integrators' and GMRES's work vectors are) carry the same kernels.
#include <gtest/gtest.h>
#include <nvector/nvector_serial.h>

#include <cmath>
#include <random>

#include "solver/fast_reductions.hpp"
#include "solver/sundials_handles.hpp"

namespace ibond {
namespace {

struct Sums {
  long double dot = 0, dot_abs = 0, wrms2 = 0, masked2 = 0;
};

TEST(FastReductions, AgreeWithTheSerialKernelsToRoundOff) {
  ContextPtr ctx = makeContext();
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const sunindextype n : {1, 2, 3, 4, 5, 6, 7, 8, 9, 17, 3456, 23820}) {
    VectorPtr x = makeVector(n, ctx.get()), y(N_VClone(x.get())), w(N_VClone(x.get())), id(N_VClone(x.get()));
    VectorPtr xs(N_VNew_Serial(n, ctx.get())), ys(N_VNew_Serial(n, ctx.get())), ws(N_VNew_Serial(n, ctx.get())),
        ids(N_VNew_Serial(n, ctx.get()));  // SUNDIALS' kernels
    Sums ref;
    for (sunindextype i = 0; i < n; ++i) {
      // magnitudes over 12 decades, as positions (m) and Maxwell displacements share a vector
      const double xi = u(rng) * std::pow(10.0, 6 * u(rng)), yi = u(rng), wi = std::abs(u(rng)) + 0.1;
      const double idi = u(rng) > 0 ? 1.0 : 0.0;
      NV_Ith_S(x.get(), i) = NV_Ith_S(xs.get(), i) = xi;
      NV_Ith_S(y.get(), i) = NV_Ith_S(ys.get(), i) = yi;
      NV_Ith_S(w.get(), i) = NV_Ith_S(ws.get(), i) = wi;
      NV_Ith_S(id.get(), i) = NV_Ith_S(ids.get(), i) = idi;
      ref.dot += (long double)xi * yi;
      ref.dot_abs += std::abs((long double)xi * yi);
      ref.wrms2 += (long double)(xi * wi) * (xi * wi);
      if (idi > 0) ref.masked2 += (long double)(xi * wi) * (xi * wi);
    }
    const double eps = 1e-15 * double(n);
    // dot: the error bound of a sum, n eps sum |x_i y_i|
    const double dot_bound = eps * double(ref.dot_abs);
    EXPECT_NEAR(N_VDotProd(x.get(), y.get()), double(ref.dot), dot_bound) << "n = " << n;
    EXPECT_NEAR(N_VDotProd(x.get(), y.get()), N_VDotProd(xs.get(), ys.get()), 2 * dot_bound) << "n = " << n;
    const double wrms = std::sqrt(double(ref.wrms2) / double(n));
    EXPECT_NEAR(N_VWrmsNorm(x.get(), w.get()), wrms, eps * wrms) << "n = " << n;
    EXPECT_NEAR(N_VWrmsNorm(x.get(), w.get()), N_VWrmsNorm(xs.get(), ws.get()), 2 * eps * wrms) << "n = " << n;
    const double masked = std::sqrt(double(ref.masked2) / double(n));
    EXPECT_NEAR(N_VWrmsNormMask(x.get(), w.get(), id.get()), masked, eps * masked + 1e-300) << "n = " << n;
    EXPECT_NEAR(N_VWrmsNormMask(x.get(), w.get(), id.get()), N_VWrmsNormMask(xs.get(), ws.get(), ids.get()),
                2 * eps * masked + 1e-300)
        << "n = " << n;
  }
}

TEST(FastReductions, ClonesCarryTheKernels) {
  ContextPtr ctx = makeContext();
  VectorPtr v = makeVector(10, ctx.get());
  VectorPtr c(N_VClone(v.get()));
  VectorPtr plain(N_VNew_Serial(10, ctx.get()));
  EXPECT_NE(plain->ops->nvdotprod, v->ops->nvdotprod);
  EXPECT_EQ(c->ops->nvdotprod, v->ops->nvdotprod);
  EXPECT_EQ(c->ops->nvwrmsnorm, v->ops->nvwrmsnorm);
  EXPECT_EQ(c->ops->nvwrmsnormmask, v->ops->nvwrmsnormmask);
}

}  // namespace
}  // namespace ibond
