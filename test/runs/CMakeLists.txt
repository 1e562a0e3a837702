# pkm::runs: run files and the run assembly (loop, plant, consistent start).
pkm_add_test(pkm_runs_tests SOURCES
  run_config_test.cpp
  run_assembly_test.cpp
  sim_plant_adapter_test.cpp
  float_run_test.cpp
  bus_config_test.cpp
  LIBS pkm_runs)
