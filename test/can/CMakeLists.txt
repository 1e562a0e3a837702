# CANopen master, CiA 402 steppers, transports (pkm::can).
pkm_add_test(pkm_can_tests SOURCES
  cia402_test.cpp
  sdo_client_test.cpp
  bus_load_test.cpp
  units_test.cpp
  master_test.cpp
  rt_plant_test.cpp
  fault_injection_test.cpp
  LIBS pkm_io LABELS can)
if(TARGET pkm_can)
  pkm_add_test(pkm_can_transport_tests SOURCES
    socketcan_transport_test.cpp
    socketcand_transport_test.cpp
    drive_startup_test.cpp
    LIBS pkm_can pkm_io LABELS can)
  include(${CMAKE_CURRENT_SOURCE_DIR}/../interop/interop.cmake OPTIONAL)
endif()
