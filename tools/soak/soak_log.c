/* soak_log.c - what every part of soak uses (soak.h): the PRNG, the log
 * lines, the first failure recorded, a scenario's duration, the enabling
 * of the well-behaved EC. */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "soak.h"

/* ---- PRNG ---- */

uint64_t soak_rnd(soak_rng_t *r)
{
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

uint32_t soak_rnd_range(soak_rng_t *r, uint32_t lo, uint32_t hi)
{
    if (hi <= lo) {
        return lo;
    }
    return lo + (uint32_t)(soak_rnd(r) % ((uint64_t)hi - lo + 1u));
}

bool soak_rnd_chance(soak_rng_t *r, double p)
{
    return (double)(soak_rnd(r) >> 11) * 0x1.0p-53 < p;
}

/* ---- log and failure ---- */

uint64_t soak_t0_ns;

static void vlog_line(soak_ctx_t *c, bool to_stderr, const char *fmt, va_list ap)
{
    char buf[1024];
    vsnprintf(buf, sizeof buf, fmt, ap);
    double t = (double)(soak_now_ns() - soak_t0_ns) / 1e9;
    if (c->log != NULL) {
        fprintf(c->log, "%9.3f %s\n", t, buf);
        fflush(c->log);
    }
    if (to_stderr) {
        fprintf(stderr, "soak: %9.3f %s\n", t, buf);
    }
}

void soak_log(soak_ctx_t *c, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vlog_line(c, c->verbose, fmt, ap);
    va_end(ap);
}

void soak_say(soak_ctx_t *c, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vlog_line(c, true, fmt, ap);
    va_end(ap);
}

int soak_fail(soak_ctx_t *c, const char *fmt, ...)
{
    char what[400], line[520];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    if (c->cur_stats != NULL) {
        c->cur_stats->failures++;
    }
    if (c->cur != NULL) {
        snprintf(line, sizeof line, "scenario #%u %s: %s", c->scen_no, c->cur->name, what);
    } else {
        snprintf(line, sizeof line, "%s", what);
    }
    c->nfail++;
    if (!c->fail_is_host) {
        c->nfail_hard++;
    }
    if (c->failure[0] == '\0') {
        snprintf(c->failure, sizeof c->failure, "%s", line);
    }
    soak_say(c, "FAIL: %s", line);
    return -1;
}

uint64_t soak_scen_ns(soak_ctx_t *c, double lo_s, double hi_s)
{
    if (hi_s > c->scen_max_s) {
        hi_s = c->scen_max_s;
    }
    if (lo_s > hi_s) {
        lo_s = hi_s;
    }
    uint32_t lo = (uint32_t)(lo_s * 1000.0), hi = (uint32_t)(hi_s * 1000.0);
    return (uint64_t)soak_rnd_range(&c->rng, lo, hi) * NS_PER_MS;
}

int soak_enable(soak_ctx_t *c, uint16_t sel)
{
    char err[200] = "";
    for (int i = 0; i < ENABLE_ATTEMPTS; i++) {
        uint64_t t0 = soak_now_ns();
        c->enable_attempts++;
        if (soak_ec_enable(&c->ec, sel, 1500 * NS_PER_MS, err, sizeof err) == 0) {
            double ms = (double)(soak_now_ns() - t0) / 1e6;
            if (ms > c->enable_ms_max) {
                c->enable_ms_max = ms;
            }
            return 0;
        }
        soak_log(c, "enabling attempt %d failed: %s", i + 1, err);
        if (soak_ins_dead(&c->ins)) {
            break;
        }
    }
    return soak_fail(c, "the INS no longer enables (%d attempts of 1.5 s): %s", ENABLE_ATTEMPTS, err);
}
