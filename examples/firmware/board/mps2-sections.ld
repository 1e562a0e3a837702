/* Sections of the pkmcore firmware images (examples/firmware/), shared by the
 * board scripts mps2-an500.ld and mps2-an386.ld, which define CODE and RAM.
 *
 * Two stacks, each painted at reset and measured at the end (src/startup.cpp):
 * the main stack (MSP) of the handlers — the 1 kHz SysTick interrupt that runs
 * the controller step — and the process stack (PSP) of thread mode, where
 * the plant model runs. No heap: there is no heap section and no _sbrk; the
 * allocator symbols trap (src/no_heap.cpp). */
ENTRY(Reset_Handler)

MSP_STACK_SIZE = DEFINED(MSP_STACK_SIZE) ? MSP_STACK_SIZE : 16K;
PSP_STACK_SIZE = DEFINED(PSP_STACK_SIZE) ? PSP_STACK_SIZE : 32K;

SECTIONS
{
  .text :
  {
    KEEP(*(.isr_vector))
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
    . = ALIGN(4);
  } > CODE

  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > CODE

  __data_load = LOADADDR(.data);
  .data : ALIGN(8)
  {
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(8);
    __data_end = .;
  } > RAM AT > CODE

  .bss (NOLOAD) : ALIGN(8)
  {
    __bss_start = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(8);
    __bss_end = .;
  } > RAM

  .stacks (NOLOAD) : ALIGN(8)
  {
    __psp_bottom = .;
    . += PSP_STACK_SIZE;
    __psp_top = .;
    __msp_bottom = .;
    . += MSP_STACK_SIZE;
    __msp_top = .;
  } > RAM

  /DISCARD/ : { *(.ARM.attributes.discard) }
}
