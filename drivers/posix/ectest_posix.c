/* ectest_posix.c - see ectest_posix.h. */
#include "ectest_posix.h"

#include <errno.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "ectest.h"
#include "port_clock.h"
#include "run.h"

#define EC_WAIT_DEFAULT_S 30u
#define EC_PERIOD_DEFAULT_S 60u     /* interface.md 4.5, the issue: 60 s */

static struct {
    const char *spec;
    const char *junit;
    uint32_t wait_s, period_s;
    uint32_t repeat;        /* --ec-repeat */
    uint32_t repeat_nav;    /* --ec-repeat-nav */
    uint32_t mask;
    bool list;
    unsigned reported;      /* cases whose progress line was printed */
    uint32_t prompt_seq;
    char started[24];       /* the run's start, UTC, for the JUnit timestamp */
} E = {NULL, NULL, EC_WAIT_DEFAULT_S, EC_PERIOD_DEFAULT_S, ECTEST_REPEAT_DEFAULT,
     ECTEST_REPEAT_NAV_DEFAULT, 0, false, 0, 0, ""};

static int seconds(const char *opt, const char *arg, uint32_t lo, uint32_t hi, uint32_t *out)
{
    char *end;
    errno = 0;
    unsigned long v = strtoul(arg, &end, 10);
    if (arg[0] == '\0' || arg[0] == '-' || *end != '\0' || errno != 0 || v < lo || v > hi) {
        fprintf(stderr, "ins: --%s wants whole seconds, %u to %u\n", opt, lo, hi);
        return -1;
    }
    *out = (uint32_t)v;
    return 0;
}

int ectest_posix_option(const char *name, const char *arg)
{
    if (strcmp(name, "ec-test") == 0) {
        if (strcmp(arg, "list") == 0) {
            E.list = true;
            return 0;
        }
        char bad[64];
        if (ectest_parse(arg, &E.mask, bad, sizeof bad) != 0) {
            fprintf(stderr, "ins: --ec-test: no case '%s' (list, all, or names from "
                    "--ec-test list, comma separated)\n", bad);
            return -1;
        }
        E.spec = arg;
        return 0;
    }
    if (strcmp(name, "junit") == 0) {
        E.junit = arg;
        return 0;
    }
    if (strcmp(name, "ec-wait") == 0) {
        return seconds(name, arg, 1, 86400, &E.wait_s);
    }
    if (strcmp(name, "ec-period") == 0) {
        return seconds(name, arg, 1, 3600, &E.period_s);
    }
    if (strcmp(name, "ec-repeat") == 0 || strcmp(name, "ec-repeat-nav") == 0) {
        char *end;
        errno = 0;
        unsigned long v = strtoul(arg, &end, 10);
        if (arg[0] == '\0' || arg[0] == '-' || *end != '\0' || errno != 0 || v < 1u ||
            v > ECTEST_REPEAT_MAX) {
            fprintf(stderr, "ins: --%s wants a whole number, 1 to %u\n", name,
                    ECTEST_REPEAT_MAX);
            return -1;
        }
        *(strcmp(name, "ec-repeat") == 0 ? &E.repeat : &E.repeat_nav) = (uint32_t)v;
        return 0;
    }
    fprintf(stderr, "ins: unknown option --%s\n", name);
    return -1;
}

bool ectest_posix_listing(void)
{
    return E.list;
}

static int file_sink(void *ctx, const char *s, size_t n)
{
    return fwrite(s, 1, n, (FILE *)ctx) == n ? 0 : -EIO;
}

void ectest_posix_list(FILE *f)
{
    (void)ectest_write_list(file_sink, f);
}

bool ectest_posix_on(void)
{
    return E.spec != NULL;
}

int ectest_posix_check(const char *link, bool virtual_time)
{
    if (!ectest_posix_on()) {
        if (E.junit != NULL) {
            fprintf(stderr, "ins: --junit goes with --ec-test\n");
            return -1;
        }
        return 0;
    }
    if (virtual_time) {
        fprintf(stderr, "ins: --ec-test runs in real time (the EC is a real program): "
                "not with --virtual-time\n");
        return -1;
    }
    if (link == NULL || strcmp(link, "none") == 0) {
        fprintf(stderr, "ins: --ec-test needs the EC's link: --link pty:PATH or fifo:DIR\n");
        return -1;
    }
    return 0;
}

static uint64_t clock_us(void *ctx)
{
    (void)ctx;
    return port_clock_ns() / 1000u;
}

int ectest_posix_begin(void)
{
    if (!ectest_posix_on()) {
        return 0;
    }
    ectest_cfg_t cfg = {
        .cases = E.mask,
        .ec_wait_s = E.wait_s,
        .period_s = E.period_s,
        .repeat = E.repeat,
        .repeat_nav = E.repeat_nav,
        .now_us = clock_us,
        .ctx = NULL,
    };
    /* the host's wall clock, read once: when the run was made (the INS's
     * simulated GMT may be anything) */
    time_t now = time(NULL);
    struct tm tm;
    if (now == (time_t)-1 || gmtime_r(&now, &tm) == NULL ||
        strftime(E.started, sizeof E.started, "%Y-%m-%dT%H:%M:%S", &tm) == 0) {
        E.started[0] = '\0';
    }
    return ectest_start(&cfg);
}

static void say(con_t *con, const char *line)
{
    if (con != NULL && con->port != NULL && con->port->screen) {
        con_notice(con, line);
    } else {
        fprintf(stderr, "ins: %s\n", line);
    }
}

static void report_new(con_t *con, unsigned upto)
{
    for (; E.reported < upto && E.reported < ectest_count(); E.reported++) {
        const ectest_result_t *r = ectest_result(E.reported);
        if (r->verdict == ECTEST_NOT_RUN) {
            continue;
        }
        char line[400];
        snprintf(line, sizeof line, "ectest: %s %s (%.3f s): %s",
                 r->verdict == ECTEST_PASS ? "PASS" : r->verdict == ECTEST_FAIL ? "FAIL" : "ERROR",
                 ectest_case(E.reported)->name, (double)(r->t_end_us - r->t_start_us) / 1e6,
                 r->message);
        say(con, line);
    }
}

bool ectest_posix_poll(con_t *con)
{
    if (!ectest_posix_on()) {
        return false;
    }
    report_new(con, ectest_finished());
    uint32_t seq;
    const char *p = ectest_prompt(&seq);
    if (seq != E.prompt_seq) {
        E.prompt_seq = seq;
        if (p != NULL) {
            char line[300];
            snprintf(line, sizeof line, "ectest: %s", p);
            say(con, line);
        }
    }
    return ectest_done();
}

int ectest_posix_finish(FILE *f, const char *link_desc)
{
    if (!ectest_posix_on()) {
        return 0;
    }
    ectest_abandon();   /* a run stopped early: what was left is not finished */
    int rc = 0;
    if (E.junit != NULL) {
        char tmp[4096];
        snprintf(tmp, sizeof tmp, "%s.tmp", E.junit);
        FILE *j = fopen(tmp, "w");
        if (j == NULL) {
            fprintf(stderr, "ins: --junit %s: %s\n", tmp, strerror(errno));
            rc = 1;
        } else {
            char host[256];
            if (gethostname(host, sizeof host) != 0) {
                host[0] = '\0';
            }
            host[sizeof host - 1u] = '\0';
            const ectest_junit_meta_t meta = {
                .link_desc = link_desc,
                .timestamp = E.started[0] != '\0' ? E.started : NULL,
                .hostname = host,
            };
            int wr = ectest_write_junit(file_sink, j, &meta);
            if (fclose(j) != 0 || wr != 0 || rename(tmp, E.junit) != 0) {
                fprintf(stderr, "ins: --junit %s: write error\n", E.junit);
                remove(tmp);
                rc = 1;
            }
        }
    }
    fprintf(f, "--- EC acceptance (interface.md; docs/ec-acceptance.md) ---\n");
    (void)ectest_write_summary(file_sink, f);
    unsigned run, failed, errors;
    ectest_totals(&run, &failed, &errors);
    if (E.junit != NULL && rc == 0) {
        fprintf(f, "JUnit report: %s\n", E.junit);
    }
    if (rc != 0 || failed != 0) {
        fprintf(f, "ectest: %s\n", rc != 0 ? "ERROR: the report was not written" :
                "FAILED: the EC failed a case (exit status 1)");
    } else if (errors != 0 || run == 0) {
        fprintf(f, "ectest: INCONCLUSIVE: no case failed, %u could not judge (exit status 7)\n",
                run == 0 ? 0u : errors);
    } else {
        fprintf(f, "ectest: PASSED: every case (%u)\n", run);
    }
    fflush(f);
    if (rc != 0 || failed != 0) {
        return RUN_EXIT_ERROR;
    }
    return errors != 0 || run == 0 ? RUN_EXIT_INCONCLUSIVE : RUN_EXIT_OK;
}
