/* Conformance: interface.md 1.1 (word frames, sliding resynchronisation)
 * and 2 (unknown and unexpected EFs, stray data words). */
#include <string.h>

#include "echarness.h"
#include "ins.h"
#include "pio.h"
#include "proto.h"
#include "tcheck.h"

static uint32_t link_errors(void)
{
    return pio_counters()->link_errors;
}

static void resync_after_garbage(void)
{
    h_init();
    /* bytes that can never start a frame, then a good SOTM */
    const uint8_t junk[] = {0x00, 0xFF, 0x12, 0x55, 0xAA, 0x7E};
    h_send_bytes(junk, sizeof junk);
    CHECK_EQ(link_errors(), sizeof junk);
    h_send_ef(PIO_EF_SOTM);
    EXPECT_EF(PIO_EF_RTR);
}

static void resync_after_bad_check(void)
{
    h_init();
    /* a frame with a wrong check byte, then a good one: the receiver slides
     * one byte at a time; every discarded byte is a link error */
    const uint8_t bad[] = {0xE5, 0x00, 0x02, 0x00};
    h_send_bytes(bad, sizeof bad);
    h_send_ef(PIO_EF_SOTM);
    EXPECT_EF(PIO_EF_RTR);
    CHECK_EQ(link_errors(), 4);
}

static void resync_inside_a_frame(void)
{
    h_init();
    /* a line code byte followed by the start of a good frame: the decoder
     * must find the good frame that begins one byte later */
    const uint8_t b[] = {0xD5, 0xE5, 0x00, 0x02, 0x18};
    CHECK_EQ(b[4], (uint8_t)~(0xE5 ^ 0x00 ^ 0x02));
    h_send_bytes(b, sizeof b);
    EXPECT_EF(PIO_EF_RTR);
    CHECK_EQ(link_errors(), 1);
}

static void half_frame_then_good(void)
{
    h_init();
    const uint8_t half[] = {0xE5, 0x00};
    h_send_bytes(half, sizeof half);
    EXPECT_NOTHING();
    h_send_ef(PIO_EF_SOTM);
    EXPECT_EF(PIO_EF_RTR);
    CHECK(link_errors() >= 2);
}

static void vector_transfer_bytes(void)
{
    /* vectors.md: a whole select-data transfer, as bytes */
    static const uint8_t v[] = {0xE5, 0x00, 0x01, 0x1B, 0xD5, 0x05, 0x04, 0x2B,
                                0xD5, 0xAA, 0xAA, 0x2A, 0xD5, 0x00, 0x03, 0x29,
                                0xD5, 0x55, 0x55, 0x2A, 0xE5, 0x00, 0x04, 0x1E};
    h_init();
    ENABLE(0);
    h_send_bytes(v, 4);
    EXPECT_EF(PIO_EF_RTR);
    h_send_bytes(v + 4, sizeof v - 4);
    EXPECT_EF(PIO_EF_ACK);
    CHECK_EQ(link_errors(), 0);
    h_frames(1);
    CHECK_EQ(proto_data_id(), 3);
}

static void unknown_ef_ignored(void)
{
    h_init();
    uint32_t pe = proto_counters()->protocol_errors;
    h_send_ef(0x0077);
    h_send_ef(0x0103);
    EXPECT_NOTHING();
    CHECK_EQ(proto_counters()->unknown_ef, 2);
    CHECK_EQ(proto_counters()->protocol_errors, pe + 2);
    CHECK_EQ(proto_link_state(), PROTO_DOWN);
}

static void unexpected_ef_ignored(void)
{
    h_init();
    ENABLE(0);
    uint32_t pe = proto_counters()->protocol_errors;
    h_send_ef(PIO_EF_EOM);     /* no transfer open */
    h_send_ef(PIO_EF_RTR);     /* nothing awaits it */
    h_send_ef(PIO_EF_ACK);
    h_send_ef(PIO_EF_NAK);
    h_send_ef(PIO_EF_ATTN1);   /* nothing to abandon */
    EXPECT_NOTHING();
    CHECK_EQ(proto_counters()->protocol_errors, pe + 5);
    CHECK_EQ(proto_link_state(), PROTO_ENABLED);
    CHECK_EQ(h_alert_count(ALERT_ATTN1_RECEIVED), 0);
}

static void stray_data_discarded(void)
{
    h_init();
    h_send_data(0x1234);
    h_send_data(0xAAAA);
    EXPECT_NOTHING();
    CHECK_EQ(proto_counters()->stray_data, 2);
}

int main(void)
{
    resync_after_garbage();
    resync_after_bad_check();
    resync_inside_a_frame();
    half_frame_then_good();
    vector_transfer_bytes();
    unknown_ef_ignored();
    unexpected_ef_ignored();
    stray_data_discarded();
    return tcheck_done();
}
