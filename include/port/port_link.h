/* port_link.h - the parallel-interface byte stream (interface.md 1): the whole
 * hardware boundary of the link. Bytes carry 4-byte word frames (pio.h).
 *
 * Receive is interrupt driven: the driver's handler (SIGIO on the host, the
 * UART RX IRQ on the board) reads what has arrived and calls pio_rx_isr().
 * Transmit never blocks: port_link_write() takes what fits and returns at once.
 */
#ifndef PORT_LINK_H
#define PORT_LINK_H

#include <stddef.h>
#include <stdint.h>

/* spec: host "pty:PATH", "fifo:DIR", "none"; board "uart1"; test "loop".
 * Returns 0 or a negative errno (unknown kind: -EINVAL). */
int port_link_open(const char *spec);
void port_link_close(void);
/* Non-blocking. Returns bytes accepted (0..len; 0 = peer full: try again
 * later), -ENOTCONN when no peer is there to read (the bytes are to be
 * discarded, not kept for a later peer), or another negative errno.
 * Called with the link interrupt masked (port_crit). */
int port_link_write(const uint8_t *buf, size_t len);
/* Drain received bytes into pio_rx_isr() now (a safety net the frame calls
 * under port_crit in case an interrupt was missed). A port whose interrupt
 * reads in bulk (the host's SIGIO) bounds what its interrupt takes between
 * two of these calls, so that a flooding EC cannot starve the frames; this
 * call starts a new allowance. */
void port_link_service(void);
/* Background housekeeping: reopen a peer that went away. Never blocks. */
void port_link_poll(void);
/* ---- implemented by the link layer (src/link/pio.c), called by the port ----
 * Declared here, with the port, so that a port needs no header above it:
 * the port library compiles against include/port/ alone. */
/* Receive handler: bytes from the link (link interrupt masked). */
void pio_rx_isr(const uint8_t *bytes, size_t n);
/* Push queued bytes to the link (also done by pio_tx_word). */
void pio_tx_kick(void);
/* Bytes queued and not yet accepted by port_link_write(). */
uint32_t pio_tx_pending(void);

/* Human-readable description ("pty /dev/pts/3 -> /tmp/ins.pty"). */
const char *port_link_describe(void);

#endif
