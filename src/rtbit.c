/* rtbit.c - runtime BIT (see rtbit.h). */
#include "rtbit.h"

#include <string.h>

#include "alert.h"
#include "evt.h"
#include "ins.h"
#include "txt.h"

static uint64_t s_failing;     /* items failing at the last pass */
static uint32_t s_runs;

void rtbit_init(void)
{
    s_failing = 0;
    s_runs = 0;
}

static bool in_range(const msg_field_t *f, double v)
{
    if (!(v >= f->lo)) {
        return false;
    }
    return f->hi_open ? v < f->hi : v <= f->hi;
}

int rtbit_check(const msg_buf_t *m, uint8_t type, uint64_t *failing)
{
    int bad = 0;
    if (msg_check_frame(m, type) != 0) {
        *failing |= (uint64_t)1 << (type == MSG_TYPE_ATTITUDE ? RTBIT_ITEM_ATT_FRAME
                                                              : RTBIT_ITEM_NAV_FRAME);
        bad++;
    }
    for (int i = 0; i < MSG_F_COUNT; i++) {
        const msg_field_t *f = msg_field((msg_field_id_t)i);
        if (f->type != type) {
            continue;
        }
        double v;
        bool ok;
        if (msg_get_field(m, (msg_field_id_t)i, &v) != 0) {
            ok = false;
        } else if (i == MSG_F_NAV_STATUS) {
            ok = ((uint16_t)v & MSG_ST_RESERVED_MASK) == 0;
        } else {
            ok = !f->bit_checked || in_range(f, v);
        }
        if (!ok) {
            *failing |= (uint64_t)1 << i;
            bad++;
        }
    }
    return bad;
}

static const char *item_name(int i)
{
    if (i == RTBIT_ITEM_ATT_FRAME) {
        return "ATTITUDE_FRAME";
    }
    if (i == RTBIT_ITEM_NAV_FRAME) {
        return "NAVIGATION_FRAME";
    }
    return msg_field((msg_field_id_t)i)->name;
}

int rtbit_run(void)
{
    ins_t *g = ins_state();
    evt_dx(DX_EV_RTBIT_ENTRY, NULL, NULL);
    uint64_t failing = 0;
    int bad = 0;
    if (g->out_att_valid) {
        bad += rtbit_check(&g->out_att, MSG_TYPE_ATTITUDE, &failing);
    }
    if (g->out_nav_valid) {
        bad += rtbit_check(&g->out_nav, MSG_TYPE_NAV, &failing);
    }
    uint64_t fresh = failing & ~s_failing;
    char list[EVT_TEXT_LEN];
    size_t k = 0;
    list[0] = '\0';
    for (int i = 0; i < RTBIT_ITEM_COUNT; i++) {
        uint64_t bit = (uint64_t)1 << i;
        if (fresh & bit) {
            evt_alert(ALERT_RUNTIME_BIT_FAILURE, item_name(i), NULL);
        }
        if ((failing & bit) && k + 2 < sizeof list) {
            if (k > 0) {
                list[k++] = ' ';
            }
            k += txt_copy(list + k, sizeof list - k, item_name(i));
        }
    }
    s_failing = failing;
    if (failing != 0) {
        g->rtbit_latched = true;
        g->bit_word |= MSG_BW_RTBIT;
    }
    s_runs++;
    evt_dx(DX_EV_RTBIT_EXIT, NULL, failing != 0 ? list : "PASS");
    return bad;
}

uint64_t rtbit_failing(void)
{
    return s_failing;
}

uint32_t rtbit_runs(void)
{
    return s_runs;
}

void rtbit_clear_latch(void)
{
    ins_t *g = ins_state();
    g->rtbit_latched = false;
    g->bit_word &= (uint16_t)~MSG_BW_RTBIT;
}
