/* Conformance: interface.md 4.4 (enabling) and 4.6 (disabling). */
#include <string.h>

#include "echarness.h"
#include "ins.h"
#include "proto.h"
#include "simtime.h"
#include "tcheck.h"

static void send_test_message(void)
{
    msg_buf_t t;
    msg_build_test(&t);
    h_send_words(t.w, t.n);
}

static void enabling_from_down(void)
{
    h_init();
    CHECK_EQ(proto_link_state(), PROTO_DOWN);
    h_send_ef(PIO_EF_SOTM);
    EXPECT_EF(PIO_EF_RTR);
    send_test_message();
    h_send_ef(PIO_EF_EOM);
    EXPECT_EF(PIO_EF_ACK);
    CHECK_EQ(proto_link_state(), PROTO_UP);
    CHECK_EQ(h_alert_count(ALERT_EC_COMMS_UP), 1);
    /* step 2: the INS's own test message, word for word */
    EXPECT_EF(PIO_EF_SOTM);
    h_send_ef(PIO_EF_RTR);
    msg_buf_t m;
    CHECK_EQ(READ_MESSAGE(&m), MSG_N_TEST);
    for (unsigned i = 0; i < MSG_N_TEST; i++) {
        CHECK_EQ(m.w[i], msg_test_word(i));
    }
    CHECK_EQ(proto_link_state(), PROTO_UP);
    h_send_ef(PIO_EF_ACK);
    /* step 3: time and status, built and sent by the next frame */
    EXPECT_NOTHING();
    h_frames(1);
    EXPECT_EF(PIO_EF_SOM);
    h_send_ef(PIO_EF_RTR);
    CHECK_EQ(READ_MESSAGE(&m), MSG_N_TIME_STATUS);
    CHECK_EQ(msg_check_frame(&m, MSG_TYPE_TIME_STATUS), 0);
    double v;
    CHECK_EQ(msg_get_field(&m, MSG_F_DATA_ID, &v), 0);
    CHECK_EQ(v, 0);             /* the selection was reset when step 1 began */
    CHECK_EQ(msg_get_field(&m, MSG_F_GMT, &v), 0);
    CHECK_EQ((uint32_t)v, simtime_gmt_ms(ins_state()->gmt0_ms, h_now()));
    CHECK_EQ(proto_link_state(), PROTO_UP);
    h_send_ef(PIO_EF_ACK);
    CHECK_EQ(proto_link_state(), PROTO_ENABLED);
    CHECK_EQ(h_alert_count(ALERT_EC_COMMS_ENABLED), 1);
    CHECK_STR(h_comms_history(), "DOWN UP ENABLED");
    /* enabled but nothing selected: silence */
    h_frames(500);
    EXPECT_NOTHING();
}

static void attn2_before_enabling(void)
{
    h_init();
    h_send_ef(PIO_EF_ATTN2);    /* optional ATTN2 first */
    EXPECT_NOTHING();
    CHECK_EQ(h_alert_count(ALERT_EC_COMMS_DOWN), 0);   /* it was not up */
    ENABLE(MSG_SEL_NAV);
    CHECK_EQ(proto_link_state(), PROTO_ENABLED);
}

static void restart_by_sotm(void)
{
    h_init();
    ENABLE(MSG_SEL_ATTITUDE);
    h_frames(1);
    EXPECT_EF(PIO_EF_SOM);      /* an attitude transfer is open */
    h_alerts_clear();
    /* SOTM restarts enabling from step 1, whatever the state */
    h_send_ef(PIO_EF_SOTM);
    EXPECT_EF(PIO_EF_RTR);
    CHECK_EQ(proto_link_state(), PROTO_DOWN);
    CHECK_EQ(h_alert_count(ALERT_EC_COMMS_DOWN), 1);
    CHECK_EQ(proto_data_id(), 0);
    CHECK_EQ(proto_counters()->aborted, 1);
    h_send_ef(PIO_EF_RTR);      /* for the abandoned attitude: unexpected now */
    send_test_message();
    h_send_ef(PIO_EF_EOM);
    EXPECT_EF(PIO_EF_ACK);
    EXPECT_EF(PIO_EF_SOTM);
    h_flush();
    /* and the whole sequence works again */
    ENABLE(MSG_SEL_ATTITUDE);
    h_frames(1);
    EXPECT_EF(PIO_EF_SOM);
}

static void ec_naks_ins_test_message(void)
{
    h_init();
    h_send_ef(PIO_EF_SOTM);
    EXPECT_EF(PIO_EF_RTR);
    send_test_message();
    h_send_ef(PIO_EF_EOM);
    EXPECT_EF(PIO_EF_ACK);
    EXPECT_EF(PIO_EF_SOTM);
    h_send_ef(PIO_EF_RTR);
    msg_buf_t m;
    CHECK_EQ(READ_MESSAGE(&m), MSG_N_TEST);
    h_send_ef(PIO_EF_NAK);
    EXPECT_NOTHING();           /* not retransmitted */
    CHECK_EQ(proto_link_state(), PROTO_DOWN);
    CHECK_EQ(h_alert_count(ALERT_NAK_RECEIVED), 1);
    CHECK_EQ(h_alert_count(ALERT_EC_COMMS_DOWN), 1);
    CHECK_EQ(proto_counters()->retransmissions, 0);
    h_frames(20);
    EXPECT_NOTHING();
    /* the EC restarts from step 1 */
    ENABLE(0);
}

static void timeout_on_ins_test_message(void)
{
    h_init();
    h_send_ef(PIO_EF_SOTM);
    EXPECT_EF(PIO_EF_RTR);
    send_test_message();
    h_send_ef(PIO_EF_EOM);
    EXPECT_EF(PIO_EF_ACK);
    EXPECT_EF(PIO_EF_SOTM);
    /* no RTR: T_RESP was started by the handler, expires 5 frames later */
    h_frames(4);
    CHECK_EQ(proto_link_state(), PROTO_UP);
    h_frames(1);
    CHECK_EQ(proto_link_state(), PROTO_DOWN);
    CHECK_EQ(h_alert_count(ALERT_EC_RESPONSE_TIMEOUT), 1);
    EXPECT_NOTHING();
}

static void time_status_failure_during_enabling(void)
{
    h_init();
    h_send_ef(PIO_EF_SOTM);
    EXPECT_EF(PIO_EF_RTR);
    send_test_message();
    h_send_ef(PIO_EF_EOM);
    EXPECT_EF(PIO_EF_ACK);
    EXPECT_EF(PIO_EF_SOTM);
    h_send_ef(PIO_EF_RTR);
    msg_buf_t m;
    READ_MESSAGE(&m);
    h_send_ef(PIO_EF_ACK);
    h_frames(1);
    EXPECT_EF(PIO_EF_SOM);      /* time and status: retransmitted once */
    h_send_ef(PIO_EF_RTR);
    READ_MESSAGE(&m);
    h_send_ef(PIO_EF_NAK);
    EXPECT_EF(PIO_EF_SOM);
    h_send_ef(PIO_EF_RTR);
    READ_MESSAGE(&m);
    h_send_ef(PIO_EF_NAK);
    EXPECT_NOTHING();
    CHECK_EQ(proto_link_state(), PROTO_DOWN);
    CHECK_EQ(h_alert_count(ALERT_RETRANSMISSION_FAILED), 1);
}

static void attn2_in_any_state(void)
{
    h_init();
    ENABLE(MSG_SEL_ATTITUDE);
    h_frames(1);
    EXPECT_EF(PIO_EF_SOM);
    h_alerts_clear();
    h_send_ef(PIO_EF_ATTN2);
    EXPECT_NOTHING();
    CHECK_EQ(proto_link_state(), PROTO_DOWN);
    CHECK_EQ(h_alert_count(ALERT_EC_COMMS_DOWN), 1);
    h_frames(100);
    EXPECT_NOTHING();
    /* DOWN: SOM is refused with NAK */
    h_send_ef(PIO_EF_SOM);
    EXPECT_EF(PIO_EF_NAK);
}

static void attn4_then_silence(void)
{
    h_init();
    ENABLE(MSG_SEL_ATTITUDE | MSG_SEL_NAV);
    h_frames(1);
    EXPECT_EF(PIO_EF_SOM);
    h_alerts_clear();
    h_comms_clear();
    h_send_ef(PIO_EF_ATTN4);
    CHECK_EQ(proto_link_state(), PROTO_DISABLED);
    CHECK_EQ(h_alert_count(ALERT_EC_COMMS_DOWN), 1);
    /* no messages, no protocol words: not even NAK or ATTN1 */
    h_send_ef(PIO_EF_RTR);
    h_send_ef(PIO_EF_SOM);
    h_send_data(0x0504);
    h_send_ef(PIO_EF_EOM);
    h_send_ef(PIO_EF_ACK);
    h_frames(800);
    EXPECT_NOTHING();
    CHECK_EQ(proto_counters()->ignored, 5);
    CHECK_EQ(proto_link_state(), PROTO_DISABLED);
    /* SOTM restarts enabling */
    ENABLE(MSG_SEL_NAV);
    h_frames(1);
    EXPECT_EF(PIO_EF_SOM);
    CHECK_STR(h_comms_history(), "DISABLED DOWN UP ENABLED");
}

/* ATTN4 while DOWN: the INS will ignore SOMs from now on; the operator is
 * told, with the cause. */
static void attn4_while_down_alerts(void)
{
    h_init();
    CHECK_EQ(proto_link_state(), PROTO_DOWN);
    h_send_ef(PIO_EF_ATTN4);
    CHECK_EQ(proto_link_state(), PROTO_DISABLED);
    CHECK_EQ(h_alert_count(ALERT_EC_COMMS_DOWN), 1);
    CHECK_STR(h_alert_name(ALERT_EC_COMMS_DOWN), "ATTN4");
    h_send_ef(PIO_EF_ATTN4);    /* DISABLED ignores it: no second alert */
    h_send_ef(PIO_EF_SOM);
    EXPECT_NOTHING();
    CHECK_EQ(h_alert_count(ALERT_EC_COMMS_DOWN), 1);
    CHECK_EQ(proto_counters()->ignored, 2);
}

/* A SOM while UP (enabling in progress) is refused at once with NAK, like
 * one while DOWN, and the enabling goes on. */
static void som_while_up_is_naked(void)
{
    h_init();
    h_send_ef(PIO_EF_SOTM);
    EXPECT_EF(PIO_EF_RTR);
    send_test_message();
    h_send_ef(PIO_EF_EOM);
    EXPECT_EF(PIO_EF_ACK);
    EXPECT_EF(PIO_EF_SOTM);
    CHECK_EQ(proto_link_state(), PROTO_UP);
    h_send_ef(PIO_EF_SOM);
    EXPECT_EF(PIO_EF_NAK);      /* no RTR */
    CHECK_EQ(proto_link_state(), PROTO_UP);
    h_send_ef(PIO_EF_RTR);      /* the enabling continues */
    msg_buf_t m;
    CHECK_EQ(READ_MESSAGE(&m), MSG_N_TEST);
    h_send_ef(PIO_EF_ACK);
    h_frames(1);
    EXPECT_EF(PIO_EF_SOM);
    h_send_ef(PIO_EF_RTR);
    CHECK_EQ(READ_MESSAGE(&m), MSG_N_TIME_STATUS);
    h_send_ef(PIO_EF_ACK);
    CHECK_EQ(proto_link_state(), PROTO_ENABLED);
}

/* ATTN1 from the EC during enabling (interface.md 2: it aborts the open
 * transfer): during step 2 (awaiting RTR, awaiting ACK), between step 2's
 * ACK and step 3's SOM, and during step 3. Each time: "ATTN1 Received from
 * EC", no retransmission, the link DOWN with "EC Communications Down"
 * naming the cause, and the EC can start over. */
static void attn1_during_enabling(void)
{
    for (int at = 0; at < 4; at++) {
        h_init();
        h_send_ef(PIO_EF_SOTM);
        EXPECT_EF(PIO_EF_RTR);
        send_test_message();
        h_send_ef(PIO_EF_EOM);
        EXPECT_EF(PIO_EF_ACK);
        EXPECT_EF(PIO_EF_SOTM);
        msg_buf_t m;
        if (at >= 1) {
            h_send_ef(PIO_EF_RTR);
            CHECK_EQ(READ_MESSAGE(&m), MSG_N_TEST);
        }
        if (at >= 2) {
            h_send_ef(PIO_EF_ACK);
        }
        if (at >= 3) {
            h_frames(1);
            EXPECT_EF(PIO_EF_SOM);
        }
        h_alerts_clear();
        h_send_ef(PIO_EF_ATTN1);
        CHECK_EQ(h_alert_count(ALERT_ATTN1_RECEIVED), 1);
        CHECK_EQ(proto_link_state(), PROTO_DOWN);
        CHECK_EQ(h_alert_count(ALERT_EC_COMMS_DOWN), 1);
        CHECK_STR(h_alert_name(ALERT_EC_COMMS_DOWN), "ATTN1 during enabling");
        h_frames(20);
        EXPECT_NOTHING();       /* nothing retransmitted, step 3 not sent */
        CHECK_EQ(proto_counters()->retransmissions, 0);
        h_send_ef(PIO_EF_RTR);  /* for the abandoned transfer: a protocol error */
        h_send_ef(PIO_EF_ACK);
        EXPECT_NOTHING();
        ENABLE(MSG_SEL_ATTITUDE);
        CHECK_EQ(proto_link_state(), PROTO_ENABLED);
    }
}

static void attn2_from_disabled(void)
{
    h_init();
    ENABLE(0);
    h_send_ef(PIO_EF_ATTN4);
    CHECK_EQ(proto_link_state(), PROTO_DISABLED);
    h_send_ef(PIO_EF_ATTN2);
    CHECK_EQ(proto_link_state(), PROTO_DOWN);
    h_send_ef(PIO_EF_SOM);
    EXPECT_EF(PIO_EF_NAK);      /* DOWN answers again */
}

int main(void)
{
    enabling_from_down();
    attn2_before_enabling();
    restart_by_sotm();
    ec_naks_ins_test_message();
    timeout_on_ins_test_message();
    time_status_failure_during_enabling();
    attn2_in_any_state();
    attn4_then_silence();
    attn2_from_disabled();
    attn4_while_down_alerts();
    som_while_up_is_naked();
    attn1_during_enabling();
    return tcheck_done();
}
