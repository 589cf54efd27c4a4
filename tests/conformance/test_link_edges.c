/* Conformance: corners of the EF protocol (interface.md 2, 4) that the
 * other conformance tests leave out:
 *  - the link states by name (and a state of no name);
 *  - a peer that takes nothing while the EC keeps asking: the INS's NAKs
 *    fill the transmit queue; the words that do not fit are counted by the
 *    protocol and by the word driver, the INS goes on, and once the peer
 *    reads again it gets exactly the queued words;
 *  - SOM while a test-message input (SOTM) is open and the link is not
 *    enabled: the open input is abandoned (a protocol error) and refused;
 *  - a select message two words long: "Invalid Word Count", NAK, the
 *    selection unchanged. */
#include <string.h>

#include "alert.h"
#include "echarness.h"
#include "ins.h"
#include "pio.h"
#include "proto.h"
#include "tcheck.h"
#include "test_port.h"

static void test_names(void)
{
    CHECK_STR(proto_link_name(PROTO_DOWN), "DOWN");
    CHECK_STR(proto_link_name(PROTO_UP), "UP");
    CHECK_STR(proto_link_name(PROTO_ENABLED), "ENABLED");
    CHECK_STR(proto_link_name(PROTO_DISABLED), "DISABLED");
    CHECK_STR(proto_link_name((proto_link_t)42), "?");
}

static void test_full_peer(void)
{
    h_init();
    CHECK(proto_link_state() == PROTO_DOWN);
    const proto_counters_t *pc = proto_counters();
    const pio_counters_t *io = pio_counters();
    uint32_t over0 = pc->tx_overflow, naks0 = pc->naks_sent;
    test_link_set_capacity(0);
    const unsigned asks = PIO_TX_QUEUE_BYTES / 4u + 20u;   /* 20 more than fit */
    for (unsigned i = 0; i < asks; i++) {
        h_send_ef(PIO_EF_SOM);                             /* DOWN: each gets a NAK */
    }
    CHECK_EQ(pio_tx_pending(), PIO_TX_QUEUE_BYTES);
    CHECK_EQ(pc->tx_overflow - over0, 20u);
    CHECK_EQ(io->tx_overflow, pc->tx_overflow);
    CHECK_EQ(pc->naks_sent - naks0, asks);                 /* each was answered */
    h_frames(3);                                           /* the INS goes on */
    test_link_set_capacity((size_t)-1);
    pio_tx_kick();                                         /* the link driver: writable */
    unsigned naks = 0, other = 0;
    h_word_t w;
    while (h_next(&w)) {
        if (w.kind == PIO_EF && w.word == PIO_EF_NAK) {
            naks++;
        } else {
            other++;
        }
    }
    CHECK_EQ(naks, PIO_TX_QUEUE_BYTES / 4u);
    CHECK_EQ(other, 0u);
}

static void test_som_during_sotm(void)
{
    h_init();
    const proto_counters_t *pc = proto_counters();
    uint32_t perr0 = pc->protocol_errors;
    h_send_ef(PIO_EF_SOTM);                  /* an EC test message begins */
    CHECK(EXPECT_EF(PIO_EF_RTR));
    h_send_data(0x0101);
    h_send_ef(PIO_EF_SOM);                   /* not enabled: refused ... */
    CHECK(EXPECT_EF(PIO_EF_NAK));
    CHECK_EQ(pc->protocol_errors - perr0, 1u);  /* ... and the open input abandoned */
    h_send_ef(PIO_EF_EOM);                   /* nothing open any more */
    CHECK_EQ(pc->protocol_errors - perr0, 2u);
    CHECK(EXPECT_NOTHING());
    CHECK(proto_link_state() == PROTO_DOWN);
}

static void test_short_select(void)
{
    h_init();
    ENABLE(MSG_SEL_ATTITUDE);
    h_alerts_clear();
    msg_buf_t s;
    msg_build_select(&s, MSG_SEL_NAV);
    h_send_ef(PIO_EF_SOM);
    CHECK(EXPECT_EF(PIO_EF_RTR));
    h_send_words(s.w, 2);                    /* header and one word of three */
    h_send_ef(PIO_EF_EOM);
    CHECK(EXPECT_EF(PIO_EF_NAK));
    CHECK_EQ(h_alert_count(ALERT_INVALID_WORD_COUNT), 1);
    CHECK_EQ(h_alert_count(ALERT_INVALID_MSG_TYPE), 0);
    h_frames(2);
    CHECK_EQ(proto_data_id(), MSG_SEL_ATTITUDE);   /* the refused NAV select changed nothing */
    CHECK(proto_link_state() == PROTO_ENABLED);
}

int main(void)
{
    test_names();
    test_full_peer();
    test_som_during_sotm();
    test_short_select();
    return tcheck_done();
}
