# Tests: one executable per area, one test file per header (STYLE.md §8).
# Areas register themselves in their own CMakeLists so they can grow apart.
find_package(GTest REQUIRED)

set(PKM_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(PKM_SOURCE_DIR ${PROJECT_SOURCE_DIR})

add_library(pkm_test_support STATIC support/allocation_counter.cpp support/test_data.cpp)
target_include_directories(pkm_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(pkm_test_support PUBLIC
  PKM_TEST_DATA_DIR="${PKM_TEST_DATA_DIR}" PKM_SOURCE_DIR="${PKM_SOURCE_DIR}")
target_link_libraries(pkm_test_support PUBLIC pkm::core GTest::gtest)
pkm_set_warnings(pkm_test_support)

include(GoogleTest)
# pkm_add_test(NAME SOURCES ... [LIBS ...] [LABELS ...])
function(pkm_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE pkm_test_support GTest::gtest_main ${ARG_LIBS})
  pkm_set_warnings(${name})
  set(labels unit ${ARG_LABELS})
  # A list-valued property must reach the generated ctest script as one
  # argument: escape its separators.
  string(REPLACE ";" "\\;" labels "${labels}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${labels}")
endfunction()

# PKM_TEST_AREAS: which areas to build (all by default). The sanitizer stage
# of scripts/test.sh builds the ones that handle raw memory, threads, sockets
# and C libraries (README.md, scripts/test.sh). `sim_math` has no directory of
# its own: the header-only DAE math tests in test/sim.
set(PKM_ALL_TEST_AREAS core prs3 control delta io apps sim sim_math can rt runs timing ident)
set(PKM_TEST_AREAS "${PKM_ALL_TEST_AREAS}" CACHE STRING "Test areas to build (subset of: ${PKM_ALL_TEST_AREAS})")
foreach(area IN LISTS PKM_TEST_AREAS)
  if(NOT area IN_LIST PKM_ALL_TEST_AREAS)
    message(FATAL_ERROR "PKM_TEST_AREAS: unknown area '${area}' (known: ${PKM_ALL_TEST_AREAS})")
  endif()
endforeach()

if(PKM_BUILD_TESTS)
  foreach(area IN LISTS PKM_ALL_TEST_AREAS)
    if(NOT area IN_LIST PKM_TEST_AREAS OR NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
      continue()
    endif()
    if(area STREQUAL "ident" AND NOT TARGET pkm_ident)
      continue()
    endif()
    if(area STREQUAL "apps" AND NOT TARGET pkm)
      continue()
    endif()
    if(area MATCHES "^(core|prs3|control|delta)$" OR TARGET pkm_io)
      add_subdirectory(${area})
    endif()
  endforeach()
endif()

if(PKM_BUILD_BENCHMARKS)
  add_subdirectory(benchmark)
endif()
