/* Linker script of the bare-metal FDI images: QEMU's mps2-an386 (Cortex-M4F on an MPS2 board),
 * whose code memory (4 MB SSRAM at 0x00000000) plays the role of the flash and whose data memory
 * (4 MB at 0x20000000) the RAM. The footprint the issue bounds is measured on the sections, not on
 * these sizes (firmware/check_image.cmake). The stack is a fixed region at the top of the used RAM,
 * ANFIS_FW_STACK_SIZE bytes; startup.S paints it so the images can report the stack they used. */
ENTRY(Reset_Handler)

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

ANFIS_FW_STACK_SIZE = DEFINED(ANFIS_FW_STACK_SIZE) ? ANFIS_FW_STACK_SIZE : 16K;
ANFIS_FW_STACK_PAINT = 0x5AFE57AC;

SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > FLASH

  .text :
  {
    *(.text .text.*)
    *(.glue_7) *(.glue_7t) *(.vfp11_veneer) *(.v4_bx)
  } > FLASH

  .rodata : { . = ALIGN(4); *(.rodata .rodata.*) . = ALIGN(4); } > FLASH

  /* Unwind index (only cantunwind entries without exceptions); kept so the linker is not asked to
   * guess, checked by check_image.cmake for a personality routine. */
  .ARM.exidx : { __exidx_start = .; *(.ARM.exidx* .gnu.linkonce.armexidx.*) __exidx_end = .; } > FLASH

  .init_array :
  {
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH

  .data :
  {
    . = ALIGN(4);
    _sdata = .;
    *(.data .data.*)
    . = ALIGN(4);
    _edata = .;
  } > RAM AT > FLASH
  _sidata = LOADADDR(.data);

  .bss (NOLOAD) :
  {
    . = ALIGN(4);
    _sbss = .;
    *(.bss .bss.*)
    *(COMMON)
    . = ALIGN(4);
    _ebss = .;
  } > RAM

  .stack (NOLOAD) :
  {
    . = ALIGN(8);
    _sstack = .;
    . = . + ANFIS_FW_STACK_SIZE;
    . = ALIGN(8);
    _estack = .;
  } > RAM

  /* Nothing runs destructors on a bare-metal target; no exception tables are wanted. */
  /DISCARD/ : { *(.fini_array*) *(.ARM.extab*) *(.eh_frame*) }
}
