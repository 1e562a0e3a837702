# The C++ examples: three small programs a user copies to start a project on an
# *installed* pkmcore (find_package, no pkmcore source tree). scripts/check-package.sh
# builds and runs them against a scratch install prefix in CI.
#
#   cmake -S examples/cpp -B build-examples -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build-examples && build-examples/ik_fk
#
#   ik_fk                   pkm::core only (Eigen): inverse and forward kinematics
#   inverse_dynamics        pkm::io: a robot file, the slider forces along a move
#   closed_loop_simulation  pkm::runs, rt, sim: computed torque on the simulated plant
cmake_minimum_required(VERSION 3.25)
project(pkmcore_examples LANGUAGES CXX)

find_package(pkmcore 0.1 REQUIRED COMPONENTS io sim rt runs)

# The smallest program: the core is header-only Eigen, nothing else to link.
add_executable(ik_fk ik_fk.cpp)
target_link_libraries(ik_fk PRIVATE pkm::core)

add_executable(inverse_dynamics inverse_dynamics.cpp)
target_link_libraries(inverse_dynamics PRIVATE pkm::io)

add_executable(closed_loop_simulation closed_loop_simulation.cpp)
target_link_libraries(closed_loop_simulation PRIVATE pkm::runs pkm::rt pkm::sim pkm::io)

# The installed robot files (share/pkmcore/robots), for the examples that load one.
foreach(example IN ITEMS inverse_dynamics closed_loop_simulation)
  target_compile_definitions(${example} PRIVATE PKMCORE_ROBOTS_DIR="${pkmcore_ROBOTS_DIR}")
endforeach()
foreach(example IN ITEMS ik_fk inverse_dynamics closed_loop_simulation)
  target_compile_features(${example} PRIVATE cxx_std_20)
  target_compile_options(${example} PRIVATE -Wall -Wextra -Wpedantic)
endforeach()
