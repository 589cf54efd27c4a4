/* tracecheck - check an `ins --trace` CSV against the equations of
 * motion.md, computed here from scratch (it calls nothing of the INS: its
 * own Table 3, parameter-file reader, closed forms, rotation, trapezoid
 * integrals and rhumb line).
 *
 *   tracecheck --trace FILE [--params FILE] [--sea-state N] [--gmt HH:MM:SS]
 *              [--every N] [--frames N] [--verbose]
 *
 * The run it checks holds its course and speed (no operator commands).
 * The schedule is the INS's own table (ins_schedule, the one thing read from
 * the INS; its rates are checked in tests/unit/test_exec.c): attitude and
 * heading every frame; speed, displacement and velocity in the frames
 * n % 16 == 0; position in the frames n % 508 == offset, each step covering
 * the time since the previous one (the first: since frame 0; none in frame 0).
 * Without --gmt, GMT at frame 0 is read from the frame-0 row. With --every
 * and --frames the rows must be exactly the frames 0, N, 2N, ... below the
 * frame count. A run with the error model on (ERRORS = 1, docs/errors.md)
 * has the true_ twins after nav_mode: then the twins are judged against the
 * equations, and each reported column with a twin must be a finite number
 * (its difference from the twin, the INS's error, is printed with
 * --verbose; tests/unit/test_errm.c judges the error itself). Exit 0: every row within tolerance; 1: a row is not; 2: usage
 * or unreadable input. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "exec.h"
#include "ins.h"

#define PI 3.14159265358979323846
#define D2R (PI / 180.0)
#define RE_FT 20925646.3
#define KT_FPS (6076.115 / 3600.0)
#define LAT_LIMIT (89.99 * D2R)
#define DAY_MS 86400000ull

/* ---- parameters: Table 1 names, Table 3 columns, motion.md 8 ---- */

enum {
    HA, HW, HP, LA, LB, LC, LIST, PA, PW, PP, RA, RW, RP, COURSE, SUA, SUW, SUP,
    SWA, SWW, SWP, TRIM, YA, YW, YP, LAT, LON, SPEED, SEA, NPAR
};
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

static void defaults(double *p, int sea)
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
static int read_params(const char *path, int sea_default, double *p)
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
    defaults(p, sea);
    for (int i = 0; i < n; i++) {
        p[ids[i]] = vals[i];
    }
    p[SEA] = sea;
    return 0;
}

/* ---- the reference model ---- */

typedef struct {
    double roll, pitch, yaw, heading, course, roll_rate, pitch_rate, heading_rate;
    double speed, surge, sway, heave, vn, ve, vz, vi_n, vi_e, lat_deg, lon_deg;
} row_t;

typedef struct {
    const double *p;
    double course;           /* beta, held */
    uint64_t vel_frame;      /* last velocity update done (frame) */
    int have_vel;
    double vn, ve, vz, surge, sway, heave;
    double vi_n, vi_e;
    uint64_t pos_frame;      /* last position step done */
    double lat, lon;         /* rad */
} model_t;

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
static void model_row(model_t *m, uint64_t n, row_t *r)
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

static const char k_header[] =
    "frame,t,gmt,roll,pitch,yaw,heading,course,roll_rate,pitch_rate,heading_rate,speed,"
    "surge,sway,heave,v_n,v_e,v_z,vi_n,vi_e,latitude,longitude,nav_mode";

static const char k_true_cols[] =
    ",true_roll,true_pitch,true_heading,true_course,true_speed,true_v_n,true_v_e,"
    "true_vi_n,true_vi_e,true_latitude,true_longitude";
#define NTRUE 11
/* each column's true_ twin (its index after nav_mode), -1: none */
static const int k_twin[] = {0, 1, -1, 2, 3, -1, -1, -1, 4, -1, -1, -1, 5, 6, -1, 7, 8, 9, 10};

#define NCOL 19
static const char *k_col[NCOL] = {"roll", "pitch", "yaw", "heading", "course",
                                  "roll_rate", "pitch_rate", "heading_rate", "speed",
                                  "surge", "sway", "heave", "v_n", "v_e", "v_z", "vi_n",
                                  "vi_e", "latitude", "longitude"};

static void fmt_gmt(uint32_t ms, char *b, size_t n)
{
    snprintf(b, n, "%02u:%02u:%02u.%03u", ms / 3600000u, ms / 60000u % 60u,
             ms / 1000u % 60u, ms % 1000u);
}

static int parse_gmt(const char *s, uint32_t *ms)
{
    unsigned h, m, sec, f = 0;
    char c;
    int k = sscanf(s, "%2u:%2u:%2u.%3u%c", &h, &m, &sec, &f, &c);
    if ((k != 3 && k != 4) || h > 23 || m > 59 || sec > 59) {
        return -1;
    }
    *ms = ((h * 60u + m) * 60u + sec) * 1000u + f;
    return 0;
}

static void usage(void)
{
    fprintf(stderr, "usage: tracecheck --trace FILE [--params FILE] [--sea-state N] "
                    "[--gmt HH:MM:SS] [--every N] [--frames N] [--verbose]\n");
}

/* the options */
typedef struct {
    const char *trace, *params, *gmt;
    int sea, verbose;
    unsigned long long every, frames;
} opts_t;

/* the check of the rows so far */
typedef struct {
    model_t m;
    unsigned long long every;
    double worst[NCOL + 1];             /* of the tolerance, by column */
    unsigned long long worst_at[NCOL + 1];
    unsigned long long rows, failures, gmt_bad, seq_bad;
    unsigned long long expect, prev_n;
    uint32_t gmt0;
    int have_gmt0;
    int lineno;
    int has_true;                       /* the error model's true_ twins follow */
    int want_nf;                        /* fields in a row: 23, or 23 + NTRUE */
    double err_max[NCOL];               /* largest |reported - true| by column */
} check_t;

/* -1 to go on, else the exit status */
static int parse_args(int argc, char **argv, opts_t *o)
{
    o->sea = 3;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(a, "--verbose") == 0) {
            o->verbose = 1;
            continue;
        }
        if (v == NULL) {
            usage();
            return 2;
        }
        i++;
        if (strcmp(a, "--trace") == 0) {
            o->trace = v;
        } else if (strcmp(a, "--params") == 0) {
            o->params = v;
        } else if (strcmp(a, "--gmt") == 0) {
            o->gmt = v;
        } else if (strcmp(a, "--sea-state") == 0) {
            o->sea = atoi(v);
        } else if (strcmp(a, "--every") == 0) {
            o->every = strtoull(v, NULL, 10);
        } else if (strcmp(a, "--frames") == 0) {
            o->frames = strtoull(v, NULL, 10);
        } else {
            usage();
            return 2;
        }
    }
    if (o->trace == NULL || o->sea < 1 || o->sea > 7) {
        usage();
        return 2;
    }
    return -1;
}

/* The trace opened and its header checked: -1 to go on (*f open), else
 * the exit status. */
static int open_trace(check_t *ck, const char *trace, FILE **f, char *line, size_t len)
{
    *f = fopen(trace, "r");
    if (*f == NULL) {
        fprintf(stderr, "tracecheck: %s: %s\n", trace, strerror(errno));
        return 2;
    }
    if (fgets(line, (int)len, *f) == NULL) {
        fprintf(stderr, "tracecheck: %s: empty\n", trace);
        fclose(*f);
        return 2;
    }
    line[strcspn(line, "\r\n")] = '\0';
    const size_t hl = strlen(k_header);
    ck->has_true = strncmp(line, k_header, hl) == 0 && strcmp(line + hl, k_true_cols) == 0;
    if (strcmp(line, k_header) != 0 && !ck->has_true) {
        fprintf(stderr, "tracecheck: header is\n  %s\nnot\n  %s\n(or that%s)\n", line,
                k_header, k_true_cols);
        fclose(*f);
        return 1;
    }
    ck->want_nf = 23 + (ck->has_true ? NTRUE : 0);
    return -1;
}

/* A row's 23 fields (and the true_ twins), its mode word and its frame
 * number in sequence: 0 (*n set), or -1 (a failure counted: the row is
 * skipped). */
static int row_frame(check_t *ck, char *line, char *fields[23 + NTRUE], unsigned long long *n)
{
    char *save = NULL;
    char *tok = strtok_r(line, ",", &save);
    int nf = 0;
    while (tok != NULL && nf < ck->want_nf) {
        fields[nf++] = tok;
        tok = strtok_r(NULL, ",", &save);
    }
    const char *bad = NULL;
    char *end = NULL;
    if (nf != ck->want_nf || tok != NULL) {
        fprintf(stderr, "tracecheck: line %d: %d fields, not %d\n", ck->lineno, nf,
                ck->want_nf);
        bad = "";
    } else if (strcmp(fields[22], "ALIGNING") != 0 && strcmp(fields[22], "AIDED") != 0 &&
               strcmp(fields[22], "UNAIDED") != 0) {
        /* the navigation mode: one of its words (the model has no mode to
         * compare it with: the operator sets it) */
        fprintf(stderr, "tracecheck: line %d: nav_mode %s\n", ck->lineno, fields[22]);
        bad = "";
    } else if ((*n = strtoull(fields[0], &end, 10), *end != '\0')) {
        fprintf(stderr, "tracecheck: line %d: bad frame\n", ck->lineno);
        bad = "";
    } else if (ck->rows > 0 && *n <= ck->prev_n) {
        fprintf(stderr, "tracecheck: line %d: frame %llu goes backwards\n", ck->lineno, *n);
        bad = "";
    }
    if (bad != NULL) {
        ck->failures++;
        return -1;
    }
    if (ck->every != 0 && *n != ck->expect) {
        if (ck->seq_bad < 5) {
            fprintf(stderr, "tracecheck: line %d: frame %llu, expected %llu\n", ck->lineno,
                    *n, ck->expect);
        }
        ck->seq_bad++;
    }
    ck->expect = *n + (ck->every ? ck->every : 1);
    ck->prev_n = *n;
    ck->rows++;
    return 0;
}

/* t from the counter, GMT = GMT0 + t to the nearest ms modulo 24 h:
 * 0, or 2 (no GMT0 to compare with: the check cannot go on). */
static int check_time(check_t *ck, unsigned long long n, char *const fields[23])
{
    char *end;
    double t = strtod(fields[1], &end);
    long double t_ref = (long double)n * 2.56e-3L;
    if (*end != '\0' || fabsl((long double)t - t_ref) > 1e-11L * (1.0L + t_ref)) {
        if (ck->failures < 10) {
            fprintf(stderr, "tracecheck: frame %llu: t %s, want %.12Lg\n", n, fields[1], t_ref);
        }
        ck->failures++;
    }
    uint64_t t_ms = (n * 2560u + 500u) / 1000u;
    if (!ck->have_gmt0) {
        uint32_t g;
        if (n != 0 || parse_gmt(fields[2], &g) != 0) {
            fprintf(stderr, "tracecheck: no frame-0 row to take GMT0 from (or --gmt)\n");
            return 2;
        }
        ck->gmt0 = g;
        ck->have_gmt0 = 1;
    }
    char want_gmt[16];
    fmt_gmt((uint32_t)((ck->gmt0 + t_ms) % DAY_MS), want_gmt, sizeof want_gmt);
    if (strcmp(want_gmt, fields[2]) != 0) {
        if (ck->gmt_bad < 5) {
            fprintf(stderr, "tracecheck: frame %llu: GMT %s, want %s\n", n, fields[2], want_gmt);
        }
        ck->gmt_bad++;
    }
    return 0;
}

/* The row's values against the model's, each within its tolerance. */
static void check_values(check_t *ck, unsigned long long n, char *const fields[23 + NTRUE])
{
    row_t r;
    model_row(&ck->m, n, &r);
    const double ref[NCOL] = {r.roll, r.pitch, r.yaw, r.heading, r.course,
                              r.roll_rate, r.pitch_rate, r.heading_rate, r.speed,
                              r.surge, r.sway, r.heave, r.vn, r.ve, r.vz,
                              r.vi_n, r.vi_e, r.lat_deg, r.lon_deg};
    for (int c = 0; c < NCOL; c++) {
        char *end;
        double got = strtod(fields[3 + c], &end);
        if (*end != '\0' || !isfinite(got)) {
            fprintf(stderr, "tracecheck: frame %llu: %s is \"%s\"\n", n, k_col[c],
                    fields[3 + c]);
            ck->failures++;
            continue;
        }
        if (ck->has_true && k_twin[c] >= 0) {
            /* the reported value is the INS's (truth + error): judge the twin */
            const char *tw = fields[23 + k_twin[c]];
            double truth = strtod(tw, &end);
            if (*end != '\0' || !isfinite(truth)) {
                fprintf(stderr, "tracecheck: frame %llu: true_%s is \"%s\"\n", n, k_col[c], tw);
                ck->failures++;
                continue;
            }
            ck->err_max[c] = fmax(ck->err_max[c], fabs(got - truth));
            got = truth;
        }
        double err = fabs(got - ref[c]);
        if (c == 3 || c == 4 || c == 18) {
            /* angles that wrap: heading, course, longitude */
            err = fmod(err, 360.0);
            if (err > 180.0) {
                err = 360.0 - err;
            }
        }
        /* the printed 12 significant digits, plus the rounding of two
         * independent computations (the integrals sum 2 million terms) */
        double tol = 1e-9 + 2e-11 * fabs(ref[c]);
        if (c == 15 || c == 16) {
            tol = 1e-6 + 1e-10 * fabs(ref[c]);
        }
        double rel = err / tol;
        if (rel > ck->worst[c]) {
            ck->worst[c] = rel;
            ck->worst_at[c] = n;
        }
        if (err > tol) {
            if (ck->failures < 10) {
                fprintf(stderr, "tracecheck: frame %llu: %s = %.12g, want %.12g (|d| %.3g > %.3g)\n",
                        n, k_col[c], got, ref[c], err, tol);
            }
            ck->failures++;
        }
    }
}

/* The verdict over all rows: the exit status. */
static int report(check_t *ck, const opts_t *o, const double *p)
{
    if (o->frames != 0 && o->every != 0) {
        unsigned long long want_rows = (o->frames + o->every - 1) / o->every;
        if (ck->rows != want_rows) {
            fprintf(stderr, "tracecheck: %llu rows, expected %llu (frames 0..%llu every %llu)\n",
                    ck->rows, want_rows, o->frames - 1, o->every);
            ck->seq_bad++;
        }
    }
    if (ck->rows == 0) {
        fprintf(stderr, "tracecheck: no rows\n");
        return 1;
    }
    printf("tracecheck: %llu rows, last frame %llu; sea state %d, course %.10g, speed %.10g kt\n",
           ck->rows, ck->prev_n, (int)p[SEA], ck->m.course, p[SPEED]);
    if (o->verbose) {
        for (int c = 0; c < NCOL; c++) {
            printf("  %-12s worst %.3f of tolerance (frame %llu)\n", k_col[c], ck->worst[c],
                   ck->worst_at[c]);
            if (ck->has_true && k_twin[c] >= 0) {
                printf("  %-12s largest |reported - true| %.6g\n", k_col[c], ck->err_max[c]);
            }
        }
    }
    if (ck->failures || ck->gmt_bad || ck->seq_bad) {
        printf("tracecheck: FAIL: %llu value errors, %llu GMT errors, %llu sequence errors\n",
               ck->failures, ck->gmt_bad, ck->seq_bad);
        return 1;
    }
    printf("tracecheck: every row matches the equations\n");
    return 0;
}

int main(int argc, char **argv)
{
    static opts_t o;
    static check_t ck;
    int rc = parse_args(argc, argv, &o);
    if (rc >= 0) {
        return rc;
    }
    double p[NPAR];
    defaults(p, o.sea);
    if (o.params != NULL && read_params(o.params, o.sea, p) != 0) {
        return 2;
    }
    if (o.gmt != NULL) {
        if (parse_gmt(o.gmt, &ck.gmt0) != 0) {
            usage();
            return 2;
        }
        ck.have_gmt0 = 1;
    }
    static char line[4096];
    FILE *f;
    rc = open_trace(&ck, o.trace, &f, line, sizeof line);
    if (rc >= 0) {
        return rc;
    }
    ck.m.p = p;
    ck.m.course = p[COURSE] >= 360.0 ? 0.0 : p[COURSE];
    ck.m.lat = p[LAT] * D2R;
    ck.m.lon = (p[LON] >= 180.0 ? p[LON] - 360.0 : p[LON]) * D2R;
    ck.every = o.every;
    ck.lineno = 1;
    while (fgets(line, sizeof line, f) != NULL) {
        ck.lineno++;
        line[strcspn(line, "\r\n")] = '\0';
        char *fields[23 + NTRUE];
        unsigned long long n;
        if (row_frame(&ck, line, fields, &n) != 0) {
            continue;
        }
        if (check_time(&ck, n, fields) != 0) {
            fclose(f);
            return 2;
        }
        check_values(&ck, n, fields);
    }
    fclose(f);
    return report(&ck, &o, p);
}
