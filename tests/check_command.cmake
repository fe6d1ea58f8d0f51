# `ibond check` on the default case (src/solver/case_check.hpp): exit 0, and the summary names the agglomerate the
# case's answer file brackets (150 particles, 426 bonds: tests/cases/titania_pin.answer.json, "of 426") and its four
# protocol segments; bad cases through `ibond check` are rows of tests/input/bad_cases.txt.
add_test(NAME check.titania_pin COMMAND $<TARGET_FILE:ibond> check ${CMAKE_SOURCE_DIR}/cases/titania_pin.toml)
set_tests_properties(check.titania_pin PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION
  "150 particles \\(radius [^)]+\\), 426 bonds.*protocol: 4 segment\\(s\\).*ok: the case is valid")
# The explicit step that `ibond check` reports is the one the explicit integrator takes: on the inertial
# explicit-comparison case (bond damping ratio 0.5) S (sqrt(1 + 0.25) - 0.5) h_crit = 0.1 * 0.618 * 2.775e-8 s =
# 1.715e-9 s, the largest explicit step of its run (`ibond compare`: "explicit step (min / max)" 4.307e-10 /
# 1.715e-09 s); without the damping factor the check said 2.78e-09 s.
add_test(NAME check.explicit_comparison_step COMMAND $<TARGET_FILE:ibond> check
  ${CMAKE_SOURCE_DIR}/cases/explicit_comparison.toml)
set_tests_properties(check.explicit_comparison_step PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION
  "damping factor 0\\.618 \\(largest damping ratio 0\\.5\\) an explicit run of this protocol takes [0-9.e+]+ steps of 1\\.715e-09 s")
# The summary names the largest BDF order the run will use (bdfMaxOrder): the automatic order is 2 for the inertial
# explicit-comparison case at a loose rtol (src/solver/simulation.hpp, tests BdfOrder.*).
add_test(NAME check.loose_inertial_bdf_order COMMAND $<TARGET_FILE:ibond> check
  ${CMAKE_SOURCE_DIR}/cases/explicit_comparison.toml --set solver.rtol=1e-2)
set_tests_properties(check.loose_inertial_bdf_order PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION
  "mode inertial, integrator auto \\(cvode\\), BDF order <= 2 \\(automatic\\)")
