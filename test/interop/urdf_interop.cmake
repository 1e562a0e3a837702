# Interop test of `pkm urdf` (ctest label `interop`): the written URDF of every
# shipped prs3 robot loaded in python MuJoCo and Pinocchio, its loop
# constraints closed in Pinocchio and the platform pose compared with pkm ik
# (test/interop/urdf_interop.py; docs/robot-format.md §Loading the URDF in
# other tools). The venv is test/interop/setup.sh's (set `urdf`: mujoco, pin,
# numpy), made when the test runs; the lock is the CANopen tests' so that one
# test at a time installs into it.
add_test(NAME pkm_urdf_interop
  COMMAND bash -c "py=$(\"$0\" \"$1\" urdf | tail -1) && shift && exec \"$py\" \"$@\""
          ${CMAKE_CURRENT_LIST_DIR}/setup.sh ${CMAKE_BINARY_DIR}
          ${CMAKE_CURRENT_LIST_DIR}/urdf_interop.py $<TARGET_FILE:pkm> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/urdf-interop)
set_tests_properties(pkm_urdf_interop PROPERTIES LABELS interop TIMEOUT 600 RESOURCE_LOCK pkm_can_interop_venv)
