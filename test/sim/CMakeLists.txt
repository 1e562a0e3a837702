if(TARGET pkm_sim)
  find_package(Ceres REQUIRED)
  pkm_add_test(pkm_sim_tests SOURCES
    ida_integrator_test.cpp
    ode_integrator_test.cpp
    plant_test.cpp
    open_loop_test.cpp
    stick_slip_test.cpp
    delta_plant_test.cpp
    end_stop_test.cpp
    allocation_test.cpp
    force_table_test.cpp
    LIBS pkm_sim pkm_io LABELS sim)
  target_include_directories(pkm_sim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../prs3
    $<TARGET_PROPERTY:Ceres::ceres,INTERFACE_INCLUDE_DIRECTORIES>)
  # The header-only fixed-size math of the DAE (residual, Jacobians, consistent
  # states): the test area `sim_math`, left out of the sanitizer build like
  # prs3, control and delta (test/CMakeLists.txt).
  if("sim_math" IN_LIST PKM_TEST_AREAS)
    pkm_add_test(pkm_sim_math_tests SOURCES
      redundant_dynamics_test.cpp
      consistent_state_test.cpp
      LIBS pkm_sim pkm_io LABELS sim)
    target_include_directories(pkm_sim_math_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../prs3
      $<TARGET_PROPERTY:Ceres::ceres,INTERFACE_INCLUDE_DIRECTORIES>)
  endif()
endif()
