/* Conformance: the protocol's interface for the acceptance test of the EC
 * (proto.h proto_test_*, docs/ec-acceptance.md): off by default; every arm
 * does what it says for the one transfer it names and then clears itself;
 * the events tell what happened, time-tagged. Virtual time: the tags are
 * frame x 2560 us. */
#include <string.h>

#include "echarness.h"
#include "ins.h"
#include "pio.h"
#include "proto.h"
#include "tcheck.h"
#include "test_port.h"

static proto_event_t s_ev[PROTO_TEST_EVENTS];
static unsigned s_nev;

static void observe(void)
{
    proto_test_t t;
    memset(&t, 0, sizeof t);
    t.observe = true;
    proto_test_set(&t);
}

static void arm(proto_test_t t)
{
    t.observe = true;
    proto_test_set(&t);
}

static unsigned take(void)
{
    uint32_t lost = 0;
    s_nev = proto_test_take(s_ev, PROTO_TEST_EVENTS, &lost);
    CHECK_EQ(lost, 0);
    return s_nev;
}

/* Enabled with attitude selected, observing; returns with the first
 * attitude SOM read (the message-output task of frame h_now()). */
static void attitude_due(void)
{
    h_init();
    ENABLE(MSG_SEL_ATTITUDE);
    observe();
    h_alerts_clear();
    h_frames(1);
    EXPECT_EF(PIO_EF_SOM);
}

static void off_by_default(void)
{
    h_init();
    ENABLE(MSG_SEL_ATTITUDE);
    h_frames(1);
    EXPECT_EF(PIO_EF_SOM);
    h_send_ef(PIO_EF_RTR);
    msg_buf_t m;
    CHECK_EQ(READ_MESSAGE(&m), MSG_N_ATTITUDE);
    CHECK_EQ(msg_check_frame(&m, MSG_TYPE_ATTITUDE), 0);
    h_send_ef(PIO_EF_ACK);
    CHECK_EQ(take(), 0);        /* nothing recorded unless observing */
    proto_test_t t;
    proto_test_get(&t);
    CHECK(!t.observe && !t.mute && t.fault == 0 && t.deaf == 0 && t.no_rtr == 0);
    CHECK_EQ(proto_counters()->test_withheld, 0);
}

static void events_of_a_transfer(void)
{
    attitude_due();
    uint64_t n = h_now();
    h_send_ef(PIO_EF_RTR);
    msg_buf_t m;
    CHECK_EQ(READ_MESSAGE(&m), MSG_N_ATTITUDE);
    h_send_ef(PIO_EF_ACK);
    CHECK_EQ(take(), 5);
    static const uint8_t k_ev[] = {PROTO_EV_TX, PROTO_EV_RX, PROTO_EV_TX, PROTO_EV_RX,
                                   PROTO_EV_OUT_END};
    static const uint16_t k_word[] = {PIO_EF_SOM, PIO_EF_RTR, PIO_EF_EOM, PIO_EF_ACK, 0};
    for (unsigned i = 0; i < 5 && i < s_nev; i++) {
        CHECK_EQ(s_ev[i].ev, k_ev[i]);
        CHECK_EQ(s_ev[i].word, k_word[i]);
        CHECK_EQ(s_ev[i].t_us, n * PROTO_FRAME_US);
    }
    CHECK_EQ(s_ev[0].type, MSG_TYPE_ATTITUDE);
    CHECK_EQ(s_ev[0].attempt, 0);
    CHECK_EQ(s_ev[2].arg, PROTO_TF_NONE);
    CHECK_EQ(s_ev[4].arg, PROTO_OUT_ACK);
    /* an input transfer: select data */
    CHECK_EQ(h_select(MSG_SEL_ATTITUDE | MSG_SEL_NAV), PIO_EF_ACK);
    CHECK_EQ(take(), 5);        /* RX SOM, TX RTR, RX EOM, IN_END, TX ACK */
    CHECK_EQ(s_ev[3].ev, PROTO_EV_IN_END);
    CHECK_EQ(s_ev[3].arg, PROTO_IN_ACK);
    CHECK_EQ(s_ev[3].type, MSG_TYPE_SELECT);
    CHECK_EQ(s_ev[3].n, MSG_N_SELECT);
    CHECK_EQ(s_ev[3].word, MSG_SEL_ATTITUDE | MSG_SEL_NAV);
    CHECK_EQ(s_ev[4].word, PIO_EF_ACK);
    /* a rejected one names its alert */
    msg_buf_t s;
    msg_build_select(&s, MSG_SEL_ATTITUDE);
    s.w[1] = 0xAAAB;
    h_send_ef(PIO_EF_SOM);
    EXPECT_EF(PIO_EF_RTR);
    h_send_words(s.w, s.n);
    h_send_ef(PIO_EF_EOM);
    EXPECT_EF(PIO_EF_NAK);
    CHECK_EQ(take(), 5);
    CHECK_EQ(s_ev[3].arg, PROTO_IN_NAK);
    CHECK_EQ(s_ev[3].alert, ALERT_INVALID_TEST_PATTERN);
}

/* One fault on the wire of the first attempt; the retransmission is the
 * message as built; the next message is clean again. */
static void one_fault(uint8_t f, unsigned word, uint16_t want)
{
    attitude_due();
    proto_test_t a;
    memset(&a, 0, sizeof a);
    a.fault = f;
    arm(a);
    /* the transfer already open is not the one: the next attitude is */
    h_send_ef(PIO_EF_RTR);
    msg_buf_t clean;
    CHECK_EQ(READ_MESSAGE(&clean), MSG_N_ATTITUDE);
    CHECK_EQ(msg_check_frame(&clean, MSG_TYPE_ATTITUDE), 0);
    h_send_ef(PIO_EF_ACK);
    h_frames(24);
    EXPECT_EF(PIO_EF_SOM);
    h_send_ef(PIO_EF_RTR);
    msg_buf_t bad;
    CHECK_EQ(READ_MESSAGE(&bad), MSG_N_ATTITUDE);
    CHECK_EQ(bad.w[word], want);
    CHECK(msg_check_frame(&bad, MSG_TYPE_ATTITUDE) != 0 || f == PROTO_TF_RANGE);
    proto_test_get(&a);
    CHECK_EQ(a.fault, PROTO_TF_NONE);       /* consumed */
    h_send_ef(PIO_EF_NAK);
    EXPECT_EF(PIO_EF_SOM);                  /* the retransmission */
    h_send_ef(PIO_EF_RTR);
    msg_buf_t again;
    CHECK_EQ(READ_MESSAGE(&again), MSG_N_ATTITUDE);
    CHECK_EQ(msg_check_frame(&again, MSG_TYPE_ATTITUDE), 0);
    bad.w[word] = again.w[word];
    CHECK(memcmp(bad.w, again.w, sizeof bad.w) == 0);   /* only that word differed */
    h_send_ef(PIO_EF_ACK);
    h_frames(24);
    EXPECT_EF(PIO_EF_SOM);
    h_send_ef(PIO_EF_RTR);
    msg_buf_t next;
    CHECK_EQ(READ_MESSAGE(&next), MSG_N_ATTITUDE);
    CHECK_EQ(msg_check_frame(&next, MSG_TYPE_ATTITUDE), 0);
    h_send_ef(PIO_EF_ACK);
    take();
    /* the events: the faulted SOM and EOM say which fault they carried */
    unsigned faulted = 0;
    for (unsigned i = 0; i < s_nev; i++) {
        if (s_ev[i].ev == PROTO_EV_TX && s_ev[i].arg == f) {
            faulted++;
        }
    }
    CHECK_EQ(faulted, 2);
}

static void faults_on_the_wire(void)
{
    one_fault(PROTO_TF_BAD_TYPE, 0, 0x070E);
    one_fault(PROTO_TF_BAD_COUNT, 0, 0x010F);
    one_fault(PROTO_TF_BAD_FIRST, 1, 0xAAAB);
    one_fault(PROTO_TF_BAD_LAST, MSG_N_ATTITUDE - 1, 0x5554);
    one_fault(PROTO_TF_RANGE, msg_field(MSG_F_ROLL)->word - 1u, 0x4000);
}

/* A bad check byte: the peer's decoder discards that frame's 4 bytes and
 * loses that word alone. */
static void bad_check_loses_one_word(void)
{
    attitude_due();
    proto_test_t a;
    memset(&a, 0, sizeof a);
    a.fault = PROTO_TF_BAD_CHECK;
    arm(a);
    h_send_ef(PIO_EF_RTR);
    msg_buf_t m;
    CHECK_EQ(READ_MESSAGE(&m), MSG_N_ATTITUDE);
    h_send_ef(PIO_EF_ACK);
    h_frames(24);
    EXPECT_EF(PIO_EF_SOM);
    h_send_ef(PIO_EF_RTR);
    uint8_t raw[256];
    size_t n = test_link_take(raw, sizeof raw);
    CHECK_EQ(n, (MSG_N_ATTITUDE + 1u) * PIO_FRAME_BYTES);
    pio_dec_t d;
    pio_dec_init(&d);
    unsigned data = 0, eom = 0;
    for (size_t i = 0; i < n; i++) {
        pio_kind_t k;
        uint16_t w;
        if (pio_dec_push(&d, raw[i], &k, &w)) {
            data += k == PIO_DATA;
            eom += k == PIO_EF && w == PIO_EF_EOM;
        }
    }
    CHECK_EQ(d.discarded, PIO_FRAME_BYTES);
    CHECK_EQ(data, MSG_N_ATTITUDE - 1u);
    CHECK_EQ(eom, 1);
    take();
    bool carried = false;
    for (unsigned i = 0; i < s_nev; i++) {
        carried = carried || (s_ev[i].ev == PROTO_EV_TX && s_ev[i].word == PIO_EF_EOM &&
                              s_ev[i].arg == PROTO_TF_BAD_CHECK);
    }
    CHECK(carried);
    h_send_ef(PIO_EF_NAK);
    EXPECT_EF(PIO_EF_SOM);
    h_send_ef(PIO_EF_RTR);
    CHECK_EQ(READ_MESSAGE(&m), MSG_N_ATTITUDE);    /* all 14 again */
    CHECK_EQ(msg_check_frame(&m, MSG_TYPE_ATTITUDE), 0);
}

/* Every word that pio_frame_spoil_check accepts loses exactly its frame,
 * whatever frame follows; the others are refused. */
static void spoil_check_exhaustive(void)
{
    uint32_t ok = 0, bad = 0;
    for (uint32_t v = 0; v <= 0xFFFFu; v++) {
        uint8_t f[PIO_FRAME_BYTES];
        pio_frame_encode(f, PIO_DATA, (uint16_t)v);
        uint8_t good = f[3];
        if (pio_frame_spoil_check(f) != 0) {
            continue;
        }
        pio_dec_t d;
        pio_dec_init(&d);
        pio_kind_t k;
        uint16_t w;
        bool got = false;
        for (unsigned i = 0; i < PIO_FRAME_BYTES; i++) {
            got = got || pio_dec_push(&d, f[i], &k, &w);
        }
        uint8_t next[PIO_FRAME_BYTES];
        pio_frame_encode(next, PIO_EF, PIO_EF_EOM);
        bool eom = false;
        for (unsigned i = 0; i < PIO_FRAME_BYTES; i++) {
            eom = pio_dec_push(&d, next[i], &k, &w) && k == PIO_EF && w == PIO_EF_EOM;
        }
        if (!got && eom && d.discarded == PIO_FRAME_BYTES && f[3] != good) {
            ok++;
        } else {
            bad++;
        }
    }
    CHECK_EQ(bad, 0);
    CHECK(ok > 60000u);
}

static void bad_test_message(void)
{
    h_init();
    observe();
    proto_test_t a;
    memset(&a, 0, sizeof a);
    a.fault = PROTO_TF_BAD_TEST;
    arm(a);
    h_send_ef(PIO_EF_SOTM);
    EXPECT_EF(PIO_EF_RTR);
    msg_buf_t t;
    msg_build_test(&t);
    h_send_words(t.w, t.n);
    h_send_ef(PIO_EF_EOM);
    EXPECT_EF(PIO_EF_ACK);
    EXPECT_EF(PIO_EF_SOTM);
    h_send_ef(PIO_EF_RTR);
    msg_buf_t m;
    CHECK_EQ(READ_MESSAGE(&m), MSG_N_TEST);
    CHECK_EQ(m.w[5], 0xFF01);
    h_send_ef(PIO_EF_NAK);
    CHECK_EQ(proto_link_state(), PROTO_DOWN);   /* 4.4 step 2: not retransmitted */
    EXPECT_NOTHING();
    /* the next enabling is clean */
    ENABLE(MSG_SEL_ATTITUDE);
    CHECK_EQ(proto_link_state(), PROTO_ENABLED);
}

static void deaf_to_rtr_and_ack(void)
{
    /* RTR ignored: T_RESP runs out at frame n + 5, the SOM again */
    attitude_due();
    uint64_t n0 = h_now();
    proto_test_t a;
    memset(&a, 0, sizeof a);
    a.deaf = PIO_EF_RTR;
    arm(a);
    h_send_ef(PIO_EF_RTR);
    EXPECT_NOTHING();
    h_frames(4);
    EXPECT_NOTHING();
    h_frames(1);
    EXPECT_EF(PIO_EF_SOM);
    CHECK_EQ(h_alert_count(ALERT_EC_RESPONSE_TIMEOUT), 1);
    CHECK_EQ(proto_counters()->test_withheld, 1);
    h_send_ef(PIO_EF_RTR);
    msg_buf_t m;
    CHECK_EQ(READ_MESSAGE(&m), MSG_N_ATTITUDE);
    h_send_ef(PIO_EF_ACK);
    CHECK_EQ(proto_counters()->msgs_sent[MSG_TYPE_ATTITUDE], 1);
    /* ACK ignored: the retransmission of the same words */
    a.deaf = PIO_EF_ACK;
    arm(a);
    h_frames(n0 + 24 - h_now());    /* the next attitude message */
    EXPECT_EF(PIO_EF_SOM);
    h_send_ef(PIO_EF_RTR);
    msg_buf_t first;
    CHECK_EQ(READ_MESSAGE(&first), MSG_N_ATTITUDE);
    h_send_ef(PIO_EF_ACK);
    h_frames(5);
    EXPECT_EF(PIO_EF_SOM);
    h_send_ef(PIO_EF_RTR);
    msg_buf_t second;
    CHECK_EQ(READ_MESSAGE(&second), MSG_N_ATTITUDE);
    CHECK(memcmp(first.w, second.w, sizeof first.w) == 0);
    h_send_ef(PIO_EF_ACK);
    CHECK_EQ(proto_counters()->msgs_sent[MSG_TYPE_ATTITUDE], 2);
    CHECK_EQ(proto_counters()->retransmissions, 2);
    take();
    unsigned withheld = 0;
    for (unsigned i = 0; i < s_nev; i++) {
        withheld += s_ev[i].ev == PROTO_EV_RX && s_ev[i].arg == 1;
    }
    CHECK_EQ(withheld, 2);
}

/* deafness is for a periodic message's first attempt: enabling is spared */
static void deaf_spares_enabling(void)
{
    h_init();
    proto_test_t a;
    memset(&a, 0, sizeof a);
    a.deaf = PIO_EF_ACK;
    arm(a);
    ENABLE(MSG_SEL_ATTITUDE);
    CHECK_EQ(proto_link_state(), PROTO_ENABLED);
    proto_test_get(&a);
    CHECK_EQ(a.deaf, PIO_EF_ACK);   /* still armed for the first attitude message */
}

static void no_rtr_to_sotm(void)
{
    h_init();
    proto_test_t a;
    memset(&a, 0, sizeof a);
    a.no_rtr = PIO_EF_SOTM;
    arm(a);
    h_send_ef(PIO_EF_SOTM);
    EXPECT_NOTHING();
    h_frames(10);
    EXPECT_NOTHING();
    CHECK_EQ(proto_counters()->test_withheld, 1);
    ENABLE(MSG_SEL_ATTITUDE);       /* the next SOTM is answered */
    CHECK_EQ(proto_link_state(), PROTO_ENABLED);
}

static void no_ack_to_select(void)
{
    h_init();
    ENABLE(MSG_SEL_ATTITUDE);
    proto_test_t a;
    memset(&a, 0, sizeof a);
    a.no_ack = PIO_EF_SOM;
    arm(a);
    CHECK_EQ(h_select(MSG_SEL_NAV), 0);      /* RTR, words, EOM: no answer */
    h_frames(10);
    h_word_t w;
    bool attn1 = false;
    while (h_next(&w)) {
        attn1 = attn1 || (w.kind == PIO_EF && w.word == PIO_EF_ATTN1);
    }
    CHECK(!attn1);                  /* forgotten, not timed out */
    CHECK_EQ(proto_data_id(), MSG_SEL_ATTITUDE);
    take();
    bool withheld = false;
    for (unsigned i = 0; i < s_nev; i++) {
        withheld = withheld || (s_ev[i].ev == PROTO_EV_IN_END && s_ev[i].arg == PROTO_IN_WITHHELD);
    }
    CHECK(withheld);
    CHECK_EQ(h_select(MSG_SEL_NAV), PIO_EF_ACK);    /* the retry is taken */
    h_frames(1);
    CHECK_EQ(proto_data_id(), MSG_SEL_NAV);
}

/* in_fault: the EC's next select data NAKed as if invalid, then (a new
 * arm) its EOM ignored: the INS's T_RESP runs out, ATTN1 */
static void refusals_of_select(void)
{
    h_init();
    ENABLE(MSG_SEL_ATTITUDE);
    proto_test_t a;
    memset(&a, 0, sizeof a);
    a.in_fault = PROTO_TI_NAK;
    arm(a);
    uint32_t naks = proto_counters()->naks_sent, withheld = proto_counters()->test_withheld;
    CHECK_EQ(h_select(MSG_SEL_NAV), PIO_EF_NAK);
    CHECK_EQ(proto_counters()->naks_sent, naks + 1u);
    CHECK_EQ(proto_counters()->test_withheld, withheld + 1u);
    take();
    bool test_nak = false;
    for (unsigned i = 0; i < s_nev; i++) {
        test_nak = test_nak || (s_ev[i].ev == PROTO_EV_IN_END && s_ev[i].arg == PROTO_IN_TEST_NAK &&
                                s_ev[i].word == MSG_SEL_NAV);
    }
    CHECK(test_nak);
    a.in_fault = PROTO_TI_NO_EOM;
    arm(a);
    uint32_t attn1s = proto_counters()->attn1_sent;
    CHECK_EQ(h_select(MSG_SEL_NAV), 0);     /* RTR, words, EOM ignored: no answer yet */
    h_frames(10);
    h_word_t w;
    bool attn1 = false;
    while (h_next(&w)) {
        attn1 = attn1 || (w.kind == PIO_EF && w.word == PIO_EF_ATTN1);
    }
    CHECK(attn1);                           /* timed out, as when the words stop */
    CHECK_EQ(proto_counters()->attn1_sent, attn1s + 1u);
    take();
    bool eom_withheld = false;
    for (unsigned i = 0; i < s_nev; i++) {
        eom_withheld = eom_withheld || (s_ev[i].ev == PROTO_EV_RX && s_ev[i].word == PIO_EF_EOM &&
                                        s_ev[i].arg == 1u);
    }
    CHECK(eom_withheld);
    proto_test_get(&a);
    CHECK_EQ(a.in_fault, PROTO_TI_NONE);    /* one-shot */
    CHECK_EQ(proto_data_id(), MSG_SEL_ATTITUDE);    /* neither was taken */
    CHECK_EQ(h_select(MSG_SEL_NAV), PIO_EF_ACK);    /* the next is */
    a.in_fault = 200;                       /* no such arm: ignored */
    arm(a);
    proto_test_get(&a);
    CHECK_EQ(a.in_fault, PROTO_TI_NONE);
}

static void attn1_to_test_message(void)
{
    h_init();
    proto_test_t a;
    memset(&a, 0, sizeof a);
    a.attn1 = PIO_EF_SOTM;
    arm(a);
    h_send_ef(PIO_EF_SOTM);
    EXPECT_EF(PIO_EF_RTR);
    msg_buf_t t;
    msg_build_test(&t);
    h_send_words(t.w, t.n);
    h_send_ef(PIO_EF_EOM);
    EXPECT_EF(PIO_EF_ATTN1);
    EXPECT_NOTHING();
    CHECK_EQ(proto_link_state(), PROTO_DOWN);
    CHECK_EQ(h_alert_count(ALERT_EC_COMMS_UP), 0);
    CHECK_EQ(proto_counters()->attn1_sent, 1);
    ENABLE(MSG_SEL_ATTITUDE);
    CHECK_EQ(proto_link_state(), PROTO_ENABLED);
}

static void mute_drops_the_link(void)
{
    h_init();
    ENABLE(MSG_SEL_ATTITUDE);
    h_alerts_clear();
    proto_test_t a;
    memset(&a, 0, sizeof a);
    a.mute = true;
    arm(a);
    CHECK_EQ(proto_link_state(), PROTO_DOWN);
    CHECK_EQ(h_alert_count(ALERT_EC_COMMS_DOWN), 1);
    CHECK_STR(h_alert_name(ALERT_EC_COMMS_DOWN), "ectest: link dropped");
    /* nothing answered, nothing sent: not even the NAK of a SOM (4.1) */
    h_send_ef(PIO_EF_SOM);
    h_send_data(0x1234);
    h_send_ef(PIO_EF_EOM);
    h_send_ef(PIO_EF_RTR);
    h_send_ef(PIO_EF_ACK);
    h_frames(400);
    EXPECT_NOTHING();
    CHECK_EQ(proto_counters()->protocol_errors, 0);
    CHECK_EQ(proto_counters()->stray_data, 0);
    CHECK_EQ(proto_counters()->test_withheld, 5);
    /* the EC's SOTM ends it */
    ENABLE(MSG_SEL_ATTITUDE);
    CHECK_EQ(proto_link_state(), PROTO_ENABLED);
    proto_test_get(&a);
    CHECK(!a.mute);
}

int main(void)
{
    off_by_default();
    events_of_a_transfer();
    faults_on_the_wire();
    bad_check_loses_one_word();
    spoil_check_exhaustive();
    bad_test_message();
    deaf_to_rtr_and_ack();
    deaf_spares_enabling();
    no_rtr_to_sotm();
    no_ack_to_select();
    refusals_of_select();
    attn1_to_test_message();
    mute_drops_the_link();
    return tcheck_done();
}
