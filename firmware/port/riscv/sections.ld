/*
 * Sections of every RISC-V target (INCLUDEd by port/<target>/<machine>.ld, which defines
 * the MEMORY regions FLASH and RAM and __stack_size): the startup code first, code and
 * read-only data in FLASH, .data (loaded from FLASH) and .bss in RAM, the stack growing
 * down from the top of RAM.
 */
ENTRY(_start)

__stack_top = ORIGIN(RAM) + LENGTH(RAM);

SECTIONS
{
  .text : ALIGN(4)
  {
    KEEP(*(.text.init))
    *(.text .text.*)
    *(.rodata .rodata.* .srodata .srodata.*)
    . = ALIGN(4);
  } > FLASH

  __data_load = LOADADDR(.data);
  .data : ALIGN(4)
  {
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(8);
    __global_pointer$ = . + 0x800;
    *(.sdata .sdata.*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > FLASH

  .bss (NOLOAD) : ALIGN(4)
  {
    __bss_start = .;
    *(.sbss .sbss.*)
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > RAM

  /* picolibc's malloc (unused by the harness' stdio) takes the heap from here. */
  __heap_start = .;
  __heap_end = __stack_top - __stack_size;

  ASSERT(__bss_end <= __stack_top - __stack_size, "RAM overflow: .data + .bss leave less than __stack_size of stack")
}
