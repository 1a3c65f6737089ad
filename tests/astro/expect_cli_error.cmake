# Runs adcs-model with ARGS ('|'-separated) and requires the documented failure contract:
# exit code 1 or 2 (not a crash), nothing on stdout, exactly one "adcs-model: ..." line on stderr.
string(REPLACE "|" ";" _args "${ARGS}")
execute_process(COMMAND ${CMD} ${_args} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT (rc STREQUAL "1" OR rc STREQUAL "2"))
  message(FATAL_ERROR "expected exit code 1 or 2, got '${rc}'")
endif()
if(NOT out STREQUAL "")
  message(FATAL_ERROR "expected no stdout, got: ${out}")
endif()
if(NOT err MATCHES "^adcs-model: [^\n]+\n$")
  message(FATAL_ERROR "expected one 'adcs-model: ...' line on stderr, got: ${err}")
endif()
