# Runs CMD (arguments separated by |), and passes if it exits with exactly CODE and its output
# (stdout, then stderr) matches REGEX: both the code and the message must be right.
string(REPLACE "|" ";" CMD "${CMD}")
execute_process(COMMAND ${CMD} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL CODE)
  message(FATAL_ERROR "expected exit code ${CODE}, got ${rc}\nstdout: ${out}\nstderr: ${err}")
endif()
if(NOT "${out}${err}" MATCHES "${REGEX}")
  message(FATAL_ERROR "output does not match '${REGEX}':\nstdout: ${out}\nstderr: ${err}")
endif()
message(STATUS "ok: exit ${rc}: ${err}")
