# pkmcore on a microcontroller: bare-metal images for QEMU's MPS2 boards
# (docs/firmware.md, README.md here). Configure with a toolchain file:
#
#   cmake -S examples/firmware -B build-fw-m7 -G Ninja \
#     -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/arm-none-eabi-cortex-m7.cmake \
#     -DPKM_FW_BOARD=mps2-an500 -DPKM_FW_SCALAR=double
#
# Targets: pkm_fw_app (the closed loop: controller tick + plant), pkm_fw_heap_probe
# (an image that allocates: the no-heap check's own test), and with
# PKM_FW_EXTRAS=ON pkm_fw_bench (instruction counts) and the code-size images
# pkm_fw_size_kin, pkm_fw_size_dyn, pkm_fw_size_step.
cmake_minimum_required(VERSION 3.25)
project(pkmcore_firmware LANGUAGES C CXX ASM)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
if(NOT CMAKE_CROSSCOMPILING)
  message(FATAL_ERROR "examples/firmware is a cross build: configure it with "
                      "-DCMAKE_TOOLCHAIN_FILE=<repo>/cmake/toolchains/arm-none-eabi-cortex-m7.cmake (or -m4f)")
endif()

set(PKM_FW_BOARD "mps2-an500" CACHE STRING "QEMU board: mps2-an500 (Cortex-M7) or mps2-an386 (Cortex-M4F)")
set_property(CACHE PKM_FW_BOARD PROPERTY STRINGS mps2-an500 mps2-an386)
set(PKM_FW_SCALAR "float" CACHE STRING "The controller's scalar: float or double")
set_property(CACHE PKM_FW_SCALAR PROPERTY STRINGS float double)
set(PKM_FW_DURATION_S "" CACHE STRING "Simulated run length, s (empty: the run file's duration)")
set(PKM_FW_RUN_HEADER "${CMAKE_CURRENT_SOURCE_DIR}/generated/huang2025-smc.hpp" CACHE FILEPATH
    "The run compiled in (`pkm firmware-header --config RUN --out FILE`)")
option(PKM_FW_EXTRAS "Also build the instruction-count and code-size images" OFF)
if(NOT PKM_FW_BOARD MATCHES "^mps2-an(500|386)$")
  message(FATAL_ERROR "PKM_FW_BOARD must be mps2-an500 or mps2-an386, got '${PKM_FW_BOARD}'")
endif()
if(NOT PKM_FW_SCALAR MATCHES "^(float|double)$")
  message(FATAL_ERROR "PKM_FW_SCALAR must be float or double, got '${PKM_FW_SCALAR}'")
endif()

# pkm::core: the Eigen-only headers of this repository (a firmware project of
# your own would use find_package(pkmcore) on an installed tree instead).
set(PKMCORE_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../.." CACHE PATH "pkmcore source tree")
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# The run header is copied under a fixed name, so the sources include "run_config.hpp".
configure_file(${PKM_FW_RUN_HEADER} ${CMAKE_CURRENT_BINARY_DIR}/run/run_config.hpp COPYONLY)

set(PKM_FW_COMMON_OPTIONS -O2 -fstack-usage -Wall -Wextra -Wno-psabi)
set(PKM_FW_DEFINITIONS
  NDEBUG EIGEN_NO_DEBUG
  PKM_FW_SCALAR=${PKM_FW_SCALAR}
  PKM_FW_TARGET="${PKM_ARM_TARGET}"
  PKM_FW_BOARD="${PKM_FW_BOARD}")
if(NOT PKM_FW_DURATION_S STREQUAL "")
  list(APPEND PKM_FW_DEFINITIONS PKM_FW_DURATION_S=${PKM_FW_DURATION_S})
endif()

# Start-up, semihosting, the heap traps: every image.
add_library(pkm_fw_runtime OBJECT src/startup.cpp src/semihosting.cpp src/no_heap.cpp)

function(pkm_fw_setup target)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_BINARY_DIR}/run
                                               ${PKMCORE_SOURCE_DIR}/include)
  target_link_libraries(${target} PRIVATE Eigen3::Eigen)
  target_compile_options(${target} PRIVATE ${PKM_FW_COMMON_OPTIONS})
  target_compile_definitions(${target} PRIVATE ${PKM_FW_DEFINITIONS})
endfunction()
pkm_fw_setup(pkm_fw_runtime)

# pkm_fw_image(NAME SOURCES...): an ELF for the board, with its link map
# (NAME.map, with the cross-reference table) beside it.
function(pkm_fw_image name)
  add_executable(${name} ${ARGN} $<TARGET_OBJECTS:pkm_fw_runtime>)
  pkm_fw_setup(${name})
  set_target_properties(${name} PROPERTIES SUFFIX ".elf")
  target_link_options(${name} PRIVATE
    -nostartfiles --specs=nano.specs
    -L${CMAKE_CURRENT_SOURCE_DIR}/board -T${CMAKE_CURRENT_SOURCE_DIR}/board/${PKM_FW_BOARD}.ld
    -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/${name}.map -Wl,--cref -Wl,--no-demangle -Wl,--print-memory-usage)
  set_property(TARGET ${name} APPEND PROPERTY LINK_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/board/${PKM_FW_BOARD}.ld ${CMAKE_CURRENT_SOURCE_DIR}/board/mps2-sections.ld)
  target_link_libraries(${name} PRIVATE m)
endfunction()

# The closed loop. The controller step (controller.cpp) is a library of its
# own, so its object file sits at a known path for the double-arithmetic check.
add_library(pkm_fw_controller_step OBJECT src/controller.cpp)
pkm_fw_setup(pkm_fw_controller_step)
pkm_fw_image(pkm_fw_app src/main.cpp src/plant.cpp src/controller_setup.cpp
             $<TARGET_OBJECTS:pkm_fw_controller_step>)

# The no-heap guard's own test: an image that calls malloc (scripts/firmware-qemu.sh
# expects its link map to show the reference and its run to end in the trap).
pkm_fw_image(pkm_fw_heap_probe src/heap_probe.cpp)

if(PKM_FW_EXTRAS)
  pkm_fw_image(pkm_fw_bench src/bench.cpp src/controller_setup.cpp $<TARGET_OBJECTS:pkm_fw_controller_step>)
  foreach(part kin dyn step)
    pkm_fw_image(pkm_fw_size_${part} src/size_image.cpp)
    string(TOUPPER ${part} PART)
    target_compile_definitions(pkm_fw_size_${part} PRIVATE PKM_FW_SIZE_${PART}=1)
  endforeach()
  target_sources(pkm_fw_size_step PRIVATE src/controller_setup.cpp $<TARGET_OBJECTS:pkm_fw_controller_step>)
endif()
