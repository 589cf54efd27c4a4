/* mps2_an385.ld - the ins image for the QEMU mps2-an385 (Cortex-M3).
 *
 * QEMU hw/arm/mps2.c, AN385: ZBT SSRAM1 at 0x00000000 (4 MiB, where the
 * image is loaded and the vector table is read at reset: the "flash"), ZBT
 * SSRAM2/3 at 0x20000000 (4 MiB, data). The regions below are the budgets
 * (flash of issue 5, RAM of issue 11), not the memories: the link fails
 * when the image outgrows them (tests/board/budgets.sh prints the figures
 * and checks the stack rule).
 *   FLASH   128 KiB  vectors, code, read-only data, .data's load image
 *   RAM      24 KiB  .data, .bss, heap (newlib), stack
 *   BITRAM    8 KiB  initial BIT's test area, besides the RAM budget
 *
 * Symbols initial BIT relies on (the same names as GNU ld's default
 * script on the host): __executable_start, __data_start, _edata,
 * __bss_start, _end. The stack and heap are outside [__data_start, _end),
 * so the march never touches the stack it runs on. */

MEMORY
{
    FLASH  (rx)  : ORIGIN = 0x00000000, LENGTH = 128K
    RAM    (rwx) : ORIGIN = 0x20000000, LENGTH = 24K
    BITRAM (rw)  : ORIGIN = 0x20008000, LENGTH = 8K
}

ENTRY(board_reset_isr)

/* The stack: the worst case that tests/board/stack_usage.py computes from
 * the code (every phase of main with the interrupts that can preempt it,
 * nested; 4204 bytes), rounded up to 64; board_perf fails if it ever
 * exceeds this. The measured use is about 2.8 KiB at start-up (the
 * parameter file on the stack) and 1.5-1.9 KiB in a run (board_perf). The heap: newlib's floating-point formatting only, 628
 * bytes at most for the values the firmware prints (docs/board.md). */
STACK_SIZE = 4224;
HEAP_SIZE = 768;

SECTIONS
{
    .text :
    {
        __executable_start = .;
        KEEP(*(.vectors))
        *(.text .text.*)
        *(.rodata .rodata.*)
        . = ALIGN(4);
    } > FLASH

    .init_array : ALIGN(4)
    {
        __init_array_start = .;
        KEEP(*(SORT(.init_array.*)))
        KEEP(*(.init_array))
        __init_array_end = .;
    } > FLASH

    .ARM.exidx :
    {
        *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    } > FLASH
    __etext = .;

    .data : ALIGN(4)
    {
        __data_start = .;
        *(.data .data.*)
        . = ALIGN(4);
        _edata = .;
    } > RAM AT > FLASH
    __data_load = LOADADDR(.data);

    /* initial BIT's test area (bit/bit.c: bit_test_area), before .bss so
     * that this pattern takes it */
    .bit_test_area (NOLOAD) : ALIGN(4)
    {
        *(.bss.bit_test_area)
    } > BITRAM

    .bss (NOLOAD) : ALIGN(4)
    {
        __bss_start = .;
        *(.bss .bss.* COMMON)
        . = ALIGN(4);
        _end = .;
    } > RAM

    .heap (NOLOAD) : ALIGN(8)
    {
        __heap_start = .;
        . += HEAP_SIZE;
        __heap_end = .;
    } > RAM

    .stack (NOLOAD) : ALIGN(8)
    {
        __stack_limit = .;
        . += STACK_SIZE;
        . = ALIGN(8);
        __stack_top = .;
    } > RAM

    .ARM.attributes 0 : { *(.ARM.attributes) }
}
