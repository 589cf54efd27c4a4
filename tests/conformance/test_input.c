/* Conformance: interface.md 4.1 (input transfer) and 4.3 (validation). */
#include <string.h>

#include "echarness.h"
#include "ins.h"
#include "proto.h"
#include "tcheck.h"

static void nominal_select(void)
{
    h_init();
    ENABLE(0);
    h_alerts_clear();
    msg_buf_t s;
    msg_build_select(&s, MSG_SEL_ATTITUDE);
    h_send_ef(PIO_EF_SOM);
    EXPECT_EF(PIO_EF_RTR);
    h_send_words(s.w, s.n);
    EXPECT_NOTHING();           /* nothing until EOM */
    h_send_ef(PIO_EF_EOM);
    EXPECT_EF(PIO_EF_ACK);
    CHECK_EQ(h_alert_count(ALERT_SELECT_RECEIVED), 1);
    CHECK_EQ(proto_counters()->msgs_received[MSG_TYPE_SELECT], 1);
}

/* T_RESP: a timer started by the handler during frame n expires in frame
 * n + 5, the first boundary at least 10.24 ms later. */
static void timeout_sends_attn1(void)
{
    h_init();
    ENABLE(0);
    h_alerts_clear();
    h_send_ef(PIO_EF_SOM);
    EXPECT_EF(PIO_EF_RTR);
    h_frames(4);                /* frames n+1 .. n+4: still open */
    EXPECT_NOTHING();
    CHECK_EQ(h_alert_count(ALERT_EC_RESPONSE_TIMEOUT), 0);
    h_frames(1);                /* frame n+5 */
    EXPECT_EF(PIO_EF_ATTN1);
    CHECK_EQ(h_alert_count(ALERT_EC_RESPONSE_TIMEOUT), 1);
    CHECK_EQ(proto_counters()->attn1_sent, 1);
    /* the transfer is abandoned: a late EOM is unexpected */
    uint32_t pe = proto_counters()->protocol_errors;
    h_send_ef(PIO_EF_EOM);
    EXPECT_NOTHING();
    CHECK_EQ(proto_counters()->protocol_errors, pe + 1);
}

static void timer_restarts_at_every_word(void)
{
    h_init();
    ENABLE(0);
    msg_buf_t s;
    msg_build_select(&s, MSG_SEL_NAV);
    h_send_ef(PIO_EF_SOM);
    EXPECT_EF(PIO_EF_RTR);
    for (unsigned i = 0; i < s.n; i++) {
        h_frames(4);            /* 4 frames between words: never 10.24 ms idle */
        h_send_data(s.w[i]);
    }
    h_frames(4);
    EXPECT_NOTHING();
    h_send_ef(PIO_EF_EOM);
    EXPECT_EF(PIO_EF_ACK);
}

static void attn1_from_ec(void)
{
    h_init();
    ENABLE(0);
    h_alerts_clear();
    h_send_ef(PIO_EF_SOM);
    EXPECT_EF(PIO_EF_RTR);
    h_send_data(0x0504);
    h_send_ef(PIO_EF_ATTN1);
    EXPECT_NOTHING();
    CHECK_EQ(h_alert_count(ALERT_ATTN1_RECEIVED), 1);
    h_frames(10);
    EXPECT_NOTHING();           /* no timeout: nothing is open any more */
    CHECK_EQ(h_alert_count(ALERT_EC_RESPONSE_TIMEOUT), 0);
    CHECK_EQ(proto_link_state(), PROTO_ENABLED);
}

static void som_during_open_transfer(void)
{
    h_init();
    ENABLE(0);
    uint32_t pe = proto_counters()->protocol_errors;
    h_send_ef(PIO_EF_SOM);
    EXPECT_EF(PIO_EF_RTR);
    h_send_data(0x0504);
    h_send_data(0xAAAA);
    h_send_ef(PIO_EF_SOM);      /* abandons the first, starts a new one */
    EXPECT_EF(PIO_EF_RTR);
    CHECK_EQ(proto_counters()->protocol_errors, pe + 1);
    msg_buf_t s;
    msg_build_select(&s, MSG_SEL_ATTITUDE);
    h_send_words(s.w, s.n);
    h_send_ef(PIO_EF_EOM);
    EXPECT_EF(PIO_EF_ACK);      /* only the second transfer's words count */
}

static void som_when_not_enabled(void)
{
    h_init();
    h_send_ef(PIO_EF_SOM);      /* DOWN */
    EXPECT_EF(PIO_EF_NAK);
    EXPECT_NOTHING();
    CHECK_EQ(proto_counters()->naks_sent, 1);
    /* and after the data, nothing more: the words are stray */
    h_send_data(0x0504);
    h_send_ef(PIO_EF_EOM);
    EXPECT_NOTHING();
}

static void more_than_32_words(void)
{
    h_init();
    ENABLE(0);
    h_alerts_clear();
    h_send_ef(PIO_EF_SOM);
    EXPECT_EF(PIO_EF_RTR);
    uint16_t w[40];
    msg_buf_t s;
    msg_build_select(&s, MSG_SEL_ATTITUDE);
    for (unsigned i = 0; i < 40; i++) {
        w[i] = i < s.n ? s.w[i] : 0x5555;
    }
    h_send_words(w, 40);
    h_send_ef(PIO_EF_EOM);
    EXPECT_EF(PIO_EF_NAK);
    CHECK_EQ(h_alert_count(ALERT_INVALID_WORD_COUNT), 1);
    CHECK_EQ(proto_counters()->excess_words, 8);
    h_frames(1);
    CHECK_EQ(proto_data_id(), 0);   /* rejected: no effect */
}

/* 4.3: each validation failure, its alert and NAK, and no effect. */
typedef struct {
    const char *what;
    uint16_t ef;            /* SOM or SOTM */
    uint16_t w[16];
    unsigned n;
    alert_id_t alert;
} vcase_t;

static void validation_failures(void)
{
    static const vcase_t cases[] = {
        {"no words", PIO_EF_SOM, {0}, 0, ALERT_INVALID_MSG_TYPE},
        {"test message after SOM", PIO_EF_SOM,
         {0x040B, 0xAAAA, 0x0000, 0xFFFF, 0x00FF, 0xFF00, 0x0F0F, 0xF0F0, 0x3333, 0xCCCC, 0x5555},
         11, ALERT_INVALID_MSG_TYPE},
        {"reserved selection bit", PIO_EF_SOM, {0x0504, 0xAAAA, 0x0004, 0x5555}, 4,
         ALERT_INVALID_MSG_TYPE},
        {"NAVSAT type", PIO_EF_SOM, {0x0604, 0xAAAA, 0x0001, 0x5555}, 4,
         ALERT_INVALID_MSG_TYPE},
        {"header count wrong", PIO_EF_SOM, {0x0505, 0xAAAA, 0x0001, 0x5555}, 4,
         ALERT_INVALID_WORD_COUNT},
        {"too few words", PIO_EF_SOM, {0x0504, 0xAAAA, 0x0001}, 3, ALERT_INVALID_WORD_COUNT},
        {"too many words", PIO_EF_SOM, {0x0504, 0xAAAA, 0x0001, 0x5555, 0x5555}, 5,
         ALERT_INVALID_WORD_COUNT},
        {"bad first test word", PIO_EF_SOM, {0x0504, 0xAAAB, 0x0001, 0x5555}, 4,
         ALERT_INVALID_TEST_PATTERN},
        {"bad last test word", PIO_EF_SOM, {0x0504, 0xAAAA, 0x0001, 0x5554}, 4,
         ALERT_INVALID_TEST_PATTERN},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const vcase_t *c = &cases[i];
        h_init();
        ENABLE(MSG_SEL_NAV);
        h_frames(1);
        h_flush();
        h_alerts_clear();
        h_send_ef(c->ef);
        EXPECT_EF(PIO_EF_RTR);
        h_send_words(c->w, c->n);
        h_send_ef(PIO_EF_EOM);
        if (!EXPECT_EF(PIO_EF_NAK)) {
            tcheck_fail(__FILE__, __LINE__, "case: %s", c->what);
        }
        CHECK_EQ(h_alert_count(c->alert), 1);
        CHECK_EQ(h_alert_total(), 1);
        h_frames(1);
        CHECK_EQ(proto_data_id(), MSG_SEL_NAV);          /* no effect */
        CHECK_EQ(proto_link_state(), PROTO_ENABLED);
    }
}

static void test_message_validation(void)
{
    /* during enabling (step 1): a wrong test message is NAKed with its
     * alert and the link stays DOWN */
    static const struct {
        uint16_t w[12];
        unsigned n;
        alert_id_t alert;
    } cases[] = {
        {{0x0504, 0xAAAA, 0x0001, 0x5555}, 4, ALERT_INVALID_MSG_TYPE},
        {{0x040A, 0xAAAA, 0x0000, 0xFFFF, 0x00FF, 0xFF00, 0x0F0F, 0xF0F0, 0x3333, 0xCCCC, 0x5555}, 11,
         ALERT_INVALID_WORD_COUNT},
        {{0x040B, 0xAAAA, 0x0000, 0xFFFF, 0x00FF, 0xFF00, 0x0F0F, 0xF0F0, 0x3333, 0xCCCC}, 10,
         ALERT_INVALID_WORD_COUNT},
        {{0x040B, 0xAAAA, 0x0000, 0xFFFF, 0x00FF, 0xFF00, 0x0F0E, 0xF0F0, 0x3333, 0xCCCC, 0x5555}, 11,
         ALERT_INVALID_TEST_PATTERN},
        {{0x040B, 0xAAAA, 0x0000, 0xFFFF, 0x00FF, 0xFF00, 0x0F0F, 0xF0F0, 0x3333, 0xCCCC, 0x5554}, 11,
         ALERT_INVALID_TEST_PATTERN},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        h_init();
        h_alerts_clear();
        h_send_ef(PIO_EF_SOTM);
        EXPECT_EF(PIO_EF_RTR);
        h_send_words(cases[i].w, cases[i].n);
        h_send_ef(PIO_EF_EOM);
        EXPECT_EF(PIO_EF_NAK);
        EXPECT_NOTHING();
        CHECK_EQ(h_alert_count(cases[i].alert), 1);
        CHECK_EQ(proto_link_state(), PROTO_DOWN);
        CHECK_EQ(h_alert_count(ALERT_EC_COMMS_UP), 0);
    }
}

int main(void)
{
    nominal_select();
    timeout_sends_attn1();
    timer_restarts_at_every_word();
    attn1_from_ec();
    som_during_open_transfer();
    som_when_not_enabled();
    more_than_32_words();
    validation_failures();
    test_message_validation();
    return tcheck_done();
}
