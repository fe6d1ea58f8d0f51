# One bad-input test (registered by tests/bad_input.cmake):
#   cmake -DIBOND=<ibond> -DCASE=<case.toml> -DEXPECT=<regex> -DOUT=<dir> -P check_bad_input.cmake
#   cmake -DIBOND=<ibond> -DARGS="<subcommand and options>" -DINPUT=<tests/input> -DEXPECT=... -DOUT=... -P ...
# Runs `ibond run CASE --out OUT` (or `ibond ARGS --out OUT`, %INPUT% in ARGS replaced by INPUT; `ibond check
# ...` without --out) and passes
# only if ibond rejects the input cleanly: exit status exactly 2 (not 0, not 1, not a crash or signal), an
# "error: " message on stderr matching EXPECT, and no OUT directory.
foreach(var IBOND EXPECT OUT)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "check_bad_input.cmake: -D${var}=... is required")
  endif()
endforeach()

if(DEFINED ARGS)
  string(REPLACE "%INPUT%" "${INPUT}" _args "${ARGS}")
  separate_arguments(_args UNIX_COMMAND "${_args}")
  if(_args MATCHES "^check;")  # `ibond check` has no --out (it writes nothing)
    set(_command "${IBOND}" ${_args})
  else()
    set(_command "${IBOND}" ${_args} --out "${OUT}")
  endif()
elseif(DEFINED CASE)
  set(_command "${IBOND}" run "${CASE}" --out "${OUT}")
else()
  message(FATAL_ERROR "check_bad_input.cmake: -DCASE=... or -DARGS=... is required")
endif()

file(REMOVE_RECURSE "${OUT}")
execute_process(
  COMMAND ${_command}
  RESULT_VARIABLE rc
  OUTPUT_VARIABLE out
  ERROR_VARIABLE err
  TIMEOUT 60)

set(problems "")
if(NOT rc STREQUAL "2")
  string(APPEND problems "\n  - exit status '${rc}', expected 2 (bad input)")
endif()
if(NOT err MATCHES "error: ")
  string(APPEND problems "\n  - stderr has no 'error: ' message")
endif()
if(NOT err MATCHES "${EXPECT}")
  string(APPEND problems "\n  - stderr does not match the regex: ${EXPECT}")
endif()
if(EXISTS "${OUT}")
  string(APPEND problems "\n  - the output directory was created: ${OUT}")
endif()

if(problems)
  message(FATAL_ERROR "bad input ${CASE}${ARGS} was not rejected cleanly:${problems}\n--- stderr ---\n${err}\n--- stdout ---\n${out}")
endif()
message(STATUS "rejected as expected: ${err}")
