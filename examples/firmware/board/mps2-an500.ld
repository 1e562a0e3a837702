/* QEMU mps2-an500 (Cortex-M7), memory map of QEMU 7.2 (hw/arm/mps2.c, `info mtree`):
 *   0x00000000  ZBT SSRAM1, 4 MiB (aliased at 0x00400000)   code, vector table at 0 (VTOR reset value)
 *   0x20000000  ZBT SSRAM2/3, 4 MiB (aliased at 0x20400000) data, bss, stacks
 *   0x60000000  PSRAM, 16 MiB                                unused here
 * On the real AN500 board the same SSRAMs hold the image the MCC loads. */
MEMORY
{
  CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM  (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
INCLUDE mps2-sections.ld
