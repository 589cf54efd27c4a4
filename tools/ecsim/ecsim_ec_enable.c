/* ecsim_ec_enable.c - enabling (interface.md 4.4) and the selection: the
 * test message, the retries, disabling, the select data once enabled. */
#include <string.h>

#include "ecsim_ec.h"

#define ENABLE_RETRY_NS (1000 * NS_PER_MS)    /* a failed enabling is retried */

void ec_submit_select(ecsim_t *ec, uint16_t sel, ecsim_purpose_t purpose, uint64_t now)
{
    ecsim_xfer_t x;
    memset(&x, 0, sizeof x);
    x.purpose = purpose;
    x.ef = PIO_EF_SOM;
    x.sel = sel;
    x.what = "select data";
    msg_build_select(&x.m, sel);
    ec_out_submit(ec, &x, now);
}

void ec_enable_start(ecsim_t *ec, uint64_t now, bool attn2, bool bad_test)
{
    ec_out_abort(ec);
    ec_in_abort(ec);
    ec_periods_break(ec);
    ec->got_ins_test = false;
    ec->sel_in_force = 0;       /* the INS resets it when enabling starts */
    ec->retry_at_ns = 0;
    ec->reenable_at_ns = 0;
    ec_set_state(ec, EC_DOWN, now);
    if (attn2) {
        ec_send_ef(ec, PIO_EF_ATTN2);
    }
    ec->enable_attempts++;
    if (ec->t_first_sotm_ns == 0) {
        ec->t_first_sotm_ns = now;
    }
    if (ec->badtest_attempts_left > 0) {
        ec->badtest_attempts_left--;
        bad_test = true;
    }
    ecsim_xfer_t x;
    memset(&x, 0, sizeof x);
    x.purpose = OT_TEST;
    x.ef = PIO_EF_SOTM;
    x.what = "test message";
    msg_build_test(&x.m);
    if (bad_test) {
        x.m.w[5] ^= 0x0001;     /* 0xFF00 -> 0xFF01: Invalid Test Pattern */
        x.expect_nak = true;
    }
    ec_note(ec, now, "-> %sSOTM + %stest message (enabling, attempt %u)", attn2 ? "ATTN2, " : "",
            bad_test ? "bad " : "", ec->enable_attempts);
    ec_out_submit(ec, &x, now);
}

void ec_enable_retry_later(ecsim_t *ec, uint64_t now)
{
    ec_set_state(ec, EC_DOWN, now);
    ec_out_abort(ec);
    ec_in_abort(ec);
    ec->retry_at_ns = now + ENABLE_RETRY_NS;
}

void ec_go_disabled(ecsim_t *ec, uint64_t now)
{
    ec_in_abort(ec);
    ec_out_abort(ec);
    ec->sel_in_force = 0;
    ec_periods_break(ec);
    ec_set_state(ec, EC_DISABLED, now);
}

void ec_became_enabled(ecsim_t *ec, uint64_t now)
{
    ec_set_state(ec, EC_ENABLED, now);
    ec->enabled_count++;
    if (ec->t_enabled_first_ns == 0) {
        ec->t_enabled_first_ns = now;
    }
    ec->last_msg_ns = now;
    ec->sel_time_ns = now;
    if (ec->select >= 0) {
        ec_submit_select(ec, (uint16_t)ec->select, OT_SELECT, now);
    }
}
