/* QEMU mps2-an386 (Cortex-M4F), sized like the paper's Pixracer (STM32F427: 2 MB flash, 256 KB
 * RAM). Code and constants in the ZBT SSRAM1 at 0 (QEMU loads the ELF there: our "flash"), data,
 * bss and the stack in SSRAM2/3. There is deliberately no heap section and no _sbrk: anything that
 * pulls in malloc (newlib's strtof, printf's float formatting, operator new) fails to link. */
ENTRY(Reset_Handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 2048K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 256K
}

__stack_size = 32K;

SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > FLASH
  .text :
  {
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH
  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH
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
    *(.bss .bss.* COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > RAM
  .stack (NOLOAD) : ALIGN(8)
  {
    __stack_limit = .;
    . += __stack_size;
    __stack_top = .;
  } > RAM
  /DISCARD/ : { *(.ARM.attributes) }
}
