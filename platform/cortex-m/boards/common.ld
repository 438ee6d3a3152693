/*
 * Sections of every image, included by the board scripts after they define the memory
 * regions FLASH (code, read-only data, .data's load image) and RAM (.data, .bss, stack).
 * No heap: nothing here allocates, and with no heap symbols a link that pulls malloc in
 * fails to resolve _sbrk's "end".
 */
ENTRY(Reset_Handler)
STACK_SIZE = DEFINED(STACK_SIZE) ? STACK_SIZE : 0x2000;

SECTIONS
{
    .isr_vector : ALIGN(512) { KEEP(*(.isr_vector)) } > FLASH
    .text : { *(.text .text.*) *(.glue_7 .glue_7t .vfp11_veneer .v4_bx) } > FLASH
    .rodata : ALIGN(4) { *(.rodata .rodata.*) } > FLASH
    .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
    .ARM.exidx : { __exidx_start = .; *(.ARM.exidx* .gnu.linkonce.armexidx.*) __exidx_end = .; } > FLASH

    .data : ALIGN(4)
    {
        _sdata = .;
        *(.data .data.*)
        . = ALIGN(4);
        _edata = .;
    } > RAM AT > FLASH
    _sidata = LOADADDR(.data);

    .bss (NOLOAD) : ALIGN(4)
    {
        _sbss = .;
        *(.bss .bss.* COMMON)
        . = ALIGN(4);
        _ebss = .;
    } > RAM

    .stack (NOLOAD) : ALIGN(8)
    {
        . = . + STACK_SIZE;
        _estack = .;
    } > RAM

    /DISCARD/ : { *(.init) *(.fini) }
    .ARM.attributes 0 : { *(.ARM.attributes) }
}
