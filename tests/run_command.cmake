# `ibond run` (and `ibond compare`, for each of its two runs) flags a run whose energy balance misses by more than
# 1 % of the plate work (3 % for the explicit integrator; src/cli/main.cpp, kEnergyBalanceWarning; issue 2, item 7).
# The inertial explicit-comparison case at rtol 1e-1 with BDF order 5 forced misses by -0.10 (measured 2026-12-24;
# at the automatic order 2 by -2.0e-3, tests BdfOrder.*): the warning appears, also with --quiet, for the implicit
# run and not for the explicit one (-1.3e-4). The same case at its own settings (1.6e-6) prints none.
set(IBOND_RUN_OUT ${CMAKE_CURRENT_BINARY_DIR}/run_out)
add_test(NAME run.energy_balance_warning
         COMMAND sh -c "rm -rf '${IBOND_RUN_OUT}/miss' && '$<TARGET_FILE:ibond>' run '${CMAKE_SOURCE_DIR}/cases/explicit_comparison.toml' --out '${IBOND_RUN_OUT}/miss' --no-plot --quiet --set solver.rtol=1e-1 --set solver.max_order=5 2>&1")
set_tests_properties(run.energy_balance_warning PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION
  "warning: the energy balance misses by -0\\.1 of the plate work \\(more than 0\\.01\\)")
add_test(NAME run.energy_balance_no_warning
         COMMAND sh -c "rm -rf '${IBOND_RUN_OUT}/ok' && '$<TARGET_FILE:ibond>' run '${CMAKE_SOURCE_DIR}/cases/explicit_comparison.toml' --out '${IBOND_RUN_OUT}/ok' --no-plot 2>&1")
set_tests_properties(run.energy_balance_no_warning PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION
  "ibond: done in .* energy balance error" FAIL_REGULAR_EXPRESSION "warning: the energy balance")
add_test(NAME compare.energy_balance_warning
         COMMAND sh -c "rm -rf '${IBOND_RUN_OUT}/compare' && '$<TARGET_FILE:ibond>' compare '${CMAKE_SOURCE_DIR}/cases/explicit_comparison.toml' --out '${IBOND_RUN_OUT}/compare' --no-plot --quiet --set solver.rtol=1e-1 --set solver.max_order=5 2>&1")
set_tests_properties(compare.energy_balance_warning PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION
  "warning: the energy balance of the implicit run misses by -0\\.1" FAIL_REGULAR_EXPRESSION "of the explicit run misses")
