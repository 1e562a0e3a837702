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
  allocation_test.cpp
  float_instantiation_test.cpp)
find_package(Ceres REQUIRED)
target_link_libraries(pkm_prs3_tests PRIVATE Ceres::ceres)
# The float kinematics must do no double arithmetic (docs/firmware.md): this
# TU instantiates them for float with the promotions as errors.
set_source_files_properties(float_instantiation_test.cpp PROPERTIES
  COMPILE_OPTIONS "-Wdouble-promotion;-Wfloat-conversion;-Werror")
# Float against double on every shipped robot: reads config/robots through pkm::io.
if(TARGET pkm_io)
  target_sources(pkm_prs3_tests PRIVATE float_accuracy_test.cpp)
  target_link_libraries(pkm_prs3_tests PRIVATE pkm_io)
endif()
