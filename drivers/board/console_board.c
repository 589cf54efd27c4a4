/* console_board.c - the operator's terminal on UART0.
 *
 * port_console.h, line mode (port_con_lines): the same console as the
 * host's headless one (src/console/con.c) - typed lines in, alerts, replies,
 * notices and status lines out. Typed characters come in by the RX
 * interrupt into a bounded queue; getkey() takes them in the background
 * and echoes them (the UART is a raw line: nothing else would show what is
 * typed); CR, LF or CR LF end a line, BS/DEL erase, ESC (0x1b) shows the
 * next alert. A UART has no end of input.
 *
 * Output is polled from the background (the frame and the link handler
 * never print); "\n" goes out as CR LF. board_con_* serve what runs
 * before or outside the console (start-up, BIT details, statistics, the
 * fault handler). */
#include <stdio.h>
#include <string.h>

#include "board.h"
#include "port_console.h"
#include "ring.h"

#define RX_QUEUE 256u

static uint8_t s_rx_store[RX_QUEUE];
static ring_t s_rx;
static bool s_last_cr;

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
    while ((UART_STATE(UART0_BASE) & UART_STATE_RXFULL) != 0u) {
        uint8_t c = (uint8_t)UART_DATA(UART0_BASE);
        (void)ring_push(&s_rx, &c);    /* full: counted, the byte is lost */
    }
}

bool board_console_rx_pending(void)
{
    return ring_count(&s_rx) != 0u;
}

uint32_t board_console_rx_dropped(void)
{
    return ring_dropped(&s_rx);
}

static void put_raw(char c)
{
    while ((UART_STATE(UART0_BASE) & UART_STATE_TXFULL) != 0u) {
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
    board_con_write(buf, (size_t)n < sizeof buf ? (size_t)n : sizeof buf - 1u);
}

void board_con_hex32(uint32_t v)
{
    static const char k_hex[] = "0123456789abcdef";
    char s[10] = {'0', 'x', '0', '0', '0', '0', '0', '0', '0', '0'};   /* no NUL: 10 written */
    for (unsigned i = 0u; i < 8u; i++) {
        s[2u + i] = k_hex[(v >> (28u - (4u * i))) & 0xfu];
    }
    board_con_write(s, sizeof s);
}

/* ---- port_console.h ---- */

static int uc_open(void)
{
    s_last_cr = false;
    return 0;
}

static void uc_close(void)
{
}

static int uc_getkey(void)
{
    uint8_t c;
    while (ring_pop(&s_rx, &c)) {
        int key = con_edit_byte_key(&s_last_cr, c);
        if (key == CON_KEY_NONE) {
            continue;
        }
        switch (key) {
        case CON_KEY_ENTER: board_con_write("\n", 1); break;
        case CON_KEY_BACKSPACE: board_con_write("\b \b", 3); break;
        case CON_KEY_ESC: break;
        default: board_con_write((const char *)&c, 1); break;   /* a tab or printable */
        }
        return key;
    }
    return CON_KEY_NONE;
}

static int uc_write_line(const char *line)
{
    board_con_write(line, strlen(line));
    board_con_write("\n", 1);
    return 0;
}

/* UART0 is a terminal: BEL rings it (an alert: 2 s, about four a second) */
static void uc_bell(void)
{
    board_con_write("\a", 1);
}

static const port_con_t k_uart0 = {
    .name = "uart0",
    .screen = NULL,
    .open = uc_open,
    .close = uc_close,
    .getkey = uc_getkey,
    .write_line = uc_write_line,
    .size = NULL,
    .draw = NULL,
    .bell = uc_bell,
};

const port_con_t *port_con_lines(void)
{
    return &k_uart0;
}

/* no full-screen terminal on the board */
const port_con_t *port_con_screen(void)
{
    return NULL;
}
