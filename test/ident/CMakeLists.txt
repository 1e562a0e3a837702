find_package(Ceres REQUIRED)
pkm_add_test(pkm_ident_tests SOURCES
  inertial_parameters_test.cpp
  regressor_test.cpp
  base_parameters_test.cpp
  motion_data_test.cpp
  excitation_test.cpp
  identify_test.cpp
  robot_writer_test.cpp
  LIBS pkm_ident pkm_io Ceres::ceres)

# The 30 s / 1 kHz case of issue #7 (≤ 5 s, and the accuracy bounds on the
# long log). Runtime now 3.3–3.6 s (huang2025) and 3.8–5.1 s (chen2021) here,
# but the load-dependent slider μ bound does not hold yet (huang2025 5.4 % off,
# chen2021 not identifiable on this excitation; docs/results/identification.md),
# so it keeps its own label, `ident-budget`, and is not part of CI's
# `ctest -L timing`: run `ctest -L ident-budget` to see where it stands.
add_executable(pkm_ident_timing identify_timing_test.cpp)
target_link_libraries(pkm_ident_timing PRIVATE pkm_test_support GTest::gtest_main pkm_ident pkm_io)
pkm_set_warnings(pkm_ident_timing)
gtest_discover_tests(pkm_ident_timing PROPERTIES LABELS "ident-budget" DISCOVERY_TIMEOUT 60)
