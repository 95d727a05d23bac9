/*
 * stm32f205rf.ld - STM32F205RF: 768 KB flash at 0x08000000, 128 KB SRAM at 0x20000000
 * (SRAM1 112 KB + SRAM2 16 KB, contiguous).
 *
 * Layout: vectors, code and constants in flash; in RAM a fixed main stack (MSP, shared
 * with interrupts) at the bottom, then .data (copied from flash) and .bss. Nothing is allocated at run
 * time (no heap section), so `arm-none-eabi-size` of the image is the whole RAM use,
 * stack included. The stack size is a link-time symbol so the footprint check and the
 * high-water report read the same number.
 */
ENTRY(stm32_reset_handler)

OA_STACK_SIZE = DEFINED(OA_STACK_SIZE) ? OA_STACK_SIZE : 2048;

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 768K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}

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
    . = ALIGN(4);
  } > FLASH

  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

  /* The stack first, at the bottom of RAM: an overflow runs off 0x20000000 and faults
   * instead of silently overwriting .bss. */
  .stack (NOLOAD) : ALIGN(8)
  {
    _sstack = .;
    . = . + OA_STACK_SIZE;
    . = ALIGN(8);
    _estack = .;
  } > RAM

  _sidata = LOADADDR(.data);
  .data : ALIGN(4)
  {
    _sdata = .;
    *(.data .data.*)
    . = ALIGN(4);
    _edata = .;
  } > RAM AT > FLASH

  .bss (NOLOAD) : ALIGN(4)
  {
    _sbss = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(4);
    _ebss = .;
  } > RAM

  /DISCARD/ : { *(.ARM.attributes) *(.comment) *(.note*) }
}
