/* test_trace.c - the trace rows (trace.h): the header's columns, a row
 * with 12 significant digits, the exact form (every double as the 16 hex
 * digits of its IEEE-754 bits, formatted without stdio) read back to the
 * same bits, and a buffer too short refused with -ENOSPC in both forms,
 * never overrun. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nav.h"
#include "simtime.h"
#include "tcheck.h"
#include "trace.h"

#define NVAL 19

static trace_sample_t sample(void)
{
    trace_sample_t s = {
        .frame = 390625, .t_s = 1000.0, .gmt_ms = 12u * 3600000u + 16u * 60000u + 40000u + 5u,
        .roll_deg = 1.5, .pitch_deg = -2.25, .yaw_deg = 0.1, .heading_deg = 359.999999999,
        .course_deg = 90, .roll_rate_dps = 1e-9, .pitch_rate_dps = -1e20,
        .heading_rate_dps = 0, .speed_kt = 12.345678901234, .surge_ft = -0.0,
        .sway_ft = 3, .heave_ft = 4, .vel_n_fps = 5, .vel_e_fps = 6, .vel_z_fps = 7,
        .vi_n_ft = 8, .vi_e_ft = 9, .lat_deg = 45.123456789012, .lon_deg = -122.5,
        .nav_mode = (uint8_t)NAV_UNAIDED,
    };
    return s;
}

static void test_header(void)
{
    const char *h = trace_header();
    size_t n = strlen(h);
    CHECK(n > 0 && h[n - 1] == '\n');
    int commas = 0;
    for (size_t i = 0; i < n; i++) {
        commas += h[i] == ',';
    }
    CHECK_EQ(commas, 3 + NVAL);         /* frame, t, gmt, 19 values and the mode */
    CHECK(strncmp(h, "frame,t,gmt,roll,", 17) == 0);
    CHECK(strstr(h, ",latitude,longitude,nav_mode\n") != NULL);
}

static void test_decimal(void)
{
    trace_sample_t s = sample();
    char buf[640];
    int n = trace_format(&s, 0, buf, sizeof buf);
    const char *want = "390625,1000,12:16:40.005,1.5,-2.25,0.1,359.999999999,90,1e-09,-1e+20,"
                       "0,12.3456789012,-0,3,4,5,6,7,8,9,45.123456789,-122.5,UNAIDED\n";
    CHECK_STR(buf, want);
    CHECK_EQ(n, (int)strlen(want));
    /* the smallest buffer that holds it: the row with its newline, and the NUL */
    char small[640];
    memset(small, 'x', sizeof small);
    CHECK_EQ(trace_format(&s, 0, small, (size_t)n), -ENOSPC);
    CHECK_EQ(small[n], 'x');                          /* nothing beyond len */
    CHECK_EQ(trace_format(&s, 0, small, (size_t)n + 1), n);
    CHECK_STR(small, want);
    /* far too short: cut in the first columns, in the middle of the values */
    memset(small, 'x', sizeof small);
    CHECK_EQ(trace_format(&s, 0, small, 8), -ENOSPC);
    CHECK_EQ(small[8], 'x');
    CHECK_EQ(trace_format(&s, 0, small, 40), -ENOSPC);
    CHECK_EQ(small[40], 'x');
    /* the mode's word in the last column; a value that is no mode: "?" */
    s.nav_mode = (uint8_t)NAV_AIDED;
    CHECK(trace_format(&s, 0, buf, sizeof buf) > 0 && strstr(buf, ",-122.5,AIDED\n") != NULL);
    s.nav_mode = 7;
    CHECK(trace_format(&s, 0, buf, sizeof buf) > 0 && strstr(buf, ",-122.5,?\n") != NULL);
}

static uint64_t bits(double v)
{
    uint64_t b;
    memcpy(&b, &v, sizeof b);
    return b;
}

/* read 16 hex digits after a comma at *p */
static int hex_field(const char **p, uint64_t *out)
{
    if (**p != ',') {
        return 0;
    }
    (*p)++;
    uint64_t v = 0;
    for (int i = 0; i < 16; i++) {
        char c = (*p)[i];
        int d = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
        if (d < 0) {
            return 0;
        }
        v = v << 4 | (uint64_t)d;
    }
    *p += 16;
    *out = v;
    return 1;
}

static void test_exact(void)
{
    trace_sample_t s = sample();
    char buf[640];
    int n = trace_format(&s, 1, buf, sizeof buf);
    CHECK_EQ(n, (int)strlen(buf));
    CHECK(n > 0 && buf[n - 1] == '\n');
    const char *p = buf;
    CHECK(strncmp(p, "390625,", 7) == 0);
    p += 6;
    uint64_t t;
    CHECK(hex_field(&p, &t) && t == bits(1000.0));
    CHECK(strncmp(p, ",12:16:40.005", 13) == 0);
    p += 13;
    const double want[NVAL] = {s.roll_deg, s.pitch_deg, s.yaw_deg, s.heading_deg,
                               s.course_deg, s.roll_rate_dps, s.pitch_rate_dps,
                               s.heading_rate_dps, s.speed_kt, s.surge_ft, s.sway_ft,
                               s.heave_ft, s.vel_n_fps, s.vel_e_fps, s.vel_z_fps,
                               s.vi_n_ft, s.vi_e_ft, s.lat_deg, s.lon_deg};
    int same = 1;
    for (int i = 0; i < NVAL; i++) {
        uint64_t b = 0;
        same &= hex_field(&p, &b) && b == bits(want[i]);
    }
    CHECK(same);
    CHECK_STR(p, ",UNAIDED\n");
    /* -0.0 keeps its sign bit, which %.12g also shows but a parse loses */
    CHECK(strstr(buf, ",8000000000000000,") != NULL);

    /* frame 0 and the largest frame: 1 and 20 digits */
    s.frame = 0;
    CHECK(trace_format(&s, 1, buf, sizeof buf) > 0 && strncmp(buf, "0,", 2) == 0);
    s.frame = UINT64_MAX;
    n = trace_format(&s, 1, buf, sizeof buf);
    CHECK(n > 0 && strncmp(buf, "18446744073709551615,", 21) == 0);
    /* the exact form needs room for its longest row before it starts */
    const size_t need = 20u + 17u + 13u + 17u * NVAL + 9u + 2u;
    CHECK((size_t)n + 1 <= need);
    memset(buf, 'x', sizeof buf);
    CHECK_EQ(trace_format(&s, 1, buf, need - 1), -ENOSPC);
    CHECK_EQ(buf[0], 'x');
    CHECK_EQ(trace_format(&s, 1, buf, need), n);
}

/* The error model's true_ twins (ERRORS = 1): the header's extra columns,
 * and a row with has_true ends with the eleven twins, in both forms; a
 * row without keeps its 23 fields. */
static void test_true_twins(void)
{
    const char *h = trace_header_errors();
    CHECK(strncmp(h, trace_header(), strlen(trace_header()) - 1u) == 0);
    CHECK(strstr(h, ",nav_mode,true_roll,true_pitch,true_heading,true_course,true_speed,"
                    "true_v_n,true_v_e,true_vi_n,true_vi_e,true_latitude,true_longitude\n") != NULL);
    CHECK_STR(trace_header_for(0), trace_header());
    CHECK_STR(trace_header_for(1), h);
    trace_sample_t s = sample();
    s.has_true = 1u;
    for (int i = 0; i < TRACE_TRUE_N; i++) {
        s.truth.v[i] = 100.0 + i;
    }
    char buf[640];
    int n = trace_format(&s, 0, buf, sizeof buf);
    CHECK(n > 0 && strstr(buf, ",UNAIDED,100,101,102,103,104,105,106,107,108,109,110\n") != NULL);
    n = trace_format(&s, 1, buf, sizeof buf);
    CHECK(n > 0);
    const char *p = strstr(buf, ",UNAIDED");
    CHECK(p != NULL);
    if (p != NULL) {
        p += 8;
        int same = 1;
        for (int i = 0; i < TRACE_TRUE_N; i++) {
            uint64_t b = 0;
            same &= hex_field(&p, &b) && b == bits(100.0 + i);
        }
        CHECK(same);
        CHECK_STR(p, "\n");
    }
    /* the decimal form: a buffer that holds the row but not its twins */
    n = trace_format(&s, 0, buf, sizeof buf);
    CHECK_EQ(trace_format(&s, 0, buf, (size_t)n - 20u), -ENOSPC);
    CHECK_EQ(trace_format(&s, 0, buf, (size_t)n + 1u), n);
    /* the exact form's room counts the twins */
    const size_t need = 20u + 17u + 13u + 17u * (NVAL + TRACE_TRUE_N) + 9u + 2u;
    CHECK_EQ(trace_format(&s, 1, buf, need - 1), -ENOSPC);
    CHECK(trace_format(&s, 1, buf, need) > 0);
    s.has_true = 0u;
    n = trace_format(&s, 0, buf, sizeof buf);
    CHECK(n > 0 && strstr(buf, ",UNAIDED\n") != NULL);
}

int main(void)
{
    test_header();
    test_decimal();
    test_exact();
    test_true_twins();
    return tcheck_done();
}
