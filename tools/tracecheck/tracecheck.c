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
 * --verbose; tests/unit/test_errm.c judges the error itself). Exit 0: every
 * row within tolerance; 1: a row is not; 2: usage
 * or unreadable input. */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tracecheck.h"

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
static int open_trace(tc_check_t *ck, const char *trace, FILE **f, char *line, size_t len)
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
    const size_t hl = strlen(tc_header);
    ck->has_true = strncmp(line, tc_header, hl) == 0 && strcmp(line + hl, tc_true_cols) == 0;
    if (strcmp(line, tc_header) != 0 && !ck->has_true) {
        fprintf(stderr, "tracecheck: header is\n  %s\nnot\n  %s\n(or that%s)\n", line,
                tc_header, tc_true_cols);
        fclose(*f);
        return 1;
    }
    ck->want_nf = 23 + (ck->has_true ? NTRUE : 0);
    return -1;
}

/* The verdict over all rows: the exit status. */
static int report(tc_check_t *ck, const opts_t *o, const double *p)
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
            printf("  %-12s worst %.3f of tolerance (frame %llu)\n", tc_col[c], ck->worst[c],
                   ck->worst_at[c]);
            if (ck->has_true && tc_twin[c] >= 0) {
                printf("  %-12s largest |reported - true| %.6g\n", tc_col[c], ck->err_max[c]);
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
    static tc_check_t ck;
    int rc = parse_args(argc, argv, &o);
    if (rc >= 0) {
        return rc;
    }
    double p[NPAR];
    tc_defaults(p, o.sea);
    if (o.params != NULL && tc_read_params(o.params, o.sea, p) != 0) {
        return 2;
    }
    if (o.gmt != NULL) {
        if (tc_parse_gmt(o.gmt, &ck.gmt0) != 0) {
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
        char *fields[NFIELDS_MAX];
        unsigned long long n;
        if (tc_row_frame(&ck, line, fields, &n) != 0) {
            continue;
        }
        if (tc_check_time(&ck, n, fields) != 0) {
            fclose(f);
            return 2;
        }
        tc_check_values(&ck, n, fields);
    }
    fclose(f);
    return report(&ck, &o, p);
}
