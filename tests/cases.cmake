# Case regressions: every case in cases/ runs through the real binary and its solver_stats.json is compared
# with the stored answer tests/cases/<name>.answer.json (values, tolerances and their origin are in that file).
# A case with tests/cases/<name>.compare.answer.json instead runs `ibond compare` (implicit vs explicit) and its
# compare.json is checked against that file.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
file(GLOB IBOND_CASE_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cases/*.toml)
foreach(case_file ${IBOND_CASE_FILES})
  get_filename_component(name ${case_file} NAME_WE)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/case_out/${name})
  set(compare_answer ${CMAKE_SOURCE_DIR}/tests/cases/${name}.compare.answer.json)
  if(EXISTS ${compare_answer})
    add_test(NAME case.${name}
             COMMAND ${CMAKE_COMMAND} -E env
                     sh -c "rm -rf '${out}' && '$<TARGET_FILE:ibond>' compare '${case_file}' --out '${out}' --no-plot --quiet && '${Python3_EXECUTABLE}' '${CMAKE_SOURCE_DIR}/tests/cases/compare_answer.py' '${out}/compare.json' '${compare_answer}'")
    set_tests_properties(case.${name} PROPERTIES TIMEOUT 3000)
    continue()
  endif()
  add_test(NAME case.${name}
           COMMAND ${CMAKE_COMMAND} -E env
                   sh -c "rm -rf '${out}' && '$<TARGET_FILE:ibond>' run '${case_file}' --out '${out}' --no-plot --quiet && '${Python3_EXECUTABLE}' '${CMAKE_SOURCE_DIR}/tests/cases/compare_answer.py' '${out}/solver_stats.json' '${CMAKE_SOURCE_DIR}/tests/cases/${name}.answer.json'")
  set_tests_properties(case.${name} PROPERTIES TIMEOUT 3000)
endforeach()
# Case directories (cases/<dir>/<variant>.toml, e.g. cases/multisphere_vs_bpm): test case.<dir>.<variant> against
# tests/cases/<dir>.<variant>.answer.json.
file(GLOB IBOND_CASE_DIR_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cases/*/*.toml)
foreach(case_file ${IBOND_CASE_DIR_FILES})
  get_filename_component(name ${case_file} NAME_WE)
  get_filename_component(dir ${case_file} DIRECTORY)
  get_filename_component(dir ${dir} NAME)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/case_out/${dir}/${name})
  add_test(NAME case.${dir}.${name}
           COMMAND ${CMAKE_COMMAND} -E env
                   sh -c "rm -rf '${out}' && '$<TARGET_FILE:ibond>' run '${case_file}' --out '${out}' --no-plot --quiet && '${Python3_EXECUTABLE}' '${CMAKE_SOURCE_DIR}/tests/cases/compare_answer.py' '${out}/solver_stats.json' '${CMAKE_SOURCE_DIR}/tests/cases/${dir}.${name}.answer.json'")
  set_tests_properties(case.${dir}.${name} PROPERTIES TIMEOUT 3000)
endforeach()
