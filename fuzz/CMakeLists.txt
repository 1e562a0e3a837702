# libFuzzer targets (PKM_BUILD_FUZZERS=ON, preset `fuzz`; docs/robustness.md,
# "Fuzzing"). One target per parser or decoder; each calls the library's own
# entry point and treats only its documented errors as a normal outcome.
#
# The top-level CMakeLists.txt compiles everything of this build with
# -fsanitize=fuzzer-no-link,address,undefined and adds only this directory
# (not src/, apps/, test/); the targets add libFuzzer's main
# (-fsanitize=fuzzer).

find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)
find_path(TINYXML_INCLUDE_DIR tinyxml.h REQUIRED)  # as in src/CMakeLists.txt
find_library(TINYXML_LIBRARY tinyxml REQUIRED)

# The parsers of pkm::io that the targets call: robot files (YAML and the URDF
# route) and CSV. Not pkm_io itself: its kinematics and dynamics tables (the
# Eigen-heavy 3-PRS dynamics) would more than double the stage's compile time
# on 2 cores, and no target calls them. Same sources, same dependencies.
add_library(pkm_fuzz_io STATIC
  ${PROJECT_SOURCE_DIR}/src/io/robot_file.cpp
  ${PROJECT_SOURCE_DIR}/src/io/urdf.cpp
  ${PROJECT_SOURCE_DIR}/src/io/urdf_xml_check.cpp
  ${PROJECT_SOURCE_DIR}/src/io/csv.cpp
  ${PROJECT_SOURCE_DIR}/src/io/input_file.cpp
  ${PROJECT_SOURCE_DIR}/src/io/output_file.cpp
  ${PROJECT_SOURCE_DIR}/src/io/closest_name.cpp
  ${PROJECT_SOURCE_DIR}/src/io/robot_names.cpp)
target_link_libraries(pkm_fuzz_io PUBLIC pkm_core PRIVATE yaml-cpp ${urdfdom_LIBRARIES} ${TINYXML_LIBRARY} csv)
target_include_directories(pkm_fuzz_io PRIVATE ${urdfdom_INCLUDE_DIRS} ${TINYXML_INCLUDE_DIR})
pkm_set_warnings(pkm_fuzz_io)

# pkm_add_fuzzer(name SOURCES … [LIBS …]): a libFuzzer executable.
function(pkm_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE pkm_core ${ARG_LIBS})
  # The shipped robot files and test data the loaders resolve names against.
  target_compile_definitions(${name} PRIVATE PKM_FUZZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  pkm_set_warnings(${name})
endfunction()

pkm_add_fuzzer(fuzz_robot_yaml SOURCES fuzz_robot_yaml.cpp LIBS pkm_fuzz_io)
pkm_add_fuzzer(fuzz_urdf SOURCES fuzz_urdf.cpp LIBS pkm_fuzz_io)
pkm_add_fuzzer(fuzz_csv SOURCES fuzz_csv.cpp LIBS pkm_fuzz_io)
# The run-file loader is one file of pkm::runs; the rest of that library (the
# run assembly) pulls in pkm::sim, pkm::can and pkm::rt, which the loader does
# not call, so its source is compiled into the target.
# A run file's `can:` section is a bus description (bus_config.cpp), whose
# `eds:` files are read by the EDS reader of pkm::can (eds.cpp): both compiled in.
set(PKM_FUZZ_RUN_FILE_SOURCES ${PROJECT_SOURCE_DIR}/src/runs/run_config.cpp ${PROJECT_SOURCE_DIR}/src/runs/bus_config.cpp
    ${PROJECT_SOURCE_DIR}/src/can/eds.cpp)
pkm_add_fuzzer(fuzz_run_file SOURCES fuzz_run_file.cpp ${PKM_FUZZ_RUN_FILE_SOURCES} LIBS pkm_fuzz_io yaml-cpp)
pkm_add_fuzzer(fuzz_bus_file SOURCES fuzz_bus_file.cpp ${PKM_FUZZ_RUN_FILE_SOURCES} LIBS pkm_fuzz_io yaml-cpp)
pkm_add_fuzzer(fuzz_eds SOURCES fuzz_eds.cpp ${PROJECT_SOURCE_DIR}/src/can/eds.cpp)
# The CANopen core is header-only.
pkm_add_fuzzer(fuzz_socketcand_codec SOURCES fuzz_socketcand_codec.cpp)
pkm_add_fuzzer(fuzz_sdo_client SOURCES fuzz_sdo_client.cpp)
pkm_add_fuzzer(fuzz_cia402_status SOURCES fuzz_cia402_status.cpp)

set(PKM_FUZZ_TARGETS fuzz_robot_yaml fuzz_urdf fuzz_csv fuzz_run_file fuzz_bus_file fuzz_eds fuzz_socketcand_codec
    fuzz_sdo_client fuzz_cia402_status)
add_custom_target(pkm_fuzzers DEPENDS ${PKM_FUZZ_TARGETS})
