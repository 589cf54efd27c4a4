/* test_misc_edges.c - small corners of the shared helpers, each with its
 * answer: reading a message field from a buffer that is not its message;
 * the GMT text into no room and a parse of no text or a bad separator;
 * case folding of the characters past 'z'; a number cut to its room; the
 * runtime BIT's navigation frame check and its item name; the executive's
 * "ok"; a wrap of a tiny negative angle that rounds to 360; the NMEA
 * sampling of a frame that does not advance. */
#include <errno.h>
#include <string.h>

#include "evt.h"
#include "exec.h"
#include "motion.h"
#include "msg.h"
#include "nmea_feed.h"
#include "rtbit.h"
#include "simtime.h"
#include "tcheck.h"
#include "txt.h"

static void test_msg(void)
{
    double v[MSG_F_COUNT];
    memset(v, 0, sizeof v);
    msg_buf_t att, nav;
    CHECK_EQ(msg_build(&att, MSG_TYPE_ATTITUDE, v, NULL), 0);
    CHECK_EQ(msg_build(&nav, MSG_TYPE_NAV, v, NULL), 0);
    double out = -1;
    CHECK_EQ(msg_get_field(&att, MSG_F_ROLL, &out), 0);
    CHECK(out == 0.0);
    CHECK_EQ(msg_get_field(&att, (msg_field_id_t)MSG_F_COUNT, &out), -EINVAL);
    CHECK_EQ(msg_get_field(&nav, MSG_F_ROLL, &out), -EINVAL);      /* not its message */
    msg_buf_t cut = att;
    cut.n--;
    CHECK_EQ(msg_get_field(&cut, MSG_F_ROLL, &out), -EINVAL);
    msg_buf_t retyped = att;
    retyped.w[0] = (uint16_t)((MSG_TYPE_NAV << 8) | (att.w[0] & 0xFFu));
    CHECK_EQ(msg_get_field(&retyped, MSG_F_ROLL, &out), -EINVAL);

    /* runtime BIT: a navigation buffer with a damaged header */
    uint64_t failing = 0;
    msg_buf_t bad = nav;
    bad.w[0] ^= 0x0100u;
    CHECK(rtbit_check(&bad, MSG_TYPE_NAV, &failing) > 0);
    CHECK(failing & ((uint64_t)1 << RTBIT_ITEM_NAV_FRAME));
    CHECK(!(failing & ((uint64_t)1 << RTBIT_ITEM_ATT_FRAME)));
    evt_init(false);
    rtbit_init();
    CHECK(rtbit_pass(&att, &bad) > 0);
    evt_t e;
    int named = 0;
    while (evt_pop(&e)) {
        named += e.kind == EVT_ALERT && strcmp(e.name, "NAVIGATION_FRAME") == 0;
    }
    CHECK_EQ(named, 1);
    CHECK(rtbit_latched());
}

static void test_text(void)
{
    char b[16];
    strcpy(b, "x");
    CHECK(simtime_fmt_gmt(1000, b, 0) == b);
    CHECK_STR(b, "x");                           /* no room: untouched */
    CHECK(simtime_fmt_gmt(1000, b, 5) == b);
    CHECK_STR(b, "");
    uint32_t ms = 0;
    CHECK_EQ(simtime_parse_gmt(NULL, &ms), -EINVAL);
    CHECK_EQ(simtime_parse_gmt("12:34-56", &ms), -EINVAL);
    CHECK_EQ(simtime_parse_gmt("12-34:56", &ms), -EINVAL);
    CHECK_EQ(simtime_parse_gmt("12:34:56", &ms), 0);
    CHECK_EQ(ms, 45296000u);

    char n[32];
    CHECK_EQ(txt_normalize("a{b} ~z", 7, n, sizeof n), 6);
    CHECK_STR(n, "A{B}~Z");
    CHECK_EQ(txt_fmt_uint(n, 3, 12345), 2u);     /* the room for two digits and NUL */
    CHECK_STR(n, "12");
    CHECK_EQ(txt_fmt_uint(n, sizeof n, UINT64_MAX), 20u);
    CHECK_STR(n, "18446744073709551615");
    CHECK_EQ(txt_fmt_uint(n, 1, 7), 0u);
    CHECK_STR(n, "");
}

static void test_small(void)
{
    CHECK_STR(exec_strerror(0), "ok");
    CHECK(motion_wrap360(-1e-20) == 0.0);        /* -1e-20 + 360 rounds to 360 */
    CHECK(motion_wrap360(-90.0) == 270.0);
    /* a frame that does not advance (or goes back): treated as a first */
    uint64_t prev = 100;
    CHECK_EQ(nmea_feed_due(0, &prev, 100), NMEA_RATE_10HZ | NMEA_RATE_1HZ);
    CHECK_EQ(nmea_feed_due(0, &prev, 50), NMEA_RATE_10HZ | NMEA_RATE_1HZ);
    CHECK_EQ(nmea_feed_due(0, &prev, 101), 0);
}

int main(void)
{
    test_msg();
    test_text();
    test_small();
    return tcheck_done();
}
