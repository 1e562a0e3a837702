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
