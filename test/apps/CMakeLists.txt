# The `pkm` tool run as a user would (cli_test.cpp plus the add_test lines
# below); the pkm_io helpers it is built from are tested in test/io.

# The robot the app tests run against (a cache variable so a build can point
# at another copy of huang2025).
set(PKM_APP_TEST_ROBOT "${PROJECT_SOURCE_DIR}/config/robots/huang2025.yaml"
    CACHE FILEPATH "huang2025 robot file used by the pkm app tests")

pkm_add_test(pkm_app_tests SOURCES
  cli_test.cpp
  LIBS pkm_io)
add_dependencies(pkm_app_tests pkm)
target_compile_definitions(pkm_app_tests PRIVATE
  PKM_BINARY="$<TARGET_FILE:pkm>"
  PKM_APP_TEST_ROBOT="${PKM_APP_TEST_ROBOT}"
  PKM_APP_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work")

# The binary's own contract: help, version, exit codes (expect_exit.cmake
# runs pkm through a cmake -P script that checks the exit code and a regular expression on stdout+stderr).
function(pkm_cli_test name rc regex)
  string(REPLACE ";" "|" args "${ARGN}")  # ';' would split the -D argument
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DPKM=$<TARGET_FILE:pkm> -DRC=${rc}
    "-DREGEX=${regex}" "-DARGS=${args}" -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
  set_tests_properties(${name} PROPERTIES LABELS "unit;cli")
endfunction()
add_test(NAME pkm_cli.version COMMAND $<TARGET_FILE:pkm> --version)
set_tests_properties(pkm_cli.version PROPERTIES LABELS "unit;cli"
  PASS_REGULAR_EXPRESSION "pkm \\(pkmcore\\) ${PROJECT_VERSION}")
foreach(sub ik fk workspace urdf)
  add_test(NAME pkm_cli.${sub}_help COMMAND $<TARGET_FILE:pkm> ${sub} --help)
  set_tests_properties(pkm_cli.${sub}_help PROPERTIES LABELS "unit;cli"
    PASS_REGULAR_EXPRESSION "--robot")
endforeach()
pkm_cli_test(pkm_cli.no_subcommand 2 "subcommand")
pkm_cli_test(pkm_cli.unknown_option 2 "--bogus" ik --robot x --in y --bogus)
pkm_cli_test(pkm_cli.missing_required_option 2 "--in" ik --robot ${PKM_APP_TEST_ROBOT})
pkm_cli_test(pkm_cli.missing_robot_file 2 "no_such_robot.yaml" ik --robot /nonexistent/no_such_robot.yaml --in y)
pkm_cli_test(pkm_cli.missing_input_column 2 "missing column 'alpha'" ik --robot ${PKM_APP_TEST_ROBOT}
  --in ${CMAKE_CURRENT_SOURCE_DIR}/data/poses_without_alpha.csv --out ${CMAKE_CURRENT_BINARY_DIR}/unused.csv)
pkm_cli_test(pkm_cli.bad_grid 2 "START:STOP:N" workspace --robot ${PKM_APP_TEST_ROBOT} --alpha 10)

# `pkm id`, `pkm traj`, `pkm ici`.
pkm_add_test(pkm_dynamics_app_tests SOURCES
  dynamics_cli_test.cpp
  LIBS pkm_io)
add_dependencies(pkm_dynamics_app_tests pkm)
target_compile_definitions(pkm_dynamics_app_tests PRIVATE
  PKM_BINARY="$<TARGET_FILE:pkm>"
  PKM_APP_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work")
foreach(sub id traj ici)
  add_test(NAME pkm_cli.${sub}_help COMMAND $<TARGET_FILE:pkm> ${sub} --help)
  set_tests_properties(pkm_cli.${sub}_help PROPERTIES LABELS "unit;cli"
    PASS_REGULAR_EXPRESSION "--robot|--kind")
endforeach()
pkm_cli_test(pkm_cli.id_missing_column 2 "missing columns 'alpha, dz" id --robot ${PROJECT_SOURCE_DIR}/config/robots/chen2021.yaml
  --in ${CMAKE_CURRENT_SOURCE_DIR}/data/poses_without_alpha.csv --out ${CMAKE_CURRENT_BINARY_DIR}/unused_id.csv)

# `pkm run --plant can` and `pkm can-scan` against `pkm drive-sim` over socketcand on a free
# loopback port (label interop: two processes over TCP, like the python
# canopen test; not `unit`, so the sanitizer stage does not spawn them), and
# its failures (no --can, nothing listening, no drives, drives gone mid-run).
if(TARGET pkm_can)
  add_executable(pkm_can_run_tests can_run_test.cpp can_scan_test.cpp can_bus_test.cpp)
  target_link_libraries(pkm_can_run_tests PRIVATE pkm_test_support GTest::gtest_main pkm_runs)
  pkm_set_warnings(pkm_can_run_tests)
  add_dependencies(pkm_can_run_tests pkm)
  target_compile_definitions(pkm_can_run_tests PRIVATE
    PKM_BINARY="$<TARGET_FILE:pkm>"
    PKM_APP_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work")
  gtest_discover_tests(pkm_can_run_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "interop;cli" TIMEOUT 60)
endif()
# `pkm can-scan`: its help and exit codes, and a malformed --nodes refused before any link is opened.
add_test(NAME pkm_cli.can_scan_help COMMAND $<TARGET_FILE:pkm> can-scan --help)
set_tests_properties(pkm_cli.can_scan_help PROPERTIES LABELS "unit;cli"
  PASS_REGULAR_EXPRESSION "--can.*Exit codes: 0 at least one node answered, 1 none answered, 2 usage error")
pkm_cli_test(pkm_cli.can_scan_without_can 2 "--can is required" can-scan)
pkm_cli_test(pkm_cli.can_scan_bad_nodes 2 "--nodes: expected FIRST-LAST" can-scan --can socketcand://127.0.0.1:1 --nodes 5-200)
pkm_cli_test(pkm_cli.run_bad_plant 2 "--plant must be ida, ode or can" run --config
  ${PROJECT_SOURCE_DIR}/config/runs/huang2025-smc.yaml --plant foo)
# Issue #18, defects 9 and 10: an overflowing row is a failed row (exit 1), not
# NaN marked reachable; --gravity nan is refused, not ignored.
pkm_cli_test(pkm_cli.id_overflow_row_fails 1 "row 1: the dynamics overflow.*row 2: the dynamics overflow" id
  --robot ${PKM_APP_TEST_ROBOT} --in ${CMAKE_CURRENT_SOURCE_DIR}/data/id_overflow.csv
  --out ${CMAKE_CURRENT_BINARY_DIR}/id_overflow_out.csv)
pkm_cli_test(pkm_cli.sim_gravity_nan_refused 2 "--gravity must be a finite magnitude" sim
  --robot ${PKM_APP_TEST_ROBOT} --duration 0.01 --out ${CMAKE_CURRENT_BINARY_DIR}/sim_gravity_out.csv --gravity nan)
# SIGINT / SIGTERM stop a real-time run at the next cycle (issue #18, defect 8).
add_test(NAME pkm_cli.run_signal_stop
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/signal_stop_test.sh $<TARGET_FILE:pkm>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/hold-run.yaml ${CMAKE_CURRENT_BINARY_DIR}/signal-work)
set_tests_properties(pkm_cli.run_signal_stop PROPERTIES LABELS "unit;cli" TIMEOUT 60)
# The safety envelope before the run (issue #18, defect 1): a one-glitch CSV
# trajectory is refused with its first time instead of running away.
pkm_cli_test(pkm_cli.run_glitch_trajectory_refused 2 "at t = 0.000 s the reference needs .* above limits.force_max"
  run --config ${CMAKE_CURRENT_SOURCE_DIR}/data/glitch-run.yaml)

# `pkm excite` and `pkm identify` (pkm::ident): the round trip with known truth,
# a `pkm run` log as input, and named input errors.
if(TARGET pkm_ident)
  pkm_add_test(pkm_ident_app_tests SOURCES ident_cli_test.cpp LIBS pkm_io pkm_ident)
  target_include_directories(pkm_ident_app_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../ident)
  add_dependencies(pkm_ident_app_tests pkm)
  target_compile_definitions(pkm_ident_app_tests PRIVATE
    PKM_BINARY="$<TARGET_FILE:pkm>"
    PKM_APP_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work")
  foreach(sub excite identify)
    add_test(NAME pkm_cli.${sub}_help COMMAND $<TARGET_FILE:pkm> ${sub} --help)
    set_tests_properties(pkm_cli.${sub}_help PROPERTIES LABELS "unit;cli" PASS_REGULAR_EXPRESSION "--robot")
  endforeach()
  pkm_cli_test(pkm_cli.identify_missing_force_columns 2 "log_without_forces.csv.*F1,F2,F3" identify
    --robot ${PKM_APP_TEST_ROBOT} --log ${CMAKE_CURRENT_SOURCE_DIR}/data/log_without_forces.csv
    --out ${CMAKE_CURRENT_BINARY_DIR}/unused_identified.yaml)
  pkm_cli_test(pkm_cli.identify_unknown_friction_model 2 "unknown friction model 'stribeck'" identify
    --robot ${PKM_APP_TEST_ROBOT} --log ${CMAKE_CURRENT_SOURCE_DIR}/data/log_without_forces.csv
    --out ${CMAKE_CURRENT_BINARY_DIR}/unused_identified.yaml --friction stribeck)
endif()

# The control robustness matrix (scripts/control-robustness.py, docs/results/
# control-robustness.md): every controller x condition through `pkm run`, and
# the ordering claims the doc makes asserted (--check). About 10 s.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME control_robustness
           COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/control-robustness.py
                   --pkm $<TARGET_FILE:pkm> --check)
  set_tests_properties(control_robustness PROPERTIES LABELS "control" TIMEOUT 300)
endif()

# Hostile inputs (scripts/hostile-inputs.py, docs/results/hostile-inputs.md):
# malformed, extreme and non-file inputs against `pkm`, each a clear error
# (exit 1/2 with the reason, printable), none a crash, a hang or silent (--check).
if(Python3_Interpreter_FOUND)
  add_test(NAME hostile_inputs
           COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/hostile-inputs.py
                   --pkm $<TARGET_FILE:pkm> --check)
  set_tests_properties(hostile_inputs PROPERTIES LABELS "cli;robustness" TIMEOUT 300)
endif()

# SIGINT / SIGTERM stop `pkm drive-sim` cleanly (issue #18): quick stop, summary,
# exit 128 + signal; the connected run ends in a safe stop.
add_test(NAME pkm_cli.drive_sim_signal_stop
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/drive_sim_signal_test.sh $<TARGET_FILE:pkm>
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/hold-run.yaml ${CMAKE_CURRENT_BINARY_DIR}/drive-sim-signal-work)
set_tests_properties(pkm_cli.drive_sim_signal_stop PROPERTIES LABELS "cli" TIMEOUT 60)

# The firmware image's run header is the run file's (examples/firmware/,
# docs/firmware.md): `pkm firmware-header` regenerates it, and it must equal
# the committed one.
add_test(NAME pkm_cli.firmware_header_up_to_date
  COMMAND ${CMAKE_COMMAND} -DPKM=$<TARGET_FILE:pkm> -DRUN=config/runs/huang2025-smc.yaml
          -DHEADER=examples/firmware/generated/huang2025-smc.hpp
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/firmware-header-huang2025-smc.hpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware_header_check.cmake
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(pkm_cli.firmware_header_up_to_date PROPERTIES LABELS "unit;cli")
pkm_cli_test(pkm_cli.firmware_header_refuses_plant_friction 2 "plant.friction: slider friction"
  firmware-header --config ${PROJECT_SOURCE_DIR}/config/runs/huang2025-actual-ct.yaml)
# `pkm check`: the shipped robot, run, bus and EDS files are valid; a broken bus file is refused
# with its file:line and key, exit 1 (issue #16 `pkm check`, issue #17 bus files).
pkm_cli_test(pkm_cli.check_shipped_files 0
  "drive-sim-csp.yaml: ok: bus description, slider 0: node 11 csp, slider 1: node 12 csp, slider 2: node 13 csp.*huang2025-smc.yaml: ok: run file: robot huang2025.*pkm-sim-drive.eds: ok: EDS of"
  check ${PROJECT_SOURCE_DIR}/config/buses/drive-sim-csp.yaml ${PROJECT_SOURCE_DIR}/config/robots/huang2025.yaml
  ${PROJECT_SOURCE_DIR}/config/runs/huang2025-smc.yaml ${PROJECT_SOURCE_DIR}/config/eds/pkm-sim-drive.eds --robot huang2025)
pkm_cli_test(pkm_cli.check_bad_bus_file 1
  "bad-bus.yaml: not valid as a bus file: .*bad-bus.yaml:3: key 'axes': must list the three slider drives"
  check ${CMAKE_CURRENT_SOURCE_DIR}/data/bad-bus.yaml ${PROJECT_SOURCE_DIR}/config/robots/huang2025.yaml)
# `pkm info`: the home pose at mid-stroke and the drive scale of huang2025 (io::summarize_robot; RobotSummaryOf.*
# checks the numbers by inverse kinematics), a missing robot named with the exit code of an input error.
pkm_cli_test(pkm_cli.info_huang2025 0
  "home sliders +h = 0.4, 0.4, 0.4 m.*drive scale +tau/F = 0.000884194 m"
  info --robot huang2025)
pkm_cli_test(pkm_cli.info_missing_robot 2 "no_such_robot" info --robot no_such_robot)
# Issue #16: an axis whose error is outside its band at the end of the run is
# "not settled", not "settling <run length> s" (huang2025-smc: z still creeps
# at 3 s, alpha and beta settle).
pkm_cli_test(pkm_cli.run_not_settled 0
  "z +RMS [^\n]* not settled \\(band[^\n]*\n +alpha +RMS [^\n]* settling [0-9.]+ s \\(band"
  run --config ${PROJECT_SOURCE_DIR}/config/runs/huang2025-smc.yaml)
if(TARGET pkm_ident)
  # The progress line of `pkm excite`, forced on (PKM_PROGRESS=1: stderr is not a terminal here).
  add_test(NAME pkm_cli.excite_progress
    COMMAND ${CMAKE_COMMAND} -E env PKM_PROGRESS=1 $<TARGET_FILE:pkm> excite --robot huang2025 --duration 1
            --iterations 40 --out ${CMAKE_CURRENT_BINARY_DIR}/excite_progress.csv)
  set_tests_properties(pkm_cli.excite_progress PROPERTIES LABELS "unit;cli"
    PASS_REGULAR_EXPRESSION "pkm excite: 100% \\(40/40 optimiser steps\\), [0-9.]+ s")
endif()
pkm_cli_test(pkm_cli.run_unknown_robot 2
  "unknown-robot-run.yaml:3: key 'robot': 'huang2052' is neither a file nor a shipped robot; did you mean 'huang2025'.*shipped robots: .*minh2020"
  run --config ${CMAKE_CURRENT_SOURCE_DIR}/data/unknown-robot-run.yaml)
if(TARGET pkm_ident)
  # identify --friction on / off are the model names load / none (issue #16): accepted, so the
  # refusal is the log's (parsed after the model), not "unknown friction model".
  foreach(word on off)
    pkm_cli_test(pkm_cli.identify_friction_${word} 2 "log_without_forces.csv.*F1,F2,F3" identify
      --robot ${PKM_APP_TEST_ROBOT} --log ${CMAKE_CURRENT_SOURCE_DIR}/data/log_without_forces.csv
      --out ${CMAKE_CURRENT_BINARY_DIR}/unused_identified.yaml --friction ${word})
  endforeach()
endif()

# `pkm urdf` loaded by MuJoCo and Pinocchio (label interop; test/interop/urdf_interop.cmake).
include(${CMAKE_CURRENT_SOURCE_DIR}/../interop/urdf_interop.cmake)
# `pkm mjcf`: prs3 only; its MJCF in MuJoCo (label interop; test/interop/mjcf_mujoco.cmake).
pkm_cli_test(pkm_cli.mjcf_stdout 0 "<mujoco model=.huang2025.>.*<connect name=.leg_3_sphere." mjcf --robot huang2025)
pkm_cli_test(pkm_cli.mjcf_delta 2 "mechanism is linear_delta3; pkm mjcf writes prs3 robots only" mjcf --robot minh2020)
include(${CMAKE_CURRENT_SOURCE_DIR}/../interop/mjcf_mujoco.cmake)

# docs/results/minh2020-control.md "Model 1 versus Model 2" (issue #15): each run's RMS / max
# error per axis and peak slider force, as `pkm run` prints them, must equal the doc's table row
# (reproduce_doc_row.cmake); the full 5 s lock-step runs take < 1 s each.
foreach(run minh2020-pd minh2020-pid minh2020-pd-model2 minh2020-pid-model2)
  add_test(NAME reproduce.${run} COMMAND ${CMAKE_COMMAND} -DPKM=$<TARGET_FILE:pkm>
    -DCONFIG=${PROJECT_SOURCE_DIR}/config/runs/${run}.yaml
    -DDOC=${PROJECT_SOURCE_DIR}/docs/results/minh2020-control.md -DROW=${run}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/reproduce_doc_row.cmake)
  set_tests_properties(reproduce.${run} PROPERTIES LABELS "reproduce;cli"
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endforeach()
# Wang 2016 §4 motor currents (docs/results/wang2016-currents.md): the script's
# fast path (no plot) and every number the doc quotes.
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  add_test(NAME reproduce.wang2016_currents COMMAND ${CMAKE_COMMAND}
    -DPYTHON=${Python3_EXECUTABLE} -DSCRIPT=${PROJECT_SOURCE_DIR}/scripts/reproduce-wang2016-currents.py
    -DBUILD=${CMAKE_BINARY_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/work/wang2016-currents
    -P ${CMAKE_CURRENT_SOURCE_DIR}/wang2016_currents.cmake)
  set_tests_properties(reproduce.wang2016_currents PROPERTIES LABELS "reproduce;cli" TIMEOUT 20)
endif()
