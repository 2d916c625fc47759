/*
 * Sections of every Cortex-M target (INCLUDEd by port/<target>/<machine>.ld, which defines
 * the MEMORY regions FLASH and RAM and __stack_size): vector table and code in FLASH,
 * .data (loaded from FLASH) and .bss in RAM, the stack growing down from the top of RAM.
 */
ENTRY(Reset_Handler)

/* The stack grows down from the top of RAM; the heap (semihosting harness only)
   grows up from the end of .bss. */
__stack_top = ORIGIN(RAM) + LENGTH(RAM);

SECTIONS
{
  .isr_vector : ALIGN(4)
  {
    KEEP(*(.isr_vector))
  } > FLASH

  .text : ALIGN(4)
  {
    *(.text .text.*)
    *(.rodata .rodata.*)
    KEEP(*(.init))
    KEEP(*(.fini))
    . = ALIGN(4);
  } > FLASH

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx : { __exidx_start = .; *(.ARM.exidx* .gnu.linkonce.armexidx.*) __exidx_end = .; } > FLASH

  .preinit_array : { PROVIDE_HIDDEN(__preinit_array_start = .); KEEP(*(.preinit_array)) PROVIDE_HIDDEN(__preinit_array_end = .); } > FLASH
  .init_array : { PROVIDE_HIDDEN(__init_array_start = .); KEEP(*(SORT(.init_array.*))) KEEP(*(.init_array)) PROVIDE_HIDDEN(__init_array_end = .); } > FLASH
  .fini_array : { PROVIDE_HIDDEN(__fini_array_start = .); KEEP(*(SORT(.fini_array.*))) KEEP(*(.fini_array)) PROVIDE_HIDDEN(__fini_array_end = .); } > FLASH

  __data_load = LOADADDR(.data);
  .data : ALIGN(4)
  {
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > FLASH

  .bss (NOLOAD) : ALIGN(4)
  {
    __bss_start = .;
    __bss_start__ = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(4);
    __bss_end = .;
    __bss_end__ = .;
  } > RAM

  /* newlib's sbrk (librdimon) starts the heap here. */
  end = .;
  PROVIDE(_end = .);

  ASSERT(end <= __stack_top - __stack_size, "RAM overflow: .data + .bss leave less than __stack_size of stack")

  /DISCARD/ : { *(.ARM.attributes) }
}
