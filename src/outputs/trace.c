/* trace.c - trace rows (see trace.h). Background context only (snprintf).
 * The exact mode formats without stdio, so that the host and the board
 * (newlib) print the same bytes for the same values. */
#include "trace.h"

#include <errno.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "nav.h"
#include "simtime.h"

const char *trace_header(void)
{
    return "frame,t,gmt,roll,pitch,yaw,heading,course,roll_rate,pitch_rate,"
           "heading_rate,speed,surge,sway,heave,v_n,v_e,v_z,vi_n,vi_e,"
           "latitude,longitude,nav_mode\n";
}

const char *trace_header_errors(void)
{
    return "frame,t,gmt,roll,pitch,yaw,heading,course,roll_rate,pitch_rate,"
           "heading_rate,speed,surge,sway,heave,v_n,v_e,v_z,vi_n,vi_e,"
           "latitude,longitude,nav_mode,true_roll,true_pitch,true_heading,true_course,"
           "true_speed,true_v_n,true_v_e,true_vi_n,true_vi_e,true_latitude,"
           "true_longitude\n";
}

const char *trace_header_for(int errors)
{
    return errors != 0 ? trace_header_errors() : trace_header();
}

/* "," and the IEEE-754 bits of v as 16 hex digits: 17 bytes at p. */
static char *put_bits(char *p, double v)
{
    static const char k_hex[] = "0123456789abcdef";
    uint64_t b;
    (void)memcpy(&b, &v, sizeof b);
    *p++ = ',';
    for (int i = 15; i >= 0; i--) {
        p[i] = k_hex[b & 0xfu];
        b >>= 4;
    }
    return p + 16;
}

/* the true_ twins: how many the row has */
static size_t true_count(const trace_sample_t *s)
{
    return s->has_true != 0u ? (size_t)TRACE_TRUE_N : 0u;
}

static int format_exact(const trace_sample_t *s, const double *v, size_t nv, char *buf,
                        size_t len)
{
    /* frame (<= 20 digits), t, gmt (12), the values, the mode (",?" to
     * ",ALIGNING": at most 9), the true_ twins, newline, NUL */
    const char *mode = nav_mode_name((nav_mode_t)s->nav_mode);
    const double *tv = s->truth.v;
    const size_t nt = true_count(s);
    if (len < 20u + 17u + 13u + 17u * (nv + nt) + 9u + 2u) {
        return -ENOSPC;
    }
    char digits[20];
    int nd = 0;
    uint64_t f = s->frame;
    do {
        const uint64_t digit = f % 10u;
        digits[nd++] = (char)('0' + (int)digit);
        f /= 10u;
    } while (f != 0u);
    char *p = buf;
    while (nd > 0) {
        *p++ = digits[--nd];
    }
    p = put_bits(p, s->t_s);
    *p++ = ',';
    (void)simtime_fmt_gmt(s->gmt_ms, p, 13);
    p += strlen(p);
    for (size_t i = 0; i < nv; i++) {
        p = put_bits(p, v[i]);
    }
    *p++ = ',';
    while (*mode != '\0') {
        *p++ = *mode++;
    }
    for (size_t i = 0; i < nt; i++) {
        p = put_bits(p, tv[i]);
    }
    *p++ = '\n';
    *p = '\0';
    const ptrdiff_t used = p - buf;   /* below the buffer's size */
    return (int)used;
}

int trace_format(const trace_sample_t *s, int exact, char *buf, size_t len)
{
    const double v[] = {s->roll_deg, s->pitch_deg, s->yaw_deg, s->heading_deg,
                        s->course_deg, s->roll_rate_dps, s->pitch_rate_dps,
                        s->heading_rate_dps, s->speed_kt, s->surge_ft, s->sway_ft,
                        s->heave_ft, s->vel_n_fps, s->vel_e_fps, s->vel_z_fps,
                        s->vi_n_ft, s->vi_e_ft, s->lat_deg, s->lon_deg};
    if (exact != 0) {
        return format_exact(s, v, sizeof v / sizeof v[0], buf, len);
    }
    char gmt[16];
    (void)simtime_fmt_gmt(s->gmt_ms, gmt, sizeof gmt);
    /* the frame as %.0f: exact below 2^53; newlib-nano has no %llu */
    int n = snprintf(buf, len, "%.0f,%.12g,%s", (double)s->frame, s->t_s, gmt);
    /* the values, then the mode's word, then the true_ twins (if any) */
    const size_t nv = sizeof v / sizeof v[0];
    const size_t nt = true_count(s);
    for (size_t i = 0; i <= nv + nt && n >= 0 && (size_t)n < len; i++) {
        if (i < nv) {
            n += snprintf(buf + n, len - (size_t)n, ",%.12g", v[i]);
        } else if (i == nv) {
            n += snprintf(buf + n, len - (size_t)n, ",%s", nav_mode_name((nav_mode_t)s->nav_mode));
        } else {
            n += snprintf(buf + n, len - (size_t)n, ",%.12g", s->truth.v[i - nv - 1u]);
        }
    }
    if (n < 0 || (size_t)n + 1u >= len) {
        return -ENOSPC;
    }
    buf[n++] = '\n';
    buf[n] = '\0';
    return n;
}
