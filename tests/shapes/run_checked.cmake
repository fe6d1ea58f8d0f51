# run_checked(<what> <command...>): runs the command, fails the test with its output unless it exits with 0.
function(run_checked what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc STREQUAL "0")
    message(FATAL_ERROR "${what} failed (exit ${rc}):\n${ARGN}\n--- stderr ---\n${err}\n--- stdout ---\n${out}")
  endif()
  message(STATUS "${what}: ${err}")
endfunction()

# report_number(<var> <report.json> <key...>): a number from a JSON file.
function(report_number var file)
  file(READ "${file}" json)
  string(JSON value GET "${json}" ${ARGN})
  set(${var} "${value}" PARENT_SCOPE)
endfunction()
