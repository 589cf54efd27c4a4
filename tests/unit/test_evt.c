/* test_evt.c - the frame -> background event queue (evt.h): usable before
 * evt_init (the first post initializes it; a pop finds nothing), every
 * event stamped with the frame and GMT current when posted, the
 * conveniences fill the fields they say, a full queue drops and counts in
 * real time, and in virtual time the producer waits (port_yield) until the
 * background has made room, losing and counting nothing. */
#include <string.h>

#include "evt.h"
#include "simtime.h"
#include "tcheck.h"
#include "test_port.h"

#define QLEN 256u      /* INS_EVT_QUEUE_LEN */

static void test_before_init(void)
{
    evt_t e;
    CHECK(!evt_pop(&e));
    CHECK_EQ(evt_dropped(), 0u);
    CHECK_EQ(evt_pending(), 0u);
    /* the first post initializes the queue (non-blocking) */
    simtime_set_now(77, 4000);
    CHECK(evt_simple(EVT_CONSOLE, EVT_CON_QUIT, NULL));
    CHECK_EQ(evt_pending(), 1u);
    CHECK(evt_pop(&e));
    CHECK(e.kind == EVT_CONSOLE && e.code == EVT_CON_QUIT);
    CHECK(e.frame == 77u && e.gmt_ms == 4000u);
    CHECK_EQ(evt_pending(), 0u);
}

static void test_fields(void)
{
    evt_init(false);
    evt_t e;
    simtime_set_now(1, 10);
    CHECK(evt_alert(ALERT_NAK_RECEIVED, "NAME", "text"));
    simtime_set_now(2, 20);
    CHECK(evt_alert_value(ALERT_INVALID_SET, "ROLL_AMPLITUDE", 99.5));
    simtime_set_now(3, 30);
    CHECK(evt_dx(DX_EV_PARAM, "P", "t"));
    CHECK(evt_dx_value(DX_EV_FAULT, "F", -1.25));
    CHECK(evt_reply("SPEED", "12 kt", true, 12.0));
    CHECK(evt_reply(NULL, NULL, false, 0.0));
    /* names and texts longer than the fields are cut, NUL-terminated */
    CHECK(evt_alert(ALERT_NAK_RECEIVED, "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789",
                    "0123456789012345678901234567890123456789012345678901234567890"));
    CHECK_EQ(evt_pending(), 7u);

    CHECK(evt_pop(&e));
    CHECK(e.kind == EVT_ALERT && e.code == ALERT_NAK_RECEIVED && !e.has_value);
    CHECK_STR(e.name, "NAME");
    CHECK_STR(e.text, "text");
    CHECK(e.frame == 1u && e.gmt_ms == 10u);
    CHECK(evt_pop(&e));
    CHECK(e.kind == EVT_ALERT && e.code == ALERT_INVALID_SET && e.has_value && e.value == 99.5);
    CHECK_STR(e.text, "");
    CHECK(e.frame == 2u && e.gmt_ms == 20u);
    CHECK(evt_pop(&e));
    CHECK(e.kind == EVT_DX && e.code == DX_EV_PARAM && !e.has_value);
    CHECK(evt_pop(&e));
    CHECK(e.kind == EVT_DX && e.code == DX_EV_FAULT && e.has_value && e.value == -1.25);
    CHECK(e.frame == 3u && e.gmt_ms == 30u);
    CHECK(evt_pop(&e));
    CHECK(e.kind == EVT_REPLY && e.code == 0 && e.has_value && e.value == 12.0);
    CHECK_STR(e.name, "SPEED");
    CHECK_STR(e.text, "12 kt");
    CHECK(evt_pop(&e));
    CHECK(e.kind == EVT_REPLY && !e.has_value && e.name[0] == '\0' && e.text[0] == '\0');
    CHECK(evt_pop(&e));
    CHECK_EQ(strlen(e.name), EVT_NAME_LEN - 1);
    CHECK_EQ(strlen(e.text), EVT_TEXT_LEN - 1);
    CHECK(strncmp(e.name, "ABCDEFGHIJKLMNOPQRSTUVW", EVT_NAME_LEN - 1) == 0);
    CHECK(!evt_pop(&e));
}

static void test_full_drops(void)
{
    evt_init(false);
    for (unsigned i = 0; i < QLEN; i++) {
        CHECK(evt_simple(EVT_DX_CTRL, (uint16_t)i, NULL));
    }
    CHECK_EQ(evt_pending(), QLEN);
    CHECK(!evt_simple(EVT_DX_CTRL, 999, NULL));
    CHECK(!evt_simple(EVT_DX_CTRL, 998, NULL));
    CHECK_EQ(evt_dropped(), 2u);
    evt_t e;
    unsigned n = 0, bad = 0;
    while (evt_pop(&e)) {
        bad += e.code != n;
        n++;
    }
    CHECK_EQ(n, QLEN);
    CHECK_EQ(bad, 0u);
}

/* virtual time: the background (here the yield hook) takes one event per
 * yield; the producer waits and loses nothing */
static unsigned s_yields, s_taken;
static evt_t s_first_taken;

static void drain_one(void)
{
    evt_t e;
    s_yields++;
    if (s_yields >= 3 && evt_pop(&e)) {       /* the background is slow to come */
        if (s_taken++ == 0) {
            s_first_taken = e;
        }
    }
}

static void test_blocking(void)
{
    evt_init(true);
    uint32_t dropped0 = evt_dropped();
    for (unsigned i = 0; i < QLEN; i++) {
        CHECK(evt_simple(EVT_DX_CTRL, (uint16_t)i, NULL));
    }
    CHECK_EQ(s_yields, 0u);      /* room all along: no wait */
    test_set_yield_hook(drain_one);
    CHECK(evt_simple(EVT_DX_CTRL, 1000, NULL));
    test_set_yield_hook(NULL);
    CHECK_EQ(s_yields, 3u);
    CHECK_EQ(s_taken, 1u);
    CHECK_EQ(s_first_taken.code, 0u);        /* the oldest went first */
    CHECK_EQ(evt_dropped(), dropped0);       /* nothing counted as lost */
    CHECK_EQ(evt_pending(), QLEN);
    evt_t e;
    uint16_t last = 0;
    while (evt_pop(&e)) {
        last = e.code;
    }
    CHECK_EQ(last, 1000u);
}

int main(void)
{
    test_before_init();
    test_fields();
    test_full_drops();
    test_blocking();
    return tcheck_done();
}
