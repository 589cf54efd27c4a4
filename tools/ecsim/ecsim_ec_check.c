/* ecsim_ec_check.c - the checks of every valid INS message (the field
 * ranges of interface.md 6 and the reserved bits, tools/lib/ec), and what
 * it counts for (counters, periods, enabling). */
#include <stdio.h>
#include <string.h>

#include "ecsim_ec.h"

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
        if (tl_ec_field_bad((msg_field_id_t)i, v)) {
            ec->range_errors++;
            char vb[32];
            tl_fmt_field(vb, sizeof vb, f->enc, v);
            ec_warn(ec, now, "#%u %s field %s = %s outside its valid range", ec->in_no,
                    tl_msg_tag(type), f->name, vb);
        }
    }
}

void ec_on_message(ecsim_t *ec, const msg_buf_t *m, bool retrans, uint64_t now)
{
    uint8_t type = (uint8_t)(m->w[0] >> 8);
    ec->last_msg_rx_ns = now;
    char line[512];
    snprintf(line, sizeof line, "#%u %s%s", ec->in_no, tl_msg_tag(type), retrans ? " (again)" : "");
    check_fields(ec, m, now, line, sizeof line);
    ec_note(ec, ec->in.t_start_ns, "%s", line);
    switch (type) {
    case MSG_TYPE_ATTITUDE:
        if (!retrans) {
            ec->att_msgs++;
            ec_period_add(&ec->att, ec->in.t_start_ns);
        }
        ec->last_msg_ns = now;
        break;
    case MSG_TYPE_NAV:
        if (!retrans) {
            ec->nav_msgs++;
            ec_period_add(&ec->nav, ec->in.t_start_ns);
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
