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
  io/urdf.cpp
  io/csv.cpp
  io/plot.cpp
  io/kinematics_table.cpp
  io/dynamics_table.cpp)
add_library(pkm::io ALIAS pkm_io)
set_target_properties(pkm_io PROPERTIES EXPORT_NAME io)
target_link_libraries(pkm_io PUBLIC pkm_core PRIVATE yaml-cpp ${urdfdom_LIBRARIES} ${TINYXML_LIBRARY} csv)
target_include_directories(pkm_io PRIVATE ${urdfdom_INCLUDE_DIRS} ${TINYXML_INCLUDE_DIR})
file(GLOB PKM_IO_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/pkm/io/*.hpp)
target_sources(pkm_io PUBLIC FILE_SET HEADERS BASE_DIRS ${PROJECT_SOURCE_DIR}/include
  FILES ${PKM_IO_HEADERS})
pkm_set_warnings(pkm_io)

list(APPEND PKM_EXPORT_TARGETS pkm_io)

# Publish once, after every append (set(... PARENT_SCOPE) leaves the local
# value unchanged, so a second PARENT_SCOPE set would drop earlier targets).
set(PKM_EXPORT_TARGETS ${PKM_EXPORT_TARGETS} PARENT_SCOPE)
