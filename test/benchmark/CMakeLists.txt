# pkm_benchmarks: one binary, every hot-path call (names are tracked: keep them).
find_package(benchmark REQUIRED)
file(GLOB PKM_BENCHMARK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(pkm_benchmarks ${PKM_BENCHMARK_SOURCES})
target_link_libraries(pkm_benchmarks PRIVATE pkm::core benchmark::benchmark benchmark::benchmark_main)
if(TARGET pkm_io)
  target_link_libraries(pkm_benchmarks PRIVATE pkm_io)
endif()
target_compile_definitions(pkm_benchmarks PRIVATE PKM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
pkm_set_warnings(pkm_benchmarks)
# rt_benchmarks.cpp: the control loop (pkm::rt) and, with pkm::runs (the
# simulated plants' adapters), full lock-step cycles.
if(TARGET pkm_rt)
  target_link_libraries(pkm_benchmarks PRIVATE pkm_rt)
endif()
if(TARGET pkm_sim AND TARGET pkm_runs)
  target_link_libraries(pkm_benchmarks PRIVATE pkm_sim pkm_runs)
  target_compile_definitions(pkm_benchmarks PRIVATE PKM_BENCH_HAVE_SIM=1)
endif()
# `ctest -L timing`: every target in targets.csv, median of 3 repetitions,
# within 2.5× of the target (scripts/check-benchmark-targets.py). The margin
# is the spread of this 2-core machine kind from day to day: the same commit
# ran every benchmark 1.6–2.5× slower on 2026-12-17 than on 2026-12-12
# (docs/performance.md); the gate catches regressions beyond that, the
# targets themselves are the medians docs/performance.md reports.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME benchmark_targets
           COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check-benchmark-targets.py
                   $<TARGET_FILE:pkm_benchmarks> ${CMAKE_CURRENT_SOURCE_DIR}/targets.csv --margin 2.5)
  set_tests_properties(benchmark_targets PROPERTIES LABELS timing TIMEOUT 300)
  # Relative targets (ratios.csv, issue #19): a benchmark against a reference run
  # side by side, minimum CPU time of 5 interleaved repetitions each
  # (scripts/check-benchmark-ratios.py) — a ratio needs no day-to-day margin.
  add_test(NAME benchmark_ratios
           COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/scripts/check-benchmark-ratios.py
                   $<TARGET_FILE:pkm_benchmarks> ${CMAKE_CURRENT_SOURCE_DIR}/ratios.csv)
  set_tests_properties(benchmark_ratios PROPERTIES LABELS timing TIMEOUT 300)
endif()
