/* pio.c - the word driver (see pio.h). Runs in the link handler or in the
 * frame under port_crit: never both at once. */
#include "pio.h"

#include <errno.h>
#include <stdbool.h>
#include <string.h>

#include "pio_tap.h"
#include "port_clock.h"
#include "port_link.h"
#include "proto.h"
#include "simtime.h"

static pio_dec_t s_dec;
static uint8_t s_tx[PIO_TX_QUEUE_BYTES];
static uint32_t s_tx_head, s_tx_tail;   /* free-running byte indices */
static pio_counters_t s_cnt;
/* the capture's run of discarded bytes not yet queued (pio_tap.h) */
static uint8_t s_junk[PIO_TAP_MAX_BYTES];
static unsigned s_junk_n;

void pio_init(void)
{
    pio_dec_init(&s_dec);
    s_tx_head = s_tx_tail = 0;
    (void)memset(&s_cnt, 0, sizeof s_cnt);
    s_junk_n = 0;
}

static void junk_flush(uint64_t t_ns)
{
    if (s_junk_n > 0u) {
        pio_tap_push(PIO_TAP_IN, t_ns, s_junk, s_junk_n);
        s_junk_n = 0;
    }
}

/* The capture of one received byte: the decoder discards from the front of
 * what it holds, so the d bytes it dropped on this push are the first d of
 * its buffer before the push followed by the byte. */
static void tap_rx(const uint8_t *held, unsigned nheld, uint8_t byte, unsigned d,
                   bool word_done, pio_kind_t kind, uint16_t word, uint64_t t_ns)
{
    for (unsigned i = 0; i < d; i++) {
        s_junk[s_junk_n++] = i < nheld ? held[i] : byte;
        if (s_junk_n == PIO_TAP_MAX_BYTES) {
            junk_flush(t_ns);
        }
    }
    if (word_done) {
        uint8_t f[PIO_FRAME_BYTES];
        junk_flush(t_ns);
        pio_frame_encode(f, kind, word);
        pio_tap_push(PIO_TAP_IN, t_ns, f, PIO_FRAME_BYTES);
    }
}

void pio_rx_isr(const uint8_t *bytes, size_t n)
{
    uint64_t frame;
    uint32_t gmt;
    simtime_now(&frame, &gmt);
    bool tap = pio_tap_on();
    uint64_t t_ns = tap ? port_clock_ns() : 0u;
    for (size_t i = 0; i < n; i++) {
        pio_kind_t kind = PIO_DATA;
        uint16_t word = 0;
        s_cnt.rx_bytes++;
        uint8_t held[PIO_FRAME_BYTES];
        unsigned nheld = s_dec.n;
        uint32_t disc = s_dec.discarded;
        if (tap) {
            (void)memcpy(held, s_dec.buf, nheld);
        }
        bool done = pio_dec_push(&s_dec, bytes[i], &kind, &word);
        if (tap) {
            tap_rx(held, nheld, bytes[i], s_dec.discarded - disc, done, kind, word, t_ns);
        }
        if (done) {
            s_cnt.rx_words++;
            proto_on_word(kind, word, frame);
        }
    }
    if (tap) {
        junk_flush(t_ns);
    }
    s_cnt.link_errors = s_dec.discarded;
}

void pio_tx_kick(void)
{
    while (s_tx_head != s_tx_tail) {
        uint32_t off = s_tx_tail & (PIO_TX_QUEUE_BYTES - 1u);
        uint32_t len = s_tx_head - s_tx_tail;
        if (len > PIO_TX_QUEUE_BYTES - off) {
            len = PIO_TX_QUEUE_BYTES - off;     /* up to the wrap */
        }
        int rc = port_link_write(s_tx + off, len);
        if (rc == -ENOTCONN) {
            /* nobody reads: discard what is queued, so that a peer that
             * comes later does not get stale words. Frames sit at multiples
             * of 4 in the queue: a front one the peer took only part of is
             * a word not delivered either, so it is counted (rounded up). */
            uint32_t all = s_tx_head - s_tx_tail;
            s_cnt.tx_discarded += (all + PIO_FRAME_BYTES - 1u) / PIO_FRAME_BYTES;
            s_tx_tail = s_tx_head;
            return;
        }
        if (rc < 0) {
            s_cnt.tx_errors++;
            return;
        }
        if (rc == 0) {
            s_cnt.tx_blocked++;
            return;
        }
        s_tx_tail += (uint32_t)rc;
    }
}

static int tx_frame(const uint8_t f[PIO_FRAME_BYTES])
{
    if (PIO_TX_QUEUE_BYTES - (s_tx_head - s_tx_tail) < PIO_FRAME_BYTES) {
        pio_tx_kick();
        if (PIO_TX_QUEUE_BYTES - (s_tx_head - s_tx_tail) < PIO_FRAME_BYTES) {
            s_cnt.tx_overflow++;
            return -ENOSPC;
        }
    }
    for (unsigned i = 0; i < PIO_FRAME_BYTES; i++) {
        s_tx[(s_tx_head + i) & (PIO_TX_QUEUE_BYTES - 1u)] = f[i];
    }
    s_tx_head += PIO_FRAME_BYTES;
    s_cnt.tx_words++;
    if (pio_tap_on()) {
        pio_tap_push(PIO_TAP_OUT, port_clock_ns(), f, PIO_FRAME_BYTES);
    }
    pio_tx_kick();
    return 0;
}

int pio_tx_word(pio_kind_t kind, uint16_t word)
{
    uint8_t f[PIO_FRAME_BYTES];
    pio_frame_encode(f, kind, word);
    return tx_frame(f);
}

int pio_tx_word_bad_check(pio_kind_t kind, uint16_t word)
{
    uint8_t f[PIO_FRAME_BYTES];
    pio_frame_encode(f, kind, word);
    if (pio_frame_spoil_check(f) != 0) {
        return -EINVAL;
    }
    return tx_frame(f);
}

uint32_t pio_tx_pending(void)
{
    return s_tx_head - s_tx_tail;
}

const pio_counters_t *pio_counters(void)
{
    return &s_cnt;
}
