/* test_ins_feeds.c - the two sample feeds the frame fills for the
 * background, run in virtual time by the INS's own schedule:
 *  - the NMEA samples (nmea_feed.h): off until given storage (the task
 *    then does nothing); one sample in the first frame of every 100 ms of
 *    GMT, flagged 1 Hz in the first frame of every second, with that
 *    frame's GMT and UTC date (across midnight) and the state the frame
 *    left; a full queue drops and counts in real time, and in virtual time
 *    (block_when_full) the frame waits for the background and loses none;
 *  - the trace samples (trace_every): every n-th frame, the frame's time,
 *    GMT and state; the same full-queue behaviour. */
#include <errno.h>
#include <math.h>
#include <string.h>

#include "evt.h"
#include "ins.h"
#include "nmea_feed.h"
#include "simtime.h"
#include "tcheck.h"
#include "test_port.h"

#define GMT_2359 (23u * 3600000u + 59u * 60000u)

static void boot(uint32_t gmt0, uint32_t trace_every, bool block)
{
    ins_config_t cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.sea_state = 4;
    cfg.gmt0_ms = gmt0;
    cfg.trace_every = trace_every;
    cfg.block_when_full = block;
    CHECK_EQ(ins_init(&cfg, 0, NULL), 0);
}

/* ms since midnight of day 0 at frame f, rounded to the nearest ms
 * (n x 2.56 ms is never a tie) */
static uint64_t ms_at(uint32_t gmt0, uint64_t f)
{
    return gmt0 + (uint64_t)llroundl((long double)f * 2.56L);
}

static nmea_sample_t s_store[1024];

static void test_nmea_off(void)
{
    nmea_sample_t s;
    CHECK(!nmea_feed_pop(&s));
    CHECK_EQ(nmea_feed_dropped(), 0u);
    boot(0, 0, false);
    for (uint64_t f = 0; f < 100; f++) {
        ins_frame(NULL, f);
    }
    CHECK(!nmea_feed_pop(&s));
    CHECK_EQ(nmea_feed_pushed(), 0u);
    CHECK_EQ(nmea_feed_init(s_store, 1000, 0), -EINVAL);    /* not a power of two */
    CHECK(!nmea_feed_pop(&s));
}

static void test_nmea_samples(void)
{
    const uint32_t gmt0 = GMT_2359 + 59000u;     /* 23:59:59.000 */
    boot(gmt0, 0, false);
    CHECK_EQ(nmea_feed_init(s_store, 1024, 19000), 0);
    int bad_when = 0, bad_what = 0, n10 = 0, n1 = 0;
    for (uint64_t f = 0; f < 800; f++) {        /* 2.048 s: midnight at 1 s */
        ins_frame(NULL, f);
        uint64_t now = ms_at(gmt0, f), prev = f > 0 ? ms_at(gmt0, f - 1) : 0;
        bool want10 = f == 0 || now / 100u != prev / 100u;
        bool want1 = f == 0 || now / 1000u != prev / 1000u;
        nmea_sample_t s;
        bool got = nmea_feed_pop(&s);
        bad_when += got != want10;
        if (!got) {
            continue;
        }
        n10++;
        n1 += want1;
        const ins_t *g = ins_state();
        bad_when += s.frame != f || s.rate != (want1 ? NMEA_RATE_10HZ | NMEA_RATE_1HZ
                                                     : NMEA_RATE_10HZ);
        bad_what += s.gmt_ms != now % 86400000u;
        bad_what += s.day != (now >= 86400000u ? 19001 : 19000);
        bad_what += s.lat_deg != motion_lat_deg(&g->motion) ||
                    s.lon_deg != motion_lon_deg(&g->motion);
        bad_what += s.heading_deg != g->motion.s.heading_deg ||
                    s.roll_deg != g->motion.s.roll_deg ||
                    s.pitch_deg != g->motion.s.pitch_deg ||
                    s.heave_ft != g->motion.s.heave_ft ||
                    s.speed_kt != g->motion.s.speed_kt ||
                    s.course_deg != g->motion.s.course_deg ||
                    s.heading_rate_dps != g->motion.s.heading_rate_dps;
        bad_what += nmea_feed_pop(&s);          /* one sample per frame at most */
    }
    CHECK_EQ(bad_when, 0);
    CHECK_EQ(bad_what, 0);
    CHECK_EQ(n10, 21);           /* 0.0 .. 2.0 s */
    CHECK_EQ(n1, 3);             /* 23:59:59, 00:00:00, 00:00:01 */
    CHECK_EQ(nmea_feed_pushed(), 21u);
    CHECK_EQ(nmea_feed_dropped(), 0u);
}

static void test_nmea_full(void)
{
    /* real time: 4 places, 40 samples due, nobody reading */
    boot(0, 0, false);
    CHECK_EQ(nmea_feed_init(s_store, 4, 0), 0);
    for (uint64_t f = 0; f < 1563; f++) {       /* 0 .. 3.99872 s: 40 samples */
        ins_frame(NULL, f);
    }
    CHECK_EQ(nmea_feed_pushed(), 4u);
    CHECK_EQ(nmea_feed_dropped(), 36u);
    nmea_sample_t s;
    CHECK(nmea_feed_pop(&s) && s.frame == 0);  /* the oldest kept */
}

/* virtual time: the background is the yield hook, taking one sample */
static unsigned s_yields;
static uint64_t s_seen[64];
static unsigned s_nseen;

static void drain_events(void)
{
    evt_t e;
    while (evt_pop(&e)) {
    }
}

static void take_nmea(void)
{
    nmea_sample_t s;
    drain_events();
    s_yields++;
    if (nmea_feed_pop(&s) && s_nseen < 64) {
        s_seen[s_nseen++] = s.frame;
    }
}

static void test_nmea_blocking(void)
{
    boot(0, 0, true);
    CHECK_EQ(nmea_feed_init(s_store, 4, 0), 0);
    test_set_yield_hook(take_nmea);
    for (uint64_t f = 0; f < 1563; f++) {
        ins_frame(NULL, f);
    }
    test_set_yield_hook(NULL);
    nmea_sample_t s;
    while (nmea_feed_pop(&s) && s_nseen < 64) {
        s_seen[s_nseen++] = s.frame;
    }
    CHECK_EQ(nmea_feed_dropped(), 0u);
    CHECK_EQ(nmea_feed_pushed(), 40u);
    CHECK_EQ(s_nseen, 40u);
    CHECK(s_yields >= 36u);         /* at least one wait per sample beyond the 4 places */
    /* every sample, in order: the first frame of each 100 ms */
    unsigned k = 0;
    int all = 1;
    for (uint64_t f = 0; f < 1563 && k < s_nseen; f++) {
        if (f == 0 || ms_at(0, f) / 100u != ms_at(0, f - 1) / 100u) {
            all &= s_seen[k++] == f;
        }
    }
    CHECK(all && k == 40u);
}

static void test_trace(void)
{
    const uint32_t gmt0 = 1000u;
    boot(gmt0, 4, false);
    trace_sample_t t;
    CHECK(!ins_trace_pop(&t));
    int bad = 0, n = 0;
    for (uint64_t f = 0; f < 200; f++) {
        ins_frame(NULL, f);
        bool got = ins_trace_pop(&t);
        bad += got != (f % 4u == 0);
        if (got) {
            n++;
            const ins_t *g = ins_state();
            bad += t.frame != f || t.t_s != simtime_s(f) ||
                   t.gmt_ms != simtime_gmt_ms(gmt0, f);
            bad += t.roll_deg != g->motion.s.roll_deg || t.yaw_deg != g->motion.s.yaw_deg ||
                   t.surge_ft != g->motion.s.surge_ft || t.vi_e_ft != g->motion.s.vi_e_ft ||
                   t.vel_z_fps != g->motion.s.vel_z_fps ||
                   t.lat_deg != motion_lat_deg(&g->motion) ||
                   t.lon_deg != motion_lon_deg(&g->motion);
        }
    }
    CHECK_EQ(bad, 0);
    CHECK_EQ(n, 50);
    CHECK_EQ(ins_trace_dropped(), 0u);
}

/* the trace queue holds 4096 samples: real time drops the rest */
static void test_trace_full(void)
{
    boot(0, 1, false);
    for (uint64_t f = 0; f < 4100; f++) {
        ins_frame(NULL, f);
    }
    CHECK_EQ(ins_trace_dropped(), 4u);
    trace_sample_t t;
    CHECK(ins_trace_pop(&t) && t.frame == 0);
}

static unsigned s_trace_yields;

static void take_trace(void)
{
    trace_sample_t t;
    drain_events();
    s_trace_yields++;
    (void)ins_trace_pop(&t);
}

static void test_trace_blocking(void)
{
    boot(0, 1, true);
    test_set_yield_hook(take_trace);
    for (uint64_t f = 0; f < 4100; f++) {
        ins_frame(NULL, f);
    }
    test_set_yield_hook(NULL);
    CHECK_EQ(ins_trace_dropped(), 0u);
    CHECK(s_trace_yields >= 4u);
    unsigned n = 0;
    trace_sample_t t, last = {0};
    while (ins_trace_pop(&t)) {
        last = t;
        n++;
    }
    CHECK_EQ(n, 4096u);
    CHECK_EQ(last.frame, 4099u);
}

int main(void)
{
    test_nmea_off();
    /* the trace first: once on, the NMEA feed stays on (and fills) */
    test_trace();
    test_trace_full();
    test_trace_blocking();
    test_nmea_samples();
    test_nmea_full();
    test_nmea_blocking();
    return tcheck_done();
}
