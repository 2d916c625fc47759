/*
 * Memory of QEMU 7.2's mps3-an547: Arm MPS3 AN547 (SSE-300), code in the ITCM's Secure alias, data in the DTCM's, SysTick at 32 MHz.
 * On a real part put FLASH and RAM at its addresses and sizes; nothing else changes.
 */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x10000000, LENGTH = 512K
  RAM   (rwx) : ORIGIN = 0x30000000, LENGTH = 512K
}

/* Room the stack must keep below the top of RAM (checked at link time). */
__stack_size = 0x10000;

INCLUDE sections.ld
