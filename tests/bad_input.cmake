# Table-driven bad-input tests through the real binary: one CTest test "bad_input.<name>" per row of
# tests/input/bad_cases.txt ("name | case file relative to tests/input [command-line options] | stderr regex");
# each runs
# tests/input/check_bad_input.cmake (exit status 2, matching message, no output directory).
set(_bad_table ${CMAKE_CURRENT_SOURCE_DIR}/input/bad_cases.txt)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_bad_table})
file(STRINGS ${_bad_table} _bad_rows)
foreach(_row IN LISTS _bad_rows)
  if(_row MATCHES "^[ \t]*(#|$)")
    continue()
  endif()
  if(_row MATCHES "[][;]" OR NOT _row MATCHES "^([^|]+)\\|([^|]+)\\|(.+)$")
    message(FATAL_ERROR "${_bad_table}: bad row '${_row}' (expected 'name | case file | regex', without ; [ ])")
  endif()
  string(STRIP "${CMAKE_MATCH_1}" _name)
  string(STRIP "${CMAKE_MATCH_2}" _case)
  string(STRIP "${CMAKE_MATCH_3}" _expect)
  separate_arguments(_words UNIX_COMMAND "${_case}")  # "case file [options...]"
  list(POP_FRONT _words _case)
  string(REPLACE ";" "|" _options "${_words}")
  add_test(NAME bad_input.${_name}
           COMMAND ${CMAKE_COMMAND} -DIBOND=$<TARGET_FILE:ibond> -DCASE=${CMAKE_CURRENT_SOURCE_DIR}/input/${_case}
                   -DOPTIONS=${_options}
                   -DEXPECT=${_expect} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bad_out/${_name}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/input/check_bad_input.cmake)
  set_tests_properties(bad_input.${_name} PROPERTIES LABELS bad_input TIMEOUT 120)
endforeach()
