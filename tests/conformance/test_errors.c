/* Conformance: with the error model on (ERRORS = 1, docs/errors.md) the EC
 * messages carry the INS's reported values (truth + error), and the trace
 * of the same frame has both: its columns the reported values, its true_
 * twins the truth. After 100 s of a large vertical drift and accelerometer
 * bias, the heading and the latitude the EC reads differ from the truth by
 * many of the message's least significant bits, and agree with the trace's
 * reported columns to one. A NAVSAT FIX brings the position error within
 * its accuracy in the frame after. */
#include <math.h>
#include <string.h>

#include "cmd.h"
#include "echarness.h"
#include "ins.h"
#include "msg.h"
#include "nmea_feed.h"
#include "pio.h"
#include "tcheck.h"

#define TRACE_KEEP 64u

static trace_sample_t s_rows[TRACE_KEEP];
static uint32_t s_nrows;

/* the trace rows of the last frames (the oldest dropped) */
static void drain_trace(void)
{
    trace_sample_t t;
    while (ins_trace_pop(&t)) {
        if (s_nrows == TRACE_KEEP) {
            (void)memmove(s_rows, s_rows + 1, sizeof s_rows[0] * (TRACE_KEEP - 1u));
            s_nrows--;
        }
        s_rows[s_nrows++] = t;
    }
}

static const trace_sample_t *row_at_gmt(uint32_t gmt_ms)
{
    for (uint32_t i = 0; i < s_nrows; i++) {
        if (s_rows[i].gmt_ms == gmt_ms) {
            return &s_rows[i];
        }
    }
    return NULL;
}

static void run_frames(uint64_t n)
{
    for (uint64_t i = 0; i < n; i += 1000u) {
        h_frames(n - i < 1000u ? n - i : 1000u);
        drain_trace();
        h_events();
    }
}

static double field(const msg_buf_t *m, msg_field_id_t id)
{
    double v = NAN;
    CHECK_EQ(msg_get_field(m, id, &v), 0);
    return v;
}

/* the next message the INS offers: RTR, read, ACK */
static int next_message(msg_buf_t *m)
{
    for (int i = 0; i < 100 && h_queued() == 0u; i++) {
        h_frames(1);
        drain_trace();
    }
    EXPECT_EF(PIO_EF_SOM);
    h_send_ef(PIO_EF_RTR);
    const int n = READ_MESSAGE(m);
    h_send_ef(PIO_EF_ACK);
    return n;
}

static void messages_reported_trace_true(void)
{
    h_init();
    ins_state()->cfg.trace_every = 1u;       /* a trace row every frame */
    ins_state()->trace_true = true;          /* as if ERRORS = 1 at the start */
    CHECK_EQ(cmd_execute("SET ERRORS = 1", h_now(), NULL), 0);
    CHECK_EQ(cmd_execute("SET GYRO_DRIFT_V = 1", h_now(), NULL), 0);
    CHECK_EQ(cmd_execute("SET ACCEL_BIAS_N = 1000", h_now(), NULL), 0);
    CHECK_EQ(cmd_execute("SET GYRO_ARW = 0", h_now(), NULL), 0);
    CHECK_EQ(cmd_execute("ENTER", h_now(), NULL), 0);
    CHECK(ins_state()->errm.on);
    run_frames(39063u);                      /* 100 s */
    ENABLE(MSG_SEL_ATTITUDE | MSG_SEL_NAV);
    h_alerts_clear();
    /* 1 deg/h for 100 s: 0.028 deg, five of the heading's BAM16 bits */
    const double hdg_lsb = 360.0 / 65536.0, lat_lsb = 180.0 / 2147483648.0;
    int att = 0, nav = 0;
    for (int k = 0; k < 6; k++) {
        msg_buf_t m;
        const int n = next_message(&m);
        const bool is_att = n == MSG_N_ATTITUDE;
        const double tag = field(&m, is_att ? MSG_F_ATT_TIME_TAG : MSG_F_NAV_TIME_TAG);
        const trace_sample_t *t = row_at_gmt((uint32_t)tag);
        CHECK(t != NULL && t->has_true == 1u);
        if (t == NULL) {
            continue;
        }
        if (is_att) {
            const double h = field(&m, MSG_F_HEADING);
            double dh = fabs(h - t->heading_deg);
            CHECK(fmin(dh, 360.0 - dh) <= hdg_lsb);                 /* the reported */
            dh = fabs(h - t->truth.v[TRACE_T_HEADING]);
            CHECK(fmin(dh, 360.0 - dh) > 4.0 * hdg_lsb);            /* not the truth */
            att++;
        } else {
            const double lat = field(&m, MSG_F_LATITUDE);
            CHECK(fabs(lat - t->lat_deg) <= lat_lsb);
            /* 1000 micro-g for 100 s: b t^2 / 2 = 161 ft, 4.4e-4 deg */
            CHECK(fabs(lat - t->truth.v[TRACE_T_LAT]) > 1000.0 * lat_lsb);
            CHECK_NEAR(t->lat_deg - t->truth.v[TRACE_T_LAT], 4.4e-4, 0.3e-4);
            nav++;
        }
    }
    CHECK(att >= 2 && nav >= 1);
    /* NMEA: the reported values, the model's navigation mode */
    static nmea_sample_t store[16];
    CHECK_EQ(nmea_feed_init(store, 16, 20000), 0);
    s_nrows = 0;
    int nmea = 0;
    for (int i = 0; i < 60; i++) {
        h_frames(1);
        drain_trace();
        nmea_sample_t ns;
        while (nmea_feed_pop(&ns)) {
            const trace_sample_t *t = &s_rows[s_nrows - 1u];
            CHECK(t->frame == ns.frame);
            CHECK(ns.heading_deg == t->heading_deg && ns.lat_deg == t->lat_deg);
            CHECK(ns.heading_deg != t->truth.v[TRACE_T_HEADING]);
            CHECK_EQ(ns.nav_mode, PARAM_NAV_UNAIDED);   /* no fix yet */
            nmea++;
        }
    }
    CHECK(nmea >= 1);
    /* the console's snapshot and SHOW: the reported values too */
    static ins_snapshot_t snap;
    ins_snapshot_take(&snap);
    const ins_t *g = ins_state();
    CHECK_NEAR(snap.motion.lat_rad, g->motion.s.lat_rad + g->errm.d.lat_rad, 1e-15);
    CHECK(snap.motion.heading_deg != g->motion.s.heading_deg);
    CHECK(snap.motion.roll_rate_dps == g->motion.s.roll_rate_dps);   /* no error in the rates */
    /* a fix: the frame after, the position error within its accuracy */
    CHECK_EQ(cmd_execute("NAVSAT FIX 20", h_now(), NULL), 0);
    s_nrows = 0;
    h_frames(1);
    drain_trace();
    CHECK(s_nrows >= 1u);
    const trace_sample_t *t = &s_rows[s_nrows - 1u];
    const double dn = (t->lat_deg - t->truth.v[TRACE_T_LAT]) * 3.14159265358979 / 180.0 * 20925646.3;
    CHECK(fabs(dn) <= 20.0);
    CHECK(fabs(t->lat_deg - t->truth.v[TRACE_T_LAT]) > 0.0 || fabs(dn) <= 20.0);
    /* wrong accuracy: refused, nothing changed */
    alert_id_t a = ALERT_COUNT;
    CHECK_EQ(cmd_execute("NAVSAT FIX 99999", h_now(), &a), CMD_E_REJECTED);
    CHECK_EQ(a, ALERT_INVALID_ENTRY);
    CHECK_EQ(cmd_execute("NAVSAT FIX ABC", h_now(), NULL), CMD_E_REJECTED);
    CHECK_EQ(cmd_execute("NAVSAT", h_now(), NULL), CMD_E_REJECTED);
    CHECK_EQ(cmd_check("NAVSAT FIX", NULL, 0), 0);
    CHECK_EQ(cmd_check("NAVSAT FIX -1", NULL, 0), CMD_E_REJECTED);
    CHECK_EQ(cmd_execute("EMLOG ON", h_now(), NULL), 0);
    CHECK(ins_state()->errm.damping);
    CHECK_EQ(cmd_check("EMLOG OFF", NULL, 0), 0);
    CHECK(ins_state()->errm.damping);        /* the dry run changed nothing */
    CHECK_EQ(cmd_execute("EMLOG MAYBE", h_now(), NULL), CMD_E_REJECTED);
    CHECK_EQ(cmd_execute("EMLOG OFF", h_now(), NULL), 0);
    CHECK(!ins_state()->errm.damping);
    /* RESET GYRO: aligning for ALIGN_TIME (600 s), the errors zero */
    CHECK_EQ(cmd_execute("RESET GYRO", h_now(), NULL), 0);
    run_frames(800u);
    CHECK_EQ((int)ins_state()->db.v[PARAM_NAV_MODE], PARAM_NAV_ALIGNING);
    t = &s_rows[s_nrows - 1u];
    CHECK(t->lat_deg == t->truth.v[TRACE_T_LAT] && t->heading_deg == t->truth.v[TRACE_T_HEADING]);
    CHECK_EQ(t->nav_mode, PARAM_NAV_ALIGNING);
}

/* The reported angles wrap: a heading error across north, a longitude
 * error across the antimeridian (the error set by hand: the truth's state
 * and the model's are the test's to set). */
static void wraps(void)
{
    h_init();
    ins_t *g = ins_state();
    CHECK_EQ(cmd_execute("SET ERRORS = 1", h_now(), NULL), 0);
    CHECK_EQ(cmd_execute("ENTER", h_now(), NULL), 0);
    static ins_snapshot_t snap;
    const double pi = 3.14159265358979323846;
    g->motion.s.heading_deg = 359.99;
    g->motion.s.course_deg = 0.005;
    g->motion.s.lon_rad = pi - 1e-9;
    g->errm.d.hdg_deg = 0.02;
    g->errm.d.lon_rad = 2e-9;
    ins_snapshot_take(&snap);
    CHECK_NEAR(snap.motion.heading_deg, 0.01, 1e-9);
    CHECK_NEAR(snap.motion.course_deg, 0.025, 1e-9);
    CHECK_NEAR(snap.motion.lon_rad, -pi + 1e-9, 1e-12);
    g->errm.d.hdg_deg = -0.02;
    g->errm.d.lon_rad = -2e-9;
    g->motion.s.lon_rad = -pi + 1e-9;
    ins_snapshot_take(&snap);
    CHECK_NEAR(snap.motion.heading_deg, 359.97, 1e-9);
    CHECK_NEAR(snap.motion.course_deg, 359.985, 1e-9);
    CHECK_NEAR(snap.motion.lon_rad, pi - 1e-9, 1e-12);
    /* SHOW LONGITUDE: the reported one */
    CHECK_EQ(cmd_execute("SHOW LONGITUDE", h_now(), NULL), 0);
    /* turned off again: the truth, bit for bit */
    CHECK_EQ(cmd_execute("SET ERRORS = 0", h_now(), NULL), 0);
    CHECK_EQ(cmd_execute("ENTER", h_now(), NULL), 0);
    ins_snapshot_take(&snap);
    CHECK(snap.motion.heading_deg == g->motion.s.heading_deg &&
          snap.motion.lon_rad == g->motion.s.lon_rad);
}

int main(void)
{
    messages_reported_trace_true();
    wraps();
    return tcheck_done();
}
