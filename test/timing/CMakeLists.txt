# Wall-clock timing: `ctest -L timing` (not part of the unit label).
add_executable(pkm_rt_timing_test rt_timing_test.cpp)
target_link_libraries(pkm_rt_timing_test PRIVATE pkm_rt pkm_io pkm_test_support GTest::gtest_main)
pkm_set_warnings(pkm_rt_timing_test)
add_test(NAME rt_timing_10s_1kHz COMMAND pkm_rt_timing_test)
set_tests_properties(rt_timing_10s_1kHz PROPERTIES LABELS timing TIMEOUT 120)
