/* tracecheck.h - what tracecheck.c (the trace's rows) takes from
 * tracecheck_model.c (the parameters and the reference model). */
#ifndef TRACECHECK_H
#define TRACECHECK_H

#include <stdint.h>
#include <stddef.h>

#define PI 3.14159265358979323846
#define D2R (PI / 180.0)
#define DAY_MS 86400000ull

/* the parameters: Table 1 names, Table 3 columns, motion.md 8 */
enum {
    HA, HW, HP, LA, LB, LC, LIST, PA, PW, PP, RA, RW, RP, COURSE, SUA, SUW, SUP,
    SWA, SWW, SWP, TRIM, YA, YW, YP, LAT, LON, SPEED, SEA, NPAR
};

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

/* The defaults of Table 1 and Table 3 for a sea state (1..7). */
void tc_defaults(double *p, int sea);
/* A parameter file over the defaults: 0, or 2 (said on stderr). */
int tc_read_params(const char *path, int sea_default, double *p);
/* The model's row of frame n (frames in increasing order). */
void tc_model_row(model_t *m, uint64_t n, row_t *r);

/* ---- tracecheck_rows.c ---- */

#define NCOL 19                 /* the model's columns in a row */
extern const char tc_header[];  /* the trace's first line */
/* with the error model on (ERRORS = 1, docs/errors.md) the header goes on
 * with these true_ twins of the reported columns */
extern const char tc_true_cols[];
#define NTRUE 11
#define NFIELDS_MAX (23 + NTRUE)
/* each column's true_ twin (its index after nav_mode), -1: none */
extern const int tc_twin[NCOL];
extern const char *const tc_col[NCOL];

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
} tc_check_t;

/* HH:MM:SS[.mmm] as ms of the day: 0 or -1. */
int tc_parse_gmt(const char *s, uint32_t *ms);
/* A row's 23 fields, its mode word and its frame number in sequence:
 * 0 (*n set), or -1 (a failure counted: the row is skipped). */
int tc_row_frame(tc_check_t *ck, char *line, char *fields[NFIELDS_MAX], unsigned long long *n);
/* t from the counter, GMT = GMT0 + t to the nearest ms modulo 24 h:
 * 0, or 2 (no GMT0 to compare with: the check cannot go on). */
int tc_check_time(tc_check_t *ck, unsigned long long n, char *const fields[NFIELDS_MAX]);
/* The row's values against the model's, each within its tolerance (with
 * the true_ twins: the twins are judged, the reported value must be a
 * number; their difference, the INS's error, is kept in err_max). */
void tc_check_values(tc_check_t *ck, unsigned long long n, char *const fields[NFIELDS_MAX]);

#endif
