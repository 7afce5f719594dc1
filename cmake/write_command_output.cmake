# Runs COMMAND (a ;-list) and writes its standard output to OUTPUT: a build step that makes a
# file from a tool's output without relying on the generator's shell for the redirection.
# Usage: cmake -DCOMMAND=prog;arg -DOUTPUT=file -P write_command_output.cmake
execute_process(COMMAND ${COMMAND} OUTPUT_FILE ${OUTPUT} RESULT_VARIABLE failed)
if(failed)
  file(REMOVE ${OUTPUT})
  message(FATAL_ERROR "${COMMAND} failed: ${failed}")
endif()
