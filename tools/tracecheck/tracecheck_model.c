/* tracecheck_model.c - tracecheck's own reference: Table 3, the parameter
 * file reader, the closed forms, the rotation, the trapezoid integrals and
 * the rhumb line of motion.md, computed from scratch (tracecheck.h). */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "exec.h"
#include "ins.h"
#include "tracecheck.h"

#define RE_FT 20925646.3
#define KT_FPS (6076.115 / 3600.0)
#define LAT_LIMIT (89.99 * D2R)

/* ---- parameters: Table 1 names, Table 3 columns, motion.md 8 ---- */

static const char *k_names[NPAR] = {
    "HEAVE_AMP", "HEAVE_FREQ", "HEAVE_PHASE", "LAC_A", "LAC_B", "LAC_C", "LIST",
    "PITCH_AMP", "PITCH_FREQ", "PITCH_PHASE", "ROLL_AMP", "ROLL_FREQ", "ROLL_PHASE",
    "SHIP_COURSE", "SURGE_AMP", "SURGE_FREQ", "SURGE_PHASE", "SWAY_AMP", "SWAY_FREQ",
    "SWAY_PHASE", "TRIM", "YAW_AMP", "YAW_FREQ", "YAW_PHASE", "LATITUDE", "LONGITUDE",
    "SPEED", "SEA_STATE"};

/* Table 3 (appendix 12): per degree of freedom amplitude, frequency, phase */
static const double k_t3_amp[6][7] = {
    {0.0, 0.5, 0.8, 1.2, 2.1, 4.9, 10.7},    /* heave */
    {0.0, 0.2, 0.4, 0.7, 1.0, 1.7, 2.9},     /* pitch */
    {0.0, 1.0, 3.0, 5.0, 13.4, 19.5, 28.6},  /* roll */
    {0.0, 1.0, 1.8, 2.6, 4.5, 7.9, 14.8},    /* sway */
    {0.0, 0.3, 0.6, 0.9, 2.1, 3.2, 5.0},     /* yaw */
    {0.0, 1.0, 1.9, 3.0, 3.2, 5.4, 9.7},     /* surge */
};
static const double k_t3_freq[7] = {0.0, 0.21, 0.27, 0.32, 0.37, 0.37, 0.37};
static const double k_t3_phase[6] = {0.0, 60.0, 120.0, 180.0, 240.0, 300.0};
static const int k_t3_first[6] = {HA, PA, RA, SWA, YA, SUA};

void tc_defaults(double *p, int sea)
{
    for (int i = 0; i < NPAR; i++) {
        p[i] = 0.0;
    }
    for (int d = 0; d < 6; d++) {
        p[k_t3_first[d]] = k_t3_amp[d][sea - 1];
        p[k_t3_first[d] + 1] = k_t3_freq[sea - 1];
        p[k_t3_first[d] + 2] = k_t3_phase[d];
    }
    p[SEA] = sea;
}

static int name_index(const char *s)
{
    for (int i = 0; i < NPAR; i++) {
        if (strcmp(s, k_names[i]) == 0) {
            return i;
        }
    }
    return -1;
}

/* operator.md 4: NAME = VALUE, # comments, no case, blanks anywhere;
 * SEA_STATE first. Returns 0 or -1 (message printed). */
int tc_read_params(const char *path, int sea_default, double *p)
{
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        fprintf(stderr, "tracecheck: %s: %s\n", path, strerror(errno));
        return -1;
    }
    int ids[256];
    double vals[256];
    int n = 0, sea = sea_default;
    char line[512];
    int lineno = 0;
    while (fgets(line, sizeof line, f) != NULL) {
        lineno++;
        char buf[512];
        size_t k = 0;
        for (char *c = line; *c != '\0' && *c != '#'; c++) {
            if (!isspace((unsigned char)*c)) {
                buf[k++] = (char)toupper((unsigned char)*c);
            }
        }
        buf[k] = '\0';
        /* blank, the navigation state (NAV_*) or the error model's
         * parameters: nothing the motion uses */
        if (k == 0 || strncmp(buf, "NAV_", 4) == 0 || strncmp(buf, "ERRORS=", 7) == 0 ||
            strncmp(buf, "GYRO_", 5) == 0 || strncmp(buf, "ACCEL_", 6) == 0 ||
            strncmp(buf, "NAVSAT_", 7) == 0 || strncmp(buf, "ALIGN_TIME=", 11) == 0 ||
            strncmp(buf, "ERR_SEED=", 9) == 0) {
            continue;
        }
        char *eq = strchr(buf, '=');
        char *end = NULL;
        double v = eq ? strtod(eq + 1, &end) : 0.0;
        if (eq == NULL || end == eq + 1 || *end != '\0' || n >= 256) {
            fprintf(stderr, "tracecheck: %s:%d: not NAME = VALUE\n", path, lineno);
            fclose(f);
            return -1;
        }
        *eq = '\0';
        int id = name_index(buf);
        if (id < 0) {
            fprintf(stderr, "tracecheck: %s:%d: unknown %s\n", path, lineno, buf);
            fclose(f);
            return -1;
        }
        if (id == SEA) {
            sea = (int)v;
        }
        ids[n] = id;
        vals[n++] = v;
    }
    fclose(f);
    if (sea < 1 || sea > 7) {
        fprintf(stderr, "tracecheck: sea state %d\n", sea);
        return -1;
    }
    tc_defaults(p, sea);
    for (int i = 0; i < n; i++) {
        p[ids[i]] = vals[i];
    }
    p[SEA] = sea;
    return 0;
}

/* ---- the reference model ---- */


static double frame_t(uint64_t n)
{
    return (double)(n * 2560u) / 1e6;
}

static void sinus(const double *p, int first, double t, double *x, double *dx)
{
    double a = p[first], w = p[first + 1], ph = p[first + 2] * D2R;
    *x = a * sin(w * t + ph);
    if (dx != NULL) {
        *dx = a * w * cos(w * t + ph);
    }
}

static double wrap360(double d)
{
    double r = fmod(d, 360.0);
    if (r < 0) {
        r += 360.0;
    }
    return r >= 360.0 ? 0.0 : r;
}

/* attitude and heading of frame n */
static void attitude(const model_t *m, uint64_t n, row_t *r)
{
    double t = frame_t(n);
    sinus(m->p, RA, t, &r->roll, &r->roll_rate);
    r->roll += m->p[LIST];
    sinus(m->p, PA, t, &r->pitch, &r->pitch_rate);
    r->pitch += m->p[TRIM];
    double yaw_rate;
    sinus(m->p, YA, t, &r->yaw, &yaw_rate);
    r->course = m->course;
    r->heading = wrap360(m->course + r->yaw);
    r->heading_rate = yaw_rate;
}

/* the velocity update of frame n (n % 16 == 0) */
static void velocity(model_t *m, uint64_t n)
{
    row_t a;
    attitude(m, n, &a);
    double t = frame_t(n), vsu, vsw, vhe;
    sinus(m->p, SUA, t, &m->surge, &vsu);
    sinus(m->p, SWA, t, &m->sway, &vsw);
    sinus(m->p, HA, t, &m->heave, &vhe);
    double p = a.roll_rate * D2R, q = a.pitch_rate * D2R, r = a.heading_rate * D2R;
    double la = m->p[LA], lb = m->p[LB], lc = m->p[LC];
    double u = m->p[SPEED] * KT_FPS + vsu + (q * lc - r * lb);
    double v = vsw + (r * la - p * lc);
    double w = -vhe + (p * lb - q * la);
    double ps = a.heading * D2R, th = a.pitch * D2R, ph = a.roll * D2R;
    double cps = cos(ps), sps = sin(ps), cth = cos(th), sth = sin(th);
    double cph = cos(ph), sph = sin(ph);
    /* the direction cosine matrix Rz(psi) Ry(theta) Rx(phi), written out */
    double vn = cps * cth * u + (cps * sth * sph - sps * cph) * v +
                (cps * sth * cph + sps * sph) * w;
    double ve = sps * cth * u + (sps * sth * sph + cps * cph) * v +
                (sps * sth * cph - cps * sph) * w;
    double vz = -sth * u + cth * sph * v + cth * cph * w;
    if (m->have_vel) {
        m->vi_n += 0.5 * (m->vn + vn) * 0.04096;
        m->vi_e += 0.5 * (m->ve + ve) * 0.04096;
    }
    m->vn = vn;
    m->ve = ve;
    m->vz = vz;
    m->have_vel = 1;
    m->vel_frame = n;
}

/* rhumb line, motion.md 7, with the difference of isometric latitudes in a
 * form that stays accurate for short latitude steps:
 *   psi2 - psi1 = atanh((sin f2 - sin f1) / (1 - sin f1 sin f2))
 *   sin f2 - sin f1 = 2 cos((f1 + f2) / 2) sin((f2 - f1) / 2)
 *   1 - sin f1 sin f2 = 2 sin^2((f2 - f1) / 2) + cos f1 cos f2 */
static void rhumb(double *lat, double *lon, double heading_deg, double d)
{
    double al = heading_deg * D2R;
    double f1 = *lat, dphi = d * cos(al) / RE_FT, f2 = f1 + dphi;
    if (f2 > LAT_LIMIT) {
        f2 = LAT_LIMIT;
    } else if (f2 < -LAT_LIMIT) {
        f2 = -LAT_LIMIT;
    }
    if (f2 != f1 + dphi) {
        dphi = f2 - f1;
    }
    double dl;
    if (fabs(dphi) < 1e-12) {
        f2 = f1;
        dl = d * sin(al) / (RE_FT * cos(f1));
    } else {
        double h = sin(dphi / 2.0);
        double num = 2.0 * cos((f1 + f2) / 2.0) * h;
        double den = 2.0 * h * h + cos(f1) * cos(f2);
        dl = tan(al) * atanh(num / den);
    }
    double l = *lon + dl;
    l = fmod(l + PI, 2.0 * PI);
    if (l < 0) {
        l += 2.0 * PI;
    }
    l -= PI;
    if (l >= PI) {
        l -= 2.0 * PI;
    }
    *lat = f2;
    *lon = l;
}

/* the position row's offset in the INS's schedule table */
static uint64_t position_offset(void)
{
    for (uint32_t i = 0; i < ins_schedule_rows; i++) {
        if (strcmp(ins_schedule[i].name, "position") == 0) {
            return ins_schedule[i].offset;
        }
    }
    return 0;
}

/* bring the model to frame n and give the row it must print */
void tc_model_row(model_t *m, uint64_t n, row_t *r)
{
    uint64_t vf = n - n % 16;
    if (!m->have_vel) {
        velocity(m, 0);
    }
    while (m->vel_frame < vf) {
        velocity(m, m->vel_frame + 16);
    }
    const uint64_t off = position_offset();
    const uint64_t first = off == 0 ? 508 : off;
    for (;;) {
        uint64_t k = m->pos_frame == 0 ? first : m->pos_frame + 508;
        if (k > n) {
            break;
        }
        row_t a;
        attitude(m, k, &a);
        double dt = (double)((k - m->pos_frame) * 2560u) / 1e6;   /* s since the last step */
        rhumb(&m->lat, &m->lon, a.heading, m->p[SPEED] * KT_FPS * dt);
        m->pos_frame = k;
    }
    attitude(m, n, r);
    r->speed = m->p[SPEED];
    r->surge = m->surge;
    r->sway = m->sway;
    r->heave = m->heave;
    r->vn = m->vn;
    r->ve = m->ve;
    r->vz = m->vz;
    r->vi_n = m->vi_n;
    r->vi_e = m->vi_e;
    r->lat_deg = m->lat / D2R;
    r->lon_deg = m->lon / D2R;
}

/* ---- the trace ---- */
