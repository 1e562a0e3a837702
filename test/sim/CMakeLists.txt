if(TARGET pkm_sim)
  find_package(Ceres REQUIRED)
  pkm_add_test(pkm_sim_tests SOURCES
    redundant_dynamics_test.cpp
    consistent_state_test.cpp
    ida_integrator_test.cpp
    ode_integrator_test.cpp
    plant_test.cpp
    open_loop_test.cpp
    stick_slip_test.cpp
    allocation_test.cpp
    LIBS pkm_sim pkm_io LABELS sim)
  target_include_directories(pkm_sim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../prs3
    $<TARGET_PROPERTY:Ceres::ceres,INTERFACE_INCLUDE_DIRECTORIES>)
endif()
