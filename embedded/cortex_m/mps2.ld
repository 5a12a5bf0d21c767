/* The emulated MPS2 boards (QEMU's mps2-an500, Cortex-M7, and mps2-an386, Cortex-M4F): code in
 * the 4 MiB SSRAM at 0x0, data in the SSRAM at 0x20000000. The vector table is at 0x0, where
 * the core reads its initial stack pointer and reset handler. */
ENTRY(Reset_Handler)

MEMORY
{
  CODE (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  DATA (rwx) : ORIGIN = 0x20000000, LENGTH = 2M
}

STACK_BYTES = 16K;

SECTIONS
{
  .vectors : { KEEP(*(.vectors)) } > CODE
  .text : { *(.text .text.*) *(.rodata .rodata.*) . = ALIGN(8); } > CODE
  .ARM.exidx : { *(.ARM.exidx*) } > CODE
  /* Static constructors would need running: the controller has none, and startup.c runs none. */
  .init_array : { KEEP(*(.init_array*)) KEEP(*(.preinit_array*)) } > CODE
  ASSERT(SIZEOF(.init_array) == 0, "a static constructor: startup.c does not run them")
  .data : { . = ALIGN(8); _sdata = .; *(.data .data.*) . = ALIGN(8); _edata = .; } > DATA AT > CODE
  _sidata = LOADADDR(.data);
  .bss (NOLOAD) : { . = ALIGN(8); _sbss = .; *(.bss .bss.* COMMON) . = ALIGN(8); _ebss = .; } > DATA
  .stack (NOLOAD) : { . = ALIGN(8); _sstack = .; . = . + STACK_BYTES; _estack = .; } > DATA
  end = .;
}
