/* pio_frame.c - word frames and resynchronisation (see pio_frame.h). */
#include "pio_frame.h"

#include <string.h>

uint8_t pio_frame_check(uint8_t b0, uint8_t b1, uint8_t b2)
{
    return (uint8_t)~(b0 ^ b1 ^ b2);
}

void pio_frame_encode(uint8_t out[PIO_FRAME_BYTES], pio_kind_t kind, uint16_t word)
{
    out[0] = kind == PIO_EF ? PIO_LINE_EF : PIO_LINE_DATA;
    out[1] = (uint8_t)(word >> 8);
    out[2] = (uint8_t)word;
    out[3] = pio_frame_check(out[0], out[1], out[2]);
}

static bool line_ok(uint8_t b);

int pio_frame_spoil_check(uint8_t f[PIO_FRAME_BYTES])
{
    if (line_ok(f[1]) || line_ok(f[2])) {
        return -1;
    }
    uint8_t good = pio_frame_check(f[0], f[1], f[2]);
    for (uint8_t m = 0x01; m != 0u; m = (uint8_t)(m << 1)) {
        uint8_t bad = (uint8_t)(good ^ m);
        if (!line_ok(bad)) {
            f[3] = bad;
            return 0;
        }
    }
    return -1;
}

void pio_dec_init(pio_dec_t *d)
{
    (void)memset(d, 0, sizeof *d);
}

static bool line_ok(uint8_t b)
{
    return b == PIO_LINE_DATA || b == PIO_LINE_EF;
}

bool pio_dec_push(pio_dec_t *d, uint8_t byte, pio_kind_t *kind, uint16_t *word)
{
    d->buf[d->n++] = byte;
    for (;;) {
        /* drop leading bytes that cannot start a frame */
        if (d->n > 0u && !line_ok(d->buf[0])) {
            (void)memmove(d->buf, d->buf + 1, --d->n);
            d->discarded++;
            continue;
        }
        if (d->n < PIO_FRAME_BYTES) {
            return false;
        }
        if (pio_frame_check(d->buf[0], d->buf[1], d->buf[2]) == d->buf[3]) {
            *kind = d->buf[0] == PIO_LINE_EF ? PIO_EF : PIO_DATA;
            *word = (uint16_t)(d->buf[1] << 8 | d->buf[2]);
            d->n = 0;
            d->words++;
            return true;
        }
        /* bad check: slide one byte and look again */
        (void)memmove(d->buf, d->buf + 1, --d->n);
        d->discarded++;
    }
}

const char *pio_ef_name(uint16_t code)
{
    switch (code) {
    case PIO_EF_SOM: return "SOM";
    case PIO_EF_SOTM: return "SOTM";
    case PIO_EF_RTR: return "RTR";
    case PIO_EF_EOM: return "EOM";
    case PIO_EF_ACK: return "ACK";
    case PIO_EF_NAK: return "NAK";
    case PIO_EF_ATTN1: return "ATTN1";
    case PIO_EF_ATTN2: return "ATTN2";
    case PIO_EF_ATTN4: return "ATTN4";
    default: return NULL;
    }
}
