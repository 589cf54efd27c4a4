/* startup_board.c - reset and exceptions of the mps2-an385, in C: the vector
 * table, .data copy, .bss zero, stack painting, main(), and the fault
 * handlers that report on UART0 and exit QEMU with a status. */
#include <stdint.h>
#include <string.h>

#include "board.h"

/* linker/mps2_an385.ld */
extern uint32_t __data_load[], __data_start[], _edata[], __bss_start[], _end[];
extern uint32_t __stack_limit[], __stack_top[];
extern void (*const __init_array_start[])(void), (*const __init_array_end[])(void);

int main(void);

#define STACK_PAINT 0x5a5aa5a5u
#define EXIT_FAULT 5

typedef void (*board_vector_t)(void);

/* The initial stack pointer, then the 15 system exceptions and the 32
 * interrupts of the AN385 NVIC (QEMU: num-irq 32). */
typedef struct {
    const void *initial_sp;
    board_vector_t vector[15 + 32];
} board_vector_table_t;

__attribute__((section(".vectors"), used)) const board_vector_table_t board_vectors = {
    .initial_sp = __stack_top,
    .vector = {
        board_reset_isr,        /* 1 reset */
        board_nmi_isr,          /* 2 NMI */
        board_hardfault_isr,    /* 3 HardFault (MemManage, BusFault, UsageFault escalate) */
        board_hardfault_isr,    /* 4 MemManage */
        board_hardfault_isr,    /* 5 BusFault */
        board_hardfault_isr,    /* 6 UsageFault */
        0, 0, 0, 0,             /* 7-10 reserved */
        board_unexpected_isr,   /* 11 SVCall */
        board_unexpected_isr,   /* 12 DebugMonitor */
        0,                      /* 13 reserved */
        board_unexpected_isr,   /* 14 PendSV */
        board_systick_isr,      /* 15 SysTick: the minor frame */
        /* IRQ 0.. */
        board_uart0_rx_isr,     /* 0 UART0 RX: console input */
        board_unexpected_isr,   /* 1 UART0 TX (polled) */
        board_uart1_rx_isr,     /* 2 UART1 RX: the link handler */
        board_uart1_tx_isr,     /* 3 UART1 TX: link transmit queue */
        board_unexpected_isr, board_unexpected_isr, board_unexpected_isr,
        board_unexpected_isr, board_unexpected_isr, board_unexpected_isr,
        board_unexpected_isr, board_unexpected_isr, board_unexpected_isr,
        board_unexpected_isr, board_unexpected_isr, board_unexpected_isr,
        board_unexpected_isr, board_unexpected_isr, board_unexpected_isr,
        board_unexpected_isr, board_unexpected_isr, board_unexpected_isr,
        board_unexpected_isr, board_unexpected_isr, board_unexpected_isr,
        board_unexpected_isr, board_unexpected_isr, board_unexpected_isr,
        board_unexpected_isr, board_unexpected_isr, board_unexpected_isr,
        board_unexpected_isr,
    },
};

/* Paint the stack below the current frame (64 bytes below the stack
 * pointer, for this function's own frame). */
static void paint_stack(void)
{
    uintptr_t sp;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    for (volatile uint32_t *p = __stack_limit; (uintptr_t)p < sp - 64u; p++) {
        *p = STACK_PAINT;
    }
}

void board_reset_isr(void)
{
    /* the C environment: initialized data from its load image, zeroed bss */
    const uint32_t *src = __data_load;
    for (uint32_t *p = __data_start; p < _edata; p++) {
        *p = *src++;
    }
    for (uint32_t *p = __bss_start; p < _end; p++) {
        *p = 0;
    }
    /* paint the stack below the current frame, to measure its use */
    paint_stack();
    /* trap integer division by zero instead of returning 0 (hardware;
     * QEMU 7.2 does not model the trap) */
    SCB_CCR |= 1u << 4;
    /* constructors, if any library has some */
    for (void (*const *f)(void) = __init_array_start; f < __init_array_end; f++) {
        (*f)();
    }
    board_exit(main());
}

size_t board_stack_size(void)
{
    return (size_t)((uintptr_t)__stack_top - (uintptr_t)__stack_limit);
}

size_t board_stack_used(void)
{
    const uint32_t *p = __stack_limit;
    while (p < __stack_top && *p == STACK_PAINT) {
        p++;
    }
    return (size_t)((uintptr_t)__stack_top - (uintptr_t)p);
}

size_t board_stack_restart(void)
{
    size_t used = board_stack_used();
    uint32_t primask;
    __asm__ volatile("mrs %0, primask" : "=r"(primask));
    __asm__ volatile("cpsid i" ::: "memory");
    paint_stack();
    if ((primask & 1u) == 0u) {
        __asm__ volatile("cpsie i" ::: "memory");
    }
    return used;
}

/* ---- faults: report on UART0 (polled, no stdio) and exit ---- */

static void report_word(const char *name, uint32_t v)
{
    board_con_puts(name);
    board_con_hex32(v);
}

__attribute__((noreturn)) static void fault_exit(const char *what, const uint32_t *frame)
{
    __asm__ volatile("cpsid i" ::: "memory");
    board_con_puts("\n*** ");
    board_con_puts(what);
    report_word(": vector ", SCB_ICSR & SCB_ICSR_VECTACTIVE);
    report_word(" CFSR ", SCB_CFSR);
    report_word(" HFSR ", SCB_HFSR);
    report_word(" MMFAR ", SCB_MMFAR);
    report_word(" BFAR ", SCB_BFAR);
    if (frame != NULL) {
        /* the exception frame: r0 r1 r2 r3 r12 lr pc xpsr */
        report_word("\n*** pc ", frame[6]);
        report_word(" lr ", frame[5]);
        report_word(" xpsr ", frame[7]);
        report_word(" sp ", (uint32_t)(uintptr_t)(frame + 8));
        report_word(" r0 ", frame[0]);
        report_word(" r1 ", frame[1]);
        report_word(" r2 ", frame[2]);
        report_word(" r3 ", frame[3]);
        report_word(" r12 ", frame[4]);
    } else {
        board_con_puts("\n*** exception frame not found");
    }
    board_con_puts("\n*** the board stops (exit status 5)\n");
    board_exit(EXIT_FAULT);
}

/* The hardware stacked r0-r3, r12, lr, pc, xpsr on the main stack before
 * this handler's prologue pushed its own registers, the EXC_RETURN value of
 * lr last (highest): the frame is just above the first EXC_RETURN found. In
 * C, without a naked assembler stub. */
static const uint32_t *find_exception_frame(void)
{
    const uint32_t *sp;
    __asm__ volatile("mrs %0, msp" : "=r"(sp));
    for (unsigned i = 0; i < 32u && sp + i + 8u < __stack_top; i++) {
        uint32_t v = sp[i];
        if (v == 0xfffffff1u || v == 0xfffffff9u) {
            return sp + i + 1u;
        }
        if (v == 0xfffffffdu) {
            const uint32_t *psp;
            __asm__ volatile("mrs %0, psp" : "=r"(psp));
            return psp;
        }
    }
    return NULL;
}

void board_hardfault_isr(void)
{
    fault_exit("HardFault", find_exception_frame());
}

void board_nmi_isr(void)
{
    fault_exit("NMI", find_exception_frame());
}

void board_unexpected_isr(void)
{
    fault_exit("unexpected exception", find_exception_frame());
}

/* ---- NVIC ---- */

void board_irq_enable(unsigned irq, uint8_t prio)
{
    NVIC_IPR_BYTE(irq) = prio;
    NVIC_ISER0 = 1u << irq;
}

void board_irq_disable(unsigned irq)
{
    NVIC_ICER0 = 1u << irq;
}

void board_wait_for_interrupt(void)
{
    /* Console input arriving from here on stays pending under PRIMASK and
     * ends the WFI at once (it runs after cpsie). Anything a frame posted
     * after the caller last looked waits at most for the next frame's
     * interrupt, 2.56 ms. */
    __asm__ volatile("cpsid i" ::: "memory");
    if (!board_console_rx_pending()) {
        __asm__ volatile("dsb\n\twfi" ::: "memory");
    }
    __asm__ volatile("cpsie i" ::: "memory");
}
