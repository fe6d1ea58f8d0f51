# All GoogleTest sources (tests/unit, tests/verification) build into one executable; every TEST is a CTest test.
include(GoogleTest)
file(GLOB IBOND_TEST_SOURCES CONFIGURE_DEPENDS unit/*.cpp verification/*.cpp)
add_executable(ibond_tests ${IBOND_TEST_SOURCES})
target_link_libraries(ibond_tests PRIVATE ibond_lib GTest::gtest_main)
target_compile_definitions(ibond_tests PRIVATE IBOND_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(ibond_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1800)

# Google Benchmark kernels (tests/benchmarks/kernels.cpp; scripts/bench variant "kernels"). CTest runs them once
# each at N = 150 (bench.kernels_smoke): a run that errors (a failed factorisation, a solve residual above 1e-8, a
# preconditioned GMRES whose residual recomputed from its solution disagrees with its own) fails the test; no time
# is asserted.
find_package(benchmark REQUIRED)
# The Precond kernels use hypre (libhypre-dev, a dependency of libsundials-dev), and so MPI, and SuperLU.
find_package(MPI REQUIRED COMPONENTS CXX)
find_path(HYPRE_INCLUDE_DIR HYPRE.h PATH_SUFFIXES hypre REQUIRED)
find_library(HYPRE_LIBRARY HYPRE REQUIRED)
find_library(SUPERLU_LIBRARY superlu REQUIRED)  # Precond/ilu (libsuperlu-dev, a dependency of libhypre-dev)
add_executable(ibond_kernels benchmarks/kernels.cpp)
target_include_directories(ibond_kernels PRIVATE ${HYPRE_INCLUDE_DIR})
target_link_libraries(ibond_kernels PRIVATE ibond_lib benchmark::benchmark ${HYPRE_LIBRARY} ${SUPERLU_LIBRARY}
                      MPI::MPI_CXX)
target_compile_definitions(ibond_kernels PRIVATE IBOND_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Further CTest tests (bad input, case regressions) are added by the files below.
file(GLOB IBOND_TEST_CMAKE CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${IBOND_TEST_CMAKE})
  include(${f})
endforeach()
add_test(NAME bench.kernels_smoke
         COMMAND ibond_kernels --benchmark_filter=/150$ --benchmark_min_time=0.01)
set_tests_properties(bench.kernels_smoke PROPERTIES TIMEOUT 300 FAIL_REGULAR_EXPRESSION "ERROR OCCURRED"
                     PASS_REGULAR_EXPRESSION "Solve/umfpack/150")
