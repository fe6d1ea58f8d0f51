# Case regressions: every case in cases/ runs through the real binary and its outputs are compared with the stored
# answer tests/cases/<name>.answer.json (values, tolerances, bounds, trends and their origin are in that file;
# tests/cases/compare_answer.py). Layout of cases/:
#   cases/<name>.toml                   a case: case.<name> runs it and checks solver_stats.json; with
#                                       tests/cases/<name>.compare.answer.json it runs `ibond compare` (implicit vs
#                                       explicit) and checks compare.json instead
#   cases/<dir>/<name>.toml             the same for the case library's directories (answer <name>.answer.json),
#                                       or case.<dir>.<name> against <dir>.<name>.answer.json where that exists
#                                       (a directory of variants, e.g. cases/multisphere_vs_bpm), unless
#   scripts/run_<dir> exists            the directory is a series: case.<dir> runs the script (which runs its case
#                                       several times) and checks the script's summary.json
#   cases/shapes/                       shapes only (tests/shapes.cmake)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(IBOND_CASE_COMPARE ${CMAKE_SOURCE_DIR}/tests/cases/compare_answer.py)

function(ibond_case_test name case_file)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/case_out/${name})
  set(answer ${CMAKE_SOURCE_DIR}/tests/cases/${name}.answer.json)
  set(compare_answer ${CMAKE_SOURCE_DIR}/tests/cases/${name}.compare.answer.json)
  if(EXISTS ${compare_answer})
    set(command compare)
    set(result compare.json)
    set(answer ${compare_answer})
  else()
    set(command run)
    set(result solver_stats.json)
  endif()
  add_test(NAME case.${name}
           COMMAND ${CMAKE_COMMAND} -E env
                   sh -c "rm -rf '${out}' && '$<TARGET_FILE:ibond>' ${command} '${case_file}' --out '${out}' --no-plot --quiet && '${Python3_EXECUTABLE}' '${IBOND_CASE_COMPARE}' '${out}/${result}' '${answer}'")
  set_tests_properties(case.${name} PROPERTIES TIMEOUT 3000)
endfunction()

# Cases too slow for a CTest regression (measured wall time in README, "Peer comparison with Yade"): not registered;
# each has a short variant that is (peer_yade/n1000_short.toml).
set(IBOND_CASES_NOT_REGRESSED peer_yade/n1000)

file(GLOB IBOND_CASE_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cases/*.toml ${CMAKE_SOURCE_DIR}/cases/*/*.toml)
foreach(case_file ${IBOND_CASE_FILES})
  get_filename_component(name ${case_file} NAME_WE)
  get_filename_component(dir ${case_file} DIRECTORY)
  get_filename_component(dir ${dir} NAME)
  if("${dir}/${name}" IN_LIST IBOND_CASES_NOT_REGRESSED)
    continue()
  endif()
  if(EXISTS ${CMAKE_SOURCE_DIR}/tests/cases/${dir}.${name}.answer.json)
    ibond_case_test(${dir}.${name} ${case_file})
  elseif(NOT EXISTS ${CMAKE_SOURCE_DIR}/scripts/run_${dir})
    ibond_case_test(${name} ${case_file})
  endif()
endforeach()

foreach(series rate_series stiffness_study)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/case_out/${series})
  add_test(NAME case.${series}
           COMMAND sh -c "rm -rf '${out}' && '${Python3_EXECUTABLE}' '${CMAKE_SOURCE_DIR}/scripts/run_${series}' --ibond '$<TARGET_FILE:ibond>' --out '${out}' --no-plot && '${Python3_EXECUTABLE}' '${IBOND_CASE_COMPARE}' '${out}/summary.json' '${CMAKE_SOURCE_DIR}/tests/cases/${series}.answer.json'")
  set_tests_properties(case.${series} PROPERTIES TIMEOUT 3000)
endforeach()

# The shipped agglomerate of cases/titania_irregular is what build-agglomerate writes from the example STL.
set(agg_out ${CMAKE_CURRENT_BINARY_DIR}/case_out/titania_irregular_agglomerate)
set(agg_src ${CMAKE_SOURCE_DIR}/cases/titania_irregular/agglomerate)
add_test(NAME case.titania_irregular_agglomerate
         COMMAND sh -c "rm -rf '${agg_out}' && '$<TARGET_FILE:ibond>' build-agglomerate --shape '${CMAKE_SOURCE_DIR}/cases/shapes/lumpy_agglomerate.stl' --primary-radius 8e-6 --porosity 0.5 --seed 3 --quiet --out '${agg_out}' && cmp '${agg_out}/particles.csv' '${agg_src}/particles.csv' && cmp '${agg_out}/bonds.csv' '${agg_src}/bonds.csv'")
