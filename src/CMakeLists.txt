# Compiled parts of pkmcore. Each target carries its own third-party
# dependency so the core stays Eigen-only.

# pkm::io — robot files (YAML via yaml-cpp, URDF via urdfdom).
find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)
# <loop_joint> and <transmission> are read with urdfdom's own XML parser
# (urdfdom 3.0 in Debian 12 uses TinyXML 2.6, which has no CMake package).
find_path(TINYXML_INCLUDE_DIR tinyxml.h REQUIRED)
find_library(TINYXML_LIBRARY tinyxml REQUIRED)
add_library(pkm_io
  io/robot_file.cpp
  io/robot_writer.cpp
  io/urdf.cpp
  io/urdf_xml_check.cpp
  io/mjcf.cpp
  io/csv.cpp
  io/input_file.cpp
  io/output_file.cpp
  io/plot.cpp
  io/kinematics_table.cpp
  io/robot_summary.cpp
  io/dynamics_table.cpp
  io/closest_name.cpp
  io/robot_names.cpp)
add_library(pkm::io ALIAS pkm_io)
set_target_properties(pkm_io PROPERTIES EXPORT_NAME io)
target_link_libraries(pkm_io PUBLIC pkm_core PRIVATE yaml-cpp ${urdfdom_LIBRARIES} ${TINYXML_LIBRARY} csv)
target_include_directories(pkm_io PRIVATE ${urdfdom_INCLUDE_DIRS} ${TINYXML_INCLUDE_DIR})
file(GLOB PKM_IO_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/pkm/io/*.hpp)
target_sources(pkm_io PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/include
  FILES ${PKM_IO_HEADERS})
set_target_properties(pkm_io PROPERTIES VERIFY_INTERFACE_HEADER_SETS ON)
pkm_set_warnings(pkm_io)

list(APPEND PKM_EXPORT_TARGETS pkm_io)

# pkm::sim — forward dynamics (SUNDIALS IDA on the GGL DAE, RK4 on the
# minimal ODE) and the simulated plant. Ceres is used for its header-only Jet
# (the IDA Jacobian), so only its include directories are taken.
find_package(SUNDIALS REQUIRED)
find_package(Ceres REQUIRED)
add_library(pkm_sim
  sim/ida_integrator.cpp
  sim/ode_integrator.cpp
  sim/plant.cpp
  sim/open_loop.cpp)
add_library(pkm::sim ALIAS pkm_sim)
set_target_properties(pkm_sim PROPERTIES EXPORT_NAME sim)
target_link_libraries(pkm_sim PUBLIC pkm_core
  PRIVATE SUNDIALS::ida SUNDIALS::sunlinsoldense SUNDIALS::sunmatrixdense SUNDIALS::nvecserial)
target_include_directories(pkm_sim PRIVATE $<TARGET_PROPERTY:Ceres::ceres,INTERFACE_INCLUDE_DIRECTORIES>)
file(GLOB PKM_SIM_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/pkm/sim/*.hpp)
target_sources(pkm_sim PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/include
  FILES ${PKM_SIM_HEADERS})
set_target_properties(pkm_sim PROPERTIES VERIFY_INTERFACE_HEADER_SETS ON)
pkm_set_warnings(pkm_sim)

list(APPEND PKM_EXPORT_TARGETS pkm_sim)
set(PKM_PACKAGE_DEPENDENCIES_sim "SUNDIALS" PARENT_SCOPE)

# pkm::rt — the real-time control loop (pure cycle core, timing logic,
# telemetry ring), its Linux runner and the simulated-run session.
find_package(Threads REQUIRED)
add_library(pkm_rt
  rt/control_loop.cpp
  rt/prs3_loop.cpp
  rt/delta_loop.cpp
  rt/linux_runner.cpp
  rt/session.cpp
  rt/telemetry_csv.cpp)
add_library(pkm::rt ALIAS pkm_rt)
set_target_properties(pkm_rt PROPERTIES EXPORT_NAME rt)
# The loop core, its runner and the session need only the core: the simulated
# plants reach the loop through pkm::runs (runs/sim_plant_adapter.hpp).
target_link_libraries(pkm_rt PUBLIC pkm_core Threads::Threads)
file(GLOB PKM_RT_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/pkm/rt/*.hpp)
target_sources(pkm_rt PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/include
  FILES ${PKM_RT_HEADERS})
set_target_properties(pkm_rt PROPERTIES VERIFY_INTERFACE_HEADER_SETS ON)
pkm_set_warnings(pkm_rt)

list(APPEND PKM_EXPORT_TARGETS pkm_rt)
set(PKM_PACKAGE_DEPENDENCIES_rt "Threads" PARENT_SCOPE)

# pkm::can — the OS side of the CANopen master: transports (SocketCAN,
# socketcand over TCP), the monotonic clock, start-up/stop of the drives on
# the wall clock. The CANopen core itself is header-only in include/pkm/can/;
# rt_plant.hpp is the drives as the loop's plant, so pkm::can stands on pkm::rt.
add_library(pkm_can
  can/socketcan_transport.cpp
  can/socketcand.cpp
  can/clock.cpp
  can/drive_startup.cpp
  can/eds.cpp
  can/bus_scan.cpp)
add_library(pkm::can ALIAS pkm_can)
set_target_properties(pkm_can PROPERTIES EXPORT_NAME can)
target_link_libraries(pkm_can PUBLIC pkm_core pkm_rt)
file(GLOB PKM_CAN_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/pkm/can/*.hpp)
target_sources(pkm_can PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/include
  FILES ${PKM_CAN_HEADERS})
set_target_properties(pkm_can PROPERTIES VERIFY_INTERFACE_HEADER_SETS ON)
pkm_set_warnings(pkm_can)

list(APPEND PKM_EXPORT_TARGETS pkm_can)

# pkm::ident — identification of inertial, friction and drive-gain parameters
# from logged motion (Ceres: autodiff, Levenberg–Marquardt, covariance).
# docs/identification.md; on by default, -DPKM_BUILD_IDENT=OFF drops it (and pkm excite/identify).
if(PKM_BUILD_IDENT)
add_library(pkm_ident
  ident/inertial_parameters.cpp
  ident/regressor.cpp
  ident/base_parameters.cpp
  ident/motion_data.cpp
  ident/identify.cpp
  ident/excitation.cpp)
add_library(pkm::ident ALIAS pkm_ident)
set_target_properties(pkm_ident PROPERTIES EXPORT_NAME ident)
target_link_libraries(pkm_ident PUBLIC pkm_core pkm_io PRIVATE Ceres::ceres)
file(GLOB PKM_IDENT_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/pkm/ident/*.hpp)
target_sources(pkm_ident PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/include
  FILES ${PKM_IDENT_HEADERS})
set_target_properties(pkm_ident PROPERTIES VERIFY_INTERFACE_HEADER_SETS ON)
pkm_set_warnings(pkm_ident)

list(APPEND PKM_EXPORT_TARGETS pkm_ident)
set(PKM_PACKAGE_DEPENDENCIES_ident "Ceres" PARENT_SCOPE)
endif()

# pkm::runs — the run-assembly layer above rt, sim, can and io: run files, the
# plant factory and the simulated plants' adapters, the consistent start, the
# CAN rig with its start-up policy (run_assembly.hpp). What `pkm run`, the
# examples and the bindings call.
add_library(pkm_runs
  runs/run_config.cpp
  runs/bus_config.cpp
  runs/run_assembly.cpp
  runs/can_rig.cpp
  runs/firmware_header.cpp)
add_library(pkm::runs ALIAS pkm_runs)
set_target_properties(pkm_runs PROPERTIES EXPORT_NAME runs)
target_link_libraries(pkm_runs PUBLIC pkm_core pkm_io pkm_rt pkm_sim pkm_can PRIVATE yaml-cpp)
file(GLOB PKM_RUNS_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/pkm/runs/*.hpp)
target_sources(pkm_runs PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/include
  FILES ${PKM_RUNS_HEADERS})
set_target_properties(pkm_runs PROPERTIES VERIFY_INTERFACE_HEADER_SETS ON)
pkm_set_warnings(pkm_runs)

list(APPEND PKM_EXPORT_TARGETS pkm_runs)
set(PKM_PACKAGE_DEPENDENCIES_runs "yaml-cpp" PARENT_SCOPE)

# Publish once, after every append (set(... PARENT_SCOPE) leaves the local
# value unchanged, so a second PARENT_SCOPE set would drop earlier targets).
set(PKM_EXPORT_TARGETS ${PKM_EXPORT_TARGETS} PARENT_SCOPE)

