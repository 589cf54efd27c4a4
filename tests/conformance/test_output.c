/* Conformance: interface.md 4.2 (output transfer): nominal, T_RESP expiry
 * and NAK with one retransmission, drop, link loss, priority, replacement. */
#include <string.h>

#include "cmd.h"
#include "echarness.h"
#include "ins.h"
#include "pio.h"
#include "proto.h"
#include "tcheck.h"
#include "test_port.h"

/* Enabled with attitude selected; returns with the first attitude SOM read
 * (sent by the frame task in frame n = h_now()). */
static void attitude_due(void)
{
    h_init();
    ENABLE(MSG_SEL_ATTITUDE);
    h_alerts_clear();
    h_frames(1);
    EXPECT_EF(PIO_EF_SOM);
}

static void nominal_output(void)
{
    attitude_due();
    h_send_ef(PIO_EF_RTR);
    msg_buf_t m;
    CHECK_EQ(READ_MESSAGE(&m), MSG_N_ATTITUDE);
    CHECK_EQ(msg_check_frame(&m, MSG_TYPE_ATTITUDE), 0);
    h_send_ef(PIO_EF_ACK);
    EXPECT_NOTHING();
    CHECK_EQ(proto_counters()->msgs_sent[MSG_TYPE_ATTITUDE], 1);
    h_frames(23);
    EXPECT_NOTHING();
    h_frames(1);                /* 24 frames later */
    EXPECT_EF(PIO_EF_SOM);
    CHECK_EQ(h_alert_total(), 0);
}

/* A T_RESP started in frame n expires at the start of frame n + 5, also
 * for the INS's own SOM sent by the frame's message-output task: the EC
 * gets more than 10.24 ms from the moment the SOM left. */
static void rtr_timeout_retransmits_once(void)
{
    attitude_due();
    h_frames(4);
    EXPECT_NOTHING();
    h_frames(1);
    EXPECT_EF(PIO_EF_SOM);      /* the retransmission, from SOM */
    CHECK_EQ(h_alert_count(ALERT_EC_RESPONSE_TIMEOUT), 1);
    CHECK_EQ(proto_counters()->retransmissions, 1);
    h_send_ef(PIO_EF_RTR);
    msg_buf_t m;
    CHECK_EQ(READ_MESSAGE(&m), MSG_N_ATTITUDE);
    h_send_ef(PIO_EF_ACK);
    CHECK_EQ(proto_counters()->msgs_sent[MSG_TYPE_ATTITUDE], 1);
    CHECK_EQ(proto_counters()->drops, 0);
}

static void ack_timeout_retransmits(void)
{
    attitude_due();
    h_send_ef(PIO_EF_RTR);
    msg_buf_t first;
    CHECK_EQ(READ_MESSAGE(&first), MSG_N_ATTITUDE);
    /* EOM was sent by the handler: the ACK timer expires 5 frames later */
    h_frames(4);
    EXPECT_NOTHING();
    h_frames(1);
    EXPECT_EF(PIO_EF_SOM);
    CHECK_EQ(h_alert_count(ALERT_EC_RESPONSE_TIMEOUT), 1);
    h_send_ef(PIO_EF_RTR);
    msg_buf_t second;
    CHECK_EQ(READ_MESSAGE(&second), MSG_N_ATTITUDE);
    /* the same contents, although 5 frames of motion have passed */
    CHECK(memcmp(first.w, second.w, sizeof first.w) == 0);
    h_send_ef(PIO_EF_ACK);
}

static void nak_retransmits(void)
{
    attitude_due();
    h_send_ef(PIO_EF_RTR);
    msg_buf_t m;
    CHECK_EQ(READ_MESSAGE(&m), MSG_N_ATTITUDE);
    h_send_ef(PIO_EF_NAK);
    EXPECT_EF(PIO_EF_SOM);      /* at once */
    CHECK_EQ(h_alert_count(ALERT_NAK_RECEIVED), 1);
    CHECK_EQ(proto_counters()->naks_received, 1);
    h_send_ef(PIO_EF_RTR);
    CHECK_EQ(READ_MESSAGE(&m), MSG_N_ATTITUDE);
    h_send_ef(PIO_EF_ACK);
    CHECK_EQ(proto_counters()->drops, 0);
    CHECK_EQ(proto_link_state(), PROTO_ENABLED);
}

static void two_failures_drop(void)
{
    attitude_due();
    h_send_ef(PIO_EF_RTR);
    msg_buf_t m;
    CHECK_EQ(READ_MESSAGE(&m), MSG_N_ATTITUDE);
    h_send_ef(PIO_EF_NAK);
    EXPECT_EF(PIO_EF_SOM);
    h_send_ef(PIO_EF_RTR);
    CHECK_EQ(READ_MESSAGE(&m), MSG_N_ATTITUDE);
    h_send_ef(PIO_EF_NAK);
    EXPECT_NOTHING();           /* dropped: no third attempt */
    CHECK_EQ(h_alert_count(ALERT_RETRANSMISSION_FAILED), 1);
    CHECK_EQ(proto_counters()->drops, 1);
    CHECK_EQ(proto_link_state(), PROTO_ENABLED);
    /* one drop is not a lost link: the next attitude goes out */
    h_frames(24);
    EXPECT_EF(PIO_EF_SOM);
    h_send_ef(PIO_EF_RTR);
    CHECK_EQ(READ_MESSAGE(&m), MSG_N_ATTITUDE);
    h_send_ef(PIO_EF_ACK);
    CHECK_EQ(proto_counters()->msgs_sent[MSG_TYPE_ATTITUDE], 1);
}

/* ATTN1 from the EC during an INS output transfer (awaiting RTR, awaiting
 * ACK): the transfer is abandoned without retransmission (aborted, not a
 * drop), "ATTN1 Received from EC", the link stays ENABLED and the next
 * attitude message goes out at its period. */
static void attn1_aborts_output(void)
{
    for (int wait_ack = 0; wait_ack < 2; wait_ack++) {
        attitude_due();
        uint64_t due = h_now();
        if (wait_ack) {
            h_send_ef(PIO_EF_RTR);
            msg_buf_t m;
            CHECK_EQ(READ_MESSAGE(&m), MSG_N_ATTITUDE);
        }
        h_alerts_clear();
        h_send_ef(PIO_EF_ATTN1);
        CHECK_EQ(h_alert_count(ALERT_ATTN1_RECEIVED), 1);
        CHECK_EQ(proto_counters()->aborted, 1);
        CHECK_EQ(proto_counters()->retransmissions, 0);
        CHECK_EQ(proto_counters()->drops, 0);
        CHECK_EQ(proto_link_state(), PROTO_ENABLED);
        CHECK_EQ(h_alert_count(ALERT_EC_COMMS_DOWN), 0);
        h_send_ef(PIO_EF_ACK);  /* too late: a protocol error, no effect */
        h_frames(due + 23 - h_now());
        EXPECT_NOTHING();       /* no retransmission, ever */
        h_frames(1);
        EXPECT_EF(PIO_EF_SOM);  /* the next period */
        CHECK_EQ(h_now(), due + 24);
        h_send_ef(PIO_EF_RTR);
        msg_buf_t m;
        CHECK_EQ(READ_MESSAGE(&m), MSG_N_ATTITUDE);
        h_send_ef(PIO_EF_ACK);
        CHECK_EQ(proto_counters()->msgs_sent[MSG_TYPE_ATTITUDE], 1);
    }
}

static void two_drops_link_down(void)
{
    attitude_due();
    /* the EC is silent: SOM, timeout, SOM, timeout: dropped; twice */
    h_frames(5);
    EXPECT_EF(PIO_EF_SOM);
    h_frames(5);
    EXPECT_NOTHING();
    CHECK_EQ(proto_counters()->drops, 1);
    CHECK_EQ(proto_link_state(), PROTO_ENABLED);
    h_frames(14);               /* next attitude due 24 frames after the first */
    EXPECT_EF(PIO_EF_SOM);
    h_frames(5);
    EXPECT_EF(PIO_EF_SOM);
    h_frames(5);
    CHECK_EQ(proto_counters()->drops, 2);
    CHECK_EQ(proto_link_state(), PROTO_DOWN);
    CHECK_EQ(h_alert_count(ALERT_EC_COMMS_DOWN), 1);
    CHECK_EQ(h_alert_count(ALERT_RETRANSMISSION_FAILED), 2);
    CHECK_EQ(h_alert_count(ALERT_EC_RESPONSE_TIMEOUT), 4);
    /* periodic output has stopped */
    h_frames(400);
    EXPECT_NOTHING();
    CHECK_EQ(proto_data_id(), 0);
    /* and the EC can enable again */
    ENABLE(MSG_SEL_ATTITUDE);
    h_frames(1);
    EXPECT_EF(PIO_EF_SOM);
}

static void priority_attitude_then_navigation(void)
{
    h_init();
    ENABLE(MSG_SEL_ATTITUDE | MSG_SEL_NAV);
    h_frames(1);                /* both due in this frame */
    EXPECT_EF(PIO_EF_SOM);
    EXPECT_NOTHING();           /* one output transfer at a time */
    h_send_ef(PIO_EF_RTR);
    msg_buf_t m;
    CHECK_EQ(READ_MESSAGE(&m), MSG_N_ATTITUDE);
    CHECK_EQ(m.w[0], 0x010E);
    uint32_t att_tag = (uint32_t)m.w[2] << 16 | m.w[3];
    h_send_ef(PIO_EF_ACK);
    /* one message is built a frame (docs/protocol.md): the navigation
     * message, sampled in the frame both fell due, is built in the next
     * frame's message task and follows then */
    EXPECT_NOTHING();
    h_frames(1);
    EXPECT_EF(PIO_EF_SOM);
    h_send_ef(PIO_EF_RTR);
    CHECK_EQ(READ_MESSAGE(&m), MSG_N_NAV);
    CHECK_EQ(m.w[0], 0x020F);
    /* its data is that of the frame it fell due: the attitude's time tag */
    CHECK_EQ((uint32_t)m.w[2] << 16 | m.w[3], att_tag);
    h_send_ef(PIO_EF_ACK);
    EXPECT_NOTHING();
}

/* The same with an EC that answers only after a few frames: the
 * navigation message, built in the frame after the two fell due, starts at
 * the attitude's ACK, from the link handler. */
static void priority_navigation_waits_built(void)
{
    h_init();
    ENABLE(MSG_SEL_ATTITUDE | MSG_SEL_NAV);
    h_frames(1);
    EXPECT_EF(PIO_EF_SOM);
    h_frames(2);                /* the EC slow: the navigation message is built meanwhile */
    EXPECT_NOTHING();
    h_send_ef(PIO_EF_RTR);
    msg_buf_t m;
    CHECK_EQ(READ_MESSAGE(&m), MSG_N_ATTITUDE);
    uint32_t att_tag = (uint32_t)m.w[2] << 16 | m.w[3];
    h_send_ef(PIO_EF_ACK);
    EXPECT_EF(PIO_EF_SOM);      /* at once, no frame between */
    h_send_ef(PIO_EF_RTR);
    CHECK_EQ(READ_MESSAGE(&m), MSG_N_NAV);
    CHECK_EQ((uint32_t)m.w[2] << 16 | m.w[3], att_tag);
    h_send_ef(PIO_EF_ACK);
    EXPECT_NOTHING();
}

static void priority_all_three(void)
{
    h_init();
    ENABLE(MSG_SEL_ATTITUDE | MSG_SEL_NAV);
    /* RESET GYRO asks for a time and status message in the same frame as
     * the first attitude and navigation messages */
    cmd_execute("RESET GYRO", h_now(), NULL);
    h_frames(1);
    static const uint16_t order[] = {0x010E, 0x020F, 0x030A};
    for (int i = 0; i < 3; i++) {
        if (i > 0) {
            EXPECT_NOTHING();   /* built in the next frame (one a frame) */
            h_frames(1);
        }
        EXPECT_EF(PIO_EF_SOM);
        h_send_ef(PIO_EF_RTR);
        msg_buf_t m;
        READ_MESSAGE(&m);
        CHECK_EQ(m.w[0], order[i]);
        h_send_ef(PIO_EF_ACK);
    }
    EXPECT_NOTHING();
}

static void replacement_of_waiting_message(void)
{
    h_init();
    ENABLE(MSG_SEL_ATTITUDE);
    h_frames(1);
    EXPECT_EF(PIO_EF_SOM);      /* attitude in progress, the EC slow */
    /* two RESET GYROs in two frames while the attitude transfer is open:
     * the second time and status message replaces the waiting first */
    cmd_execute("RESET GYRO", h_now(), NULL);
    h_frames(1);
    uint32_t tgr1 = ins_state()->tgr_ms;
    cmd_execute("RESET GYRO", h_now(), NULL);
    h_frames(1);
    uint32_t tgr2 = ins_state()->tgr_ms;
    CHECK(tgr2 > tgr1);
    CHECK_EQ(proto_counters()->replaced, 1);
    h_send_ef(PIO_EF_RTR);
    msg_buf_t m;
    CHECK_EQ(READ_MESSAGE(&m), MSG_N_ATTITUDE);
    h_send_ef(PIO_EF_ACK);
    EXPECT_EF(PIO_EF_SOM);
    h_send_ef(PIO_EF_RTR);
    CHECK_EQ(READ_MESSAGE(&m), MSG_N_TIME_STATUS);
    double tgr;
    CHECK_EQ(msg_get_field(&m, MSG_F_TGR, &tgr), 0);
    CHECK_EQ((uint32_t)tgr, tgr2);     /* the newest data wins */
    h_send_ef(PIO_EF_ACK);
    EXPECT_NOTHING();           /* only one time and status message */
}

static void full_peer_is_counted_not_waited_for(void)
{
    h_init();
    ENABLE(MSG_SEL_ATTITUDE);
    test_link_set_capacity(0);  /* the peer takes nothing */
    uint64_t before = ins_exec()->frames;
    h_frames(200);              /* frames run on; output is queued, then counted */
    CHECK_EQ(ins_exec()->frames, before + 200);
    CHECK(pio_counters()->tx_blocked > 0);
    /* nothing reached the EC, so the messages were dropped and the link lost */
    CHECK_EQ(proto_link_state(), PROTO_DOWN);
    CHECK_EQ(h_alert_count(ALERT_EC_COMMS_DOWN), 1);
    test_link_set_capacity((size_t)-1);
}

static void absent_peer_gets_no_stale_words(void)
{
    h_init();
    ENABLE(MSG_SEL_ATTITUDE);
    test_link_set_absent(true);     /* the EC went away (FIFO: no reader) */
    h_frames(100);
    CHECK(pio_counters()->tx_discarded > 0);
    CHECK_EQ(pio_tx_pending(), 0);  /* nothing kept for a later peer */
    CHECK_EQ(proto_link_state(), PROTO_DOWN);
    test_link_set_absent(false);
    h_flush();
    h_frames(10);
    EXPECT_NOTHING();               /* a new EC finds a quiet link */
    ENABLE(MSG_SEL_ATTITUDE);
    h_frames(1);
    EXPECT_EF(PIO_EF_SOM);
}

int main(void)
{
    nominal_output();
    rtr_timeout_retransmits_once();
    ack_timeout_retransmits();
    nak_retransmits();
    two_failures_drop();
    two_drops_link_down();
    attn1_aborts_output();
    priority_attitude_then_navigation();
    priority_navigation_waits_built();
    priority_all_three();
    replacement_of_waiting_message();
    full_peer_is_counted_not_waited_for();
    absent_peer_gets_no_stale_words();
    return tcheck_done();
}
