/* test_pio_tap.c - the word driver (pio.h) and its capture tap (pio_tap.h):
 *  - off until given storage; bad storage refused, the tap stays off;
 *  - with the tap on, every received byte is captured exactly once and in
 *    order: a word frame as one record, the bytes the resynchronisation
 *    discards as runs of at most 6 (a run is closed by the next good word
 *    or the end of the handler call), including the bytes of a partial
 *    frame the decoder held from an earlier call; every word queued for
 *    sending is captured as it is queued;
 *  - a full capture queue drops and counts, never waits;
 *  - the transmit queue: the wrap of the ring is written in two pieces,
 *    a full queue refuses a word (counted), a write error is counted and
 *    keeps the bytes queued for the next push, a peer that takes nothing is
 *    counted as blocked.
 * The INS's link is DOWN (no ENABLE): the words received here get no
 * answer (checked: the tap sees no word sent but those this test queues). */
#include <errno.h>
#include <string.h>

#include "echarness.h"
#include "pio.h"
#include "pio_tap.h"
#include "proto.h"
#include "tcheck.h"
#include "test_port.h"

static pio_tap_rec_t s_store[64];

static void test_off(void)
{
    pio_tap_rec_t r;
    CHECK(!pio_tap_on());
    CHECK(!pio_tap_pop(&r));
    CHECK_EQ(pio_tap_dropped(), 0u);
    CHECK_EQ(pio_tap_pushed(), 0u);
    uint8_t b[4] = {1, 2, 3, 4};
    pio_tap_push(PIO_TAP_IN, 1, b, 4);       /* off: nothing */
    CHECK_EQ(pio_tap_pushed(), 0u);
    CHECK_EQ(pio_tap_init(s_store, 48), -EINVAL);
    CHECK_EQ(pio_tap_init(NULL, 64), -EINVAL);
    CHECK(!pio_tap_on());
}

/* all records queued so far: IN bytes concatenated, OUT frames concatenated */
static size_t s_in_n, s_out_n, s_nrec;
static uint8_t s_in[4096], s_out[4096];
static pio_tap_rec_t s_rec[256];

static void take_records(void)
{
    pio_tap_rec_t r;
    uint64_t last_t = 0;
    int order_ok = 1;
    while (pio_tap_pop(&r)) {
        if (s_nrec < 256) {
            s_rec[s_nrec] = r;
        }
        s_nrec++;
        order_ok &= r.t_ns >= last_t;
        last_t = r.t_ns;
        if (r.dir == PIO_TAP_IN) {
            memcpy(s_in + s_in_n, r.bytes, r.n);
            s_in_n += r.n;
        } else {
            CHECK_EQ(r.dir, PIO_TAP_OUT);
            CHECK_EQ(r.n, 4u);
            memcpy(s_out + s_out_n, r.bytes, r.n);
            s_out_n += r.n;
        }
    }
    CHECK(order_ok);
}

static void reset_records(void)
{
    s_in_n = s_out_n = s_nrec = 0;
}

static void test_capture_rx(void)
{
    CHECK_EQ(pio_tap_init(s_store, 64), 0);
    CHECK(pio_tap_on());
    const pio_counters_t *c = pio_counters();
    uint32_t words0 = c->rx_words, err0 = c->link_errors, bytes0 = c->rx_bytes;

    uint8_t b[64];
    size_t n = 0;
    b[n++] = 0x00;                               /* 2 bytes of junk */
    b[n++] = 0x11;
    pio_frame_encode(b + n, PIO_DATA, 0x0102);   /* a word */
    n += 4;
    for (int i = 0; i < 7; i++) {
        b[n++] = (uint8_t)(0x20 + i);            /* 7 of junk: a run of 6, then 1 */
    }
    pio_frame_encode(b + n, PIO_DATA, 0x0304);   /* split over two calls */
    n += 4;
    h_send_bytes(b, n - 2);
    h_send_bytes(b + n - 2, 2);
    /* a bad check: the 4 bytes of the bad frame are discarded when the
     * 4th arrives, 3 of them held from the call before */
    size_t m = n;
    pio_frame_encode(b + n, PIO_DATA, 0x1234);
    b[n + 3] ^= 0x40;
    n += 4;
    h_send_bytes(b + m, 3);
    h_send_bytes(b + m + 3, 1);
    /* a frame start cut off by another: E5 00 01 held, then a good frame */
    m = n;
    b[n++] = PIO_LINE_EF;
    b[n++] = 0x00;
    b[n++] = 0x01;
    pio_frame_encode(b + n, PIO_EF, PIO_EF_EOM);
    n += 4;
    h_send_bytes(b + m, 3);
    h_send_bytes(b + m + 3, 4);

    take_records();
    /* every byte captured once, in order */
    CHECK_EQ(s_in_n, n);
    CHECK(memcmp(s_in, b, n) == 0);
    CHECK_EQ(s_out_n, 0u);
    /* the records: junk(2) word junk(6) junk(1) word bad-frame(4) junk(3) word */
    static const uint8_t k_len[] = {2, 4, 6, 1, 4, 4, 3, 4};
    CHECK_EQ(s_nrec, sizeof k_len);
    int lens_ok = s_nrec == sizeof k_len;
    for (size_t i = 0; lens_ok && i < s_nrec; i++) {
        lens_ok = s_rec[i].n == k_len[i];
    }
    CHECK(lens_ok);
    CHECK_EQ(pio_tap_pushed(), 8u);
    CHECK_EQ(pio_tap_dropped(), 0u);
    CHECK_EQ(c->rx_words - words0, 3u);
    CHECK_EQ(c->rx_bytes - bytes0, n);
    CHECK_EQ(c->link_errors - err0, 2u + 7u + 4u + 3u);
}

/* words queued for sending are captured, in queue order, as the link gets them */
static void test_capture_tx(void)
{
    reset_records();
    uint8_t junk[4096];
    (void)test_link_take(junk, sizeof junk);
    CHECK_EQ(pio_tx_word(PIO_EF, PIO_EF_SOM), 0);
    CHECK_EQ(pio_tx_word(PIO_DATA, 0xABCD), 0);
    take_records();
    CHECK_EQ(s_out_n, 8u);
    uint8_t link[16];
    CHECK_EQ(test_link_take(link, sizeof link), 8u);
    CHECK(memcmp(link, s_out, 8) == 0);
    uint8_t f[4];
    pio_frame_encode(f, PIO_DATA, 0xABCD);
    CHECK(memcmp(s_out + 4, f, 4) == 0);
}

/* a full capture queue: later records are dropped and counted */
static void test_capture_full(void)
{
    reset_records();
    uint32_t pushed0 = pio_tap_pushed();
    uint8_t f[4];
    pio_frame_encode(f, PIO_DATA, 7);
    for (int i = 0; i < 70; i++) {
        h_send_bytes(f, 4);
    }
    CHECK_EQ(pio_tap_pushed() - pushed0, 64u);
    CHECK_EQ(pio_tap_dropped(), 6u);
    /* lengths the tap does not take */
    pio_tap_rec_t r;
    while (pio_tap_pop(&r)) {
    }
    pio_tap_push(PIO_TAP_IN, 1, f, 0);
    pio_tap_push(PIO_TAP_IN, 1, f, PIO_TAP_MAX_BYTES + 1);
    CHECK(!pio_tap_pop(&r));
    CHECK_EQ(pio_tap_pushed() - pushed0, 64u);
    pio_tap_push(PIO_TAP_OUT, 5, f, 1);
    CHECK(pio_tap_pop(&r) && r.n == 1 && r.dir == PIO_TAP_OUT && r.t_ns == 5u);
}

/* expected link bytes: the frames of words first..first+n-1 */
static int link_has_words(uint16_t first, unsigned n)
{
    static uint8_t got[4096];
    size_t k = test_link_take(got, sizeof got);
    if (k != n * 4u) {
        return 0;
    }
    for (unsigned i = 0; i < n; i++) {
        uint8_t f[4];
        pio_frame_encode(f, PIO_DATA, (uint16_t)(first + i));
        if (memcmp(got + i * 4u, f, 4) != 0) {
            return 0;
        }
    }
    return 1;
}

static void test_tx_queue(void)
{
    const pio_counters_t *c = pio_counters();
    uint8_t junk[4096];
    (void)test_link_take(junk, sizeof junk);
    /* the peer takes nothing: words stay queued, the push is counted blocked */
    test_link_set_capacity(0);
    uint32_t blocked0 = c->tx_blocked;
    for (uint16_t i = 0; i < 10; i++) {
        CHECK_EQ(pio_tx_word(PIO_DATA, i), 0);
    }
    CHECK_EQ(pio_tx_pending(), 40u);
    CHECK_EQ(c->tx_blocked - blocked0, 10u);
    test_link_set_capacity((size_t)-1);
    pio_tx_kick();
    CHECK_EQ(pio_tx_pending(), 0u);
    CHECK(link_has_words(0, 10));

    /* fill the whole queue from an offset that is not 0: its end wraps */
    CHECK(pio_tx_pending() == 0 && (PIO_TX_QUEUE_BYTES % 4u) == 0);
    test_link_set_capacity(0);
    unsigned words = PIO_TX_QUEUE_BYTES / 4u;
    for (unsigned i = 0; i < words; i++) {
        CHECK_EQ(pio_tx_word(PIO_DATA, (uint16_t)(100u + i)), 0);
    }
    CHECK_EQ(pio_tx_pending(), PIO_TX_QUEUE_BYTES);
    /* one more: refused, counted, nothing queued lost */
    uint32_t over0 = c->tx_overflow;
    CHECK_EQ(pio_tx_word(PIO_DATA, 0xFFFF), -ENOSPC);
    CHECK_EQ(c->tx_overflow - over0, 1u);
    CHECK_EQ(pio_tx_pending(), PIO_TX_QUEUE_BYTES);
    /* and with the peer reading again, a word finds the queue full, the
     * push it makes first frees room: taken */
    test_link_set_capacity((size_t)-1);
    CHECK_EQ(pio_tx_word(PIO_DATA, (uint16_t)(100u + words)), 0);
    CHECK_EQ(c->tx_overflow - over0, 1u);
    CHECK_EQ(pio_tx_pending(), 0u);
    CHECK(link_has_words(100, words + 1u));

    /* a write error: counted, the bytes stay for the next push */
    uint32_t err0 = c->tx_errors;
    test_link_set_write_error(-EIO);
    CHECK_EQ(pio_tx_word(PIO_DATA, 500), 0);
    CHECK_EQ(c->tx_errors - err0, 1u);
    CHECK_EQ(pio_tx_pending(), 4u);
    pio_tx_kick();
    CHECK_EQ(c->tx_errors - err0, 2u);
    test_link_set_write_error(0);
    pio_tx_kick();
    CHECK_EQ(pio_tx_pending(), 0u);
    CHECK(link_has_words(500, 1));
    CHECK_EQ(c->tx_errors - err0, 2u);
}

int main(void)
{
    test_off();
    h_init();
    CHECK(proto_link_state() == PROTO_DOWN);
    uint8_t junk[4096];
    (void)test_link_take(junk, sizeof junk);
    test_capture_rx();
    test_capture_tx();
    test_capture_full();
    test_tx_queue();
    return tcheck_done();
}
