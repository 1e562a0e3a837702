pkm_add_test(pkm_control_tests SOURCES
  pid_test.cpp
  computed_torque_test.cpp
  feedback_linearization_test.cpp
  sliding_mode_test.cpp
  actuator_limits_test.cpp
  state_estimator_test.cpp
  model_observer_test.cpp
  joint_state_estimator_test.cpp
  trajectory_test.cpp
  allocation_test.cpp)

# Float against double on the shipped robots (docs/firmware.md): reads the
# robot files, so it links pkm::io. One translation unit per header family,
# compiled with -Wdouble-promotion so a double constant in the float
# instantiation is a build error.
if(TARGET pkm::io)
  pkm_add_test(pkm_float_tests SOURCES float_dynamics_test.cpp float_controller_test.cpp LIBS pkm::io)
  target_compile_options(pkm_float_tests PRIVATE -Wdouble-promotion)
endif()
