# Runs ${PKM} with ${ARGS} (arguments separated by |) and checks its exit code against ${RC}
# and its stdout+stderr against the regular expression ${REGEX}.
string(REPLACE "|" ";" ARGS "${ARGS}")
execute_process(COMMAND ${PKM} ${ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(all "${out}${err}")
if(NOT rc STREQUAL "${RC}")
  message(FATAL_ERROR "pkm ${ARGS}: exit code ${rc}, expected ${RC}\n${all}")
endif()
if(NOT all MATCHES "${REGEX}")
  message(FATAL_ERROR "pkm ${ARGS}: output does not match '${REGEX}':\n${all}")
endif()
message(STATUS "exit ${rc}: ${all}")
