/* board.h - the QEMU mps2-an385 board (Cortex-M3, 25 MHz), private to
 * drivers/board: registers, the CMSDK UARTs, semihosting, the console.
 * Addresses and interrupt numbers are QEMU's hw/arm/mps2.c (AN385):
 *   UART0 0x40004000 RX IRQ 0, TX IRQ 1   operator console
 *   UART1 0x40005000 RX IRQ 2, TX IRQ 3   parallel-interface word frames
 *   SysTick on the 25 MHz CPU clock       minor frame (2.56 ms = 64000 cycles)
 * Priorities (lower value = more urgent): UART1 0x40 (the link handler
 * preempts the frame), UART0 0x80, SysTick 0xc0 (the frame); the main
 * loop is the background. Critical sections (port_crit) set PRIMASK. */
#ifndef BOARD_H
#define BOARD_H

#include <stdarg.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "bit.h"
#include "dx.h"

#define BOARD_CPU_HZ 25000000u
/* 2.56 ms of cycles, a plain constant so that it widens without a cast */
#define BOARD_FRAME_CYCLES 64000u
_Static_assert(BOARD_FRAME_CYCLES == BOARD_CPU_HZ / 1000000u * 2560u, "BOARD_FRAME_CYCLES: 2.56 ms");

#define BOARD_REG(addr) (*(volatile uint32_t *)(uintptr_t)(addr))

/* System control space */
#define SYST_CSR BOARD_REG(0xe000e010u)
#define SYST_RVR BOARD_REG(0xe000e014u)
#define SYST_CVR BOARD_REG(0xe000e018u)
#define SYST_CSR_ENABLE 0x1u
#define SYST_CSR_TICKINT 0x2u
#define SYST_CSR_CLKSOURCE 0x4u     /* processor clock */
#define SCB_ICSR BOARD_REG(0xe000ed04u)
#define SCB_ICSR_PENDSTSET 0x04000000u   /* bit 26 */
#define SCB_ICSR_VECTACTIVE 0x1ffu
#define SCB_SHPR3 BOARD_REG(0xe000ed20u)
#define SCB_CCR BOARD_REG(0xe000ed14u)
#define SCB_CFSR BOARD_REG(0xe000ed28u)
#define SCB_HFSR BOARD_REG(0xe000ed2cu)
#define SCB_MMFAR BOARD_REG(0xe000ed34u)
#define SCB_BFAR BOARD_REG(0xe000ed38u)
#define NVIC_ISER0 BOARD_REG(0xe000e100u)
#define NVIC_ICER0 BOARD_REG(0xe000e180u)
#define NVIC_IPR_BYTE(irq) (*(volatile uint8_t *)(uintptr_t)(0xe000e400u + (irq)))

/* CMSDK APB UART */
#define UART0_BASE 0x40004000u
#define UART1_BASE 0x40005000u
#define UART_DATA(b) BOARD_REG((b) + 0x00u)
#define UART_STATE(b) BOARD_REG((b) + 0x04u)
#define UART_CTRL(b) BOARD_REG((b) + 0x08u)
#define UART_INT(b) BOARD_REG((b) + 0x0cu)      /* INTSTATUS read, INTCLEAR write */
#define UART_BAUDDIV(b) BOARD_REG((b) + 0x10u)
#define UART_STATE_TXFULL 0x1u
#define UART_STATE_RXFULL 0x2u
#define UART_STATE_TXOVR 0x4u
#define UART_STATE_RXOVR 0x8u
#define UART_CTRL_TXEN 0x1u
#define UART_CTRL_RXEN 0x2u
#define UART_CTRL_TXIE 0x4u
#define UART_CTRL_RXIE 0x8u
#define UART_INT_TX 0x1u
#define UART_INT_RX 0x2u
#define UART_BAUDDIV_115200 (BOARD_CPU_HZ / 115200u)   /* 217 (QEMU needs >= 16) */

enum {
    BOARD_IRQ_UART0_RX = 0,
    BOARD_IRQ_UART0_TX = 1,
    BOARD_IRQ_UART1_RX = 2,
    BOARD_IRQ_UART1_TX = 3,
};
#define BOARD_PRIO_LINK 0x40u
#define BOARD_PRIO_CONSOLE 0x80u
#define BOARD_PRIO_FRAME 0xc0u

/* The handlers of the vector table (startup_board.c). */
void board_reset_isr(void);
void board_nmi_isr(void);
void board_hardfault_isr(void);
void board_unexpected_isr(void);
void board_systick_isr(void);        /* timer_board.c: the frame */
void board_uart0_rx_isr(void);       /* console_board.c */
void board_uart1_rx_isr(void);       /* link_board.c: the link handler */
void board_uart1_tx_isr(void);       /* link_board.c */

/* report_board.c: initial BIT's report (bit.h), a line per failed test
 * with what it saw, and the totals. */
void board_print_bit_report(const bit_report_t *r);
/* timer_board.c: true from port_timer_start until the last frame ran */
bool board_frames_running(void);
void board_irq_enable(unsigned irq, uint8_t prio);
void board_irq_disable(unsigned irq);
/* Idle until an interrupt, race free: call with nothing to do. */
void board_wait_for_interrupt(void);

/* ---- semihosting (QEMU -semihosting-config enable=on,target=native) ---- */
/* Exit QEMU with this status (SYS_EXIT_EXTENDED). Never returns. */
__attribute__((noreturn)) void board_exit(int status);
/* The command line (QEMU: the image name, then -append's text); "" when
 * there is none. Returns 0 or a negative errno. */
int board_cmdline(char *buf, size_t len);
/* Read a host file whole (SYS_OPEN/SYS_FLEN/SYS_READ). Returns bytes read
 * or a negative errno. */
long board_host_read_file(const char *path, char *buf, size_t len);
/* Host files for writing (SYS_OPEN "wb", SYS_WRITE, SYS_CLOSE): a handle
 * (>= 0) or a negative errno (the host's, SYS_ERRNO); write writes all of
 * buf or fails with -EIO (QEMU keeps no errno for a failed write). */
int board_host_create(const char *path);
int board_host_write(int fd, const void *buf, size_t len);
int board_host_close(int fd);

/* ---- DX files on the host (dx_board.c) ---- */
const dx_sink_t *board_dx_sink(void);
/* dir: where DX ON creates its files ("" or NULL: QEMU's working
 * directory); at most 95 characters. Returns 0 or -ENAMETOOLONG. */
int board_dx_set_dir(const char *dir);
const char *board_dx_dir(void);

/* ---- the console on UART0 (port_console.h: port_con_lines) ---- */
void board_console_init(void);
/* Polled output, "\n" sent as "\r\n"; from the background (or a fault). */
void board_con_write(const char *s, size_t n);
void board_con_puts(const char *s);
__attribute__((format(printf, 1, 2))) void board_con_printf(const char *fmt, ...);
/* Raw, without stdio, for fault handlers. */
void board_con_hex32(uint32_t v);
/* Typed characters wait to be read (port_con_lines()->getkey). */
bool board_console_rx_pending(void);
uint32_t board_console_rx_dropped(void);

/* ---- a stopwatch: CMSDK APB timer 0 (0x40000000) free running at 25 MHz,
 * no interrupt; times what runs before SysTick does (initial BIT) ---- */
void board_stopwatch_start(void);
uint32_t board_stopwatch_cycles(void);   /* since start; wraps after 171 s */

/* ---- the frame timer's time base ---- */
/* Start SysTick (interrupts on): call after initial BIT. */
void board_timebase_start(void);

/* ---- newlib's heap (syscalls_board.c) ---- */
size_t board_heap_used(void);
size_t board_heap_size(void);
/* Deepest stack use so far (the stack is painted at reset). */
size_t board_stack_used(void);
size_t board_stack_size(void);
/* The deepest use so far, then the stack below the current frame painted
 * again (interrupts masked meanwhile), so that board_stack_used() measures
 * from here on: start-up and run apart. */
size_t board_stack_restart(void);

#endif
