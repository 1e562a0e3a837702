# The firmware image's run header (examples/firmware/generated/) is what
# `pkm firmware-header` writes for its run file now: regenerates it into OUT
# and compares. Run from the source tree (the header records the run file's
# path as given).
#   cmake -DPKM=… -DRUN=config/runs/X.yaml -DHEADER=examples/firmware/generated/X.hpp -DOUT=… -P firmware_header_check.cmake
execute_process(COMMAND ${PKM} firmware-header --config ${RUN} --out ${OUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pkm firmware-header --config ${RUN} failed (exit ${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${OUT} ${HEADER} RESULT_VARIABLE differ)
if(NOT differ EQUAL 0)
  message(FATAL_ERROR "${HEADER} is out of date with ${RUN}: regenerate it with\n"
                      "  build/apps/pkm firmware-header --config ${RUN} --out ${HEADER}")
endif()
message(STATUS "${HEADER} is up to date with ${RUN}")
