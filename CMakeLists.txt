cmake_minimum_required(VERSION 3.25)
project(pkmcore VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Real-time kinematics, dynamics and control core for parallel kinematic machines")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(PKM_BUILD_TESTS "Build the unit tests" ON)
option(PKM_BUILD_BENCHMARKS "Build pkm_benchmarks (Google Benchmark)" ON)
option(PKM_BUILD_APPS "Build the pkm command-line tool" ON)
option(PKM_WARNINGS_AS_ERRORS "Treat compiler warnings as errors (CI)" OFF)
option(PKM_CORE_ONLY "Build only the Eigen-only core (firmware check)" OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(cmake/PkmWarnings.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# ---------------------------------------------------------------------------
# pkm::core — header-only kinematics (and later dynamics/control); Eigen only.
# Builds with -fno-exceptions -fno-rtti (see scripts/test.sh, firmware check).
add_library(pkm_core INTERFACE)
add_library(pkm::core ALIAS pkm_core)
set_target_properties(pkm_core PROPERTIES EXPORT_NAME core)
target_include_directories(pkm_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(pkm_core INTERFACE Eigen3::Eigen)
target_compile_features(pkm_core INTERFACE cxx_std_20)
file(GLOB_RECURSE PKM_CORE_HEADERS CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/include/pkm/core/*.hpp
  ${CMAKE_CURRENT_SOURCE_DIR}/include/pkm/prs3/*.hpp
  ${CMAKE_CURRENT_SOURCE_DIR}/include/pkm/delta/*.hpp)
target_sources(pkm_core INTERFACE FILE_SET HEADERS
  BASE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include FILES ${PKM_CORE_HEADERS})
set_target_properties(pkm_core PROPERTIES VERIFY_INTERFACE_HEADER_SETS ON)

set(PKM_EXPORT_TARGETS pkm_core)

if(NOT PKM_CORE_ONLY)
  add_subdirectory(src)
  if(PKM_BUILD_APPS)
    add_subdirectory(apps)
  endif()
endif()

if(PKM_BUILD_TESTS OR PKM_BUILD_BENCHMARKS)
  enable_testing()
  add_subdirectory(test)
endif()

# ---------------------------------------------------------------------------
# Installation and the exported CMake package: find_package(pkmcore)
install(TARGETS ${PKM_EXPORT_TARGETS} EXPORT pkmcoreTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  FILE_SET HEADERS DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT pkmcoreTargets NAMESPACE pkm::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pkmcore)
configure_package_config_file(cmake/pkmcoreConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/pkmcoreConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pkmcore)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/pkmcoreConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/pkmcoreConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/pkmcoreConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pkmcore)
install(DIRECTORY config/robots DESTINATION ${CMAKE_INSTALL_DATADIR}/pkmcore)
