# Interop test (ctest label `interop`): the pkm CANopen master against python
# canopen LocalNodes over socketcand/TCP on 127.0.0.1. The venv is made by
# test/interop/setup.sh (pip: canopen, python-can) when the test runs.
add_executable(pkm_can_interop_master ${CMAKE_CURRENT_LIST_DIR}/interop_master.cpp)
target_link_libraries(pkm_can_interop_master PRIVATE pkm_can)
pkm_set_warnings(pkm_can_interop_master)
add_test(NAME pkm_can_interop
  COMMAND bash -c "py=$(\"$0\" \"$1\" | tail -1) && exec \"$py\" \"$2\" \"$3\" --cycles 2000 --timeout 120"
          ${CMAKE_CURRENT_LIST_DIR}/setup.sh ${CMAKE_BINARY_DIR}
          ${CMAKE_CURRENT_LIST_DIR}/canopen_peer.py $<TARGET_FILE:pkm_can_interop_master>)
set_tests_properties(pkm_can_interop PROPERTIES LABELS interop TIMEOUT 300)
