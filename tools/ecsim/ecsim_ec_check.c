/* ecsim_ec_check.c - the checks of every INS message: validation (4.3
 * mirrored), the field ranges of interface.md 6 and the reserved bits, and
 * what a valid message counts for (counters, periods, enabling). */
#include <stdio.h>
#include <string.h>

#include "ecsim_ec.h"

/* 4.3 mirrored: NULL, or why the message is rejected. */
const char *ec_validate(const ecsim_t *ec, msg_buf_t *m)
{
    const uint16_t *w = ec->in.w;
    uint32_t n = ec->in.n;
    uint8_t type = n >= 1 ? (uint8_t)(w[0] >> 8) : 0;
    bool fits = ec->in.ef == PIO_EF_SOTM ? type == MSG_TYPE_TEST
                : (type == MSG_TYPE_ATTITUDE || type == MSG_TYPE_NAV ||
                   type == MSG_TYPE_TIME_STATUS);
    if (n < 1 || !fits) {
        return "Invalid Message Type";
    }
    unsigned N = msg_type_words(type);
    if ((w[0] & 0xFFu) != N || n != N) {
        return "Invalid Number of Words";
    }
    if (w[1] != MSG_TEST_WORD_FIRST || w[N - 1] != MSG_TEST_WORD_LAST) {
        return "Invalid Test Pattern";
    }
    if (type == MSG_TYPE_TEST) {
        for (unsigned i = 0; i < N; i++) {
            if (w[i] != msg_test_word(i)) {
                return "Invalid Test Pattern";
            }
        }
    }
    memset(m, 0, sizeof *m);
    memcpy(m->w, w, N * sizeof w[0]);
    m->n = (uint8_t)N;
    return NULL;
}

/* Field range checks of interface.md 6 and the reserved bits of 3.6. */
static void check_fields(ecsim_t *ec, const msg_buf_t *m, uint64_t now, char *line, size_t len)
{
    uint8_t type = (uint8_t)(m->w[0] >> 8);
    size_t off = strlen(line);
    for (int i = 0; i < MSG_F_COUNT; i++) {
        const msg_field_t *f = msg_field((msg_field_id_t)i);
        if (f->type != type) {
            continue;
        }
        double v;
        if (msg_get_field(m, (msg_field_id_t)i, &v) != 0) {
            continue;
        }
        if (off < len) {
            off += (size_t)snprintf(line + off, len - off, " %s=", f->name);
        }
        if (off < len) {
            off += (size_t)tl_fmt_field(line + off, len - off, f->enc, v);
        }
        bool bad = false;
        if (f->bit_checked) {
            bad = v < f->lo || (f->hi_open ? v >= f->hi : v > f->hi);
        }
        if ((i == MSG_F_NAV_STATUS || i == MSG_F_TS_STATUS) &&
            ((unsigned)v & MSG_ST_RESERVED_MASK) != 0) {
            bad = true;
        }
        if (i == MSG_F_BIT_WORD && ((unsigned)v & 0x7FE0u) != 0) {
            bad = true;
        }
        if (bad) {
            ec->range_errors++;
            char vb[32];
            tl_fmt_field(vb, sizeof vb, f->enc, v);
            ec_warn(ec, now, "#%u %s field %s = %s outside its valid range", ec->in.no,
                    tl_msg_tag(type), f->name, vb);
        }
    }
}

void ec_on_message(ecsim_t *ec, const msg_buf_t *m, bool retrans, uint64_t now)
{
    uint8_t type = (uint8_t)(m->w[0] >> 8);
    ec->last_msg_rx_ns = now;
    char line[512];
    snprintf(line, sizeof line, "#%u %s%s", ec->in.no, tl_msg_tag(type), retrans ? " (again)" : "");
    check_fields(ec, m, now, line, sizeof line);
    ec_note(ec, ec->in.t_som_ns, "%s", line);
    switch (type) {
    case MSG_TYPE_ATTITUDE:
        if (!retrans) {
            ec->att_msgs++;
            ec_period_add(&ec->att, ec->in.t_som_ns);
        }
        ec->last_msg_ns = now;
        break;
    case MSG_TYPE_NAV:
        if (!retrans) {
            ec->nav_msgs++;
            ec_period_add(&ec->nav, ec->in.t_som_ns);
        }
        ec->last_msg_ns = now;
        break;
    case MSG_TYPE_TIME_STATUS:
        if (!retrans) {
            ec->ts_msgs++;
        }
        if (ec->state == EC_UP && ec->got_ins_test) {
            ec_became_enabled(ec, now);
        }
        break;
    case MSG_TYPE_TEST:
        ec->test_msgs++;
        if (ec->state == EC_UP) {
            ec->got_ins_test = true;
        }
        break;
    default:
        break;
    }
}
