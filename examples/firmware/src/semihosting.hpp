#pragma once
/// \file semihosting.hpp
/// Arm semihosting (the `bkpt 0xab` call of Thumb code on M-profile): text to
/// the host's console and the program's exit status. Under QEMU it needs
/// `-semihosting-config enable=on,target=native`; on a board, a debug probe
/// that implements semihosting (else the bkpt halts the core). Real firmware
/// replaces it with a UART or a log buffer (README.md).

#include <cstdint>

namespace fw {

/// SYS_WRITE0: a NUL-terminated string to the host console.
void semihost_write0(const char* text);

/// Ends the program with `status`: SYS_EXIT (ADP_Stopped_ApplicationExit) for
/// 0; SYS_EXIT_EXTENDED (semihosting v2, status in the parameter block; QEMU
/// exits with it) otherwise, then SYS_EXIT with a run-time error reason (exit
/// status 1) if the host ignored that. Never returns.
[[noreturn]] void semihost_exit(int status);

}  // namespace fw
