pkm_add_test(pkm_rt_tests SOURCES
  cycle_scheduler_test.cpp
  watchdog_test.cpp
  spsc_ring_test.cpp
  latency_histogram_test.cpp
  prs3_loop_test.cpp
  delta_loop_test.cpp
  session_test.cpp
  tracking_summary_test.cpp
  LIBS pkm_rt pkm_io pkm_sim pkm_runs)
