/* tl_ec.c - the EC core of the instruments (see tl_ec.h). */
#include "tl_ec.h"

#include <string.h>

#include "pio_frame.h"

void tl_ec_in_start(tl_ec_in_t *in, uint16_t ef, uint64_t now_ns)
{
    in->open = true;
    in->ef = ef;
    in->n = 0;
    in->t_start_ns = now_ns;
}

void tl_ec_in_abort(tl_ec_in_t *in)
{
    in->open = false;
}

bool tl_ec_in_word(tl_ec_in_t *in, uint16_t w)
{
    if (!in->open) {
        return false;
    }
    if (in->n < MSG_MAX_WORDS) {
        in->w[in->n] = w;
    }
    if (in->n < UINT32_MAX) {
        in->n++;
    }
    return true;
}

tl_ec_verdict_t tl_ec_in_end(tl_ec_in_t *in, msg_buf_t *m)
{
    in->open = false;
    return tl_ec_validate(in->ef, in->w, in->n, m);
}

bool tl_ec_in_repeat(tl_ec_in_t *in, const msg_buf_t *m)
{
    uint8_t type = (uint8_t)((m->w[0] >> 8) & (TL_EC_TYPES - 1u));
    if (type == MSG_TYPE_TEST) {
        return false;
    }
    const msg_buf_t *l = &in->last[type];
    bool again = in->have_last[type] && l->n == m->n &&
                 memcmp(l->w, m->w, m->n * sizeof m->w[0]) == 0;
    in->last[type] = *m;
    in->have_last[type] = true;
    return again;
}

void tl_ec_in_forget(tl_ec_in_t *in)
{
    memset(in->have_last, 0, sizeof in->have_last);
}

tl_ec_verdict_t tl_ec_validate(uint16_t ef, const uint16_t *w, uint32_t n, msg_buf_t *m)
{
    uint8_t type = n >= 1 ? (uint8_t)(w[0] >> 8) : 0;
    bool fits = ef == PIO_EF_SOTM ? type == MSG_TYPE_TEST
                : (type == MSG_TYPE_ATTITUDE || type == MSG_TYPE_NAV ||
                   type == MSG_TYPE_TIME_STATUS);
    if (n < 1 || !fits) {
        return TL_EC_BAD_TYPE;
    }
    unsigned N = msg_type_words(type);
    if ((w[0] & 0xFFu) != N || n != N) {
        return TL_EC_BAD_COUNT;
    }
    memset(m, 0, sizeof *m);
    memcpy(m->w, w, N * sizeof w[0]);
    m->n = (uint8_t)N;
    if (msg_check_frame(m, type) != 0) {
        return TL_EC_BAD_PATTERN;       /* the test words */
    }
    if (type == MSG_TYPE_TEST) {
        for (unsigned i = 0; i < N; i++) {
            if (w[i] != msg_test_word(i)) {
                return TL_EC_BAD_PATTERN;
            }
        }
    }
    return TL_EC_VALID;
}

const char *tl_ec_verdict_name(tl_ec_verdict_t v)
{
    switch (v) {
    case TL_EC_VALID: return "valid";
    case TL_EC_BAD_TYPE: return "Invalid Message Type";
    case TL_EC_BAD_COUNT: return "Invalid Number of Words";
    case TL_EC_BAD_PATTERN: return "Invalid Test Pattern";
    default: return "?";
    }
}

bool tl_ec_field_bad(msg_field_id_t id, double v)
{
    const msg_field_t *f = msg_field(id);
    bool bad = f->bit_checked && (v < f->lo || (f->hi_open ? v >= f->hi : v > f->hi));
    if ((id == MSG_F_NAV_STATUS || id == MSG_F_TS_STATUS) &&
        ((unsigned)v & MSG_ST_RESERVED_MASK) != 0) {
        bad = true;
    }
    if (id == MSG_F_BIT_WORD && ((unsigned)v & 0x7FE0u) != 0) {
        bad = true;
    }
    return bad;
}
