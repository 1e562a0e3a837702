/// \file semihosting.cpp
/// Arm semihosting calls (Arm "Semihosting for AArch32 and AArch64", v2.0):
/// r0 = operation, r1 = argument, `bkpt 0xab` on M-profile.
#include "semihosting.hpp"

namespace fw {
namespace {

constexpr std::uint32_t kSysWrite0 = 0x04;
constexpr std::uint32_t kSysExit = 0x18;
constexpr std::uint32_t kSysExitExtended = 0x20;
constexpr std::uint32_t kAdpStoppedApplicationExit = 0x20026;
constexpr std::uint32_t kAdpStoppedRunTimeErrorUnknown = 0x20023;

std::uint32_t semihost_call(std::uint32_t op, const void* arg) {
  register std::uint32_t r0 asm("r0") = op;
  register const void* r1 asm("r1") = arg;
  asm volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

}  // namespace

void semihost_write0(const char* text) { (void)semihost_call(kSysWrite0, text); }

void semihost_exit(int status) {
  if (status == 0) {
    // AArch32 SYS_EXIT takes the reason itself in r1, not a block.
    (void)semihost_call(kSysExit, reinterpret_cast<const void*>(kAdpStoppedApplicationExit));
  } else {
    const std::uint32_t block[2] = {kAdpStoppedApplicationExit, static_cast<std::uint32_t>(status)};
    (void)semihost_call(kSysExitExtended, block);
    (void)semihost_call(kSysExit, reinterpret_cast<const void*>(kAdpStoppedRunTimeErrorUnknown));
  }
  for (;;) asm volatile("bkpt 0");
}

}  // namespace fw
