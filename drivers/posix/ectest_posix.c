/* ectest_posix.c - see ectest_posix.h. */
#include "ectest_posix.h"

#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "dx.h"
#include "dx_posix.h"
#include "ectest.h"
#include "port_clock.h"
#include "port_link.h"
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
    uint32_t reported_id;   /* of this run (ectest_run_id) */
    uint32_t prompt_seq;
    char started[24];       /* the run's start, UTC, for the JUnit timestamp */
    bool virtual_time;      /* the INS runs in virtual time (EC TEST refused) */
    bool no_link;           /* --link none (EC TEST refused) */
} E = {NULL, NULL, EC_WAIT_DEFAULT_S, EC_PERIOD_DEFAULT_S, ECTEST_REPEAT_DEFAULT,
     ECTEST_REPEAT_NAV_DEFAULT, 0, false, 0, 0, 0, "", false, false};

/* The control port's run (EC TEST), the last one: its number, and once
 * its end was handled, the report's outcome. */
static struct {
    uint32_t id;            /* 0: none yet */
    bool ended;
    bool never;             /* ended before the frame started it */
    bool armed;             /* the frame started it, in start_frame */
    uint64_t start_frame;
    char junit[DX_NAME_MAX + 1u];   /* "": no report asked for */
    char junit_error[200];  /* "": written (or not asked for) */
    char started[24];
} P;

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
    E.virtual_time = virtual_time;
    E.no_link = link == NULL || strcmp(link, "none") == 0;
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

/* The host's wall clock, read once: when the run was made (the INS's
 * simulated GMT may be anything); "" if unknown. */
static void stamp(char *out, size_t cap)
{
    time_t now = time(NULL);
    struct tm tm;
    if (now == (time_t)-1 || gmtime_r(&now, &tm) == NULL ||
        strftime(out, cap, "%Y-%m-%dT%H:%M:%S", &tm) == 0) {
        out[0] = '\0';
    }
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
    stamp(E.started, sizeof E.started);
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

/* The progress lines of the run going: the cases final since the last
 * pass (the run's number read first: a new run's count restarts at 0). */
static void report_new(con_t *con)
{
    uint32_t id = ectest_run_id();
    if (id != E.reported_id) {
        E.reported_id = id;
        E.reported = 0;
    }
    unsigned upto = ectest_finished();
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
    if (ectest_run_id() == 0u) {
        return false;       /* no run yet */
    }
    report_new(con);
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
    ectest_posix_service(con);
    return ectest_posix_on() && ectest_done();     /* --ec-test: the program's end */
}

const char *ectest_posix_verdict(void)
{
    unsigned run, failed, errors;
    ectest_totals(&run, &failed, &errors);
    return failed != 0u ? "FAILED" : (errors != 0u || run == 0u) ? "INCONCLUSIVE" : "PASSED";
}

/* ---- runs from the control port (EC TEST) ---- */

/* The JUnit report to j: where (the link), when (started, "" unknown)
 * and on which host the run was made. 0 or the sink's error. */
static int junit_write(FILE *j, const char *link_desc, const char *started)
{
    char host[256];
    if (gethostname(host, sizeof host) != 0) {
        host[0] = '\0';
    }
    host[sizeof host - 1u] = '\0';
    const ectest_junit_meta_t meta = {
        .link_desc = link_desc,
        .timestamp = started[0] != '\0' ? started : NULL,
        .hostname = host,
    };
    return ectest_write_junit(file_sink, j, &meta);
}

/* NAME may take the JUnit report: not the DX file recorded (or last
 * recorded: the report would replace the recording), and if it exists, a
 * regular file (never a link, a FIFO, a device, a directory). 0, or 1 / 2
 * for those two reasons (k_junit_why). */
static const char *const k_junit_why[3][2] = {
    {NULL, NULL},
    {"EC TEST: JUNIT names the DX file of this run: choose another name",
     "it is the DX file of this run"},
    {"EC TEST: JUNIT names something in --dx-dir that is not a regular file",
     "exists and is not a regular file"},
};

static int junit_target(const char *name)
{
    const con_t *con = run_console();
    const dx_writer_t *dxw = con != NULL ? con_dx(con) : NULL;
    if (dxw != NULL && dxw->name[0] != '\0' && strcmp(dxw->name, name) == 0) {
        return 1;
    }
    struct stat st;
    int dfd = dx_posix_dir_fd();
    if (dfd >= 0 && fstatat(dfd, name, &st, AT_SYMLINK_NOFOLLOW) == 0 && !S_ISREG(st.st_mode)) {
        return 2;
    }
    return 0;
}

int ectest_posix_request(const ectest_posix_req_t *r, uint32_t *id, const char **why)
{
    if (ectest_posix_on()) {
        *why = "the run of --ec-test owns the link until the program ends";
        return -EBUSY;
    }
    if (E.virtual_time) {
        *why = "EC TEST runs in real time (it times a real EC's answers): not with --virtual-time";
        return -EPERM;
    }
    if (E.no_link) {
        *why = "EC TEST needs the EC's link (ins --link pty:PATH or fifo:DIR)";
        return -EPERM;
    }
    if (P.id != 0u && !P.ended) {
        *why = "an acceptance run is going (EC TEST STOP ends it)";
        return -EBUSY;
    }
    if (r->junit != NULL) {
        int bad = junit_target(r->junit);
        if (bad != 0) {
            *why = k_junit_why[bad][0];
            return -EEXIST;
        }
    }
    ectest_cfg_t cfg = {
        .cases = r->cases,
        .ec_wait_s = r->wait_s != 0u ? r->wait_s : E.wait_s,
        .period_s = r->period_s != 0u ? r->period_s : E.period_s,
        .repeat = r->repeat != 0u ? r->repeat : E.repeat,
        .repeat_nav = r->repeat_nav != 0u ? r->repeat_nav : E.repeat_nav,
        .now_us = clock_us,
        .ctx = NULL,
        .drop_first = true,
    };
    uint32_t got = 0;
    int rc = ectest_request(&cfg, &got);
    if (rc != 0) {
        *why = rc == -EBUSY ? "an acceptance run is going (EC TEST STOP ends it)"
                            : "the run's settings are out of range";
        return rc;
    }
    P.id = got;
    P.ended = false;
    P.never = false;
    P.armed = false;
    P.junit_error[0] = '\0';
    (void)snprintf(P.junit, sizeof P.junit, "%s", r->junit != NULL ? r->junit : "");
    stamp(P.started, sizeof P.started);
    *id = got;
    return 0;
}

int ectest_posix_stop(uint32_t *id, const char **why)
{
    if (P.id == 0u || P.ended) {
        *why = ectest_posix_on() ? "the run of --ec-test is stopped by ending the program"
                                 : "no acceptance run of the control port is going";
        return -ESRCH;
    }
    /* refused only when the run is over already: then its end comes anyway */
    if (ectest_request_stop(P.id) != 0 && !(ectest_run_id() == P.id && ectest_done())) {
        *why = "no acceptance run of the control port is going";
        return -ESRCH;
    }
    *id = P.id;
    return 0;
}

/* The port's run was seen started: its first frame kept (ectest_start_frame
 * is the latest run's), the run's number read again to be sure it is its. */
static void note_start(void)
{
    if (P.id != 0u && !P.armed && ectest_run_id() == P.id) {
        uint64_t f = ectest_start_frame();
        if (ectest_run_id() == P.id) {
            P.start_frame = f;
            P.armed = true;
        }
    }
}

bool ectest_posix_started(uint32_t id, uint64_t *frame)
{
    note_start();
    if (id == 0u || id != P.id || !P.armed) {
        return false;
    }
    *frame = P.start_frame;
    return true;
}

bool ectest_posix_ended(uint32_t id, ectest_posix_end_t *out)
{
    if (id == 0u || id != P.id || !P.ended) {
        return false;
    }
    if (P.never) {
        out->verdict = "INCONCLUSIVE";
        out->run = out->failed = out->errors = 0;
    } else {
        out->verdict = ectest_posix_verdict();
        ectest_totals(&out->run, &out->failed, &out->errors);
    }
    out->junit = P.junit[0] != '\0' ? P.junit : NULL;
    out->junit_error = P.junit_error[0] != '\0' ? P.junit_error : NULL;
    return true;
}

/* The JUnit report of the port's run, NAME in the DX directory: written
 * as NAME.tmp, then renamed (a reader never sees half a report); only a
 * regular file is replaced. 0, or -errno with P.junit_error said. */
static int write_port_junit(const char *link_desc)
{
    char tmp[DX_NAME_MAX + 8u];
    (void)snprintf(tmp, sizeof tmp, "%s.tmp", P.junit);
    int why = junit_target(P.junit);
    if (why != 0) {
        (void)snprintf(P.junit_error, sizeof P.junit_error, "%s/%s: %s", dx_posix_dir(),
                       P.junit, k_junit_why[why][1]);
        return -EEXIST;
    }
    int dfd = dx_posix_dir_fd();
    /* not O_TRUNC: only a regular file is emptied (below), as DX files are */
    int fd = dfd < 0 ? -1 : openat(dfd, tmp, O_WRONLY | O_CREAT | O_NOFOLLOW | O_NONBLOCK |
                                            O_NOCTTY | O_CLOEXEC, 0644);
    struct stat st;
    const char *bad = NULL;
    int e = 0;
    if (fd < 0) {
        e = dfd < 0 ? ENOENT : errno;
    } else if (fstat(fd, &st) != 0) {
        e = errno;
    } else if (!S_ISREG(st.st_mode)) {
        e = EINVAL;
        bad = "not a regular file";
    } else if (ftruncate(fd, 0) != 0) {
        e = errno;
    } else { /* otherwise a file to write */ }
    if (e != 0) {
        (void)snprintf(P.junit_error, sizeof P.junit_error, "%s/%s: %s", dx_posix_dir(), tmp,
                       bad != NULL ? bad : strerror(e));
        if (fd >= 0) {
            close(fd);
        }
        return -e;
    }
    FILE *j = fdopen(fd, "w");
    if (j == NULL) {
        e = errno;
        close(fd);
        (void)snprintf(P.junit_error, sizeof P.junit_error, "%s/%s: %s", dx_posix_dir(), tmp,
                       strerror(e));
        return -e;
    }
    int wr = junit_write(j, link_desc, P.started);
    int cl = fclose(j);
    if (wr != 0 || cl != 0 || renameat(dfd, tmp, dfd, P.junit) != 0) {
        (void)snprintf(P.junit_error, sizeof P.junit_error, "%s/%s: write error", dx_posix_dir(),
                       P.junit);
        (void)unlinkat(dfd, tmp, 0);
        return -EIO;
    }
    return 0;
}

/* The port's run is over: its report (JUnit if asked, the summary table
 * on stdout unless the screen is up, the verdict line). */
static void end_port_run(con_t *con)
{
    P.ended = true;
    bool screen = con != NULL && con->port != NULL && con->port->screen;
    if (P.junit[0] != '\0') {
        (void)write_port_junit(port_link_describe());
    }
    if (!screen) {
        printf("--- EC acceptance, run %u of the control port (interface.md; "
               "docs/ec-acceptance.md) ---\n", (unsigned)P.id);
        (void)ectest_write_summary(file_sink, stdout);
        fflush(stdout);
    }
    unsigned run, failed, errors;
    ectest_totals(&run, &failed, &errors);
    char line[400];
    (void)snprintf(line, sizeof line, "ectest: run %u: %s (%u cases, %u failed, %u not judged)%s%s%s%s",
                   (unsigned)P.id, ectest_posix_verdict(), run, failed, errors,
                   P.junit[0] != '\0' && P.junit_error[0] == '\0' ? "; JUnit report " : "",
                   P.junit[0] != '\0' && P.junit_error[0] == '\0' ? P.junit : "",
                   P.junit_error[0] != '\0' ? "; JUnit report NOT written: " : "",
                   P.junit_error);
    say(con, line);
}

void ectest_posix_service(con_t *con)
{
    note_start();           /* before its end: a started run always has its frame */
    if (P.id != 0u && !P.ended && P.armed && ectest_run_id() == P.id && ectest_done()) {
        report_new(con);            /* every case's line before the verdict */
        end_port_run(con);
    }
}

void ectest_posix_port_close(con_t *con)
{
    if (P.id == 0u || P.ended) {
        return;
    }
    if (ectest_run_id() != P.id) {
        /* asked for, never started (the frames ended first): nothing ran */
        P.ended = true;
        P.never = true;
        (void)snprintf(P.junit_error, sizeof P.junit_error, "the run never started");
        return;
    }
    ectest_abandon();           /* the frames are over: the rest is not judged */
    ectest_posix_service(con);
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
            int wr = junit_write(j, link_desc, E.started);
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
