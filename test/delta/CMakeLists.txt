# Linear delta (Minh & Quyen 2020): one test file per header in include/pkm/delta/.
pkm_add_test(pkm_delta_tests SOURCES
  leg_angles_test.cpp
  inverse_kinematics_test.cpp
  forward_kinematics_test.cpp
  velocity_kinematics_test.cpp
  acceleration_kinematics_test.cpp
  workspace_test.cpp
  jet_instantiation_test.cpp
  allocation_test.cpp
  motion_state_test.cpp
  dynamics_model2_test.cpp
  dynamics_model1_test.cpp
  projected_dynamics_test.cpp)
find_package(Ceres REQUIRED)
target_link_libraries(pkm_delta_tests PRIVATE Ceres::ceres)
# Float against double on every shipped delta: reads config/robots through pkm::io.
if(TARGET pkm_io)
  target_sources(pkm_delta_tests PRIVATE float_accuracy_test.cpp)
  target_link_libraries(pkm_delta_tests PRIVATE pkm_io)
endif()
