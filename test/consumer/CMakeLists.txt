# A downstream project that uses an *installed* pkmcore, the way a firmware or
# application repository would. Built by scripts/check-package.sh against a
# scratch install prefix; it is not part of the pkmcore build.
#
#   cmake -S test/consumer -B /tmp/consumer -DCMAKE_PREFIX_PATH=<prefix> [-DPKM_CONSUMER_WITH_IO=ON]
cmake_minimum_required(VERSION 3.25)
project(pkmcore_consumer LANGUAGES CXX)

option(PKM_CONSUMER_WITH_IO
  "Also build the io consumer (robot files) and link every installed component" OFF)

# Core only: must not need yaml-cpp or urdfdom (check-package.sh configures
# this with CMAKE_DISABLE_FIND_PACKAGE_yaml-cpp/urdfdom to prove it).
find_package(pkmcore 0.1 REQUIRED)
message(STATUS "pkmcore ${pkmcore_VERSION} from ${pkmcore_DIR}")

add_executable(pkm_consumer_core core_consumer.cpp)
target_link_libraries(pkm_consumer_core PRIVATE pkm::core)
# Built as firmware is: no exceptions, no RTTI, warnings fatal.
target_compile_options(pkm_consumer_core PRIVATE
  -fno-exceptions -fno-rtti -Wall -Wextra -Wpedantic -Werror)

if(PKM_CONSUMER_WITH_IO)
  find_package(pkmcore 0.1 REQUIRED COMPONENTS io)
  add_executable(pkm_consumer_io io_consumer.cpp)
  target_link_libraries(pkm_consumer_io PRIVATE pkm::io)
  target_compile_options(pkm_consumer_io PRIVATE -Wall -Wextra -Wpedantic -Werror)
  target_compile_definitions(pkm_consumer_io PRIVATE
    PKMCORE_ROBOTS_DIR="${pkmcore_ROBOTS_DIR}")

  # Every component this installation has (sim, rt, …) must load with its
  # dependencies and link: the core consumer again, linked against all of them.
  find_package(pkmcore 0.1 REQUIRED COMPONENTS ${pkmcore_AVAILABLE_COMPONENTS})
  set(all_targets "")
  foreach(component IN LISTS pkmcore_AVAILABLE_COMPONENTS)
    list(APPEND all_targets pkm::${component})
  endforeach()
  message(STATUS "pkmcore components: ${pkmcore_AVAILABLE_COMPONENTS}")
  add_executable(pkm_consumer_all core_consumer.cpp)
  target_link_libraries(pkm_consumer_all PRIVATE ${all_targets})
endif()
