/* test_simtime.c - the frame-counted clock (motion.md 1): t = n x 2.56 ms
 * from the integer counter with no drift over 24 h, GMT = GMT0 + t modulo
 * 24 h (rounded to the nearest ms), the hh:mm:ss.mmm text and its parser.
 * References are computed here in long double or integer arithmetic. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "simtime.h"
#include "tcheck.h"

#define DAY_FRAMES 33750000ull      /* 86400 s / 2.56 ms, exactly */
#define DAY_MS 86400000ull

/* GMT reference: n x 2.56 ms is n x 2560 us; to the nearest ms. n x 2560 us
 * is never an odd multiple of 500 us (2560 n mod 1000 is even x 10), so there
 * are no ties to worry about. */
static uint32_t ref_gmt(uint32_t gmt0, uint64_t n)
{
    long double t_ms = (long double)n * 2.56L;
    uint64_t ms = (uint64_t)llroundl(t_ms);
    return (uint32_t)((gmt0 + ms) % DAY_MS);
}

static void test_time_from_counter(void)
{
    CHECK(simtime_s(0) == 0.0);
    CHECK(simtime_us(1) == 2560u);
    CHECK(simtime_s(1) == 0.00256);
    CHECK(simtime_s(16) == 0.04096);
    CHECK(simtime_s(508) == 1.30048);
    CHECK(simtime_s(384) == 0.98304);
    /* 24 h of frames is exactly 86400 s: no drift */
    CHECK(simtime_s(DAY_FRAMES) == 86400.0);
    CHECK(simtime_us(DAY_FRAMES) == 86400000000ull);
    CHECK(simtime_s(10 * DAY_FRAMES) == 864000.0);

    /* every frame of a day: t within half an ulp of n x 0.00256 (one
     * rounding), and strictly increasing */
    long double worst = 0.0L;
    uint64_t bad_inc = 0;
    double prev = -1.0;
    for (uint64_t n = 0; n <= DAY_FRAMES; n++) {
        double t = simtime_s(n);
        long double exact = (long double)n * 2560.0L / 1000000.0L;
        long double err = fabsl((long double)t - exact);
        long double half_ulp = (long double)nextafter(t, INFINITY) - (long double)t;
        half_ulp *= 0.5L;
        if (err > half_ulp * 1.0001L && err > worst) {
            worst = err;
        }
        if (!(t > prev)) {
            bad_inc++;
        }
        prev = t;
    }
    CHECK(worst == 0.0L);
    CHECK_EQ(bad_inc, 0);

    /* the naive sum drifts, which is why the counter is used: the same day
     * accumulated 0.00256 at a time is off by more than a microsecond */
    double acc = 0.0;
    for (uint64_t n = 0; n < DAY_FRAMES; n++) {
        acc += 0.00256;
    }
    CHECK(fabs(acc - 86400.0) > 1e-6);
    CHECK(fabs(simtime_s(DAY_FRAMES) - 86400.0) == 0.0);

    /* far beyond a day (a year of frames) still exact in microseconds */
    uint64_t year = 365ull * DAY_FRAMES;
    CHECK(simtime_us(year) == 365ull * 86400000000ull);
    CHECK(simtime_s(year) == 365.0 * 86400.0);

    /* random frames: us exact, s within half an ulp */
    tcheck_seed(0x51D71E);
    for (int i = 0; i < 10000; i++) {
        uint64_t n = (uint64_t)tcheck_uniform(0.0, 1e12);
        CHECK(simtime_us(n) == n * 2560ull);
        long double exact = (long double)n * 2560.0L / 1000000.0L;
        double t = simtime_s(n);
        long double ulp = (long double)nextafter(t, INFINITY) - (long double)t;
        CHECK(fabsl((long double)t - exact) <= 0.5001L * ulp);
    }
}

static void test_gmt(void)
{
    /* hand-computed values */
    const uint32_t noon = 12u * 3600000u;
    CHECK_EQ(simtime_gmt_ms(noon, 0), noon);
    CHECK_EQ(simtime_gmt_ms(noon, 1), noon + 3);          /* 2.56 ms -> 3 */
    CHECK_EQ(simtime_gmt_ms(noon, 2), noon + 5);          /* 5.12 ms -> 5 */
    CHECK_EQ(simtime_gmt_ms(noon, 1000), 43202560u);      /* vectors.md TIME_TAG */
    CHECK_EQ(simtime_gmt_ms(noon, 390625), noon + 1000000u);  /* exactly 1000 s */
    /* 23:59:59.000 + 2.56 s wraps to 00:00:01.560 */
    CHECK_EQ(simtime_gmt_ms(86399000u, 1000), 1560u);
    /* 24 h later: the same GMT, to the ms */
    CHECK_EQ(simtime_gmt_ms(noon, DAY_FRAMES), noon);
    CHECK_EQ(simtime_gmt_ms(noon, 7 * DAY_FRAMES), noon);
    CHECK_EQ(simtime_gmt_ms(0, DAY_FRAMES / 2), 43200000u);
    /* 12 h after noon is midnight */
    CHECK_EQ(simtime_gmt_ms(noon, DAY_FRAMES / 2), 0u);
    CHECK_EQ(simtime_gmt_ms(86399999u, 0), 86399999u);

    /* every frame of a day from 12:00:00: the reference, in range, and it
     * wraps exactly once (at 12 h) */
    uint64_t bad = 0, out_of_range = 0, wraps = 0;
    uint32_t prev = noon;
    for (uint64_t n = 0; n <= DAY_FRAMES; n++) {
        uint32_t g = simtime_gmt_ms(noon, n);
        if (g != ref_gmt(noon, n)) {
            bad++;
        }
        if (g >= DAY_MS) {
            out_of_range++;
        }
        if (g < prev) {
            wraps++;
        }
        prev = g;
    }
    CHECK_EQ(bad, 0);
    CHECK_EQ(out_of_range, 0);
    CHECK_EQ(wraps, 1);

    /* random start times and frames, several days on */
    tcheck_seed(77);
    for (int i = 0; i < 20000; i++) {
        uint32_t g0 = (uint32_t)tcheck_uniform(0.0, 86399999.999);
        uint64_t n = (uint64_t)tcheck_uniform(0.0, 10.0 * (double)DAY_FRAMES);
        CHECK_EQ(simtime_gmt_ms(g0, n), ref_gmt(g0, n));
    }
}

static void test_frames(void)
{
    CHECK_EQ(simtime_frames(86400.0), DAY_FRAMES);
    CHECK_EQ(simtime_frames(1.0), 391);          /* 390.625 */
    CHECK_EQ(simtime_frames(0.00256), 1);
    CHECK_EQ(simtime_frames(0.0), 0);
    CHECK_EQ(simtime_frames(-5.0), 0);
    CHECK_EQ(simtime_frames(NAN), 0);
    CHECK_EQ(simtime_frames(600.0), 234375);
    CHECK_EQ(simtime_frames(1.30048), 508);
}

static void test_format_parse(void)
{
    char buf[16];
    CHECK_STR(simtime_fmt_gmt(0, buf, sizeof buf), "00:00:00.000");
    CHECK_STR(simtime_fmt_gmt(86399999u, buf, sizeof buf), "23:59:59.999");
    CHECK_STR(simtime_fmt_gmt(43202560u, buf, sizeof buf), "12:00:02.560");
    CHECK_STR(simtime_fmt_gmt(3723004u, buf, sizeof buf), "01:02:03.004");
    /* a full day wraps */
    CHECK_STR(simtime_fmt_gmt(86400000u + 1u, buf, sizeof buf), "00:00:00.001");
    /* exactly 13 bytes fit; 12 do not */
    char b13[13];
    CHECK_STR(simtime_fmt_gmt(45296789u, b13, sizeof b13), "12:34:56.789");
    char b12[12];
    memset(b12, 'x', sizeof b12);
    CHECK_STR(simtime_fmt_gmt(45296789u, b12, sizeof b12), "");

    uint32_t ms = 1;
    CHECK_EQ(simtime_parse_gmt("00:00:00", &ms), 0);
    CHECK_EQ(ms, 0);
    CHECK_EQ(simtime_parse_gmt("23:59:59", &ms), 0);
    CHECK_EQ(ms, 86399000u);
    CHECK_EQ(simtime_parse_gmt("12:34:56.789", &ms), 0);
    CHECK_EQ(ms, 45296789u);
    CHECK_EQ(simtime_parse_gmt("23:59:59.999", &ms), 0);
    CHECK_EQ(ms, 86399999u);
    static const char *bad[] = {
        "24:00:00", "12:60:00", "12:00:60", "1:00:00", "12:0:00", "12:00:0",
        "12:00:00.5", "12:00:00.", "12:00:00.1234", "12:00:00x", "12-00-00",
        "", "aa:bb:cc", " 12:00:00", "12:00:00 ", "-1:00:00",
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        ms = 4242;
        int rc = simtime_parse_gmt(bad[i], &ms);
        if (rc != -EINVAL) {
            fprintf(stderr, "accepted bad GMT \"%s\"\n", bad[i]);
        }
        CHECK_EQ(rc, -EINVAL);
        CHECK_EQ(ms, 4242);   /* unchanged on error */
    }
    CHECK_EQ(simtime_parse_gmt(NULL, &ms), -EINVAL);

    /* round trip of every second of the day */
    uint64_t bad_rt = 0;
    for (uint32_t s = 0; s < 86400u; s++) {
        char t[16];
        uint32_t back = 0;
        simtime_fmt_gmt(s * 1000u + s % 1000u, t, sizeof t);
        if (simtime_parse_gmt(t, &back) != 0 || back != s * 1000u + s % 1000u) {
            bad_rt++;
        }
    }
    CHECK_EQ(bad_rt, 0);
}

static void test_now(void)
{
    uint64_t f = 0;
    uint32_t g = 0;
    simtime_set_now(123456789ull, 4321u);
    simtime_now(&f, &g);
    CHECK_EQ(f, 123456789ull);
    CHECK_EQ(g, 4321u);
}

int main(void)
{
    test_time_from_counter();
    test_gmt();
    test_frames();
    test_format_parse();
    test_now();
    return tcheck_done();
}
