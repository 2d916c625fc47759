/*
 * Memory of QEMU 7.2's mps2-an385: Arm MPS2 AN385, code in SSRAM1, data in SSRAM2/3, SysTick at 25 MHz.
 * On a real part put FLASH and RAM at its addresses and sizes; nothing else changes.
 */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

/* Room the stack must keep below the top of RAM (checked at link time). */
__stack_size = 0x10000;

INCLUDE sections.ld
