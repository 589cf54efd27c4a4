/* nmea_feed.c - the NMEA samples (see nmea_feed.h). The producer side is
 * frame context: no stdio, no waiting except the virtual-time
 * back-pressure. */
#include "nmea_feed.h"

#include <stdatomic.h>
#include <string.h>

#include "port_clock.h"
#include "ring.h"
#include "simtime.h"

static ring_t s_ring;
static atomic_bool s_on;
static int32_t s_day0;
static uint32_t s_pushed;       /* frame only */
static uint64_t s_prev_frame;   /* the frame that ran before (frame only) */
static bool s_have_prev;

int nmea_feed_init(nmea_sample_t *storage, uint32_t cap, int32_t day0)
{
    int rc = ring_init(&s_ring, storage, sizeof *storage, cap);
    if (rc != 0) {
        return rc;
    }
    s_day0 = day0;
    s_pushed = 0;
    s_have_prev = false;
    atomic_store_explicit(&s_on, true, memory_order_release);
    return 0;
}

bool nmea_feed_pop(nmea_sample_t *out)
{
    return atomic_load_explicit(&s_on, memory_order_acquire) && ring_pop(&s_ring, out);
}

uint32_t nmea_feed_dropped(void)
{
    return atomic_load_explicit(&s_on, memory_order_acquire) ? ring_dropped(&s_ring) : 0u;
}

uint32_t nmea_feed_pushed(void)
{
    return s_pushed;
}

/* ms since 00:00:00 of day 0 of frame n: GMT at frame 0 plus t rounded to
 * the nearest ms, as simtime_gmt_ms, without the modulo */
static uint64_t total_ms(uint32_t gmt0_ms, uint64_t frame)
{
    return (uint64_t)gmt0_ms + (simtime_us(frame) + 500u) / 1000u;
}

uint8_t nmea_feed_due(uint32_t gmt0_ms, const uint64_t *prev_frame, uint64_t frame)
{
    uint64_t now = total_ms(gmt0_ms, frame);
    if (prev_frame == NULL || *prev_frame >= frame) {
        return NMEA_RATE_10HZ | NMEA_RATE_1HZ;
    }
    uint64_t prev = total_ms(gmt0_ms, *prev_frame);
    uint8_t r = 0;
    if (now / 100u != prev / 100u) {
        r |= NMEA_RATE_10HZ;
    }
    if (now / 1000u != prev / 1000u) {
        r |= NMEA_RATE_1HZ;
    }
    return r;
}

void nmea_feed_time(uint32_t gmt0_ms, int32_t day0, uint64_t frame, int32_t *day,
                    uint32_t *gmt_ms)
{
    uint64_t ms = total_ms(gmt0_ms, frame);
    const uint64_t days = ms / SIMTIME_DAY_MS;
    *day = day0 + (int32_t)days;
    *gmt_ms = (uint32_t)(ms % SIMTIME_DAY_MS);
}

uint8_t nmea_feed_take_due(uint32_t gmt0_ms, uint64_t frame)
{
    if (!atomic_load_explicit(&s_on, memory_order_relaxed)) {
        return 0;
    }
    uint8_t rate = nmea_feed_due(gmt0_ms, s_have_prev ? &s_prev_frame : NULL, frame);
    s_prev_frame = frame;
    s_have_prev = true;
    return rate;
}

void nmea_feed_push(nmea_sample_t *s, uint32_t gmt0_ms, bool block)
{
    nmea_feed_time(gmt0_ms, s_day0, s->frame, &s->day, &s->gmt_ms);
    /* virtual time: wait for the writer, lose nothing (and count nothing:
     * a refused push would count as a drop) */
    while (block && !ring_has_room(&s_ring)) {
        port_yield();
    }
    if (ring_push(&s_ring, s)) {   /* else counted by the ring */
        s_pushed++;
    }
}
