# Runs doxygen on doc/Polycube and fails when it prints any warning.
set(ENV{POLYCUBE_DOC_OUTPUT} "${OUT}")
execute_process(COMMAND ${DOXYGEN} Doxyfile WORKING_DIRECTORY ${SRC}
  RESULT_VARIABLE rc ERROR_VARIABLE warnings OUTPUT_QUIET)
file(WRITE ${OUT}/doxygen_warnings.txt "${warnings}")
string(REGEX MATCHALL "[Ww]arning:" hits "${warnings}")
list(LENGTH hits n)
message(STATUS "doxygen: ${n} warnings (log: ${OUT}/doxygen_warnings.txt)")
if(NOT rc EQUAL 0 OR n GREATER 0)
  message("${warnings}")
  message(FATAL_ERROR "doxygen failed or printed ${n} warnings")
endif()
