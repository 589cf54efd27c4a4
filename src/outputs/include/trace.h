/* trace.h - sampled motion trace (ins --trace): one CSV row per sampled
 * frame. Samples are taken in the frame and formatted in the background. */
#ifndef TRACE_H
#define TRACE_H

#include <stddef.h>
#include <stdint.h>

typedef struct {
    uint64_t frame;
    double t_s;
    uint32_t gmt_ms;
    uint8_t nav_mode;   /* nav_mode_t (nav.h): in gmt_ms's padding, no RAM */
    double roll_deg, pitch_deg, yaw_deg, heading_deg, course_deg;
    double roll_rate_dps, pitch_rate_dps, heading_rate_dps;
    double speed_kt, surge_ft, sway_ft, heave_ft;
    double vel_n_fps, vel_e_fps, vel_z_fps, vi_n_ft, vi_e_ft;
    double lat_deg, lon_deg;
} trace_sample_t;

/* The CSV header line, with a newline. The last column, nav_mode, is the
 * navigation mode's word (ALIGNING, AIDED, UNAIDED) in both forms. */
const char *trace_header(void);
/* Format one row (with newline) into buf; numbers with 12 significant
 * digits; when exact is set, t and every value as its IEEE-754 bits in 16
 * hex digits, formatted without stdio (same bytes on every target).
 * Returns the length or -ENOSPC. */
int trace_format(const trace_sample_t *s, int exact, char *buf, size_t len);

#endif
