find_package(Ceres REQUIRED)
pkm_add_test(pkm_ident_tests SOURCES
  inertial_parameters_test.cpp
  regressor_test.cpp
  base_parameters_test.cpp
  motion_data_test.cpp
  excitation_test.cpp
  identify_test.cpp
  identify_stages_test.cpp
  LIBS pkm_ident pkm_io Ceres::ceres)

# The 30 s / 1 kHz case of issue #7 (≤ 5 s, and the accuracy bounds on the
# long logs: two 15 s logs, the second with a known payload), a `timing` test:
# CI runs it alone after the unit tests (scripts/test.sh).
add_executable(pkm_ident_timing identify_timing_test.cpp)
target_link_libraries(pkm_ident_timing PRIVATE pkm_test_support GTest::gtest_main pkm_ident pkm_io)
pkm_set_warnings(pkm_ident_timing)
gtest_discover_tests(pkm_ident_timing PROPERTIES LABELS "timing" DISCOVERY_TIMEOUT 60)
