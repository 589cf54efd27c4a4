/* soak_model.c - the reference model of the INS's word decoder, written
 * from interface.md 1.1 alone (it does not use pio_frame.c, the code under
 * test): a frame is looked for at the oldest byte not yet consumed; it is a
 * frame if that byte is a line code (0xD5 data, 0xE5 EF) and the fourth
 * byte is NOT(b0 ^ b1 ^ b2). Otherwise that one byte is discarded, counted
 * as a link error, and the search starts again at the next byte. A frame
 * consumes its four bytes. Bytes that may still start a frame wait for
 * more. */
#include <string.h>

#include "soak.h"

#define LINE_DATA 0xD5u
#define LINE_EF 0xE5u

void soak_model_init(soak_model_t *m)
{
    memset(m, 0, sizeof *m);
}

static bool is_line_code(uint8_t b)
{
    return b == LINE_DATA || b == LINE_EF;
}

static bool frame_ok(const uint8_t *f)
{
    return (uint8_t)(f[0] ^ f[1] ^ f[2] ^ f[3]) == 0xFFu;   /* f3 == ~(f0^f1^f2) */
}

/* Consume what can be decided: returns the number of frames completed. */
static unsigned settle(soak_model_t *m)
{
    unsigned frames = 0;
    unsigned start = 0;     /* index in win of the oldest byte not consumed */
    while (start < m->nwin) {
        if (!is_line_code(m->win[start])) {
            m->errors++;
            start++;
            continue;
        }
        if (m->nwin - start < 4) {
            break;              /* a frame may still start here */
        }
        if (frame_ok(&m->win[start])) {
            m->words++;
            if (m->win[start] == LINE_EF) {
                m->ef_words++;
            } else {
                m->data_words++;
            }
            frames++;
            start += 4;
        } else {
            m->errors++;
            start++;
        }
    }
    unsigned left = m->nwin - start;
    for (unsigned i = 0; i < left; i++) {
        m->win[i] = m->win[start + i];
    }
    m->nwin = left;
    return frames;
}

void soak_model_feed(soak_model_t *m, const uint8_t *b, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        /* at rest nwin <= 3 (four waiting bytes are always decided) */
        m->win[m->nwin++] = b[i];
        m->bytes++;
        (void)settle(m);
    }
}

bool soak_model_would_frame(const soak_model_t *m, uint8_t b)
{
    soak_model_t c = *m;
    c.win[c.nwin++] = b;
    return settle(&c) > 0;
}
