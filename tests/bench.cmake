# scripts/bench's scaling variant end to end on a tiny size (not a benchmark; no wall-time assertion): runs
# scripts/bench_scaling with N = 150 (the default case's agglomerate) under a 15 s budget (scripts/bench_scaling.toml through `ibond run --set ...
# --wall-time-limit-s`), then scripts/bench_report.py with the scaling section only, and checks with
# tests/check_bench_scaling.py that results.json has the section's quantities for that size (status complete or
# stopped by the budget, particles, KLU factor nnz >= Jacobian nnz, peak RSS > 0, the targets listed).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(_bench_out ${CMAKE_CURRENT_BINARY_DIR}/bench_out)
add_test(NAME bench.scaling_pipeline
         COMMAND ${CMAKE_COMMAND} -E env IBOND=$<TARGET_FILE:ibond> SCALING_BUDGETS_S=150:15 SCALING_GRACE_S=30
                 sh -c "rm -rf '${_bench_out}' && mkdir -p '${_bench_out}' && '${CMAKE_SOURCE_DIR}/scripts/bench_scaling' '${_bench_out}/scaling' && '${Python3_EXECUTABLE}' '${CMAKE_SOURCE_DIR}/scripts/bench_report.py' none '${_bench_out}' --scaling '${_bench_out}/scaling' && '${Python3_EXECUTABLE}' '${CMAKE_CURRENT_SOURCE_DIR}/check_bench_scaling.py' '${_bench_out}/results.json' 150")
set_tests_properties(bench.scaling_pipeline PROPERTIES TIMEOUT 300)
# scripts/bench_report.py's sections real-speed, equal-accuracy, peer and the Targets list on made-up inputs (a few
# seconds; tests/check_bench_report.py writes the inputs and checks the figures and labels computed from them).
add_test(NAME bench.report
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_bench_report.py
                 ${CMAKE_SOURCE_DIR}/scripts/bench_report.py)
set_tests_properties(bench.report PROPERTIES TIMEOUT 60)
