/* test_pio_tx.c - the word driver's transmit queue (pio.c) over the test
 * port's loopback: every word queued is delivered whole, discarded and
 * counted, or still queued. A word the peer took only part of before it
 * went away (found by fuzz_proto) is discarded and counted like the rest. */
#include <stdint.h>
#include <string.h>

#include "pio.h"
#include "pio_frame.h"
#include "port_link.h"
#include "tcheck.h"
#include "test_port.h"

static void fresh(void)
{
    CHECK_EQ(port_link_open("loop"), 0);
    uint8_t junk[256];
    while (test_link_take(junk, sizeof junk) > 0) {
    }
    pio_init();
}

/* whole frames: delivered, or all discarded while nobody reads */
static void whole_frames(void)
{
    fresh();
    CHECK_EQ(pio_tx_word(PIO_EF, PIO_EF_SOM), 0);
    uint8_t got[16], want[4];
    CHECK_EQ(test_link_take(got, sizeof got), 4);
    pio_frame_encode(want, PIO_EF, PIO_EF_SOM);
    CHECK(memcmp(got, want, 4) == 0);
    test_link_set_absent(true);
    CHECK_EQ(pio_tx_word(PIO_DATA, 0x1234), 0);
    CHECK_EQ(pio_tx_word(PIO_DATA, 0x5678), 0);
    const pio_counters_t *c = pio_counters();
    CHECK_EQ(c->tx_words, 3);
    CHECK_EQ(c->tx_discarded, 2);
    CHECK_EQ(pio_tx_pending(), 0);
    test_link_set_absent(false);
}

/* the peer takes 2 bytes of a frame, then goes away: the rest of that word
 * is discarded with the queue, and the word is counted as discarded */
static void torn_frame_is_counted(void)
{
    fresh();
    test_link_set_capacity(2);
    CHECK_EQ(pio_tx_word(PIO_EF, PIO_EF_SOM), 0);
    CHECK_EQ(pio_tx_pending(), 2);
    CHECK_EQ(test_link_pending(), 2);
    test_link_set_capacity((size_t)-1);
    test_link_set_absent(true);
    CHECK_EQ(pio_tx_word(PIO_EF, PIO_EF_EOM), 0);  /* kicks: -ENOTCONN */
    const pio_counters_t *c = pio_counters();
    CHECK_EQ(pio_tx_pending(), 0);
    CHECK_EQ(c->tx_words, 2);
    /* neither word reached the peer whole: both are discarded words */
    CHECK_EQ(c->tx_discarded, 2);
    test_link_set_absent(false);
    /* the accounting holds: words = delivered whole + discarded + queued */
    CHECK_EQ(pio_tx_word(PIO_DATA, 0x0001), 0);
    CHECK_EQ(c->tx_words, 3);
    CHECK_EQ(c->tx_discarded, 2);
    CHECK_EQ(pio_tx_pending(), 0);
}

/* a full queue refuses whole words only, and counts them */
static void full_queue(void)
{
    fresh();
    test_link_set_capacity(0);
    unsigned ok = 0, refused = 0;
    for (unsigned i = 0; i < PIO_TX_QUEUE_BYTES / PIO_FRAME_BYTES + 3u; i++) {
        if (pio_tx_word(PIO_DATA, (uint16_t)i) == 0) {
            ok++;
        } else {
            refused++;
        }
    }
    CHECK_EQ(ok, PIO_TX_QUEUE_BYTES / PIO_FRAME_BYTES);
    CHECK_EQ(refused, 3);
    CHECK_EQ(pio_counters()->tx_overflow, 3);
    CHECK_EQ(pio_tx_pending(), PIO_TX_QUEUE_BYTES);
    test_link_set_capacity((size_t)-1);
    pio_tx_kick();
    CHECK_EQ(pio_tx_pending(), 0);
    CHECK_EQ(test_link_pending(), PIO_TX_QUEUE_BYTES);
}

int main(void)
{
    whole_frames();
    torn_frame_is_counted();
    full_queue();
    return tcheck_done();
}
