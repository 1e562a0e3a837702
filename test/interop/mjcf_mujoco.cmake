# Interop test of `pkm mjcf` (ctest label `interop`): the MJCF of every shipped
# prs3 robot loaded in python MuJoCo, held assembled under gravity by pkm id's
# holding forces, and Huang 2025 eq. (33) integrated by MuJoCo against
# `pkm sim` (test/interop/mjcf_mujoco.py; docs/results/huang2025-mujoco.md).
# The venv and its lock are pkm_urdf_interop's (setup.sh set `urdf`).
add_test(NAME pkm_mjcf_mujoco
  COMMAND bash -c "py=$(\"$0\" \"$1\" urdf | tail -1) && shift && exec \"$py\" \"$@\""
          ${CMAKE_CURRENT_LIST_DIR}/setup.sh ${CMAKE_BINARY_DIR}
          ${CMAKE_CURRENT_LIST_DIR}/mjcf_mujoco.py $<TARGET_FILE:pkm> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/mjcf-mujoco)
set_tests_properties(pkm_mjcf_mujoco PROPERTIES LABELS interop TIMEOUT 600 RESOURCE_LOCK pkm_can_interop_venv)
