/// \file startup.cpp
/// Reset and exception entry for the Armv7-M MPS2 images: the vector table,
/// the C++ run-time start (copy .data, zero .bss, static constructors), the
/// FPU enable (CPACR: CP10/CP11 full access, Armv7-M B3.2.20), the two
/// painted stacks (main stack MSP for handlers, process stack PSP for thread
/// mode), and fault handlers that report over semihosting and exit non-zero.
/// Built with -nostartfiles: nothing of newlib's crt0 runs.
#include <cstdint>

#include "board.hpp"
#include "format.hpp"
#include "semihosting.hpp"

extern "C" {
extern std::uint32_t __data_load[], __data_start[], __data_end[], __bss_start[], __bss_end[];
extern std::uint32_t __psp_bottom[], __psp_top[], __msp_bottom[], __msp_top[];
using InitFunction = void (*)();
extern InitFunction __init_array_start[], __init_array_end[];

int main();
[[noreturn]] void Reset_Handler();
void SysTick_Handler();
}

namespace {

constexpr std::uint32_t kStackPaint = 0xC0FFEE11u;

[[noreturn]] void fault(const char* name) {
  fw::Line<160> line;
  line.text("PKM-FW fault").key("handler").text(name).key("cfsr").hex(fw::scb_cfsr()).key("hfsr").hex(fw::scb_hfsr());
  line.text("\n");
  fw::semihost_write0(line.c_str());
  fw::semihost_exit(2);
}

extern "C" [[noreturn]] void HardFault_Handler() { fault("hardfault"); }
extern "C" [[noreturn]] void MemManage_Handler() { fault("memmanage"); }
extern "C" [[noreturn]] void BusFault_Handler() { fault("busfault"); }
extern "C" [[noreturn]] void UsageFault_Handler() { fault("usagefault"); }
extern "C" [[noreturn]] void Default_Handler() { fault("unexpected-interrupt"); }
extern "C" [[noreturn]] void NMI_Handler() { fault("nmi"); }

/// Paints [bottom, top) with kStackPaint; inline so it touches no stack of its own.
__attribute__((always_inline)) inline void paint(std::uint32_t* bottom, std::uint32_t* top) {
  for (std::uint32_t* p = bottom; p < top; ++p) *p = kStackPaint;
}

}  // namespace

// SysTick_Handler is the application's (the controller tick); images without
// one (benchmarks, size images) get this one.
extern "C" __attribute__((weak)) void SysTick_Handler() { fault("unexpected-systick"); }

using Vector = void (*)();
/// Armv7-M vector table (B1.5.2): initial MSP, then the exception entries;
/// 32 external interrupts, none used.
extern "C" __attribute__((section(".isr_vector"), used)) const Vector g_vectors[16 + 32] = {
    reinterpret_cast<Vector>(__msp_top),
    Reset_Handler,
    NMI_Handler,
    HardFault_Handler,
    MemManage_Handler,
    BusFault_Handler,
    UsageFault_Handler,
    nullptr, nullptr, nullptr, nullptr,  // reserved
    Default_Handler,                     // SVCall
    Default_Handler,                     // debug monitor
    nullptr,                             // reserved
    Default_Handler,                     // PendSV
    SysTick_Handler,
    // external interrupts 0–31: the MPS2 UARTs, timers, … — not enabled here
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler,
};

extern "C" __attribute__((naked)) void Reset_Handler() {
  // Naked: no prologue touches the stack before it is painted. The MSP is the
  // vector table's __msp_top; paint the process stack and the main stack
  // (below a small margin for the C++ part below), then continue in C++.
  asm volatile(
      "ldr r0, =__psp_bottom\n"
      "ldr r1, =__msp_top\n"
      "sub r1, r1, #64\n"
      "ldr r2, =0xC0FFEE11\n"
      "1: cmp r0, r1\n"
      "bhs 2f\n"
      "str r2, [r0], #4\n"
      "b 1b\n"
      "2: b pkm_fw_start\n");
}

extern "C" [[noreturn]] void pkm_fw_start() {
  // .data from its load address in CODE, .bss zeroed.
  for (std::uint32_t *src = __data_load, *dst = __data_start; dst < __data_end;) *dst++ = *src++;
  for (std::uint32_t* dst = __bss_start; dst < __bss_end;) *dst++ = 0;
  // FPU: CP10 and CP11 full access, then barriers before any FP instruction.
  fw::scb_cpacr() = fw::scb_cpacr() | (0xFu << 20);
  asm volatile("dsb\n isb" ::: "memory");
  // Trap an integer divide by zero as a UsageFault (CCR.DIV_0_TRP). Unaligned
  // accesses stay allowed: GCC emits them for Armv7-M (-munaligned-access).
  fw::scb_ccr() = fw::scb_ccr() | (1u << 4);
  // Static constructors.
  for (InitFunction* f = __init_array_start; f < __init_array_end; ++f) (*f)();
  // Thread mode on the process stack: the handlers (the controller tick) keep
  // the main stack to themselves, so each high-water mark is one context's.
  asm volatile(
      "msr psp, %0\n"
      "mrs r0, control\n"
      "orr r0, r0, #2\n"
      "msr control, r0\n"
      "isb\n" ::"r"(__psp_top)
      : "r0", "memory");
  fw::semihost_exit(main());
}

namespace fw {

std::uint32_t stack_high_water_bytes(const std::uint32_t* bottom, const std::uint32_t* top) {
  const std::uint32_t* p = bottom;
  while (p < top && *p == kStackPaint) ++p;
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(top) - reinterpret_cast<std::uintptr_t>(p));
}

StackUse measure_stacks() {
  auto size = [](const std::uint32_t* b, const std::uint32_t* t) {
    return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(t) - reinterpret_cast<std::uintptr_t>(b));
  };
  return {stack_high_water_bytes(__msp_bottom, __msp_top), size(__msp_bottom, __msp_top),
          stack_high_water_bytes(__psp_bottom, __psp_top), size(__psp_bottom, __psp_top)};
}

}  // namespace fw
