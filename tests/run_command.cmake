# run(WHAT COMMAND...): runs COMMAND in WORK_DIR, fails the ctest script naming WHAT with the
# exit status, stdout and stderr when it does not exit 0, and sets run_output (stdout and
# stderr) in the caller's scope. With RUN_COMMAND_ECHO set, stdout is printed too.
function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                  WORKING_DIRECTORY ${WORK_DIR})
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  if(RUN_COMMAND_ECHO)
    message(STATUS "${what}:\n${out}")
  endif()
  set(run_output "${out}${err}" PARENT_SCOPE)
endfunction()
