#pragma once
/// \file board.hpp
/// What the firmware needs of the MPS2 boards (AN500 Cortex-M7, AN386
/// Cortex-M4F) and the Armv7-M core: the system clock, SysTick, one CMSDK APB
/// timer, the fault status registers, the two stacks. Register addresses from
/// the Armv7-M Architecture Reference Manual (B3.2, B3.3) and the MPS2 memory
/// map (QEMU 7.2 hw/arm/mps2.c). On other hardware this file and the clock
/// setup are what changes (README.md, "On real hardware").

#include <cstdint>

namespace fw {

/// The MPS2 FPGA images clock the core, SysTick and the APB timers at 25 MHz
/// (QEMU's mps2 model: SYSCLK_FRQ). Under `-icount shift=0` one instruction
/// takes 1 ns of virtual time, so one tick of this clock is 40 instructions.
inline constexpr std::uint32_t kSystemClockHz = 25'000'000;

template <std::uintptr_t A>
inline volatile std::uint32_t& reg() {
  return *reinterpret_cast<volatile std::uint32_t*>(A);
}

// SysTick (ARMv7-M B3.3)
inline volatile std::uint32_t& syst_csr() { return reg<0xE000E010>(); }
inline volatile std::uint32_t& syst_rvr() { return reg<0xE000E014>(); }
inline volatile std::uint32_t& syst_cvr() { return reg<0xE000E018>(); }
// System control block (B3.2)
inline volatile std::uint32_t& scb_icsr() { return reg<0xE000ED04>(); }
inline volatile std::uint32_t& scb_ccr() { return reg<0xE000ED14>(); }
inline volatile std::uint32_t& scb_shpr3() { return reg<0xE000ED20>(); }
inline volatile std::uint32_t& scb_cfsr() { return reg<0xE000ED28>(); }
inline volatile std::uint32_t& scb_hfsr() { return reg<0xE000ED2C>(); }
inline volatile std::uint32_t& scb_cpacr() { return reg<0xE000ED88>(); }
// CMSDK APB timer 0 (MPS2: 0x40000000): a 32-bit down-counter at the APB clock.
inline volatile std::uint32_t& timer0_ctrl() { return reg<0x40000000>(); }
inline volatile std::uint32_t& timer0_value() { return reg<0x40000004>(); }
inline volatile std::uint32_t& timer0_reload() { return reg<0x40000008>(); }

inline constexpr std::uint32_t kIcsrPendStSet = 1u << 26;

/// The 1 kHz control tick: SysTick from the core clock, its interrupt enabled.
inline void start_systick(std::uint32_t rate_hz) {
  syst_csr() = 0;
  syst_rvr() = kSystemClockHz / rate_hz - 1;
  syst_cvr() = 0;
  syst_csr() = 0x7;  // CLKSOURCE = core clock, TICKINT, ENABLE
}
inline void stop_systick() { syst_csr() = 0; }

/// A free-running 32-bit counter at kSystemClockHz (CMSDK timer 0, counting
/// down from 0xFFFFFFFF); elapsed ticks = earlier − later.
inline void start_free_running_timer() {
  timer0_ctrl() = 0;
  timer0_reload() = 0xFFFFFFFFu;
  timer0_value() = 0xFFFFFFFFu;
  timer0_ctrl() = 1;  // enable, no interrupt
}
inline std::uint32_t timer_now() { return timer0_value(); }

inline void wait_for_interrupt() { asm volatile("wfi" ::: "memory"); }
inline void disable_interrupts() { asm volatile("cpsid i" ::: "memory"); }
inline void enable_interrupts() { asm volatile("cpsie i" ::: "memory"); }

/// Bytes of a painted stack [bottom, top) that were ever written (the
/// high-water mark; startup.cpp paints both stacks at reset).
std::uint32_t stack_high_water_bytes(const std::uint32_t* bottom, const std::uint32_t* top);

/// The two stacks of the linker script (board/mps2-sections.ld).
struct StackUse {
  std::uint32_t msp_used_bytes, msp_size_bytes;  ///< handlers: the SysTick controller step
  std::uint32_t psp_used_bytes, psp_size_bytes;  ///< thread mode: main and the plant
};
StackUse measure_stacks();

}  // namespace fw
