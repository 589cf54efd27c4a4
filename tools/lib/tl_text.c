/* tl_text.c - percentiles, the benchmarks' options, message tags and field
 * values as text (toollib.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "toollib.h"

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

double tl_pct(double *v, size_t n, double p)
{
    if (n == 0) {
        return NAN;
    }
    qsort(v, n, sizeof *v, cmp_double);
    size_t i = (size_t)ceil(p / 100.0 * (double)n);
    return v[i == 0 ? 0 : i - 1];
}

int tl_bench_opts(int argc, char **argv, const char *prog, double *secs, bool *rt, bool *kv)
{
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--seconds") == 0 && i + 1 < argc) {
            *secs = atof(argv[++i]);
        } else if (strcmp(argv[i], "--rt") == 0) {
            *rt = true;
        } else if (strcmp(argv[i], "--kv") == 0) {
            *kv = true;
        } else {
            fprintf(stderr, "usage: %s [--seconds N] [--rt] [--kv]\n", prog);
            return 2;
        }
    }
    return 0;
}

const char *tl_msg_tag(uint8_t type)
{
    switch (type) {
    case MSG_TYPE_ATTITUDE: return "ATT";
    case MSG_TYPE_NAV: return "NAV";
    case MSG_TYPE_TIME_STATUS: return "TS";
    case MSG_TYPE_TEST: return "TEST";
    case MSG_TYPE_SELECT: return "SELECT";
    case MSG_TYPE_NAVSAT: return "NAVSAT";
    default: return "type?";
    }
}

int tl_fmt_field(char *out, size_t len, msg_enc_t enc, double v)
{
    switch (enc) {
    case MSG_ENC_TIME32: {
        uint32_t ms = (uint32_t)v;
        return snprintf(out, len, "%02u:%02u:%02u.%03u", ms / 3600000u, ms / 60000u % 60u,
                        ms / 1000u % 60u, ms % 1000u);
    }
    case MSG_ENC_RAW16: return snprintf(out, len, "0x%04X", (unsigned)v);
    case MSG_ENC_BAM32S: return snprintf(out, len, "%.7f", v);
    case MSG_ENC_DIST32: return snprintf(out, len, "%.3f", v);
    default: return snprintf(out, len, "%.4f", v);
    }
}
