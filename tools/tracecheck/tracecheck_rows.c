/* tracecheck_rows.c - the checks of one row of the trace: its fields, its
 * frame number in sequence, t and GMT, the model's columns (tracecheck.h). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tracecheck.h"

const char tc_header[] =
    "frame,t,gmt,roll,pitch,yaw,heading,course,roll_rate,pitch_rate,heading_rate,speed,"
    "surge,sway,heave,v_n,v_e,v_z,vi_n,vi_e,latitude,longitude,nav_mode";

const char tc_true_cols[] =
    ",true_roll,true_pitch,true_heading,true_course,true_speed,true_v_n,true_v_e,"
    "true_vi_n,true_vi_e,true_latitude,true_longitude";
const int tc_twin[NCOL] = {0, 1, -1, 2, 3, -1, -1, -1, 4, -1, -1, -1, 5, 6, -1, 7, 8, 9, 10};

const char *const tc_col[NCOL] = {"roll", "pitch", "yaw", "heading", "course",
                                  "roll_rate", "pitch_rate", "heading_rate", "speed",
                                  "surge", "sway", "heave", "v_n", "v_e", "v_z", "vi_n",
                                  "vi_e", "latitude", "longitude"};

static void fmt_gmt(uint32_t ms, char *b, size_t n)
{
    snprintf(b, n, "%02u:%02u:%02u.%03u", ms / 3600000u, ms / 60000u % 60u,
             ms / 1000u % 60u, ms % 1000u);
}

int tc_parse_gmt(const char *s, uint32_t *ms)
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

/* A row's 23 fields (and the true_ twins), its mode word and its frame
 * number in sequence: 0 (*n set), or -1 (a failure counted: the row is
 * skipped). */
int tc_row_frame(tc_check_t *ck, char *line, char *fields[NFIELDS_MAX], unsigned long long *n)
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
int tc_check_time(tc_check_t *ck, unsigned long long n, char *const fields[NFIELDS_MAX])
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
        if (n != 0 || tc_parse_gmt(fields[2], &g) != 0) {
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
void tc_check_values(tc_check_t *ck, unsigned long long n, char *const fields[NFIELDS_MAX])
{
    row_t r;
    tc_model_row(&ck->m, n, &r);
    const double ref[NCOL] = {r.roll, r.pitch, r.yaw, r.heading, r.course,
                              r.roll_rate, r.pitch_rate, r.heading_rate, r.speed,
                              r.surge, r.sway, r.heave, r.vn, r.ve, r.vz,
                              r.vi_n, r.vi_e, r.lat_deg, r.lon_deg};
    for (int c = 0; c < NCOL; c++) {
        char *end;
        double got = strtod(fields[3 + c], &end);
        if (*end != '\0' || !isfinite(got)) {
            fprintf(stderr, "tracecheck: frame %llu: %s is \"%s\"\n", n, tc_col[c],
                    fields[3 + c]);
            ck->failures++;
            continue;
        }
        if (ck->has_true && tc_twin[c] >= 0) {
            /* the reported value is the INS's (truth + error): judge the twin */
            const char *tw = fields[23 + tc_twin[c]];
            double truth = strtod(tw, &end);
            if (*end != '\0' || !isfinite(truth)) {
                fprintf(stderr, "tracecheck: frame %llu: true_%s is \"%s\"\n", n, tc_col[c], tw);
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
                        n, tc_col[c], got, ref[c], err, tol);
            }
            ck->failures++;
        }
    }
}
