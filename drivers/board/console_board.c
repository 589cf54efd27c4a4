/* console_board.c - the operator console on UART0, line mode: typed
 * characters come in by the RX interrupt into a bounded queue; the
 * background echoes them, edits the line (backspace), and hands each
 * finished line to the frame with ins_submit_line(). Output is polled from
 * the background (the frame and the link handler never print). */
#include <stdio.h>
#include <string.h>

#include "board.h"
#include "ins.h"
#include "ring.h"

#define RX_QUEUE 256u
#define LINE_MAX 127u

static uint8_t s_rx_store[RX_QUEUE];
static ring_t s_rx;
static char s_line[LINE_MAX + 1];
static size_t s_line_n;
static bool s_line_overflow;

void board_console_init(void)
{
    (void)ring_init(&s_rx, s_rx_store, 1, RX_QUEUE);
    UART_BAUDDIV(UART0_BASE) = UART_BAUDDIV_115200;
    UART_CTRL(UART0_BASE) = UART_CTRL_TXEN | UART_CTRL_RXEN | UART_CTRL_RXIE;
    board_irq_enable(BOARD_IRQ_UART0_RX, BOARD_PRIO_CONSOLE);
}

void board_uart0_rx_isr(void)
{
    UART_INT(UART0_BASE) = UART_INT_RX;
    while (UART_STATE(UART0_BASE) & UART_STATE_RXFULL) {
        uint8_t c = (uint8_t)UART_DATA(UART0_BASE);
        (void)ring_push(&s_rx, &c);    /* full: counted, the byte is lost */
    }
}

bool board_console_rx_pending(void)
{
    return ring_count(&s_rx) != 0;
}

uint32_t board_console_rx_dropped(void)
{
    return ring_dropped(&s_rx);
}

static void put_raw(char c)
{
    while (UART_STATE(UART0_BASE) & UART_STATE_TXFULL) {
    }
    UART_DATA(UART0_BASE) = (uint8_t)c;
}

void board_con_write(const char *s, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        if (s[i] == '\n') {
            put_raw('\r');
        }
        put_raw(s[i]);
    }
}

void board_con_puts(const char *s)
{
    board_con_write(s, strlen(s));
}

void board_con_printf(const char *fmt, ...)
{
    char buf[320];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    if (n < 0) {
        return;
    }
    board_con_write(buf, (size_t)n < sizeof buf ? (size_t)n : sizeof buf - 1);
}

void board_con_hex32(uint32_t v)
{
    static const char k_hex[] = "0123456789abcdef";
    char s[10] = {'0', 'x'};
    for (int i = 0; i < 8; i++) {
        s[2 + i] = k_hex[(v >> (28 - 4 * i)) & 0xfu];
    }
    board_con_write(s, sizeof s);
}

static void line_done(void)
{
    board_con_write("\n", 1);
    s_line[s_line_n] = '\0';
    if (s_line_overflow) {
        board_con_printf("console: line longer than %u characters ignored\n", LINE_MAX);
    } else if (s_line_n > 0 && ins_submit_line(s_line) != 0) {
        board_con_puts("console: command queue full, line refused\n");
    }
    s_line_n = 0;
    s_line_overflow = false;
}

bool board_console_poll(void)
{
    bool did = false;
    uint8_t c;
    while (ring_pop(&s_rx, &c)) {
        did = true;
        if (c == '\r' || c == '\n') {
            /* CR LF from a terminal is one end of line */
            if (c == '\n' && s_line_n == 0 && !s_line_overflow) {
                continue;
            }
            line_done();
        } else if (c == 0x08 || c == 0x7f) {
            if (s_line_n > 0) {
                s_line_n--;
                board_con_write("\b \b", 3);
            }
        } else if (c >= 0x20 && c < 0x7f) {
            if (s_line_n < LINE_MAX) {
                s_line[s_line_n++] = (char)c;
                board_con_write((const char *)&c, 1);
            } else {
                s_line_overflow = true;
            }
        }
    }
    return did;
}
