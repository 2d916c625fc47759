/*
 * Memory of QEMU 7.2's microbit: the nRF51822 of the BBC micro:bit, 256 KiB flash, 16 KiB RAM, SysTick at 16 MHz.
 * On a real part put FLASH and RAM at its addresses and sizes; nothing else changes.
 */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 256K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 16K
}

/* Room the stack must keep below the top of RAM (checked at link time). */
__stack_size = 0x2000;

INCLUDE sections.ld
