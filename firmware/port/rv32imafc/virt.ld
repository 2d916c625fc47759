/*
 * Memory of QEMU 7.2's RISC-V virt machine (qemu-system-riscv32 -M virt -bios none): its
 * DRAM at 0x80000000, the first 4 MiB standing for flash (code, read-only data, the load
 * image of .data), the next 4 MiB for RAM. On a real part put FLASH and RAM at its
 * addresses and sizes; nothing else changes.
 */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x80000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x80400000, LENGTH = 4M
}

/* Room the stack must keep below the top of RAM (checked at link time). */
__stack_size = 0x10000;

INCLUDE sections.ld
