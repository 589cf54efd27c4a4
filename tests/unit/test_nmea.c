/* test_nmea.c - the NMEA 0183 sentences (nmea.h) and the sampling rule
 * (nmea_feed.h): checksums against published sentences, every sentence of
 * one sample byte for byte, the field formats and their resolutions (a
 * parse back of 20 000 random positions within 1e-6 minute), the
 * hemisphere and rounding cases (equator, 180/-180, carries into the
 * degrees), null fields for values that are not finite, lengths at the
 * extremes, buffer limits, the calendar, and the 10 Hz / 1 Hz sample
 * frames (also when the host timer skipped frames) and their dates across
 * midnight. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "nav.h"
#include "nmea.h"
#include "nmea_feed.h"
#include "tcheck.h"

/* the checksum of a whole "$...*HH\r\n" sentence is right */
static int sentence_ok(const char *s)
{
    size_t n = strlen(s);
    if (n < 6 || n > NMEA_MAX_CHARS || s[0] != '$' || s[n - 2] != '\r' || s[n - 1] != '\n' ||
        s[n - 5] != '*') {
        return 0;
    }
    unsigned want;
    if (sscanf(s + n - 4, "%2X", &want) != 1) {
        return 0;
    }
    return nmea_checksum(s + 1, n - 6) == want;
}

static void test_checksum(void)
{
    /* published sentences: gpsd's HDT and PTNTHTM examples, the classic
     * RMC and GGA of the NMEA FAQ */
    static const struct {
        const char *body;
        unsigned cs;
    } k[] = {
        {"HEHDT,341.8,T", 0x21},
        {"PTNTHTM,14223,N,169,N,-43,N,13641,2454", 0x15},
        {"GPRMC,225446,A,4916.45,N,12311.12,W,000.5,054.7,191194,020.3,E", 0x68},
        {"GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,", 0x47},
    };
    for (size_t i = 0; i < sizeof k / sizeof k[0]; i++) {
        CHECK_EQ(nmea_checksum(k[i].body, strlen(k[i].body)), k[i].cs);
    }
    CHECK_EQ(nmea_checksum("", 0), 0);
}

static nmea_sample_t sample(void)
{
    nmea_sample_t s;
    memset(&s, 0, sizeof s);
    s.frame = 1234;
    s.gmt_ms = 12u * 3600000u + 34u * 60000u + 56789u;   /* 12:34:56.789 */
    s.day = 19889;                                        /* 2024-06-15 */
    s.rate = NMEA_RATE_10HZ | NMEA_RATE_1HZ;
    s.lat_deg = -(33.0 + 52.128456 / 60.0);
    s.lon_deg = 151.0 + 12.345678 / 60.0;
    s.speed_kt = 12.34;
    s.course_deg = 45.67;
    s.heading_deg = 46.12;
    s.heading_rate_dps = 0.025;     /* 1.5 deg/min */
    s.roll_deg = -2.34;
    s.pitch_deg = 1.23;
    s.heave_ft = 1.5;               /* 0.4572 m */
    s.nav_mode = (uint8_t)NAV_AIDED;
    s.roll_sigma_deg = 0.02;
    s.pitch_sigma_deg = 0.02;
    s.hdg_sigma_deg = 0.05;
    return s;
}

static void test_sentences(void)
{
    /* the checksums computed independently (bash) */
    static const char *const k_want[NMEA_COUNT] = {
        [NMEA_PASHR] = "$PASHR,123456.789,46.12,T,-2.34,+1.23,+0.46,0.020,0.020,0.050,1,1*0F\r\n",
        [NMEA_GGA] = "$INGGA,123456.789,3352.128456,S,15112.345678,E,1,00,,,M,,M,,*48\r\n",
        [NMEA_RMC] = "$INRMC,123456.789,A,3352.128456,S,15112.345678,E,12.34,45.67,150624,,,A*64\r\n",
        [NMEA_VTG] = "$INVTG,45.67,T,,M,12.34,N,22.85,K,A*14\r\n",
        [NMEA_ZDA] = "$INZDA,123456.789,15,06,2024,00,00*41\r\n",
        [NMEA_VHW] = "$INVHW,46.12,T,,M,12.34,N,22.85,K*74\r\n",
        [NMEA_HDT] = "$INHDT,46.12,T*24\r\n",
        [NMEA_ROT] = "$INROT,1.50,A*15\r\n",
        [NMEA_PTNTHTM] = "$PTNTHTM,46.12,N,1.23,N,-2.34,N,,*06\r\n",
    };
    nmea_sample_t s = sample();
    char buf[NMEA_BUF_LEN];
    for (int id = 0; id < NMEA_COUNT; id++) {
        int n = nmea_format((nmea_id_t)id, &s, buf, sizeof buf);
        CHECK_EQ(n, (int)strlen(k_want[id]));
        CHECK_STR(buf, k_want[id]);
        CHECK(sentence_ok(buf));
    }
    CHECK_STR(nmea_name(NMEA_PTNTHTM), "PTNTHTM");
    CHECK_STR(nmea_name(NMEA_GGA), "GGA");
    CHECK_EQ(nmea_format(NMEA_COUNT, &s, buf, sizeof buf), -EINVAL);
    CHECK_STR(buf, "");
    /* a buffer one byte short: refused, left empty; exactly enough: fits */
    int n = (int)strlen(k_want[NMEA_RMC]);
    CHECK_EQ(nmea_format(NMEA_RMC, &s, buf, (size_t)n), -ENOSPC);
    CHECK_STR(buf, "");
    CHECK_EQ(nmea_format(NMEA_RMC, &s, buf, (size_t)n + 1), n);
    CHECK_EQ(nmea_format(NMEA_RMC, &s, NULL, 100), -ENOSPC);
}

static void test_plan(void)
{
    nmea_sample_t s = sample();
    nmea_id_t ids[NMEA_COUNT];
    static const nmea_id_t k_both[] = {NMEA_PASHR, NMEA_GGA, NMEA_RMC, NMEA_VTG, NMEA_ZDA,
                                       NMEA_VHW, NMEA_HDT, NMEA_ROT, NMEA_PTNTHTM};
    CHECK_EQ(nmea_plan(&s, ids), 9);
    for (int i = 0; i < 9; i++) {
        CHECK_EQ(ids[i], k_both[i]);
    }
    s.rate = NMEA_RATE_10HZ;
    CHECK_EQ(nmea_plan(&s, ids), 4);
    CHECK_EQ(ids[0], NMEA_PASHR);
    CHECK_EQ(ids[1], NMEA_HDT);
    CHECK_EQ(ids[2], NMEA_ROT);
    CHECK_EQ(ids[3], NMEA_PTNTHTM);
    s.rate = 0;
    CHECK_EQ(nmea_plan(&s, ids), 0);
}

static void lat_is(double deg, const char *want)
{
    char b[32];
    int n = nmea_fmt_lat(b, sizeof b, deg);
    CHECK_EQ(n, (int)strlen(want));
    if (strcmp(b, want) != 0) {
        fprintf(stderr, "lat %.17g: \"%s\", want \"%s\"\n", deg, b, want);
    }
    CHECK_STR(b, want);
}

static void lon_is(double deg, const char *want)
{
    char b[32];
    int n = nmea_fmt_lon(b, sizeof b, deg);
    CHECK_EQ(n, (int)strlen(want));
    if (strcmp(b, want) != 0) {
        fprintf(stderr, "lon %.17g: \"%s\", want \"%s\"\n", deg, b, want);
    }
    CHECK_STR(b, want);
}

static void test_hemispheres(void)
{
    /* the equator: N, also for a value that rounds to zero from the south */
    lat_is(0.0, "0000.000000,N");
    lat_is(-0.0, "0000.000000,N");
    lat_is(-1e-10, "0000.000000,N");
    lat_is(-1e-8, "0000.000001,S");     /* 0.6e-6 minute rounds to 1e-6 */
    lat_is(1e-8, "0000.000001,N");
    lat_is(45.5, "4530.000000,N");
    lat_is(-89.99, "8959.400000,S");
    lat_is(89.99, "8959.400000,N");
    /* rounding carries into the minutes and the degrees */
    lat_is(59.99999999999, "6000.000000,N");
    lat_is(9.999999999999, "1000.000000,N");
    /* 180 / -180 and the prime meridian */
    lon_is(180.0, "18000.000000,E");
    lon_is(-180.0, "18000.000000,W");
    lon_is(179.99999999999, "18000.000000,E");
    lon_is(-179.99999999999, "18000.000000,W");
    lon_is(179.999999, "17959.999940,E");
    lon_is(-179.999999, "17959.999940,W");
    lon_is(0.0, "00000.000000,E");
    lon_is(-1e-10, "00000.000000,E");
    lon_is(-0.5, "00030.000000,W");
    lon_is(7.25, "00715.000000,E");
    /* not a number: both fields null */
    lat_is(NAN, ",");
    lon_is(INFINITY, ",");
    char b[8];
    CHECK_EQ(nmea_fmt_lat(b, sizeof b, 45.0), -ENOSPC);
    CHECK_STR(b, "");
}

/* parse (d)ddmm.mmmmmm,H back to degrees */
static double parse_latlon(const char *f, int deg_digits)
{
    char d[4] = {0};
    memcpy(d, f, (size_t)deg_digits);
    double v = atof(d) + atof(f + deg_digits) / 60.0;
    const char *h = strchr(f, ',');
    return h != NULL && (h[1] == 'S' || h[1] == 'W') ? -v : v;
}

static void test_resolution(void)
{
    /* 1e-6 minute: a position within 0.5e-6 / 60 deg (8.3e-9), far inside
     * the 1e-6 deg the output promises */
    tcheck_seed(12);
    double worst = 0;
    char b[32];
    for (int i = 0; i < 10000; i++) {
        double lat = tcheck_uniform(-89.99, 89.99);
        double lon = tcheck_uniform(-180.0, 180.0);
        CHECK(nmea_fmt_lat(b, sizeof b, lat) == 13);
        double e = fabs(parse_latlon(b, 2) - lat);
        worst = e > worst ? e : worst;
        CHECK(nmea_fmt_lon(b, sizeof b, lon) == 14);
        double back = parse_latlon(b, 3);
        e = fabs(back - lon);
        if (fabs(back) == 180.0 && fabs(lon) > 179.9999) {
            e = fabs(fabs(back) - fabs(lon));
        }
        worst = e > worst ? e : worst;
    }
    CHECK(worst <= 0.5e-6 / 60.0 + 1e-12);
    printf("position: worst parse-back error %.3g deg over 20000 values\n", worst);

    /* angles and fixed-point fields: 0.01, wrapped, no "-0" */
    static const struct {
        double v;
        const char *want;
    } k_ang[] = {
        {0.0, "0.00"},       {359.994, "359.99"}, {359.996, "0.00"}, {360.0, "0.00"},
        {-0.004, "0.00"},    {-90.0, "270.00"},   {720.5, "0.50"},   {12.3456, "12.35"},
        {-359.999, "0.00"},  {180.0, "180.00"},
    };
    for (size_t i = 0; i < sizeof k_ang / sizeof k_ang[0]; i++) {
        CHECK_EQ(nmea_fmt_angle(b, sizeof b, k_ang[i].v), (int)strlen(k_ang[i].want));
        CHECK_STR(b, k_ang[i].want);
    }
    static const struct {
        double v;
        int d;
        const char *want;
    } k_fix[] = {
        {-2.3456, 2, "-2.35"}, {-0.004, 2, "0.00"}, {-0.006, 2, "-0.01"}, {0.0, 2, "0.00"},
        {40.0, 2, "40.00"},    {1.5, 0, "2"},       {-1.5, 0, "-2"},      {0.125, 3, "0.125"},
        {123.4567891, 6, "123.456789"},             {NAN, 2, ""},         {-INFINITY, 2, ""},
    };
    for (size_t i = 0; i < sizeof k_fix / sizeof k_fix[0]; i++) {
        CHECK_EQ(nmea_fmt_fixed(b, sizeof b, k_fix[i].v, k_fix[i].d), (int)strlen(k_fix[i].want));
        CHECK_STR(b, k_fix[i].want);
    }
    CHECK_EQ(nmea_fmt_fixed(b, sizeof b, 1.0, 7), -ENOSPC);
    CHECK_EQ(nmea_fmt_fixed(b, 3, 12.5, 2), -ENOSPC);
}

static void test_nulls_and_extremes(void)
{
    nmea_sample_t s = sample();
    char buf[NMEA_BUF_LEN];
    /* values that are not finite: null fields, still a valid sentence */
    s.roll_deg = NAN;
    s.heading_deg = INFINITY;
    s.lat_deg = NAN;
    CHECK(nmea_format(NMEA_PASHR, &s, buf, sizeof buf) > 0);
    s.hdg_sigma_deg = NAN;
    CHECK(strncmp(buf, "$PASHR,123456.789,,T,,+1.23,+0.46,0.020,0.020,0.050,1,1*", 56) == 0);
    CHECK(nmea_format(NMEA_PASHR, &s, buf, sizeof buf) > 0);
    CHECK(strncmp(buf, "$PASHR,123456.789,,T,,+1.23,+0.46,0.020,0.020,,1,1*", 51) == 0);
    CHECK(sentence_ok(buf));
    CHECK(nmea_format(NMEA_GGA, &s, buf, sizeof buf) > 0);
    CHECK(strncmp(buf, "$INGGA,123456.789,,,15112.345678,E,1,", 37) == 0);
    CHECK(sentence_ok(buf));

    /* the longest values: every sentence within 82 characters */
    nmea_sample_t x;
    memset(&x, 0, sizeof x);
    x.gmt_ms = 86399999u;
    x.day = 47540;      /* 2100-02-28 */
    x.rate = NMEA_RATE_10HZ | NMEA_RATE_1HZ;
    x.lat_deg = -89.99;
    x.lon_deg = -179.999999;
    x.speed_kt = 40.0;
    x.course_deg = 359.99;
    x.heading_deg = 359.99;
    x.heading_rate_dps = -5.0;
    x.roll_deg = -31.0;
    x.pitch_deg = -6.0;
    x.heave_ft = -99.0;
    x.nav_mode = (uint8_t)NAV_UNAIDED;
    x.roll_sigma_deg = 9.999;
    x.pitch_sigma_deg = 12.0;       /* beyond the field: written as 9.999 */
    x.hdg_sigma_deg = -1.0;         /* no sigma is negative: 0.000 */
    size_t longest = 0;
    for (int id = 0; id < NMEA_COUNT; id++) {
        int n = nmea_format((nmea_id_t)id, &x, buf, sizeof buf);
        CHECK(n > 0 && n <= (int)NMEA_MAX_CHARS);
        CHECK(sentence_ok(buf));
        longest = (size_t)n > longest ? (size_t)n : longest;
    }
    CHECK(nmea_format(NMEA_ZDA, &x, buf, sizeof buf) > 0);
    CHECK(strncmp(buf, "$INZDA,235959.999,28,02,2100,00,00*", 35) == 0);
    CHECK(nmea_format(NMEA_RMC, &x, buf, sizeof buf) > 0);
    CHECK(strstr(buf, ",8959.400000,S,17959.999940,W,40.00,359.99,280200,,,E*") != NULL);
    CHECK(nmea_format(NMEA_ROT, &x, buf, sizeof buf) > 0);
    CHECK(strncmp(buf, "$INROT,-300.00,A*", 17) == 0);
    CHECK(nmea_format(NMEA_PASHR, &x, buf, sizeof buf) > 0);
    CHECK(strstr(buf, "$PASHR,235959.999,359.99,T,-31.00,-6.00,-30.18,9.999,9.999,0.000,0,1*") ==
          buf);
    printf("longest sentence: %zu characters\n", longest);
}

/* The mode table (docs/nmea-pcap.md, the navigation state): every
 * validity field of every
 * sentence follows the mode, and NMEA 4.x's rule holds in every row:
 * RMC status A only with FAA mode A or D. */
static void test_mode_table(void)
{
    static const struct {
        nav_mode_t mode;
        const char *gga, *rmc, *vtg, *pashr, *rot;
    } k[] = {
        {NAV_ALIGNING, ",E,0,00,", ",V,3352", ",K,N*", ",0.050,0,0*", ",1.50,V*"},
        {NAV_AIDED, ",E,1,00,", ",A,3352", ",K,A*", ",0.050,1,1*", ",1.50,A*"},
        {NAV_UNAIDED, ",E,6,00,", ",V,3352", ",K,E*", ",0.050,0,1*", ",1.50,A*"},
    };
    char buf[NMEA_BUF_LEN];
    for (size_t i = 0; i < sizeof k / sizeof k[0]; i++) {
        nmea_sample_t s = sample();
        s.nav_mode = (uint8_t)k[i].mode;
        const nmea_mode_row_t *row = nmea_mode_row(s.nav_mode);
        CHECK(row->rmc_status != 'A' || row->faa_mode == 'A' || row->faa_mode == 'D');
        CHECK(nmea_format(NMEA_GGA, &s, buf, sizeof buf) > 0 && strstr(buf, k[i].gga) != NULL);
        CHECK(nmea_format(NMEA_RMC, &s, buf, sizeof buf) > 0 && strstr(buf, k[i].rmc) != NULL);
        CHECK(buf[strlen(buf) - 6] == row->faa_mode);     /* "...,M*hh\r\n" */
        CHECK(nmea_format(NMEA_VTG, &s, buf, sizeof buf) > 0 && strstr(buf, k[i].vtg) != NULL);
        CHECK(nmea_format(NMEA_PASHR, &s, buf, sizeof buf) > 0 &&
              strstr(buf, k[i].pashr) != NULL);
        CHECK(nmea_format(NMEA_ROT, &s, buf, sizeof buf) > 0 && strstr(buf, k[i].rot) != NULL);
        CHECK(sentence_ok(buf));
    }
    /* a value that is no mode: ALIGNING's row (claims nothing) */
    CHECK(nmea_mode_row(3) == nmea_mode_row((uint8_t)NAV_ALIGNING));
    CHECK(nmea_mode_row(255) == nmea_mode_row((uint8_t)NAV_ALIGNING));
    /* a value too large for any field: null, as put_fixed's */
    nmea_sample_t h = sample();
    h.pitch_deg = 1e13;
    CHECK(nmea_format(NMEA_PASHR, &h, buf, sizeof buf) > 0);
    CHECK(strstr(buf, ",T,-2.34,,+0.46,") != NULL);
    /* a rounded zero keeps its sign written: +0.00 */
    nmea_sample_t z = sample();
    z.roll_deg = -0.004;
    z.pitch_deg = 0.0;
    z.heave_ft = -0.0;
    CHECK(nmea_format(NMEA_PASHR, &z, buf, sizeof buf) > 0);
    CHECK(strstr(buf, ",T,+0.00,+0.00,+0.00,") != NULL);
}

static void date_is(int32_t day, int y, int m, int d)
{
    int yy, mm, dd;
    nmea_civil_date(day, &yy, &mm, &dd);
    CHECK_EQ(yy, y);
    CHECK_EQ(mm, m);
    CHECK_EQ(dd, d);
}

static void test_calendar(void)
{
    /* the days of `date -u -d D +%s` / 86400 */
    date_is(0, 1970, 1, 1);
    date_is(-1, 1969, 12, 31);
    date_is(11016, 2000, 2, 29);
    date_is(11017, 2000, 3, 1);
    date_is(19889, 2024, 6, 15);
    date_is(24855, 2038, 1, 19);
    date_is(47540, 2100, 2, 28);
    date_is(47541, 2100, 3, 1);     /* 2100 is no leap year */
}

static void test_sampling(void)
{
    /* 10 s from 12:00:00.000: one sample in each 100 ms of GMT (100), the
     * second's flag on ten of them, each in the first frame of its slot */
    const uint32_t gmt0 = 12u * 3600000u;
    unsigned n10 = 0, n1 = 0, bad = 0;
    uint64_t frames = 3906;     /* 9.99936 s */
    for (uint64_t f = 0; f <= frames; f++) {
        uint64_t prev = f - 1;
        uint8_t r = nmea_feed_due(gmt0, f > 0 ? &prev : NULL, f);
        int32_t day;
        uint32_t gmt;
        nmea_feed_time(gmt0, 100, f, &day, &gmt);
        uint64_t ms = (f * 2560u + 500u) / 1000u;
        if (r & NMEA_RATE_10HZ) {
            n10++;
            /* the first frame of its 100 ms: the frame before is in the slot before */
            if (f > 0 && ((f - 1) * 2560u + 500u) / 1000u / 100u == ms / 100u) {
                bad++;
            }
        }
        if (r & NMEA_RATE_1HZ) {
            n1++;
            if (!(r & NMEA_RATE_10HZ)) {
                bad++;      /* the second's sample is one of the ten */
            }
        }
        if (gmt != gmt0 + ms || day != 100) {
            bad++;
        }
    }
    CHECK_EQ(n10, 100);
    CHECK_EQ(n1, 10);
    CHECK_EQ(bad, 0);
    uint64_t p;
    CHECK_EQ(nmea_feed_due(gmt0, NULL, 0), NMEA_RATE_10HZ | NMEA_RATE_1HZ);
    CHECK_EQ(nmea_feed_due(gmt0, NULL, 1234), NMEA_RATE_10HZ | NMEA_RATE_1HZ);
    /* frame 39 starts at 99.84 ms (100 ms: 12:00:00.100), frame 40 at 102.4 ms */
    p = 38;
    CHECK_EQ(nmea_feed_due(gmt0, &p, 39), NMEA_RATE_10HZ);
    p = 39;
    CHECK_EQ(nmea_feed_due(gmt0, &p, 40), 0);
    p = 390;
    CHECK_EQ(nmea_feed_due(gmt0, &p, 391), NMEA_RATE_10HZ | NMEA_RATE_1HZ);    /* 1000.96 ms */
    /* the host timer skipped frames 38 to 41 (a stall): frame 42 is the
     * first of its 100 ms that ran, and samples */
    p = 37;
    CHECK_EQ(nmea_feed_due(gmt0, &p, 42), NMEA_RATE_10HZ);
    p = 42;
    CHECK_EQ(nmea_feed_due(gmt0, &p, 43), 0);
    /* a skip over a whole second and more: one sample, flagged */
    p = 100;
    CHECK_EQ(nmea_feed_due(gmt0, &p, 900), NMEA_RATE_10HZ | NMEA_RATE_1HZ);

    /* across midnight: the date moves on with the GMT */
    const uint32_t late = 86400000u - 50u;      /* 23:59:59.950 */
    int32_t day;
    uint32_t gmt;
    nmea_feed_time(late, 19889, 0, &day, &gmt);
    CHECK_EQ(day, 19889);
    CHECK_EQ(gmt, late);
    nmea_feed_time(late, 19889, 20, &day, &gmt);    /* 51.2 ms later */
    CHECK_EQ(day, 19890);
    CHECK_EQ(gmt, 1);
    p = 19;
    CHECK_EQ(nmea_feed_due(late, &p, 20), NMEA_RATE_10HZ | NMEA_RATE_1HZ);
    p = 18;
    CHECK_EQ(nmea_feed_due(late, &p, 19), 0);
}

int main(void)
{
    test_checksum();
    test_sentences();
    test_mode_table();
    test_plan();
    test_hemispheres();
    test_resolution();
    test_nulls_and_extremes();
    test_calendar();
    test_sampling();
    return tcheck_done();
}
