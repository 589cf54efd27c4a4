/* test_edges.c - the edges of the pure helpers the module tests leave out,
 * each checked for its answer:
 *  - NMEA fields: no buffer, a bad number of decimals, values beyond what
 *    a field shows (null fields), dates before year 0; sentences: an
 *    unknown id, no sample, no buffer, a buffer too short, and a sample so
 *    large that a sentence would exceed NMEA 0183's 82 characters;
 *  - parameters: an id beyond the table, staging what SET may not change,
 *    a commit of a staged value gone out of range (with and without the
 *    callbacks), every error text, a file naming a SET-only parameter, a
 *    default sea state out of range;
 *  - pcapng: blocks without an option, no buffer, a packet without data,
 *    an empty packet, a sink that answers a bogus positive value, a
 *    user-application text too long for the header block;
 *  - alerts: an id beyond the table, a text that names none, a list
 *    capacity clamped, adding and removing without a copy of the removed. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "alert.h"
#include "nmea.h"
#include "param.h"
#include "pcapng.h"
#include "tcheck.h"

static void test_nmea(void)
{
    char b[64];
    CHECK_EQ(nmea_fmt_lat(NULL, 10, 1.0), -ENOSPC);
    CHECK_EQ(nmea_fmt_lon(b, 0, 1.0), -ENOSPC);
    CHECK_EQ(nmea_fmt_angle(NULL, 10, 1.0), -ENOSPC);
    CHECK_EQ(nmea_fmt_fixed(NULL, 10, 1.0, 2), -ENOSPC);
    CHECK_EQ(nmea_fmt_fixed(b, sizeof b, 1.0, -1), -ENOSPC);
    CHECK_EQ(nmea_fmt_fixed(b, sizeof b, 1.0, 7), -ENOSPC);
    CHECK_EQ(nmea_fmt_fixed(b, sizeof b, 1e12, 0), 13);
    CHECK_STR(b, "1000000000000");
    CHECK_EQ(nmea_fmt_fixed(b, sizeof b, 1.5e12, 0), 0);     /* beyond: a null field */
    CHECK_STR(b, "");
    CHECK_EQ(nmea_fmt_fixed(b, sizeof b, -INFINITY, 1), 0);
    CHECK_EQ(nmea_fmt_lat(b, sizeof b, 360.5), 1);           /* both fields null */
    CHECK_STR(b, ",");
    CHECK_EQ(nmea_fmt_lon(b, sizeof b, -361.0), 1);
    CHECK_EQ(nmea_fmt_lon(b, sizeof b, -360.0), 14);
    CHECK_STR(b, "36000.000000,W");
    CHECK_EQ(nmea_fmt_angle(b, sizeof b, NAN), 0);

    int y, m, d;
    nmea_civil_date(-719468, &y, &m, &d);                     /* 0000-03-01 */
    CHECK(y == 0 && m == 3 && d == 1);
    nmea_civil_date(-719469, &y, &m, &d);                     /* year 0 is a leap year */
    CHECK(y == 0 && m == 2 && d == 29);
    nmea_civil_date(-719529, &y, &m, &d);                     /* -0001-12-31 */
    CHECK(y == -1 && m == 12 && d == 31);
    nmea_civil_date(-1000000, &y, &m, &d);                    /* -0768-02-04 (Julian Day 1440588) */
    CHECK(y == -768 && m == 2 && d == 4);

    CHECK_STR(nmea_name(NMEA_COUNT), "?");
    CHECK_STR(nmea_name((nmea_id_t)-1), "?");

    nmea_sample_t s;
    memset(&s, 0, sizeof s);
    s.rate = NMEA_RATE_10HZ | NMEA_RATE_1HZ;
    s.day = 19000;
    char out[NMEA_BUF_LEN];
    strcpy(out, "x");
    CHECK_EQ(nmea_format(NMEA_COUNT, &s, out, sizeof out), -EINVAL);
    CHECK_STR(out, "");
    strcpy(out, "x");
    CHECK_EQ(nmea_format(NMEA_GGA, NULL, out, sizeof out), -EINVAL);
    CHECK_STR(out, "");
    CHECK_EQ(nmea_format(NMEA_COUNT, &s, NULL, 0), -EINVAL);
    CHECK_EQ(nmea_format(NMEA_COUNT, &s, out, 0), -EINVAL);
    CHECK_EQ(nmea_format(NMEA_GGA, &s, NULL, 100), -ENOSPC);
    int n = nmea_format(NMEA_GGA, &s, out, sizeof out);
    CHECK(n > 0 && out[0] == '$' && out[n - 1] == '\n');
    char small[20];
    strcpy(small, "x");
    CHECK_EQ(nmea_format(NMEA_GGA, &s, small, (size_t)n), -ENOSPC);    /* no room for NUL */
    CHECK_STR(small, "");
    CHECK_EQ(nmea_format(NMEA_GGA, &s, small, 0), -ENOSPC);
    char exact[NMEA_BUF_LEN];
    CHECK_EQ(nmea_format(NMEA_GGA, &s, exact, (size_t)n + 1), n);
    CHECK_STR(exact, out);

    /* values far beyond a ship's: every sentence either fits 82 characters
     * or is refused whole (never cut), and the long ones are refused */
    s.speed_kt = s.course_deg = s.heading_deg = 9.99e11;
    s.roll_deg = s.pitch_deg = s.heave_ft = -9.99e11;
    s.heading_rate_dps = 9.99e11;
    int refused = 0, bad = 0;
    for (int id = 0; id < NMEA_COUNT; id++) {
        strcpy(out, "x");
        int k = nmea_format((nmea_id_t)id, &s, out, sizeof out);
        if (k == -ENOSPC) {
            refused++;
            bad += out[0] != '\0';
        } else {
            bad += k <= 0 || (size_t)k > NMEA_MAX_CHARS || strlen(out) != (size_t)k;
        }
    }
    CHECK(refused > 0);
    CHECK_EQ(bad, 0);
}

static int s_changes, s_rejects;

static void on_change(void *ctx, param_id_t id, double v)
{
    (void)ctx;
    (void)id;
    (void)v;
    s_changes++;
}

static void on_reject(void *ctx, param_id_t id, double v)
{
    (void)ctx;
    (void)id;
    (void)v;
    s_rejects++;
}

static void test_param(void)
{
    CHECK(param_info((param_id_t)PARAM_COUNT) == NULL);
    CHECK_EQ(param_check((param_id_t)PARAM_COUNT, 0.0), PARAM_E_NAME);
    CHECK_EQ(param_check((param_id_t)-1, 0.0), PARAM_E_NAME);
    param_stage_t st;
    memset(&st, 0, sizeof st);
    CHECK_EQ(param_stage(&st, (param_id_t)PARAM_COUNT, 0.0), PARAM_E_NAME);
    int file_only = -1, set_only = -1;
    for (int i = 0; i < PARAM_COUNT; i++) {
        uint32_t f = param_info((param_id_t)i)->flags;
        if (!(f & PARAM_F_SET) && file_only < 0) {
            file_only = i;
        }
        if (!(f & PARAM_F_FILE) && set_only < 0) {
            set_only = i;
        }
    }
    CHECK(file_only >= 0);
    if (file_only >= 0) {
        CHECK_EQ(param_stage(&st, (param_id_t)file_only, param_info((param_id_t)file_only)->min),
                 PARAM_E_NAME);
    }
    CHECK(param_stage_empty(&st));

    /* a staged value that is out of range at commit time: rejected, told
     * (or silently, without a callback), the others applied */
    param_set_t db;
    CHECK_EQ(param_defaults(&db, 3), 0);
    CHECK_EQ(param_stage(&st, PARAM_ROLL_AMP, 5.0), 0);
    CHECK_EQ(param_stage(&st, PARAM_ROLL_FREQ, 0.1), 0);
    st.v[PARAM_ROLL_FREQ] = 99.0;
    CHECK_EQ(param_commit(&db, &st, on_change, on_reject, NULL), 1);
    CHECK(s_changes == 1 && s_rejects == 1);
    CHECK(db.v[PARAM_ROLL_AMP] == 5.0 && db.v[PARAM_ROLL_FREQ] != 99.0);
    CHECK(param_stage_empty(&st));
    CHECK_EQ(param_stage(&st, PARAM_ROLL_AMP, 6.0), 0);
    CHECK_EQ(param_stage(&st, PARAM_ROLL_FREQ, 0.1), 0);
    st.v[PARAM_ROLL_FREQ] = -1.0;
    CHECK_EQ(param_commit(&db, &st, NULL, NULL, NULL), 1);
    CHECK(db.v[PARAM_ROLL_AMP] == 6.0 && s_changes == 1 && s_rejects == 1);

    CHECK_STR(param_strerror(0), "ok");
    CHECK_STR(param_strerror(PARAM_E_NAME), "unknown parameter name");
    CHECK_STR(param_strerror(PARAM_E_NUMBER), "not a number");
    CHECK_STR(param_strerror(PARAM_E_RANGE), "value out of range");
    CHECK_STR(param_strerror(PARAM_E_SYNTAX), "expected NAME = VALUE");
    CHECK_STR(param_strerror(PARAM_E_SEA), "sea state must be a whole number from 1 to 7");
    CHECK_STR(param_strerror(-1), "unknown parameter error");

    param_file_error_t err;
    if (set_only >= 0) {
        char text[64];
        snprintf(text, sizeof text, "# c\n%s = 1\n", param_info((param_id_t)set_only)->name);
        CHECK_EQ(param_parse_file(text, strlen(text), 3, &db, &err), PARAM_E_NAME);
        CHECK_EQ(err.line, 2);
        CHECK_STR(err.name, param_info((param_id_t)set_only)->name);
    }
    CHECK_EQ(param_parse_file("", 0, 8, &db, &err), PARAM_E_SEA);
    CHECK_EQ(err.line, 0);
    CHECK_STR(err.name, "SEA_STATE");
}

static uint8_t s_cap[4096];
static size_t s_capn;
static int s_sink_rc;

static int cap_sink(void *ctx, const uint8_t *p, size_t n)
{
    (void)ctx;
    if (s_sink_rc != 0) {
        return s_sink_rc;
    }
    memcpy(s_cap + s_capn, p, n);
    s_capn += n;
    return 0;
}

static void test_pcapng(void)
{
    uint8_t b[512];
    /* no options: the smallest blocks */
    CHECK_EQ(pcapng_shb(b, sizeof b, NULL), 28);
    CHECK_EQ(pcapng_shb(b, sizeof b, ""), 28);
    CHECK_EQ(pcapng_idb(b, sizeof b, 147, 64, NULL, ""), 8 + 8 + 8 + 4 + 4);
    CHECK_EQ(pcapng_shb(NULL, 100, "x"), -ENOSPC);
    CHECK_EQ(pcapng_epb(b, sizeof b, 0, 1, NULL, 4, 0), -EINVAL);
    CHECK_EQ(pcapng_epb(b, sizeof b, 0, 1, NULL, 0, 0), 32);      /* an empty packet */
    uint32_t captured = 99;
    memcpy(&captured, b + 20, 4);
    CHECK_EQ(captured, 0u);
    CHECK_EQ(pcapng_epb(b, sizeof b, 0, 1, b, PCAPNG_SNAPLEN + 1, 0), -EINVAL);

    pcapng_writer_t w;
    /* a sink that answers neither 0 nor an error: a failure (-EIO) */
    s_sink_rc = 2;
    CHECK_EQ(pcapng_writer_open(&w, cap_sink, NULL, "t"), -EIO);
    CHECK_EQ(w.err, -EIO);
    s_sink_rc = 0;
    /* the header's text too long for the writer's 256-byte block */
    char longtext[300];
    memset(longtext, 'u', sizeof longtext - 1);
    longtext[sizeof longtext - 1] = '\0';
    s_capn = 0;
    CHECK_EQ(pcapng_writer_open(&w, cap_sink, NULL, longtext), -ENOSPC);
    CHECK_EQ(w.err, -ENOSPC);
    CHECK_EQ(s_capn, 0u);                 /* nothing written: no half header */
    uint8_t f[4] = {0xD5, 1, 2, 3};
    CHECK_EQ(pcapng_writer_packet(&w, 1, PCAPNG_DIR_INBOUND, f, 4), 0);
    CHECK_EQ(w.lost, 1u);
    CHECK_EQ(w.packets, 0u);
}

static void test_alert(void)
{
    CHECK_STR(alert_text(ALERT_COUNT), "?");
    CHECK_STR(alert_text((alert_id_t)-1), "?");
    CHECK_EQ(alert_lookup("No Such Alert"), -1);
    CHECK_EQ(alert_lookup(alert_text(ALERT_NAK_RECEIVED)), ALERT_NAK_RECEIVED);
    alert_list_t l;
    alert_list_init(&l, 1000);
    CHECK_EQ(l.cap, ALERT_LIST_CAP);
    alert_list_init(&l, 1);
    CHECK_EQ(l.cap, ALERT_LIST_MIN);
    /* fill, then replace the lowest without asking for it back */
    alert_t a;
    memset(&a, 0, sizeof a);
    a.id = ALERT_INVALID_ENTRY;
    for (uint32_t i = 0; i < l.cap; i++) {
        CHECK_EQ(alert_list_add(&l, &a, NULL), ALERT_ADDED);
    }
    a.id = ALERT_NAK_RECEIVED;
    CHECK_EQ(alert_list_add(&l, &a, NULL), ALERT_REPLACED);
    CHECK_EQ(alert_list_peek(&l, 0)->id, ALERT_NAK_RECEIVED);
    CHECK_EQ(alert_list_next(&l, NULL), 1);
    CHECK_EQ(alert_list_displayed(&l)->id, ALERT_NAK_RECEIVED);
    CHECK_EQ(alert_list_pending(&l), l.cap - 2u);
}

int main(void)
{
    test_nmea();
    test_param();
    test_pcapng();
    test_alert();
    return tcheck_done();
}
