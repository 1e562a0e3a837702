# pkm/core: what every mechanism shares (rotations, friction, the actuator and
# its units, the holding-force interface, the shared parameter checks).
pkm_add_test(pkm_core_tests SOURCES
  rotation_test.cpp
  friction_test.cpp
  actuator_test.cpp
  parameter_check_test.cpp)
