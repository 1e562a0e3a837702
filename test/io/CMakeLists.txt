pkm_add_test(pkm_io_tests SOURCES
  robot_file_test.cpp
  urdf_test.cpp
  mjcf_test.cpp
  delta_parameter_check_test.cpp
  shipped_robots_kinematics_test.cpp
  csv_test.cpp
  plot_test.cpp
  kinematics_table_test.cpp
  dynamics_table_test.cpp
  robot_writer_test.cpp
  input_file_test.cpp
  robot_summary_test.cpp
  closest_name_test.cpp
  LIBS pkm_io)
target_compile_definitions(pkm_io_tests PRIVATE
  PKM_APP_TEST_ROBOT="${PROJECT_SOURCE_DIR}/config/robots/huang2025.yaml"
  PKM_APP_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/work")
# The tests cross-check with the parsers themselves: urdfdom (zero-configuration
# transforms) and yaml-cpp (the reference data's JSON parameter record).
find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)
target_link_libraries(pkm_io_tests PRIVATE yaml-cpp ${urdfdom_LIBRARIES} ${TINYXML_LIBRARY})
target_include_directories(pkm_io_tests PRIVATE ${urdfdom_INCLUDE_DIRS} ${TINYXML_INCLUDE_DIR}
  ${PROJECT_SOURCE_DIR}/src/io)
