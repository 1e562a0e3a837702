# Cortex-M7 with the double-precision FPU (FPv5-D16: single and double in
# hardware), hard-float ABI — QEMU mps2-an500 (examples/firmware/). Used for
# the double and the float builds of the firmware (scripts/firmware-qemu.sh).
#
#   cmake -S examples/firmware -B build-fw-m7 \
#     -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/arm-none-eabi-cortex-m7.cmake
set(PKM_ARM_CPU_FLAGS "-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard")
set(PKM_ARM_TARGET cortex-m7)
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi-common.cmake)
