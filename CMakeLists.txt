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
option(PKM_BUILD_IDENT "Build pkm::ident, parameter identification (docs/identification.md; needs Ceres)" ON)
option(PKM_FIRMWARE_CHECK "Build pkm_core_firmware_check (all core headers, -fno-exceptions -fno-rtti)" OFF)
option(PKM_BUILD_FUZZERS "Build only the libFuzzer targets in fuzz/ (clang only; docs/robustness.md, Fuzzing)" OFF)
option(PKM_BUILD_PYTHON "Build the Python module pkmcore when pybind11 and Python are found (docs/python.md)" ON)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(cmake/PkmWarnings.cmake)
include(cmake/PkmBuildSpeed.cmake)

# libFuzzer needs clang. Every translation unit of the fuzz build gets the
# coverage instrumentation and the sanitizers (-fsanitize=fuzzer-no-link: the
# libraries the targets link are instrumented, but only the targets link
# libFuzzer's main, -fsanitize=fuzzer in fuzz/CMakeLists.txt).
if(PKM_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PKM_BUILD_FUZZERS=ON needs clang (libFuzzer), but the C++ compiler is "
                        "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER}: use the `fuzz` preset "
                        "(clang++-14; Debian 12: apt-get install clang-14 libclang-rt-14-dev)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
endif()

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
  ${CMAKE_CURRENT_SOURCE_DIR}/include/pkm/delta/*.hpp
  ${CMAKE_CURRENT_SOURCE_DIR}/include/pkm/control/*.hpp)
file(GLOB PKM_CORE_AGGREGATE_HEADERS CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/include/pkm/prs3.hpp
  ${CMAKE_CURRENT_SOURCE_DIR}/include/pkm/delta.hpp)
list(APPEND PKM_CORE_HEADERS ${PKM_CORE_AGGREGATE_HEADERS})
target_sources(pkm_core INTERFACE FILE_SET HEADERS
  BASE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include FILES ${PKM_CORE_HEADERS})
set_target_properties(pkm_core PROPERTIES VERIFY_INTERFACE_HEADER_SETS ON)

set(PKM_EXPORT_TARGETS pkm_core)

if(PKM_FIRMWARE_CHECK)
  include(cmake/PkmFirmwareCheck.cmake)
endif()

# A fuzz build is the fuzz targets alone: they compile the sources they call
# (fuzz/CMakeLists.txt), and the rest of the libraries would need what clang
# does not bring on Debian (SUNDIALS' OpenMP).
if(PKM_BUILD_FUZZERS)
  add_subdirectory(fuzz)
elseif(NOT PKM_CORE_ONLY)
  add_subdirectory(src)
  if(PKM_BUILD_APPS)
    add_subdirectory(apps)
  endif()
endif()

# One Python interpreter for the whole tree (the module, its tests, the test
# scripts): Debian's, where python3-numpy, python3-pytest and python3-matplotlib
# install, before any other python3 on PATH (pyenv, a venv). A cache entry, so
# that the first find_package(Python3) of any directory (test/ is configured
# before python/) finds the same one; -DPython3_EXECUTABLE=... overrides.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH
      "The Python interpreter of the module and the test scripts (Debian's python3)")
endif()

if((PKM_BUILD_TESTS OR PKM_BUILD_BENCHMARKS) AND NOT PKM_BUILD_FUZZERS)
  enable_testing()
  add_subdirectory(test)
endif()

# Python bindings (python/; skipped with a message without pybind11-dev and python3-dev).
if(PKM_BUILD_PYTHON AND NOT PKM_CORE_ONLY AND NOT PKM_BUILD_FUZZERS)
  add_subdirectory(python)
endif()

# The Doxygen API reference: target `docs` (cmake/PkmApiDocs.cmake).
if(NOT PKM_BUILD_FUZZERS)
  include(cmake/PkmApiDocs.cmake)
endif()

# ---------------------------------------------------------------------------
# Installation and the exported CMake package: find_package(pkmcore)
#
# pkm::core (Eigen only) is always there: pkmcoreTargets.cmake. Every other
# exported target is a component named by its EXPORT_NAME (pkm_io → `io`) in
# its own file pkmcore-<name>-targets.cmake, loaded with its third-party
# dependencies only when asked for: find_package(pkmcore COMPONENTS io). A
# firmware project that links pkm::core alone never looks for yaml-cpp or
# urdfdom. PKM_PACKAGE_DEPENDENCIES_<name> lists, per component, the
# find_package() arguments a consumer needs (a static library's private
# dependencies must still be linked downstream; src/ may set more with
# PARENT_SCOPE); a component also loads the components it links (ident → io).
if(NOT DEFINED PKM_PACKAGE_DEPENDENCIES_io)
  set(PKM_PACKAGE_DEPENDENCIES_io "yaml-cpp" "urdfdom")
endif()
set(PKM_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/pkmcore)
set(PKM_INSTALL_ROBOTSDIR ${CMAKE_INSTALL_DATADIR}/pkmcore/robots)

install(TARGETS pkm_core EXPORT pkmcoreTargets
  FILE_SET HEADERS DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT pkmcoreTargets NAMESPACE pkm:: DESTINATION ${PKM_INSTALL_CMAKEDIR})

# Component name of an exported target (its EXPORT_NAME: pkm_io → io).
function(pkm_component_of target out)
  get_target_property(name ${target} EXPORT_NAME)
  if(NOT name)
    string(REGEX REPLACE "^pkm_" "" name ${target})
  endif()
  set(${out} ${name} PARENT_SCOPE)
endfunction()

# Exported components `target` links (PUBLIC or PRIVATE: a static library's
# private dependencies are linked downstream too), transitively, dependencies
# first, ending with the target's own component: the load order of its
# targets files (a targets file checks that the targets it uses exist).
function(pkm_component_closure target out)
  set(closure "")
  get_target_property(links ${target} LINK_LIBRARIES)
  get_target_property(interface_links ${target} INTERFACE_LINK_LIBRARIES)
  foreach(item IN LISTS links interface_links)
    if(NOT TARGET "${item}")
      continue()
    endif()
    get_target_property(aliased ${item} ALIASED_TARGET)
    if(aliased)
      set(item ${aliased})
    endif()
    if(item STREQUAL "pkm_core" OR item STREQUAL target OR NOT item IN_LIST PKM_EXPORT_TARGETS)
      continue()
    endif()
    pkm_component_closure(${item} sub)
    list(APPEND closure ${sub})
  endforeach()
  pkm_component_of(${target} self)
  list(APPEND closure ${self})
  list(REMOVE_DUPLICATES closure)
  set(${out} ${closure} PARENT_SCOPE)
endfunction()

set(PKM_PACKAGE_COMPONENTS "")
set(PKM_PACKAGE_COMPONENT_DEPENDENCIES "")
foreach(target IN LISTS PKM_EXPORT_TARGETS)
  if(target STREQUAL "pkm_core")
    continue()
  endif()
  pkm_component_of(${target} component)
  list(APPEND PKM_PACKAGE_COMPONENTS ${component})
  install(TARGETS ${target} EXPORT pkmcore_${component}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
    FILE_SET HEADERS DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT pkmcore_${component} NAMESPACE pkm::
    FILE pkmcore-${component}-targets.cmake DESTINATION ${PKM_INSTALL_CMAKEDIR})
  set(deps "")
  foreach(dep IN LISTS PKM_PACKAGE_DEPENDENCIES_${component})
    string(APPEND deps " \"${dep}\"")
  endforeach()
  pkm_component_closure(${target} closure)
  string(REPLACE ";" " " closure "${closure}")
  string(APPEND PKM_PACKAGE_COMPONENT_DEPENDENCIES
    "set(_pkmcore_dependencies_${component}${deps})\n"
    "set(_pkmcore_load_order_${component} ${closure})\n")
endforeach()

configure_package_config_file(cmake/pkmcoreConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/pkmcoreConfig.cmake
  INSTALL_DESTINATION ${PKM_INSTALL_CMAKEDIR}
  PATH_VARS PKM_INSTALL_ROBOTSDIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/pkmcoreConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/pkmcoreConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/pkmcoreConfigVersion.cmake
        DESTINATION ${PKM_INSTALL_CMAKEDIR})
install(DIRECTORY config/robots DESTINATION ${CMAKE_INSTALL_DATADIR}/pkmcore)
# Bus descriptions and the EDS files they name (relative: ../eds/), as the source tree has them.
install(DIRECTORY config/buses config/eds DESTINATION ${CMAKE_INSTALL_DATADIR}/pkmcore)
install(FILES LICENSE CHANGELOG.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

# Install into a scratch prefix, then build and run test/consumer against it
# (scripts/check-package.sh; scripts/test.sh runs the same script as a stage).
if(PKM_BUILD_TESTS AND NOT PKM_CORE_ONLY AND NOT PKM_BUILD_FUZZERS AND NOT CMAKE_CROSSCOMPILING)
  add_test(NAME pkm_package_consumer
    COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-package.sh
            ${CMAKE_BINARY_DIR} ${CMAKE_BINARY_DIR}/package-test)
  set_tests_properties(pkm_package_consumer PROPERTIES LABELS package TIMEOUT 600)
endif()
