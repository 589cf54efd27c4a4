/* pio_tap.h - a tap on the word driver for the link capture (ins --pcap):
 * every word frame the INS receives (pio_rx_isr) or queues to send
 * (pio_tx_word), and every run of bytes the resynchronisation discards,
 * with its port_clock_ns time, pushed into a bounded SPSC queue (ring.h)
 * that the background empties into the pcapng writer (pcapng.h). The
 * producers are the link handler and the frame, serialised by port_crit as
 * the word driver itself is; the consumer is the background. A full queue
 * counts a drop, never waits. Off (one test per call, nothing queued)
 * until pio_tap_init gives it storage; the board never does. */
#ifndef PIO_TAP_H
#define PIO_TAP_H

#include <stdbool.h>
#include <stdint.h>

#define PIO_TAP_IN 1u           /* from the EC (pcapng inbound) */
#define PIO_TAP_OUT 2u          /* to the EC (pcapng outbound) */
#define PIO_TAP_MAX_BYTES 6u

typedef struct {
    uint64_t t_ns;              /* port_clock_ns: the read that brought the word, or its queueing */
    uint8_t dir;                /* PIO_TAP_IN, PIO_TAP_OUT */
    uint8_t n;                  /* 4: a word frame; else discarded bytes (1-6) */
    uint8_t bytes[PIO_TAP_MAX_BYTES];
} pio_tap_rec_t;

/* Background, before the link opens: storage of cap records (a power of
 * two). Returns 0 or -EINVAL. */
int pio_tap_init(pio_tap_rec_t *storage, uint32_t cap);
bool pio_tap_on(void);
/* Handler or frame (under port_crit): queue n (1..6) bytes. */
void pio_tap_push(uint8_t dir, uint64_t t_ns, const uint8_t *bytes, unsigned n);
/* Background. */
bool pio_tap_pop(pio_tap_rec_t *out);
uint32_t pio_tap_dropped(void);
uint32_t pio_tap_pushed(void);

#endif
