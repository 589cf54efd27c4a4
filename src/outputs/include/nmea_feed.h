/* nmea_feed.h - the NMEA output's samples (ins --nmea): the frame context
 * samples the INS state ten times a second - in the first frame that runs
 * in every 100 ms of GMT, flagged as the second's sample in the first of
 * every second - and pushes it, with that frame's GMT and date, through a bounded
 * SPSC queue (ring.h) to the background, which formats the sentences
 * (nmea.h) and writes them. A full queue counts a drop (real time) or, with
 * the INS's block_when_full (virtual time), waits for the background. Off
 * until nmea_feed_init gives it storage; the board never does. The
 * schedule's row "nmea" (ins.c, which owns the state) asks
 * nmea_feed_take_due every frame and pushes a sample when one is due. */
#ifndef NMEA_FEED_H
#define NMEA_FEED_H

#include <stdbool.h>
#include <stdint.h>

#include "nmea.h"

/* Background, before the frames start: storage of cap samples (a power of
 * two); day0: the UTC date of frame 0, days since 1970-01-01. Returns 0 or
 * -EINVAL. */
int nmea_feed_init(nmea_sample_t *storage, uint32_t cap, int32_t day0);
/* Background: the oldest sample. */
bool nmea_feed_pop(nmea_sample_t *out);
uint32_t nmea_feed_dropped(void);
/* Frame: the rate flags of a sample due in this frame (0: none, or the
 * output is off). */
uint8_t nmea_feed_take_due(uint32_t gmt0_ms, uint64_t frame);
/* Frame: queue the sample (its frame, rate and state filled in; the date
 * and GMT are set here). block: virtual time, wait for room. */
void nmea_feed_push(nmea_sample_t *s, uint32_t gmt0_ms, bool block);
uint32_t nmea_feed_pushed(void);

/* Pure: the sample's rate flags for frame n (0 = none), given GMT at frame
 * 0 and the frame that ran before it (prev; none for the first frame: both
 * flags). Frames can jump (the host timer skips frames after a stall): a
 * frame samples when it is the first that ran in its 100 ms (its second).
 * And the date and GMT of frame n. Exposed for the tests. */
uint8_t nmea_feed_due(uint32_t gmt0_ms, const uint64_t *prev, uint64_t frame);
void nmea_feed_time(uint32_t gmt0_ms, int32_t day0, uint64_t frame, int32_t *day,
                    uint32_t *gmt_ms);

#endif
