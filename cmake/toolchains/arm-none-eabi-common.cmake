# Shared part of the arm-none-eabi toolchain files (cmake/toolchains/*.cmake):
# the Debian 12 GNU Arm Embedded compiler (gcc-arm-none-eabi,
# libstdc++-arm-none-eabi-newlib, libnewlib-arm-none-eabi; scripts/install-deps.sh,
# group FIRMWARE), bare metal (no OS, newlib), static libraries for the
# try-compile checks (nothing can be linked without a linker script and start-up
# code, which the firmware project brings: examples/firmware/).
#
# The including file sets PKM_ARM_CPU_FLAGS (the -mcpu/-mfpu/-mfloat-abi triple)
# before including this one.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

find_program(PKM_ARM_GCC arm-none-eabi-gcc)
find_program(PKM_ARM_GXX arm-none-eabi-g++)
if(NOT PKM_ARM_GCC OR NOT PKM_ARM_GXX)
  message(FATAL_ERROR "arm-none-eabi-gcc/g++ not found: on Debian 12, apt-get install gcc-arm-none-eabi "
                      "libstdc++-arm-none-eabi-newlib libnewlib-arm-none-eabi (scripts/install-deps.sh)")
endif()
set(CMAKE_C_COMPILER ${PKM_ARM_GCC})
set(CMAKE_CXX_COMPILER ${PKM_ARM_GXX})
set(CMAKE_ASM_COMPILER ${PKM_ARM_GCC})
foreach(tool objcopy objdump size nm)
  string(TOUPPER ${tool} TOOL)
  find_program(PKM_ARM_${TOOL} arm-none-eabi-${tool})
endforeach()

# -ffunction-sections -fdata-sections with --gc-sections in the link: only the
# functions an image calls stay in it (the code-size tables of docs/firmware.md).
set(CMAKE_C_FLAGS_INIT "${PKM_ARM_CPU_FLAGS} -mthumb -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT
    "${PKM_ARM_CPU_FLAGS} -mthumb -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti -fno-threadsafe-statics")
set(CMAKE_ASM_FLAGS_INIT "${PKM_ARM_CPU_FLAGS} -mthumb")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${PKM_ARM_CPU_FLAGS} -mthumb -Wl,--gc-sections")

# Eigen is header-only and architecture-independent: its CMake package is
# found in the host's /usr/share/eigen3 (no sysroot to confine the search to).
