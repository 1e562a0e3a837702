# Python bindings: the module `pkmcore` (pybind11, NumPy in and out;
# docs/python.md). Built by default when Debian's pybind11-dev and python3-dev
# are found, skipped with a message when not. The module goes to
# <build>/python (PYTHONPATH=build/python) and installs into
# PKM_PYTHON_INSTALL_DIR under the prefix.

# The interpreter: Python3_EXECUTABLE, set for the whole tree in the
# top-level CMakeLists.txt (Debian's python3 unless overridden).
find_package(Python3 3.9 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "pkmcore Python bindings: skipped (needs python3-dev and pybind11-dev; "
                 "Debian 12: apt-get install python3-dev pybind11-dev python3-numpy)")
  return()
endif()
message(STATUS "pkmcore Python bindings: Python ${Python3_VERSION}, pybind11 ${pybind11_VERSION}")

# The module is a shared object: the static libraries it links need
# position-independent code (no effect on the numbers they compute).
set_property(TARGET pkm_io pkm_sim pkm_rt pkm_can pkm_runs PROPERTY POSITION_INDEPENDENT_CODE ON)

# NO_EXTRAS: no LTO (compile time) and no strip; hidden visibility set below.
# One file per concept (python/src/bindings.hpp lists them); identification
# only when pkm::ident is built (PKM_BUILD_IDENT).
pybind11_add_module(pkmcore_python MODULE NO_EXTRAS src/pkmcore.cpp src/dynamics.cpp src/simulation.cpp)
set_target_properties(pkmcore_python PROPERTIES
  OUTPUT_NAME pkmcore
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(pkmcore_python PRIVATE pkm::core pkm_io pkm_sim pkm_rt pkm_runs)
target_compile_definitions(pkmcore_python PRIVATE
  PKM_VERSION="${PROJECT_VERSION}"
  PKM_SOURCE_ROBOT_DIR="${PROJECT_SOURCE_DIR}/config/robots"
  PKM_INSTALL_ROBOT_DIR="${CMAKE_INSTALL_FULL_DATADIR}/pkmcore/robots")
pkm_set_warnings(pkmcore_python)
if(TARGET pkm_ident)
  set_property(TARGET pkm_ident PROPERTY POSITION_INDEPENDENT_CODE ON)
  target_sources(pkmcore_python PRIVATE src/identification.cpp)
  target_link_libraries(pkmcore_python PRIVATE pkm_ident)
  target_compile_definitions(pkmcore_python PRIVATE PKM_PYTHON_IDENT=1)
endif()

# Debian's python3 has /usr/lib/python3/dist-packages on sys.path; for another
# prefix add <prefix>/${PKM_PYTHON_INSTALL_DIR} to PYTHONPATH.
set(PKM_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Where `pkmcore` installs, relative to CMAKE_INSTALL_PREFIX")
install(TARGETS pkmcore_python LIBRARY DESTINATION ${PKM_PYTHON_INSTALL_DIR})

if(PKM_BUILD_TESTS AND NOT CMAKE_CROSSCOMPILING)
  # A C++ reference the tests compare the module against bit for bit: the
  # same library calls, results as shortest round-trip CSV / %.17g.
  add_executable(pkmcore_python_reference tests/reference.cpp)
  target_link_libraries(pkmcore_python_reference PRIVATE pkm::core pkm_io pkm_runs pkm_rt pkm_sim)
  if(TARGET pkm_ident)
    target_link_libraries(pkmcore_python_reference PRIVATE pkm_ident)
    target_compile_definitions(pkmcore_python_reference PRIVATE PKM_PYTHON_IDENT=1)
  endif()
  target_compile_definitions(pkmcore_python_reference PRIVATE
    PKM_SOURCE_ROBOT_DIR="${PROJECT_SOURCE_DIR}/config/robots")
  pkm_set_warnings(pkmcore_python_reference)

  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy, pytest"
                  RESULT_VARIABLE PKM_PYTHON_TEST_MODULES OUTPUT_QUIET ERROR_QUIET)
  if(PKM_PYTHON_TEST_MODULES EQUAL 0)
    add_test(NAME python_pkmcore
      COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    set_tests_properties(python_pkmcore PROPERTIES
      LABELS "python;unit"
      TIMEOUT 300
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PKM_SOURCE_DIR=${PROJECT_SOURCE_DIR};PKMCORE_REFERENCE=$<TARGET_FILE:pkmcore_python_reference>")
  else()
    message(STATUS "pkmcore Python tests: skipped (needs python3-numpy and python3-pytest)")
  endif()
endif()
