/* Conformance: interface.md 4.5 (while enabled): select data, periods of
 * 24 and 384 frames from the frame the selection took effect, data sampled
 * in the frame the message falls due, time and status after RESET GYRO. */
#include <math.h>
#include <string.h>

#include "cmd.h"
#include "echarness.h"
#include "ins.h"
#include "proto.h"
#include "simtime.h"
#include "tcheck.h"

#define LOG_MAX 4096

typedef struct {
    uint64_t frame;
    msg_buf_t m;
} rx_t;

static rx_t s_log[LOG_MAX];
static int s_n;

/* A well-behaved EC for n frames: every SOM gets RTR, every message ACK. */
static void serve(uint64_t frames)
{
    for (uint64_t f = 0; f < frames; f++) {
        h_frames(1);
        h_word_t w;
        while (h_next(&w)) {
            if (w.kind == PIO_EF && w.word == PIO_EF_SOM) {
                h_send_ef(PIO_EF_RTR);
                msg_buf_t m;
                if (READ_MESSAGE(&m) > 0 && s_n < LOG_MAX) {
                    s_log[s_n].frame = h_now();
                    s_log[s_n].m = m;
                    s_n++;
                }
                h_send_ef(PIO_EF_ACK);
            }
        }
    }
}

static int count_type(uint8_t type)
{
    int n = 0;
    for (int i = 0; i < s_n; i++) {
        n += (s_log[i].m.w[0] >> 8) == type;
    }
    return n;
}

/* every message of the type comes exactly `period` frames after the last */
static void check_period(uint8_t type, uint64_t period, uint64_t first)
{
    uint64_t prev = 0;
    int k = 0;
    for (int i = 0; i < s_n; i++) {
        if ((s_log[i].m.w[0] >> 8) != type) {
            continue;
        }
        if (k == 0) {
            CHECK_EQ(s_log[i].frame, first);
        } else {
            CHECK_EQ(s_log[i].frame - prev, period);
        }
        prev = s_log[i].frame;
        k++;
    }
    CHECK(k > 1);
}

static void select_new_periods(void)
{
    h_init();
    ENABLE(MSG_SEL_ATTITUDE | MSG_SEL_NAV);
    CHECK_EQ(h_alert_count(ALERT_SELECT_RECEIVED), 1);
    uint64_t sel = h_now() + 1;     /* takes effect in the next frame */
    s_n = 0;
    serve(384 * 3 + 2);
    check_period(MSG_TYPE_ATTITUDE, 24, sel);
    /* due with an attitude message, built in the next frame (one a frame) */
    check_period(MSG_TYPE_NAV, 384, sel + 1);
    CHECK_EQ(count_type(MSG_TYPE_ATTITUDE), 384 * 3 / 24 + 1);
    CHECK_EQ(count_type(MSG_TYPE_NAV), 4);
    CHECK_EQ(count_type(MSG_TYPE_TIME_STATUS), 0);
    CHECK_EQ(proto_counters()->retransmissions, 0);
    CHECK_EQ(proto_counters()->protocol_errors, 0);
}

static void select_same_is_ignored(void)
{
    h_init();
    ENABLE(MSG_SEL_ATTITUDE);
    uint64_t sel = h_now() + 1;
    s_n = 0;
    serve(30);
    h_alerts_clear();
    CHECK_EQ(h_select(MSG_SEL_ATTITUDE), PIO_EF_ACK);
    CHECK_EQ(h_alert_count(ALERT_SELECT_RECEIVED), 0);
    serve(100);
    /* the phase is untouched: still every 24 frames from the first selection */
    check_period(MSG_TYPE_ATTITUDE, 24, sel);
}

static void select_change_rephases(void)
{
    h_init();
    ENABLE(MSG_SEL_ATTITUDE);
    s_n = 0;
    serve(30);
    CHECK_EQ(h_select(MSG_SEL_NAV), PIO_EF_ACK);
    uint64_t sel = h_now() + 1;
    s_n = 0;
    serve(384 * 2 + 1);
    CHECK_EQ(count_type(MSG_TYPE_ATTITUDE), 0);    /* no longer selected */
    check_period(MSG_TYPE_NAV, 384, sel);
}

static void select_zero_disables(void)
{
    h_init();
    ENABLE(MSG_SEL_ATTITUDE);
    serve(10);
    h_alerts_clear();
    CHECK_EQ(h_select(0), PIO_EF_ACK);     /* ACK, then disabled as by ATTN4 */
    CHECK_EQ(proto_link_state(), PROTO_DISABLED);
    CHECK_EQ(h_alert_count(ALERT_EC_COMMS_DOWN), 1);
    h_frames(400);
    EXPECT_NOTHING();
}

/* interface.md 3.5: 0x0000 disables exactly as ATTN4 does, unconditionally:
 * also right after enabling, when no selection is in force (its id is 0),
 * and while a new selection waits for its frame. */
static void select_zero_with_none_in_force(void)
{
    h_init();
    ENABLE(0);
    CHECK_EQ(proto_data_id(), 0);
    h_alerts_clear();
    CHECK_EQ(h_select(0), PIO_EF_ACK);
    CHECK_EQ(proto_link_state(), PROTO_DISABLED);
    CHECK_EQ(h_alert_count(ALERT_EC_COMMS_DOWN), 1);
    CHECK_STR(h_alert_name(ALERT_EC_COMMS_DOWN), "select data 0x0000");
    h_send_ef(PIO_EF_SOM);      /* DISABLED: ignored, not even NAK */
    h_frames(100);
    EXPECT_NOTHING();

    h_init();
    ENABLE(0);
    CHECK_EQ(h_select(MSG_SEL_ATTITUDE), PIO_EF_ACK);   /* takes effect next frame */
    CHECK_EQ(h_select(0), PIO_EF_ACK);
    CHECK_EQ(proto_link_state(), PROTO_DISABLED);
    h_frames(50);
    EXPECT_NOTHING();
}

static void data_sampled_in_due_frame(void)
{
    h_init();
    ENABLE(MSG_SEL_ATTITUDE | MSG_SEL_NAV);
    /* the attitude message is built in the frame it falls due, and the EC
     * answers later: its contents are those of the due frame */
    h_frames(1);
    uint64_t due = h_now();
    const motion_state_t *ms = &ins_state()->motion.s;
    double roll = ms->roll_deg, pitch = ms->pitch_deg, hdg = ms->heading_deg;
    double rr = ms->roll_rate_dps, vn = ms->vel_n_fps;
    EXPECT_EF(PIO_EF_SOM);
    h_frames(3);                /* motion moves on */
    CHECK(ms->roll_deg != roll);
    h_send_ef(PIO_EF_RTR);
    msg_buf_t m;
    CHECK_EQ(READ_MESSAGE(&m), MSG_N_ATTITUDE);
    h_send_ef(PIO_EF_ACK);
    double v;
    msg_get_field(&m, MSG_F_ATT_TIME_TAG, &v);
    CHECK_EQ((uint32_t)v, simtime_gmt_ms(ins_state()->gmt0_ms, due));
    msg_get_field(&m, MSG_F_ROLL, &v);
    CHECK_NEAR(v, roll, 360.0 / 65536 / 2);
    msg_get_field(&m, MSG_F_PITCH, &v);
    CHECK_NEAR(v, pitch, 360.0 / 65536 / 2);
    msg_get_field(&m, MSG_F_HEADING, &v);
    CHECK_NEAR(v, hdg, 360.0 / 65536 / 2);
    msg_get_field(&m, MSG_F_ROLL_RATE, &v);
    CHECK_NEAR(v, rr, 1.0 / 1024 / 2);
    msg_get_field(&m, MSG_F_VEL_NORTH, &v);
    CHECK_NEAR(v, vn, 1.0 / 128 / 2);
    /* the navigation message follows, also sampled in the due frame */
    EXPECT_EF(PIO_EF_SOM);
    h_send_ef(PIO_EF_RTR);
    CHECK_EQ(READ_MESSAGE(&m), MSG_N_NAV);
    h_send_ef(PIO_EF_ACK);
    msg_get_field(&m, MSG_F_NAV_TIME_TAG, &v);
    CHECK_EQ((uint32_t)v, simtime_gmt_ms(ins_state()->gmt0_ms, due));
    msg_get_field(&m, MSG_F_NAV_STATUS, &v);
    uint16_t st = (uint16_t)v;
    CHECK(st & MSG_ST_COMMS_ENABLED);
    CHECK(st & MSG_ST_IBIT_PASSED);
    CHECK_EQ((st & MSG_ST_SEA_MASK) >> MSG_ST_SEA_SHIFT, 3);
    CHECK_EQ(st & MSG_ST_RESERVED_MASK, 0);
}

static void time_status_after_reset_gyro(void)
{
    h_init();
    ENABLE(MSG_SEL_NAV);
    s_n = 0;
    serve(50);
    CHECK_EQ(count_type(MSG_TYPE_TIME_STATUS), 0);
    CHECK_EQ(cmd_execute("RESET GYRO", h_now(), NULL), 0);
    uint32_t tgr = ins_state()->tgr_ms;
    serve(50);
    CHECK_EQ(count_type(MSG_TYPE_TIME_STATUS), 1);   /* once more, exactly */
    for (int i = 0; i < s_n; i++) {
        if ((s_log[i].m.w[0] >> 8) == MSG_TYPE_TIME_STATUS) {
            double v;
            msg_get_field(&s_log[i].m, MSG_F_TGR, &v);
            CHECK_EQ((uint32_t)v, tgr);
            msg_get_field(&s_log[i].m, MSG_F_DATA_ID, &v);
            CHECK_EQ(v, MSG_SEL_NAV);
            msg_get_field(&s_log[i].m, MSG_F_BIT_WORD, &v);
            CHECK_EQ((uint16_t)v & MSG_BW_IBIT_RUN, MSG_BW_IBIT_RUN);
        }
    }
    /* RESET GYRO while not enabled: no message */
    h_send_ef(PIO_EF_ATTN4);
    cmd_execute("RESET GYRO", h_now(), NULL);
    s_n = 0;
    serve(20);
    CHECK_EQ(s_n, 0);
}

int main(void)
{
    select_new_periods();
    select_same_is_ignored();
    select_change_rephases();
    select_zero_disables();
    select_zero_with_none_in_force();
    data_sampled_in_due_frame();
    time_status_after_reset_gyro();
    return tcheck_done();
}
