/* link_board.c - the parallel-interface byte stream on UART1
 * (port_link.h): the CMSDK UART's one-byte receive buffer raises the RX
 * interrupt, whose handler (the link handler) hands each byte to
 * pio_rx_isr(); transmit takes what the transmit buffer accepts and never
 * waits, and the TX interrupt pushes the rest of pio's queue while any is
 * left. The handlers run at BOARD_PRIO_LINK, preempting the frame, which
 * masks them with port_crit (PRIMASK). */
#include <errno.h>
#include <string.h>

#include "board.h"
#include "port_crit.h"
#include "port_link.h"

static bool s_open;

int port_link_open(const char *spec)
{
    if (spec == NULL || strcmp(spec, "uart1") != 0) {
        return -EINVAL;
    }
    UART_BAUDDIV(UART1_BASE) = UART_BAUDDIV_115200;
    UART_INT(UART1_BASE) = UART_INT_RX | UART_INT_TX;
    UART_CTRL(UART1_BASE) = UART_CTRL_TXEN | UART_CTRL_RXEN | UART_CTRL_RXIE;
    s_open = true;
    board_irq_enable(BOARD_IRQ_UART1_RX, BOARD_PRIO_LINK);
    board_irq_enable(BOARD_IRQ_UART1_TX, BOARD_PRIO_LINK);
    return 0;
}

void port_link_close(void)
{
    board_irq_disable(BOARD_IRQ_UART1_RX);
    board_irq_disable(BOARD_IRQ_UART1_TX);
    UART_CTRL(UART1_BASE) = 0;
    s_open = false;
}

/* Called with the link interrupts masked (port_crit) or from them. */
int port_link_write(const uint8_t *buf, size_t len)
{
    if (!s_open) {
        return -ENOTCONN;
    }
    size_t n = 0;
    for (;;) {
        while (n < len && !(UART_STATE(UART1_BASE) & UART_STATE_TXFULL)) {
            UART_DATA(UART1_BASE) = buf[n++];
        }
        if (n == len) {
            return (int)n;
        }
        /* the rest when the transmitter frees; if it freed before the
         * interrupt was enabled, no interrupt comes: go on writing */
        UART_CTRL(UART1_BASE) |= UART_CTRL_TXIE;
        if ((UART_STATE(UART1_BASE) & UART_STATE_TXFULL) != 0u) {
            return (int)n;
        }
    }
}

static void rx_drain(void)
{
    while ((UART_STATE(UART1_BASE) & UART_STATE_RXFULL) != 0u) {
        uint8_t b = (uint8_t)UART_DATA(UART1_BASE);
        pio_rx_isr(&b, 1);
    }
}

void board_uart1_rx_isr(void)
{
    UART_INT(UART1_BASE) = UART_INT_RX;    /* before reading: a later byte raises it again */
    rx_drain();
}

void board_uart1_tx_isr(void)
{
    UART_INT(UART1_BASE) = UART_INT_TX;
    pio_tx_kick();
    if (pio_tx_pending() == 0u) {
        UART_CTRL(UART1_BASE) &= ~UART_CTRL_TXIE;
    }
}

void port_link_service(void)
{
    if (s_open) {
        rx_drain();
        pio_tx_kick();
    }
}

void port_link_poll(void)
{
}

const char *port_link_describe(void)
{
    return s_open ? "uart1 (CMSDK UART 0x40005000, IRQ 2/3)" : "uart1 (closed)";
}
