# Cortex-M4F: single-precision FPU only (FPv4-SP-D16), hard-float ABI — QEMU
# mps2-an386 (examples/firmware/). For float builds: a double on this core is
# a software library call (__aeabi_d*), which scripts/firmware-qemu.sh checks
# the controller's object code for.
#
#   cmake -S examples/firmware -B build-fw-m4f \
#     -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/arm-none-eabi-cortex-m4f.cmake
set(PKM_ARM_CPU_FLAGS "-mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
set(PKM_ARM_TARGET cortex-m4f)
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi-common.cmake)
