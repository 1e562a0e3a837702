# CANopen master, CiA 402 steppers, transports (pkm::can).
pkm_add_test(pkm_can_tests SOURCES
  cia402_test.cpp
  sdo_client_test.cpp
  bus_load_test.cpp
  units_test.cpp
  master_test.cpp
  master_modes_test.cpp
  rt_plant_test.cpp
  fault_injection_test.cpp
  LIBS pkm_io LABELS can)
if(TARGET pkm_can)
  pkm_add_test(pkm_can_transport_tests SOURCES
    socketcan_transport_test.cpp
    socketcand_transport_test.cpp
    drive_startup_test.cpp
    bus_scan_test.cpp
    LIBS pkm_can pkm_io LABELS can)
  # EDS/DCF import (pkm/can/eds.hpp) against config/eds/ and the master's start-up.
  pkm_add_test(pkm_can_eds_tests SOURCES eds_test.cpp LIBS pkm_can LABELS can)
  include(${CMAKE_CURRENT_SOURCE_DIR}/../interop/interop.cmake OPTIONAL)
endif()
# The CAN fault soak (fault_soak_test.cpp): the master and the 3-PRS loop
# against simulated drives with injected faults. The short variant (3 seeds
# per fault class) is a `unit` test (ci and asan stages); the long one (1000
# per class, label `soak`, about 90 s) runs with `ctest -L soak`.
if(TARGET pkm_runs)
  pkm_add_test(pkm_can_soak_tests SOURCES fault_soak_test.cpp LIBS pkm_runs LABELS can)
  add_test(NAME pkm_can_fault_soak_long COMMAND pkm_can_soak_tests)
  set_tests_properties(pkm_can_fault_soak_long PROPERTIES LABELS soak ENVIRONMENT PKM_SOAK_RUNS=1000 TIMEOUT 1800)
endif()
