# Interop test (ctest label `interop`): the pkm CANopen master against python
# canopen LocalNodes over socketcand/TCP on 127.0.0.1. The venv is made by
# test/interop/setup.sh (pip: canopen, python-can) when the test runs.
# docs/canopen.md §Interop test says what each test checks.
add_executable(pkm_can_interop_master ${CMAKE_CURRENT_LIST_DIR}/interop_master.cpp)
target_link_libraries(pkm_can_interop_master PRIVATE pkm_can)
pkm_set_warnings(pkm_can_interop_master)

# pkm_interop_test(NAME PEER_ARGS...): canopen_peer.py MASTER PEER_ARGS... with
# the venv's python. RESOURCE_LOCK: the first test to run creates the venv, and
# the lock-step timing is measured with the bus to itself.
function(pkm_interop_test name)
  add_test(NAME ${name}
    COMMAND bash -c "py=$(\"$0\" \"$1\" | tail -1) && shift && exec \"$py\" \"$@\""
            ${CMAKE_CURRENT_LIST_DIR}/setup.sh ${CMAKE_BINARY_DIR}
            ${CMAKE_CURRENT_LIST_DIR}/canopen_peer.py $<TARGET_FILE:pkm_can_interop_master> ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS interop TIMEOUT 300 RESOURCE_LOCK pkm_can_interop_venv)
endfunction()

pkm_interop_test(pkm_can_interop --mode cst --nodes 1,2,3 --cycles 2000 --timeout 120)
# CSP with homing method 37 (current position) to a home offset beyond 24 bits first.
pkm_interop_test(pkm_can_interop_csp --mode csp --nodes 11,12,13 --homing 37 --cycles 2000 --timeout 120)
pkm_interop_test(pkm_can_interop_csv --mode csv --nodes 21,22,23 --cycles 2000 --timeout 120)
# Node 32 advertises hm|csp|cst (0x6502 = 0x2A0) to a master configured for CSV.
pkm_interop_test(pkm_can_interop_unsupported_mode --mode csv --nodes 31,32,33 --supported-modes-of 32=0x2A0
                 --expect-refusal 32 --cycles 0 --timeout 60)
