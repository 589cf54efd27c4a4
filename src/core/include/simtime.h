/* simtime.h - the frame-counted clock (motion.md 1).
 * Frame n starts at t = n x 2.56 ms exactly, computed from the integer counter.
 * INS GMT = GMT at frame 0 + t, in ms, modulo 24 h. */
#ifndef SIMTIME_H
#define SIMTIME_H

#include <stddef.h>
#include <stdint.h>

#define SIMTIME_DAY_MS 86400000u

/* Simulation time of frame n, seconds. Exact to one rounding. */
double simtime_s(uint64_t frame);
/* Simulation time of frame n, microseconds (exact). */
uint64_t simtime_us(uint64_t frame);
/* GMT of frame n, ms since 00:00:00, [0, 86 399 999]; t rounded to nearest ms. */
uint32_t simtime_gmt_ms(uint32_t gmt0_ms, uint64_t frame);
/* Frames in a duration (seconds, >= 0), rounded to nearest. */
uint64_t simtime_frames(double seconds);
/* "hh:mm:ss.mmm" into buf (>= 13 bytes). Returns buf. No stdio. */
char *simtime_fmt_gmt(uint32_t ms_of_day, char *buf, size_t len);
/* Parse "HH:MM:SS" or "HH:MM:SS.mmm". Returns 0 or -EINVAL. */
int simtime_parse_gmt(const char *s, uint32_t *ms_of_day);

/* The frame now running (or last run) and its GMT: set by the frame context
 * at the start of each frame, read by any context without the mask (a
 * sequence lock: the background may retry, never blocks a frame). */
void simtime_set_now(uint64_t frame, uint32_t gmt_ms);
void simtime_now(uint64_t *frame, uint32_t *gmt_ms);

#endif
