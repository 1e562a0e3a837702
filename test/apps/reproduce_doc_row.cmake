# Runs `pkm run --config ${CONFIG}` and checks that the row of ${DOC} whose first cell is
# `${ROW}` quotes exactly the numbers the run prints (so a stale doc, or a changed result,
# fails). Row format (docs/results/minh2020-control.md, "Model 1 versus Model 2"):
#   | `ROW` | controller | model | x RMS / max | y RMS / max | z RMS / max | peak |F| | ...
# with the errors in mm and the force in N, each as `pkm run` prints it (%.4g).
cmake_minimum_required(VERSION 3.20)  # policies: list() keeps the empty cell before the first |
execute_process(COMMAND ${PKM} run --config ${CONFIG} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pkm run --config ${CONFIG}: exit code ${rc}\n${out}${err}")
endif()
message(STATUS "${out}")

# What the run printed.
set(num "[-+0-9.eE]+")
set(printed "")
foreach(axis x y z)
  if(NOT out MATCHES "\n  ${axis}     RMS (${num}) mm  max (${num}) mm")
    message(FATAL_ERROR "${CONFIG}: no '${axis} RMS ... max ...' line in the summary:\n${out}")
  endif()
  list(APPEND printed "${CMAKE_MATCH_1} / ${CMAKE_MATCH_2}")
endforeach()
if(NOT out MATCHES "peak \\|slider force\\| (${num}) N")
  message(FATAL_ERROR "${CONFIG}: no 'peak |slider force|' line in the summary:\n${out}")
endif()
list(APPEND printed "${CMAKE_MATCH_1}")

# What the doc quotes.
file(STRINGS ${DOC} rows REGEX "^\\| `${ROW}` \\|")
list(LENGTH rows n)
if(NOT n EQUAL 1)
  message(FATAL_ERROR "${DOC}: expected one table row starting with | `${ROW}` |, found ${n}")
endif()
string(REPLACE "|" ";" cells "${rows}")  # cells 0 (empty), 1 run, 2 controller, 3 model, 4..7 numbers
set(names "x RMS / max (mm)" "y RMS / max (mm)" "z RMS / max (mm)" "peak |F| (N)")
set(bad "")
foreach(i RANGE 3)
  math(EXPR c "${i} + 4")
  list(GET cells ${c} quoted)
  string(STRIP "${quoted}" quoted)
  string(REPLACE "**" "" quoted "${quoted}")
  list(GET printed ${i} value)
  list(GET names ${i} name)
  if(NOT quoted STREQUAL value)
    string(APPEND bad "\n  ${name}: doc says '${quoted}', pkm run prints '${value}'")
  endif()
endforeach()
if(bad)
  message(FATAL_ERROR "${DOC}, row ${ROW}: stale numbers (update the doc or find what changed):${bad}")
endif()
message(STATUS "${ROW}: doc matches the run: ${printed}")
