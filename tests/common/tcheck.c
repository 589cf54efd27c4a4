/* tcheck.c - see tcheck.h */
#include "tcheck.h"

#include <stdarg.h>
#include <stdio.h>

static uint64_t s_pass, s_fail;
static uint64_t s_rng = 0x9E3779B97F4A7C15ull;

void tcheck_fail(const char *file, int line, const char *fmt, ...)
{
    va_list ap;
    s_fail++;
    fprintf(stderr, "%s:%d: check failed: ", file, line);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

void tcheck_pass(void)
{
    s_pass++;
}

uint64_t tcheck_count(void)
{
    return s_pass + s_fail;
}

int tcheck_done(void)
{
    if (s_pass + s_fail == 0) {
        fprintf(stderr, "no checks ran\n");
        return 1;
    }
    printf("%llu checks, %llu failed\n", (unsigned long long)(s_pass + s_fail),
           (unsigned long long)s_fail);
    return s_fail == 0 ? 0 : 1;
}

void tcheck_seed(uint64_t seed)
{
    s_rng = seed ? seed : 1;
}

double tcheck_uniform(double lo, double hi)
{
    /* xorshift64* */
    s_rng ^= s_rng >> 12;
    s_rng ^= s_rng << 25;
    s_rng ^= s_rng >> 27;
    uint64_t r = s_rng * 2685821657736338717ull;
    return lo + (hi - lo) * ((double)(r >> 11) / 9007199254740992.0);
}
