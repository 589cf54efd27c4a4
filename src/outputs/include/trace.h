/* trace.h - sampled motion trace (ins --trace): one CSV row per sampled
 * frame. Samples are taken in the frame and formatted in the background. */
#ifndef TRACE_H
#define TRACE_H

#include <stddef.h>
#include <stdint.h>

/* The truth of the quantities the error model changes (ERRORS = 1): the
 * true_ columns, in the header's order. */
enum { TRACE_T_ROLL, TRACE_T_PITCH, TRACE_T_HEADING, TRACE_T_COURSE, TRACE_T_SPEED,
       TRACE_T_VEL_N, TRACE_T_VEL_E, TRACE_T_VI_N, TRACE_T_VI_E, TRACE_T_LAT, TRACE_T_LON,
       TRACE_TRUE_N };
typedef struct {
    double v[TRACE_TRUE_N];   /* deg, kt, ft/s, ft, deg */
} trace_true_t;

typedef struct {
    uint64_t frame;
    double t_s;
    uint32_t gmt_ms;
    uint8_t nav_mode;   /* nav_mode_t (nav.h): in gmt_ms's padding, no RAM */
    uint8_t has_true;   /* 1: truth holds the true_ twins (the padding too) */
    double roll_deg, pitch_deg, yaw_deg, heading_deg, course_deg;
    double roll_rate_dps, pitch_rate_dps, heading_rate_dps;
    double speed_kt, surge_ft, sway_ft, heave_ft;
    double vel_n_fps, vel_e_fps, vel_z_fps, vi_n_ft, vi_e_ft;
    double lat_deg, lon_deg;
    trace_true_t truth;  /* reported columns above, the truth here */
} trace_sample_t;

/* The CSV header line, with a newline. The last column, nav_mode, is the
 * navigation mode's word (ALIGNING, AIDED, UNAIDED) in both forms. */
const char *trace_header(void);
/* The header of a run with the error model on (ERRORS = 1 at the start):
 * the same columns, then the true_ twins of the reported quantities
 * (true_roll ... true_longitude). A row with has_true set has them. */
const char *trace_header_errors(void);
/* The header for a run: trace_header_errors() if errors, else trace_header(). */
const char *trace_header_for(int errors);
/* Format one row (with newline) into buf; numbers with 12 significant
 * digits; when exact is set, t and every value as its IEEE-754 bits in 16
 * hex digits, formatted without stdio (same bytes on every target).
 * Returns the length or -ENOSPC. */
int trace_format(const trace_sample_t *s, int exact, char *buf, size_t len);

#endif
