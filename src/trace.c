/* trace.c - trace rows (see trace.h). Background context only (snprintf). */
#include "trace.h"

#include <errno.h>
#include <stdio.h>

#include "simtime.h"

const char *trace_header(void)
{
    return "frame,t,gmt,roll,pitch,yaw,heading,course,roll_rate,pitch_rate,"
           "heading_rate,speed,surge,sway,heave,v_n,v_e,v_z,vi_n,vi_e,"
           "latitude,longitude\n";
}

int trace_format(const trace_sample_t *s, int exact, char *buf, size_t len)
{
    char gmt[16];
    simtime_fmt_gmt(s->gmt_ms, gmt, sizeof gmt);
    const double v[] = {s->roll_deg, s->pitch_deg, s->yaw_deg, s->heading_deg,
                        s->course_deg, s->roll_rate_dps, s->pitch_rate_dps,
                        s->heading_rate_dps, s->speed_kt, s->surge_ft, s->sway_ft,
                        s->heave_ft, s->vel_n_fps, s->vel_e_fps, s->vel_z_fps,
                        s->vi_n_ft, s->vi_e_ft, s->lat_deg, s->lon_deg};
    int n = snprintf(buf, len, "%llu,%.12g,%s", (unsigned long long)s->frame,
                     s->t_s, gmt);
    for (size_t i = 0; i < sizeof v / sizeof v[0] && n >= 0 && (size_t)n < len; i++) {
        n += snprintf(buf + n, len - (size_t)n, exact ? ",%a" : ",%.12g", v[i]);
    }
    if (n < 0 || (size_t)n + 1 >= len) {
        return -ENOSPC;
    }
    buf[n++] = '\n';
    buf[n] = '\0';
    return n;
}
