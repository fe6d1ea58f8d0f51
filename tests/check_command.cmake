# `ibond check` on the default case (src/solver/case_check.hpp): exit 0, and the summary names the agglomerate the
# case's answer file brackets (150 particles, 426 bonds: tests/cases/titania_pin.answer.json, "of 426") and its four
# protocol segments; bad cases through `ibond check` are rows of tests/input/bad_cases.txt.
add_test(NAME check.titania_pin COMMAND $<TARGET_FILE:ibond> check ${CMAKE_SOURCE_DIR}/cases/titania_pin.toml)
set_tests_properties(check.titania_pin PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION
  "150 particles \\(radius [^)]+\\), 426 bonds.*protocol: 4 segment\\(s\\).*ok: the case is valid")
