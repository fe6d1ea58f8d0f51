// oneBlasThreadUnlessAsked (solver/umfpack_solver.hpp): with OpenBLAS linked (UMFPACK's BLAS), it sets one thread unless
// OPENBLAS_NUM_THREADS is set, and then it leaves the count alone. The count is read back through OpenBLAS's own
// openblas_get_num_threads; with another BLAS there is nothing to set and the test checks the call says so.
#include <gtest/gtest.h>

#include <dlfcn.h>

#include <cstdlib>
#include <optional>
#include <string>

#include "solver/umfpack_solver.hpp"

namespace ibond {
namespace {

using GetThreads = int (*)();
using SetThreads = void (*)(int);

/// Restores OPENBLAS_NUM_THREADS and the thread count on scope exit.
struct BlasState {
  std::optional<std::string> env;
  GetThreads get = reinterpret_cast<GetThreads>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
  SetThreads set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  int threads = get ? get() : 0;
  BlasState() {
    if (const char* e = std::getenv("OPENBLAS_NUM_THREADS")) env = e;
  }
  ~BlasState() {
    if (env) setenv("OPENBLAS_NUM_THREADS", env->c_str(), 1);
    else unsetenv("OPENBLAS_NUM_THREADS");
    if (set) set(threads);
  }
};

TEST(BlasThreads, OneThreadUnlessTheEnvironmentSetsIt) {
  BlasState saved;
  unsetenv("OPENBLAS_NUM_THREADS");
  if (!saved.get) {
    EXPECT_FALSE(oneBlasThreadUnlessAsked()) << "no OpenBLAS linked: nothing to set";
    return;
  }
  saved.set(2);
  EXPECT_TRUE(oneBlasThreadUnlessAsked());
  EXPECT_EQ(saved.get(), 1);
  saved.set(2);
  setenv("OPENBLAS_NUM_THREADS", "2", 1);
  EXPECT_FALSE(oneBlasThreadUnlessAsked());
  EXPECT_EQ(saved.get(), 2) << "the user's OPENBLAS_NUM_THREADS is left alone";
}

}  // namespace
}  // namespace ibond
