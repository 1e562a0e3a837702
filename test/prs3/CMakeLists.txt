pkm_add_test(pkm_prs3_tests SOURCES
  parasitic_motion_test.cpp
  inverse_kinematics_test.cpp
  velocity_kinematics_test.cpp
  acceleration_kinematics_test.cpp
  forward_kinematics_test.cpp
  workspace_test.cpp
  parameter_check_test.cpp
  jet_instantiation_test.cpp
  dynamics_test.cpp
  joint_reactions_test.cpp
  joint_space_dynamics_test.cpp
  holding_forces_test.cpp
  allocation_test.cpp)
find_package(Ceres REQUIRED)
target_link_libraries(pkm_prs3_tests PRIVATE Ceres::ceres)
