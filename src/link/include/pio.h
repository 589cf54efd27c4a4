/* pio.h - the parallel-interface word driver (the INS side): received bytes
 * become words through the sliding-resynchronisation decoder and go to the
 * protocol; words to send become frames in a bounded transmit queue that is
 * pushed to the link without ever blocking (a full or absent peer is counted).
 * pio_rx_isr() is the receive handler: the link driver calls it from its
 * interrupt (SIGIO / UART IRQ) with the link interrupt masked. */
#ifndef PIO_H
#define PIO_H

#include <stddef.h>
#include <stdint.h>

#include "pio_frame.h"
#include "port_link.h"   /* pio_rx_isr, pio_tx_kick, pio_tx_pending: declared there */

#include "ins_config.h"      /* PIO_TX_QUEUE_BYTES */

typedef struct {
    uint32_t rx_bytes;
    uint32_t rx_words;
    uint32_t link_errors;     /* bytes discarded by resynchronisation */
    uint32_t tx_words;
    uint32_t tx_overflow;     /* words refused: the transmit queue was full */
    uint32_t tx_blocked;      /* pushes that found the peer full or absent */
    uint32_t tx_errors;       /* write errors reported by the link */
    uint32_t tx_discarded;    /* words discarded: no peer was reading */
} pio_counters_t;

void pio_init(void);
/* pio_rx_isr(): the receive handler, declared in port_link.h (the port
 * calls it; this layer implements it). */
/* Queue one word and push what the link takes. Returns 0 or -ENOSPC. */
int pio_tx_word(pio_kind_t kind, uint16_t word);
/* The same with a wrong check byte (pio_frame_spoil_check): the peer loses
 * this word alone. For the acceptance test. Returns 0, -EINVAL (the word's
 * bytes do not allow it; nothing queued) or -ENOSPC. */
int pio_tx_word_bad_check(pio_kind_t kind, uint16_t word);
/* pio_tx_kick(), pio_tx_pending(): in port_link.h as well. */
const pio_counters_t *pio_counters(void);

#endif
