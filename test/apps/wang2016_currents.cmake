# Runs scripts/reproduce-wang2016-currents.py --no-plot (the fast path, ~2 s) and
# checks that every headline number docs/results/wang2016-currents.md quotes is
# printed, to the printed precision. -DPYTHON= -DSCRIPT= -DBUILD= -DOUT=
execute_process(COMMAND ${PYTHON} ${SCRIPT} --build ${BUILD} --out ${OUT} --no-plot
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "reproduce-wang2016-currents.py exited ${rc}:\n${out}\n${err}")
endif()
# The numbers of docs/results/wang2016-currents.md (K_t calibrated on exp1 at alpha 0).
set(expected
  "stroke: cruise 56.2 mm/s, ramp 88.3 ms, stroke 0.800 s"
  "K_t (calibrated: exp1, alpha 0, mean 3.13 A) = 5.517 N.m/A"
  "alpha  0 exp1: tau3 mean 17.267 max 21.159 N.m; I3 mean 3.13 max 3.84 A"
  "alpha  0 exp2: tau3 mean 17.267 max 21.177 N.m; I3 mean 3.13 max 3.84 A"
  "alpha 20 exp1: tau3 mean 17.080 max 20.952 N.m; I3 mean 3.10 max 3.80 A"
  "alpha 20 exp2: tau3 mean 17.078 max 20.979 N.m; I3 mean 3.10 max 3.80 A"
  "alpha  0 exp2 vs exp1: mean +0.0 % (paper +9.3 %), max +0.1 % (paper +3.0 %)"
  "alpha 20 exp2 vs exp1: mean -0.0 % (paper +8.4 %), max +0.1 % (paper +5.2 %)")
foreach(line IN LISTS expected)
  string(FIND "${out}" "${line}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "missing from the output: '${line}'\noutput:\n${out}")
  endif()
endforeach()
message(STATUS "${out}")
