/*
 * Memory of QEMU 7.2's mps2-an505: Arm MPS2 AN505 (SSE-200), code in SSRAM1's Secure alias, data in SSRAM2's, SysTick at 20 MHz.
 * On a real part put FLASH and RAM at its addresses and sizes; nothing else changes.
 */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x10000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x38000000, LENGTH = 2M
}

/* Room the stack must keep below the top of RAM (checked at link time). */
__stack_size = 0x10000;

INCLUDE sections.ld
