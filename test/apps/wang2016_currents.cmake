# Runs scripts/reproduce-wang2016-currents.py --no-plot (the fast path, ~2 s) and
# checks that every headline number docs/results/wang2016-currents.md quotes is
# printed, to the printed precision. -DPYTHON= -DSCRIPT= -DBUILD= -DOUT=
execute_process(COMMAND ${PYTHON} ${SCRIPT} --build ${BUILD} --out ${OUT} --no-plot
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "reproduce-wang2016-currents.py exited ${rc}:\n${out}\n${err}")
endif()
# The numbers of docs/results/wang2016-currents.md (K_t calibrated on exp1 at alpha 0);
# at alpha = 0, exp2 (Z2, Z3) and z1z3 (Z1, Z3) are mirror images, so their Z3 rows agree.
set(expected
  "stroke: cruise 56.2 mm/s, ramp 88.3 ms, stroke 0.800 s"
  "K_t (calibrated: exp1, alpha 0, mean 3.13 A) = 5.517 N.m/A"
  "alpha  0 exp1: tau3 mean 17.267 max 21.159 N.m; I3 mean 3.13 max 3.84 A (paper 3.13, 5.27); max |alpha - alpha0| 0.000 deg, max |beta| 0.000 deg"
  "alpha  0 exp1: inertial part of tau3 mean 0.550 max 3.913 N.m, gravity part 17.245 .. 17.245 N.m"
  "alpha  0 exp2: tau3 mean 17.267 max 21.177 N.m; I3 mean 3.13 max 3.84 A (paper 3.42, 5.43); max |alpha - alpha0| 0.000 deg, max |beta| 3.809 deg"
  "alpha  0 exp2: inertial part of tau3 mean 0.551 max 3.922 N.m, gravity part 17.235 .. 17.256 N.m"
  "alpha  0 z3: tau3 mean 17.268 max 21.201 N.m; I3 mean 3.13 max 3.84 A; max |alpha - alpha0| 3.300 deg, max |beta| 1.903 deg"
  "alpha  0 z3: inertial part of tau3 mean 0.553 max 3.935 N.m, gravity part 17.224 .. 17.266 N.m"
  "alpha  0 z1z3: tau3 mean 17.267 max 21.177 N.m; I3 mean 3.13 max 3.84 A; max |alpha - alpha0| 3.300 deg, max |beta| 1.903 deg"
  "alpha  0 z1z3: inertial part of tau3 mean 0.551 max 3.922 N.m, gravity part 17.235 .. 17.256 N.m"
  "alpha 20 exp1: tau3 mean 17.080 max 20.952 N.m; I3 mean 3.10 max 3.80 A (paper 5.14, 7.31); max |alpha - alpha0| 0.000 deg, max |beta| 0.000 deg"
  "alpha 20 exp1: inertial part of tau3 mean 0.547 max 3.894 N.m, gravity part 17.058 .. 17.058 N.m"
  "alpha 20 exp2: tau3 mean 17.078 max 20.979 N.m; I3 mean 3.10 max 3.80 A (paper 5.57, 7.69); max |alpha - alpha0| 0.139 deg, max |beta| 3.805 deg"
  "alpha 20 exp2: inertial part of tau3 mean 0.550 max 3.917 N.m, gravity part 17.036 .. 17.072 N.m"
  "alpha 20 z3: tau3 mean 17.076 max 21.082 N.m; I3 mean 3.10 max 3.82 A; max |alpha - alpha0| 3.497 deg, max |beta| 1.847 deg"
  "alpha 20 z3: inertial part of tau3 mean 0.560 max 3.996 N.m, gravity part 16.970 .. 17.122 N.m"
  "alpha 20 z1z3: tau3 mean 17.076 max 21.049 N.m; I3 mean 3.10 max 3.82 A; max |alpha - alpha0| 3.626 deg, max |beta| 1.974 deg"
  "alpha 20 z1z3: inertial part of tau3 mean 0.558 max 3.983 N.m, gravity part 16.989 .. 17.107 N.m"
  "alpha  0 exp2 vs exp1: mean +0.0 % (paper +9.3 %), max +0.1 % (paper +3.0 %)"
  "alpha  0 exp2 vs exp1, inertial part only: mean +0.2 %, max +0.2 %"
  "alpha  0 z1z3 vs z3 (not in the paper): mean -0.0 %, max -0.1 %; inertial part only: mean -0.3 %, max -0.3 %"
  "alpha 20 exp2 vs exp1: mean -0.0 % (paper +8.4 %), max +0.1 % (paper +5.2 %)"
  "alpha 20 exp2 vs exp1, inertial part only: mean +0.5 %, max +0.6 %"
  "alpha 20 z1z3 vs z3 (not in the paper): mean -0.0 %, max -0.2 %; inertial part only: mean -0.4 %, max -0.3 %")
foreach(line IN LISTS expected)
  string(FIND "${out}" "${line}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "missing from the output: '${line}'\noutput:\n${out}")
  endif()
endforeach()
message(STATUS "${out}")
