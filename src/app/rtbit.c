/* rtbit.c - runtime BIT (see rtbit.h). */
#include "rtbit.h"

#include <string.h>

#include "alert.h"
#include "evt.h"
#include "port_clock.h"
#include "txt.h"

static uint64_t s_failing;     /* items failing at the last pass */
static uint32_t s_runs;
static bool s_latched;         /* STATUS bit 2, BIT_WORD bit 4 */

void rtbit_init(void)
{
    s_failing = 0;
    s_runs = 0;
    s_latched = false;
}

int rtbit_check(const msg_buf_t *m, uint8_t type, uint64_t *failing)
{
    int bad = 0;
    if (msg_check_frame(m, type) != 0) {
        const int item = type == (unsigned)MSG_TYPE_ATTITUDE ? RTBIT_ITEM_ATT_FRAME
                                                             : RTBIT_ITEM_NAV_FRAME;
        *failing |= (uint64_t)1 << (unsigned)item;
        bad++;
    }
    for (int i = 0; i < (int)MSG_F_COUNT; i++) {
        const msg_field_t *f = msg_field((msg_field_id_t)i);
        if (f->type != type) {
            continue;
        }
        double v;
        bool ok;
        if (msg_get_field(m, (msg_field_id_t)i, &v) != 0) {
            ok = false;
        } else if (i == (int)MSG_F_NAV_STATUS) {
            ok = ((uint16_t)v & MSG_ST_RESERVED_MASK) == 0u;
        } else {
            ok = !f->bit_checked || msg_value_in_range(f, v);
        }
        if (!ok) {
            *failing |= (uint64_t)1 << (unsigned)i;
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

int rtbit_pass(const msg_buf_t *att, const msg_buf_t *nav)
{
    uint64_t t0 = port_cycles();
    (void)evt_dx(DX_EV_RTBIT_ENTRY, NULL, NULL);
    uint64_t failing = 0;
    int bad = 0;
    if (att != NULL) {
        bad += rtbit_check(att, MSG_TYPE_ATTITUDE, &failing);
    }
    if (nav != NULL) {
        bad += rtbit_check(nav, MSG_TYPE_NAV, &failing);
    }
    uint64_t fresh = failing & ~s_failing;
    char list[EVT_TEXT_LEN];
    size_t k = 0;
    list[0] = '\0';
    for (int i = 0; i < RTBIT_ITEM_COUNT; i++) {
        uint64_t bit = (uint64_t)1 << (unsigned)i;
        if ((fresh & bit) != 0u) {
            (void)evt_alert(ALERT_RUNTIME_BIT_FAILURE, item_name(i), NULL);
        }
        if ((failing & bit) && k + 2u < sizeof list) {
            if (k > 0u) {
                list[k++] = ' ';
            }
            k += txt_copy(list + k, sizeof list - k, item_name(i));
        }
    }
    s_failing = failing;
    if (failing != 0u) {
        s_latched = true;
    }
    s_runs++;
    /* the pass's duration (the ENTRY and EXIT records share the frame's
     * time), in microseconds with one decimal, in the name column */
    char dur[EVT_NAME_LEN];
    const uint64_t cycles = port_cycles() - t0;
    const double tenths_f = (double)cycles * 10.0 / port_cycles_per_us() + 0.5;
    uint64_t tenths = (uint64_t)tenths_f;
    k = txt_fmt_uint(dur, sizeof dur - 5u, tenths / 10u);
    dur[k++] = '.';
    const uint64_t digit = tenths % 10u;
    dur[k++] = (char)('0' + (int)digit);
    (void)txt_copy(dur + k, sizeof dur - k, "us");
    (void)evt_dx(DX_EV_RTBIT_EXIT, dur, failing != 0u ? list : "PASS");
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

bool rtbit_latched(void)
{
    return s_latched;
}

void rtbit_clear_latch(void)
{
    s_latched = false;
}
