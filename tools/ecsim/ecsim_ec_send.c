/* ecsim_ec_send.c - what the EC sends: every byte through the shadow
 * decoder (ecsim_ec.c), so injected garbage never forms a frame at the INS
 * and never eats one of ours. */
#include <stdio.h>
#include <stdlib.h>

#include "ecsim_ec.h"

void ec_queue_raw(ecsim_t *ec, const uint8_t *b, size_t n)
{
    if (ecsim_link_queue(ec->link, b, n) != 0) {
        fprintf(stderr, "ecsim: out of memory\n");
        exit(1);
    }
}

static bool shadow_would_frame(const pio_dec_t *d, uint8_t b)
{
    pio_dec_t c = *d;
    pio_kind_t k;
    uint16_t w;
    return pio_dec_push(&c, b, &k, &w);
}

/* Garbage byte: pushed to the shadow, never completing a frame. */
void ec_queue_garbage_byte(ecsim_t *ec, uint8_t b)
{
    pio_kind_t k;
    uint16_t w;
    while (shadow_would_frame(&ec->shadow, b)) {
        b = (uint8_t)ec_rnd(ec);
    }
    (void)pio_dec_push(&ec->shadow, b, &k, &w);
    ec_queue_raw(ec, &b, 1);
    ec->garbage_bytes++;
}

/* Empty the shadow (and so the INS's decoder) with bytes that cannot start
 * a frame; each is a link error at the INS. */
void ec_shadow_flush(ecsim_t *ec)
{
    while (ec->shadow.n > 0) {
        uint8_t b = 0x00;
        while (b == PIO_LINE_DATA || b == PIO_LINE_EF || shadow_would_frame(&ec->shadow, b)) {
            b++;
        }
        ec_queue_garbage_byte(ec, b);
    }
}

void ec_send_word(ecsim_t *ec, pio_kind_t kind, uint16_t word)
{
    uint8_t f[PIO_FRAME_BYTES];
    pio_frame_encode(f, kind, word);
    /* the frame must decode as itself at its last byte, and not before */
    pio_dec_t c = ec->shadow;
    bool ok = true;
    for (unsigned i = 0; i < PIO_FRAME_BYTES && ok; i++) {
        pio_kind_t k;
        uint16_t w;
        bool got = pio_dec_push(&c, f[i], &k, &w);
        ok = i + 1 < PIO_FRAME_BYTES ? !got : (got && k == kind && w == word);
    }
    if (!ok) {
        ec_shadow_flush(ec);
    }
    for (unsigned i = 0; i < PIO_FRAME_BYTES; i++) {
        pio_kind_t k;
        uint16_t w;
        (void)pio_dec_push(&ec->shadow, f[i], &k, &w);
    }
    ec_queue_raw(ec, f, sizeof f);
    ec->words_tx++;
}

void ec_send_ef(ecsim_t *ec, uint16_t ef)
{
    ec_send_word(ec, PIO_EF, ef);
    if (ef == PIO_EF_NAK) {
        ec->naks_sent++;
    } else if (ef == PIO_EF_ACK) {
        ec->acks_sent++;
    }
}
