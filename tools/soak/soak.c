/* soak.c - the adversarial soak of the real ins process (docs/reliability.md):
 * options, the INS's start, the scenarios chosen by a seeded PRNG, the
 * well-behaved EC's check after every scenario, the exact counters at the
 * end and the per-scenario table. */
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

#define EXIT_USAGE 2
#define ATT_MS 61.44
#define NAV_MS 983.04
#define TAG_TOL_MS 1.5          /* a time tag is GMT rounded to 1 ms */
#define HOLD_NS (20 * NS_PER_MS)  /* the hold-up one arrival may have (host) */
#define STALL_SIGN_NS (10 * NS_PER_MS)
#define CHECK_ATTEMPTS 3         /* windows in a row, one without host signs among them */
#define CHECK_ATTEMPTS_HOST 5    /* windows in a row, all with host signs */
#define ENABLE_ATTEMPTS 4
#define TERM_TIMEOUT_NS (2 * NS_PER_S)
#define MAX_EXTRA 32
#define DAY_MS 86400000u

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

static uint64_t s_t0;

static void vlog_line(soak_ctx_t *c, bool to_stderr, const char *fmt, va_list ap)
{
    char buf[1024];
    vsnprintf(buf, sizeof buf, fmt, ap);
    double t = (double)(soak_now_ns() - s_t0) / 1e9;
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

static void say(soak_ctx_t *c, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void say(soak_ctx_t *c, const char *fmt, ...)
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
    say(c, "FAIL: %s", line);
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

/* ---- the check window ---- */

typedef struct {
    unsigned n, gaps;
    uint64_t k;             /* periods spanned (from the time tags) */
    double span_ms;         /* last arrival - first */
    double mean_ms, lim_ms;
    double hold_ms;         /* spread of arrival - time tag */
    char bad_tag[160];
} series_t;

static void analyse(const soak_ec_t *ec, uint8_t type, double nom, series_t *s)
{
    memset(s, 0, sizeof *s);
    const soak_sample_t *prev = NULL;
    double off_min = 0, off_max = 0;
    for (size_t i = 0; i < ec->nsamples; i++) {
        const soak_sample_t *x = &ec->samples[i];
        if (x->type != type) {
            continue;
        }
        double off = (double)x->t_ns / 1e6 - (double)x->tag_ms;
        if (prev == NULL) {
            off_min = off_max = off;
        } else {
            off_min = off < off_min ? off : off_min;
            off_max = off > off_max ? off : off_max;
            double dtag = (double)((x->tag_ms + DAY_MS - prev->tag_ms) %
                                   DAY_MS);
            long k = lround(dtag / nom);
            if ((k < 1 || fabs(dtag - (double)k * nom) > TAG_TOL_MS) && s->bad_tag[0] == '\0') {
                snprintf(s->bad_tag, sizeof s->bad_tag,
                         "time tag step %u -> %u ms (%.0f ms: not a whole number of %.2f ms periods%s)",
                         prev->tag_ms, x->tag_ms, dtag, nom, k < 1 ? ", or not forward" : "");
            }
            if (k >= 1) {
                s->k += (uint64_t)k;
                s->gaps += (unsigned)(k - 1);
            }
        }
        if (prev == NULL) {
            s->span_ms = 0;
        }
        s->n++;
        prev = x;
    }
    if (s->n >= 2) {
        const soak_sample_t *first = NULL;
        for (size_t i = 0; i < ec->nsamples && first == NULL; i++) {
            if (ec->samples[i].type == type) {
                first = &ec->samples[i];
            }
        }
        s->span_ms = (double)(prev->t_ns - first->t_ns) / 1e6;
        if (s->k > 0) {
            s->mean_ms = s->span_ms / (double)s->k;
        }
    }
    double lim = 2.0 * (double)HOLD_NS / 1e6 / (double)(s->k ? s->k : 1);
    s->lim_ms = lim > 0.002 * nom ? lim : 0.002 * nom;
    s->hold_ms = off_max - off_min;
}

/* One window: enable, select both, receive for check_s. 0 ok; -1 hard
 * failure (invalid messages, time tags); -2 enabling failed (reported);
 * a timing failure (counts, periods): 1 with signs that the host held an
 * end up, 2 without. */
/* what one check window measured (check_window) */
typedef struct {
    series_t a, n;          /* attitude, navigation */
    double win_ms, hold_ms, late_ms;
    unsigned a_min, n_min;  /* due in the window */
    unsigned starts, failed;    /* the INS's transfers, those that failed */
    unsigned a_nm, n_nm;    /* never made (the INS's timer skipped frames) */
    unsigned a_allow;       /* attitude messages that may be lost */
} window_t;

/* The figures of the window [t_sel, t_end), logged and added to the run's. */
static void window_figures(soak_ctx_t *c, uint64_t t_sel, uint64_t t_end, window_t *w)
{
    soak_ec_t *ec = &c->ec;
    analyse(ec, MSG_TYPE_ATTITUDE, ATT_MS, &w->a);
    analyse(ec, MSG_TYPE_NAV, NAV_MS, &w->n);
    w->win_ms = (double)(t_end - t_sel) / 1e6;
    /* due in the window: floor(win / period) + 1, the last may be in flight */
    w->a_min = (unsigned)floor(w->win_ms / ATT_MS);
    w->n_min = (unsigned)floor(w->win_ms / NAV_MS);
    /* Messages missing from the time tags, with no transfer of the INS
     * failing in the window (every SOM it started ended in a message we
     * ACKed), were never made: the INS's timer skips the frames a host
     * held it up for (beyond 8 caught up), and a message due in a skipped
     * frame is not made. Those are counted, not held against the link.
     * Messages lost in failed transfers: 1 in 20 attitude messages, no
     * navigation message, or the window fails. */
    /* a transfer open at either end of the window is not a failure */
    w->starts = ec->starts - (ec->in.open && ec->starts > 0 ? 1u : 0u);
    w->failed = w->starts > ec->delivered ? w->starts - ec->delivered : 0;
    bool none_failed = w->failed == 0;
    w->a_nm = none_failed ? w->a.gaps : 0;
    w->n_nm = none_failed ? w->n.gaps : 0;
    w->a_allow = w->a_min / 20;
    w->hold_ms = w->a.hold_ms > w->n.hold_ms ? w->a.hold_ms : w->n.hold_ms;
    w->late_ms = (double)ec->max_late_ns / 1e6;
    soak_log(c, "check: att %u msgs mean %.3f ms (lim %.3f) gaps %u, nav %u msgs mean %.2f ms "
             "(lim %.2f) gaps %u, hold-up %.1f ms, soak late %.1f ms, retrans %u, attn1 %u, "
             "invalid %u, range %u, TS %u; INS transfers %u, failed %u; our RTR ignored %u (%u "
             ">= 9 ms), ACK ignored %u (>= 9 ms, up to %.1f ms)", w->a.n, w->a.mean_ms,
             w->a.lim_ms, w->a.gaps, w->n.n, w->n.mean_ms, w->n.lim_ms, w->n.gaps, w->hold_ms,
             w->late_ms, ec->retrans_seen, ec->attn1_rx, ec->invalid, ec->range_errors,
             ec->msgs[MSG_TYPE_TIME_STATUS], w->starts, w->failed, ec->rtr_ignored,
             ec->rtr_ignored_rt, ec->ack_ignored_rt, ec->ignored_gap_ms_max);
    c->rtr_ignored_rt += ec->rtr_ignored_rt;
    c->ack_ignored_rt += ec->ack_ignored_rt;
    if (ec->max_late_ns > c->late_max_ns) {
        c->late_max_ns = ec->max_late_ns;
    }
}

/* The timing checks (retried when the host held either end up): NULL, or
 * what failed, written in b. */
static const char *window_timing(const window_t *w, char *b, size_t len)
{
    const series_t *a = &w->a, *n = &w->n;
    if (a->n + w->a_nm + w->a_allow < w->a_min || n->n + w->n_nm < w->n_min) {
        snprintf(b, len, "%u attitude and %u navigation messages in %.0f ms (%u and %u never "
                 "made), want >= %u and >= %u", a->n, n->n, w->win_ms, w->a_nm, w->n_nm,
                 w->a_min - w->a_allow, w->n_min);
        return b;
    }
    if (a->gaps - w->a_nm > w->a_allow || n->gaps - w->n_nm > 0) {
        snprintf(b, len, "%u attitude (%u allowed) and %u navigation messages lost in failed "
                 "transfers (time tags; %u of the INS's %u transfers failed)", a->gaps - w->a_nm,
                 w->a_allow, n->gaps - w->n_nm, w->failed, w->starts);
        return b;
    }
    if (fabs(a->mean_ms - ATT_MS) > a->lim_ms || fabs(n->mean_ms - NAV_MS) > n->lim_ms) {
        snprintf(b, len, "mean period attitude %.3f ms (%.2f +- %.3f), navigation %.2f ms "
                 "(%.2f +- %.2f)", a->mean_ms, ATT_MS, a->lim_ms, n->mean_ms, NAV_MS, n->lim_ms);
        return b;
    }
    return NULL;
}

/* A sound window: its periods and gaps go into the run's figures. */
static void window_accept(soak_ctx_t *c, const window_t *w)
{
    c->att_sum_ms += w->a.span_ms;
    c->att_k += w->a.k;
    c->nav_sum_ms += w->n.span_ms;
    c->nav_k += w->n.k;
    c->att_gaps += w->a.gaps - w->a_nm;
    c->nav_gaps += w->n.gaps - w->n_nm;
    c->att_not_made += w->a_nm;
    c->nav_not_made += w->n_nm;
}

/* A timing failure: whether the host held an end up (1, retried) or not
 * (2), with why. */
static int window_host(const soak_ec_t *ec, const window_t *w, const char *bad, char *why,
                       size_t len)
{
    /* signs that the host held an end up: arrivals late against their
     * time tags, soak's own wake-ups late, the INS retransmitting (our
     * answer came late), the INS timing out our words (ATTN1), the INS
     * starting a transfer again at once after our RTR (its frames ran
     * back to back: it had been held up) */
    unsigned catchup = ec->rtr_ignored - ec->rtr_ignored_rt;
    bool host = w->hold_ms > (double)STALL_SIGN_NS / 1e6 || ec->max_late_ns > STALL_SIGN_NS / 2 ||
                ec->retrans_seen > 0 || ec->attn1_rx > 0 || catchup > 0;
    snprintf(why, len, "%s (%s: hold-up %.1f ms, soak late %.1f ms, retransmissions seen %u, "
             "ATTN1 %u, SOM again < 9 ms after our RTR %u; our RTR ignored %u and ACK ignored %u with the "
             "INS's T_RESP running >= 9 ms)", bad, host ? "host signs" : "NO host sign", w->hold_ms,
             w->late_ms, ec->retrans_seen, ec->attn1_rx, catchup, ec->rtr_ignored_rt,
             ec->ack_ignored_rt);
    return host ? 1 : 2;
}

static int check_window(soak_ctx_t *c, char *why, size_t len)
{
    soak_ec_t *ec = &c->ec;
    ec->record = false;
    soak_ec_clear_records(ec);
    ec->ntrace = 0;
    ec->trace_on = true;
    uint64_t t_trace0 = soak_now_ns();
    if (soak_enable(c, MSG_SEL_ATTITUDE | MSG_SEL_NAV) != 0) {
        ec->trace_on = false;
        if (c->log != NULL) {
            soak_ec_dump_trace(ec, c->log, t_trace0);
        }
        snprintf(why, len, "enabling");
        return -2;      /* reported */
    }
    uint64_t t_sel = soak_now_ns();
    soak_ec_clear_records(ec);
    ec->record = true;
    uint64_t t_end = t_sel + (uint64_t)(c->check_s * 1e9);
    soak_ec_poll(ec, t_end, true);
    ec->record = false;
    ec->trace_on = false;

    window_t w;
    window_figures(c, t_sel, t_end, &w);
    /* hard: nothing the host does makes these */
    if (ec->invalid > 0 || ec->range_errors > 0) {
        snprintf(why, len, "%u invalid message(s), %u field(s) out of range: %s", ec->invalid,
                 ec->range_errors, ec->last_invalid);
        return -1;
    }
    if (w.a.bad_tag[0] || w.n.bad_tag[0]) {
        snprintf(why, len, "%s %s", w.a.bad_tag[0] ? "attitude" : "navigation",
                 w.a.bad_tag[0] ? w.a.bad_tag : w.n.bad_tag);
        return -1;
    }
    if (w.hold_ms > c->hold_max_ms) {
        c->hold_max_ms = w.hold_ms;     /* of windows with sound time tags */
    }
    char b[300];
    const char *bad = window_timing(&w, b, sizeof b);
    if (bad == NULL) {
        window_accept(c, &w);
        return 0;
    }
    int rc = window_host(ec, &w, bad, why, len);
    if (c->log != NULL) {
        soak_ec_dump_trace(ec, c->log, t_trace0);
    }
    return rc;
}

/* After every scenario: the INS alive, no sanitizer report, and a
 * well-behaved EC gets both messages on time. */
static int check_after(soak_ctx_t *c)
{
    char line[600];
    if (c->ins.stopped) {
        soak_ins_signal(&c->ins, SIGCONT);
    }
    if (soak_ins_scan_stderr(&c->ins, line, sizeof line)) {
        return soak_fail(c, "the INS's stderr: %s", line);
    }
    if (soak_ins_dead(&c->ins)) {
        char st[120];
        soak_describe_status(c->ins.status, st, sizeof st);
        return soak_fail(c, "the INS died: %s", st);
    }
    char why[700] = "";
    bool unexplained = false;
    int i;
    for (i = 0; i < (unexplained ? CHECK_ATTEMPTS : CHECK_ATTEMPTS_HOST); i++) {
        c->checks++;
        int rc = check_window(c, why, sizeof why);
        if (soak_ins_scan_stderr(&c->ins, line, sizeof line)) {
            return soak_fail(c, "the INS's stderr: %s", line);
        }
        if (soak_ins_dead(&c->ins)) {
            char st[120];
            soak_describe_status(c->ins.status, st, sizeof st);
            return soak_fail(c, "the INS died: %s", st);
        }
        if (rc == 0) {
            return 0;
        }
        if (rc == -2) {
            return -1;  /* soak_enable said why */
        }
        if (rc == -1) {
            return soak_fail(c, "well-behaved EC: %s", why);
        }
        /* a timing failure: the window again (a broken link fails every one) */
        c->check_retries++;
        if (c->cur_stats != NULL) {
            c->cur_stats->retries++;
        }
        if (rc == 2) {
            unexplained = true;
            c->unexplained++;
        }
        soak_log(c, "RETRY check%s: %s", rc == 2 ? " (UNEXPLAINED: no sign of a host hold-up)" : "",
                 why);
    }
    c->fail_is_host = !unexplained;
    soak_fail(c, "well-behaved EC, %d windows in a row: %s", i, why);
    c->fail_is_host = false;
    return -1;
}

/* ---- options ---- */

static void usage(FILE *f)
{
    fprintf(f,
        "usage: soak --ins PATH [options]\n"
        "The adversarial soak of the real INS (docs/reliability.md): starts\n"
        "`ins --link pty:DIR/ins.pty --headless --quiet` in real time and attacks\n"
        "the link as an external computer, scenario after scenario (seeded PRNG);\n"
        "after every scenario a well-behaved EC must enable the link and receive\n"
        "attitude (61.44 ms) and navigation (983.04 ms) messages on time; at the\n"
        "end the INS's exit counters must equal the reference model's exactly.\n"
        "  --ins PATH               the ins program (e.g. build/debug/ins)\n"
        "  --seconds S | --minutes M  time budget for scenarios (default 60 s); the\n"
        "                           first round runs every selected kind once, even\n"
        "                           if it takes longer\n"
        "  --seed N                 PRNG seed (default: from the clock; printed)\n"
        "  --scenarios LIST         comma-separated kinds (default all; 'list' prints them)\n"
        "  --log FILE               every scenario and check, with parameters and figures\n"
        "  --check-seconds S        the well-behaved EC's window (default 4)\n"
        "  --scenario-seconds S     a scenario's longest duration (default 3)\n"
        "  --workdir DIR            where the pty and the INS's output go (default: a\n"
        "                           new directory in $TMPDIR, removed after a pass)\n"
        "  --ins-arg ARG            one more argument for ins (repeatable), e.g.\n"
        "                           --ins-arg --rt-priority --ins-arg 30\n"
        "  --dx                     DX ON for the whole run (DIR/soak.dx): more work for\n"
        "                           the INS's background beside the link\n"
        "  --keep-going             after a failed check, go on with the next scenario\n"
        "                           (while the INS lives); the exit status still fails\n"
        "  --verbose                the log on stderr too\n"
        "  --help                   this text\n"
        "exit status: 0 pass, 1 a check failed (the line starting FAIL says which\n"
        "scenario and what), 2 usage, 3 only the periods failed, in windows where\n"
        "the host visibly held an end up (all else passed: worth a second run)\n");
}

static int pick_scenarios(const char *list, bool *on)
{
    for (unsigned i = 0; i < soak_nscenarios; i++) {
        on[i] = list == NULL && strcmp(soak_scenarios[i].name, "idle") != 0;
    }
    if (list == NULL) {
        return 0;
    }
    char buf[1024];
    snprintf(buf, sizeof buf, "%s", list);
    for (char *save = NULL, *t = strtok_r(buf, ",", &save); t != NULL;
         t = strtok_r(NULL, ",", &save)) {
        unsigned i;
        for (i = 0; i < soak_nscenarios && strcmp(t, soak_scenarios[i].name) != 0; i++) {
        }
        if (i == soak_nscenarios) {
            fprintf(stderr, "soak: no scenario '%s' (--scenarios list)\n", t);
            return -1;
        }
        on[i] = true;
    }
    return 0;
}

static void print_table(const soak_kind_stats_t *ks, FILE *f)
{
    fprintf(f, "%-14s %5s %7s %5s %8s %12s %10s %11s %7s\n", "scenario", "runs", "retries",
            "fail", "secs", "bytes_sent", "good_words", "bad_bytes", "NAKs");
    soak_kind_stats_t tot;
    memset(&tot, 0, sizeof tot);
    for (unsigned i = 0; i < soak_nscenarios; i++) {
        const soak_kind_stats_t *s = &ks[i];
        if (s->runs == 0 && strcmp(soak_scenarios[i].name, "idle") == 0) {
            continue;   /* the control, not asked for */
        }
        char naks[32] = "-";
        if (s->naks_expected > 0) {
            snprintf(naks, sizeof naks, "%u/%u", s->naks_seen, s->naks_expected);
        }
        fprintf(f, "%-14s %5u %7u %5u %8.1f %12llu %10llu %11llu %7s\n", soak_scenarios[i].name,
                s->runs, s->retries, s->failures, s->secs, (unsigned long long)s->bytes,
                (unsigned long long)s->good_words, (unsigned long long)s->bad_bytes, naks);
        tot.runs += s->runs;
        tot.retries += s->retries;
        tot.failures += s->failures;
        tot.secs += s->secs;
        tot.bytes += s->bytes;
        tot.good_words += s->good_words;
        tot.bad_bytes += s->bad_bytes;
    }
    fprintf(f, "%-14s %5u %7u %5u %8.1f %12llu %10llu %11llu\n", "total", tot.runs, tot.retries,
            tot.failures, tot.secs, (unsigned long long)tot.bytes,
            (unsigned long long)tot.good_words, (unsigned long long)tot.bad_bytes);
}

/* ---- the end: ATTN4, SIGTERM, the exit summary ---- */

static int finish(soak_ctx_t *c, soak_summary_t *sum)
{
    soak_ec_t *ec = &c->ec;
    int rc = 0;
    if (!soak_ins_dead(&c->ins)) {
        if (c->ins.stopped) {
            soak_ins_signal(&c->ins, SIGCONT);
        }
        if (soak_ec_open(ec) == 0) {
            ec->answer = false;
            soak_ec_drain_out(ec, 500 * NS_PER_MS);
            soak_ec_align(ec);
            soak_ec_word(ec, PIO_EF, PIO_EF_ATTN4);     /* the INS says nothing more */
            if (!soak_ec_drain_out(ec, 500 * NS_PER_MS)) {
                say(c, "note: %zu bytes of ours never left (not counted)", ec->outq.len);
                soak_ec_reset(ec);
            }
        }
        /* everything we wrote reaches the INS's decoder before it stops */
        soak_ec_poll(ec, soak_now_ns() + 400 * NS_PER_MS, true);
        double took;
        if (soak_ins_terminate(&c->ins, TERM_TIMEOUT_NS, &took) != 0) {
            rc = soak_fail(c, "the INS did not exit within %.0f s of SIGTERM (killed)",
                           (double)TERM_TIMEOUT_NS / 1e9);
        } else {
            say(c, "the INS exited %.3f s after SIGTERM", took);
        }
    }
    soak_ec_close(ec);
    char line[600];
    if (soak_ins_scan_stderr(&c->ins, line, sizeof line)) {
        rc = soak_fail(c, "the INS's stderr: %s", line);
    }
    char st[120];
    soak_describe_status(c->ins.status, st, sizeof st);
    if (!(WIFEXITED(c->ins.status) && WEXITSTATUS(c->ins.status) == 0)) {
        rc = soak_fail(c, "the INS ended with %s, want exit status 0", st);
    }
    struct stat sb;
    if (lstat(c->ins.pty_path, &sb) == 0) {
        rc = soak_fail(c, "the INS left its pty link %s behind", c->ins.pty_path);
    }
    if (soak_ins_parse_summary(&c->ins, sum) != 0) {
        return soak_fail(c, "no exit summary (link: ...) on the INS's stderr (%s)", c->ins.err_path);
    }
    const soak_model_t *m = &c->model;
    uint32_t want_le = (uint32_t)m->errors, want_w = (uint32_t)m->words;
    say(c, "counters: INS words rx %lu, link errors %lu; model %llu bytes -> %llu words "
        "(%llu data, %llu EF), %llu link errors, %u byte(s) pending",
        sum->words_rx, sum->link_errors, (unsigned long long)m->bytes,
        (unsigned long long)m->words, (unsigned long long)m->data_words,
        (unsigned long long)m->ef_words, (unsigned long long)m->errors, m->nwin);
    if (sum->link_errors != want_le) {
        c->cur = NULL;
        rc = soak_fail(c, "INS link errors %lu != bad bytes sent %u (model)", sum->link_errors,
                       want_le);
    }
    if (sum->words_rx != want_w) {
        c->cur = NULL;
        rc = soak_fail(c, "INS words rx %lu != good words sent %u (model)", sum->words_rx, want_w);
    }
    if (rc == 0) {
        say(c, "counters exact: link errors = bad bytes sent (%u), words rx = good words sent (%u)",
            want_le, want_w);
    }
    return rc;
}

/* the options of a run */
typedef struct {
    const char *ins_bin, *list, *log_path, *workdir;
    double budget_s;
    bool have_seed;
    uint64_t seed;
    char *extra[MAX_EXTRA];
    int nextra;
} opts_t;

/* A number option: 0, or EXIT_USAGE after saying what it wants. */
static int num_opt(const char *arg, double *v, double min, const char *what)
{
    char *end;
    *v = strtod(arg, &end);
    if (*end != '\0' || !(*v >= min)) {
        fprintf(stderr, "soak: %s\n", what);
        return EXIT_USAGE;
    }
    return 0;
}

/* getopt's loop: -1 to go on, else the exit status. */
static int parse_opts(int argc, char **argv, soak_ctx_t *c, opts_t *op)
{
    static const struct option lo[] = {
        {"ins", required_argument, NULL, 'i'},
        {"seconds", required_argument, NULL, 's'},
        {"minutes", required_argument, NULL, 'm'},
        {"seed", required_argument, NULL, 'S'},
        {"scenarios", required_argument, NULL, 'c'},
        {"log", required_argument, NULL, 'l'},
        {"check-seconds", required_argument, NULL, 'k'},
        {"scenario-seconds", required_argument, NULL, 'x'},
        {"workdir", required_argument, NULL, 'w'},
        {"ins-arg", required_argument, NULL, 'a'},
        {"verbose", no_argument, NULL, 'v'},
        {"dx", no_argument, NULL, 'd'},
        {"keep-going", no_argument, NULL, 'K'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    int o, rc = 0;
    char *end;
    while (rc == 0 && (o = getopt_long(argc, argv, "", lo, NULL)) != -1) {
        switch (o) {
        case 'i': op->ins_bin = optarg; break;
        case 's': rc = num_opt(optarg, &op->budget_s, 0.0, "--seconds wants a number"); break;
        case 'm':
            rc = num_opt(optarg, &op->budget_s, 0.0, "--minutes wants a number");
            op->budget_s *= 60.0;
            break;
        case 'S':
            op->seed = strtoull(optarg, &end, 0);
            if (*end != '\0') {
                fprintf(stderr, "soak: --seed wants a number\n");
                return EXIT_USAGE;
            }
            op->have_seed = true;
            break;
        case 'c':
            if (strcmp(optarg, "list") == 0) {
                for (unsigned i = 0; i < soak_nscenarios; i++) {
                    printf("%-14s %s\n", soak_scenarios[i].name, soak_scenarios[i].what);
                }
                return 0;
            }
            op->list = optarg;
            break;
        case 'l': op->log_path = optarg; break;
        case 'k':
            rc = num_opt(optarg, &c->check_s, 2.5,
                         "--check-seconds wants >= 2.5 (3 navigation messages)");
            break;
        case 'x':
            rc = num_opt(optarg, &c->scen_max_s, 0.2, "--scenario-seconds wants >= 0.2");
            break;
        case 'w': op->workdir = optarg; break;
        case 'a':
            if (op->nextra == MAX_EXTRA) {
                fprintf(stderr, "soak: too many --ins-arg\n");
                return EXIT_USAGE;
            }
            op->extra[op->nextra++] = optarg;
            break;
        case 'v': c->verbose = true; break;
        case 'd': c->dx_always = true; break;
        case 'K': c->keep_going = true; break;
        case 'h': usage(stdout); return 0;
        default: usage(stderr); return EXIT_USAGE;
        }
    }
    return rc != 0 ? rc : -1;
}

/* The checks of the options, the seed, the work directory and the log:
 * -1 to go on, else the exit status. */
static int prepare(int argc, soak_ctx_t *c, opts_t *op, bool on[64])
{
    if (optind != argc || op->ins_bin == NULL) {
        usage(stderr);
        return EXIT_USAGE;
    }
    if (pick_scenarios(op->list, on) != 0) {
        return EXIT_USAGE;
    }
    if (access(op->ins_bin, X_OK) != 0) {
        fprintf(stderr, "soak: %s: %s\n", op->ins_bin, strerror(errno));
        return EXIT_USAGE;
    }
    if (!op->have_seed) {
        op->seed = soak_now_ns() ^ ((uint64_t)getpid() << 32);
    }
    c->rng.s = op->seed;
    c->ins_bin = op->ins_bin;
    if (op->workdir != NULL) {
        snprintf(c->dir, sizeof c->dir, "%s", op->workdir);
        mkdir(c->dir, 0700);
    } else {
        const char *tmp = getenv("TMPDIR");
        snprintf(c->dir, sizeof c->dir, "%s/soak.XXXXXX", tmp && *tmp ? tmp : "/tmp");
        if (mkdtemp(c->dir) == NULL) {
            fprintf(stderr, "soak: mkdtemp %s: %s\n", c->dir, strerror(errno));
            return 1;
        }
    }
    if (op->log_path != NULL) {
        c->log = fopen(op->log_path, "w");
        if (c->log == NULL) {
            fprintf(stderr, "soak: --log %s: %s\n", op->log_path, strerror(errno));
            return EXIT_USAGE;
        }
    }
    return -1;
}

/* The INS started and its pty link up, the machinery checked before any
 * attack. *failed: that check's result. 0, or 1 (the INS did not start). */
static int start_ins(soak_ctx_t *c, opts_t *op, int *failed)
{
    soak_model_init(&c->model);
    int rc = soak_ins_start(&c->ins, op->ins_bin, c->dir, op->extra, op->nextra);
    if (rc != 0) {
        fprintf(stderr, "soak: starting %s: %s\n", op->ins_bin, strerror(-rc));
        return 1;
    }
    soak_ec_init(&c->ec, c->ins.pty_path, &c->model);
    struct stat sb;
    uint64_t t_wait = soak_now_ns();
    while (lstat(c->ins.pty_path, &sb) != 0 && !soak_ins_dead(&c->ins) &&
           soak_now_ns() - t_wait < 10 * NS_PER_S) {
        soak_sleep_ns(10 * NS_PER_MS);
    }
    if (lstat(c->ins.pty_path, &sb) != 0) {
        *failed = soak_fail(c, "the INS made no pty link %s within 10 s", c->ins.pty_path);
    } else {
        say(c, "ins pid %d, pty %s", (int)c->ins.pid, c->ins.pty_path);
        if (c->dx_always) {
            soak_ins_console(&c->ins, "DX ON soak.dx");
        }
        *failed = check_after(c);     /* the machinery works before any attack */
    }
    return 0;
}

/* One scenario of kind k and the check after it: 0, or the failure. */
static int run_one(soak_ctx_t *c, unsigned k, soak_kind_stats_t *ks)
{
    c->cur = &soak_scenarios[k];
    c->cur_stats = &ks[k];
    soak_model_t before = c->model;
    uint64_t t0 = soak_now_ns();
    soak_log(c, "scenario #%u %s", c->scen_no, c->cur->name);
    int r = c->cur->run(c);
    ks[k].runs++;
    ks[k].secs += (double)(soak_now_ns() - t0) / 1e9;
    ks[k].bytes += c->model.bytes - before.bytes;
    ks[k].good_words += c->model.words - before.words;
    ks[k].bad_bytes += c->model.errors - before.errors;
    soak_log(c, "scenario #%u %s: %llu bytes accepted, %llu words, %llu bad bytes, %.2f s",
             c->scen_no, c->cur->name, (unsigned long long)(c->model.bytes - before.bytes),
             (unsigned long long)(c->model.words - before.words),
             (unsigned long long)(c->model.errors - before.errors),
             (double)(soak_now_ns() - t0) / 1e9);
    if (r == 0) {
        r = check_after(c);
    }
    return r;
}

/* Every kind once in a random order, then kinds at random until the
 * budget is spent (or a failure, or a stop signal). Returns failed. */
static int run_scenarios(soak_ctx_t *c, const unsigned *kinds, unsigned nk,
                         soak_kind_stats_t *ks, double budget_s, int failed)
{
    unsigned order[64];
    for (unsigned i = 0; i < nk; i++) {
        order[i] = kinds[i];
    }
    for (unsigned i = nk; i > 1; i--) {
        unsigned j = soak_rnd_range(&c->rng, 0, i - 1);
        unsigned t = order[i - 1];
        order[i - 1] = order[j];
        order[j] = t;
    }
    uint64_t t_budget = soak_now_ns() + (uint64_t)(budget_s * 1e9);
    if (failed != 0 && c->keep_going && !soak_ins_dead(&c->ins)) {
        failed = 0;
    }
    for (unsigned n = 0; failed == 0 && !tl_stopped(); n++) {
        if (n >= nk && soak_now_ns() >= t_budget) {
            break;
        }
        unsigned k = n < nk ? order[n] : kinds[soak_rnd_range(&c->rng, 0, nk - 1)];
        c->scen_no = n + 1;
        if (run_one(c, k, ks) != 0) {
            failed = -1;
            if (c->keep_going && !soak_ins_dead(&c->ins)) {
                failed = 0;     /* counted in nfail */
            }
        }
        if (!c->verbose && c->scen_no % 10 == 0) {
            say(c, "%u scenarios done", c->scen_no);
        }
    }
    return failed;
}

static void print_summary(const soak_ctx_t *c, const soak_kind_stats_t *ks,
                          const soak_summary_t *sum, uint64_t seed)
{
    double secs = (double)(soak_now_ns() - s_t0) / 1e9;
    printf("soak: seed %llu, %u scenarios in %.1f s (%.1f min), %u check windows (%u retried), "
           "%u enabling attempts (longest %.0f ms)\n", (unsigned long long)seed,
           c->scen_no, secs, secs / 60.0, c->checks, c->check_retries, c->enable_attempts,
           c->enable_ms_max);
    print_table(ks, stdout);
    if (c->att_k > 0 && c->nav_k > 0) {
        printf("periods over all windows: attitude %.4f ms (%llu periods), navigation %.3f ms "
               "(%llu periods); lost in failed transfers: attitude %u, navigation %u; never made "
               "(frames skipped): attitude %u, navigation %u; largest hold-up seen %.1f ms, "
               "soak's own lateness %.1f ms\n",
               c->att_sum_ms / (double)c->att_k, (unsigned long long)c->att_k,
               c->nav_sum_ms / (double)c->nav_k, (unsigned long long)c->nav_k, c->att_gaps,
               c->nav_gaps, c->att_not_made, c->nav_not_made, c->hold_max_ms,
               (double)c->late_max_ns / 1e6);
    }
    if (sum->have_link) {
        printf("ins: state %s, words rx %lu tx %lu, link errors %lu, protocol errors %lu, "
               "NAK rx %lu tx %lu, timeouts %lu, retransmissions %lu, drops %lu, tx overflow %lu\n",
               sum->state, sum->words_rx, sum->words_tx, sum->link_errors, sum->protocol_errors,
               sum->naks_rx, sum->naks_tx, sum->timeouts, sum->retransmissions, sum->drops,
               sum->tx_overflow);
        printf("ins: %llu frames, %llu over 2.56 ms; timer slips %llu, skipped %llu, release "
               "latency max %.0f us; events dropped %lu\n", sum->frames, sum->frames_over,
               sum->slips, sum->skipped, sum->lat_max_us, sum->events_dropped);
        printf("model: %llu bytes accepted by the pty, %llu words, %llu link errors\n",
               (unsigned long long)c->model.bytes, (unsigned long long)c->model.words,
               (unsigned long long)c->model.errors);
    }
    if (c->log != NULL) {
        print_table(ks, c->log);
    }
    if (c->unexplained > 0) {
        printf("note: %u check window(s) failed on timing with no sign of a host hold-up (passed "
               "when repeated; see RETRY ... UNEXPLAINED in the log)\n", c->unexplained);
    }
    if (c->rtr_ignored_rt + c->ack_ignored_rt > 0) {
        printf("the INS ignored a timely answer of ours in the check windows: RTR %u times, ACK "
               "%u times (its SOM again >= 9 ms after our answer)\n", c->rtr_ignored_rt,
               c->ack_ignored_rt);
    }
}

/* The exit status, and the work directory removed after a PASS of soak's
 * own making. */
static int verdict(const soak_ctx_t *c, bool failed, bool interrupted, const opts_t *op)
{
    if (failed || c->failure[0] != '\0') {
        if (c->nfail > 1) {
            printf("FAIL: %u failures (%u of them timing with host signs); the first:\n", c->nfail,
                   c->nfail - c->nfail_hard);
        }
        printf("FAIL: %s\n", c->failure);
        printf("(INS output kept in %s; replay the choices with --seed %llu)\n", c->dir,
               (unsigned long long)op->seed);
        /* 3: the only failure was timing, every window with signs that the
         * host held an end up, and everything else passed */
        return c->nfail_hard == 0 ? 3 : 1;
    }
    if (interrupted) {
        printf("soak: interrupted (counters checked, but the run is not complete)\n");
        return 1;
    }
    printf("PASS\n");
    if (op->workdir == NULL) {
        unlink(c->ins.err_path);
        unlink(c->ins.out_path);
        char dx[600];
        snprintf(dx, sizeof dx, "%.500s/soak.dx", c->dir);
        unlink(dx);
        rmdir(c->dir);
    }
    return 0;
}

int main(int argc, char **argv)
{
    static soak_ctx_t ctx;
    static opts_t opts;
    soak_ctx_t *c = &ctx;
    opts_t *op = &opts;
    op->budget_s = 60.0;
    c->check_s = 4.0;
    c->scen_max_s = 3.0;
    bool on[64];
    int rc = parse_opts(argc, argv, c, op);
    if (rc < 0) {
        rc = prepare(argc, c, op, on);
    }
    if (rc >= 0) {
        return rc;
    }
    tl_catch_stop_signals();
    s_t0 = soak_now_ns();
    unsigned kinds[64], nk = 0;
    for (unsigned i = 0; i < soak_nscenarios; i++) {
        if (on[i]) {
            kinds[nk++] = i;
        }
    }
    say(c, "seed %llu, ins %s, budget %.0f s, check window %.1f s, scenarios up to %.1f s, "
        "%u kinds, work directory %s", (unsigned long long)op->seed, op->ins_bin, op->budget_s,
        c->check_s, c->scen_max_s, nk, c->dir);
    if (c->log != NULL) {
        fprintf(c->log, "# replay: --seed %llu%s%s\n", (unsigned long long)op->seed,
                op->list ? " --scenarios " : "", op->list ? op->list : "");
    }
    static soak_kind_stats_t ks[64];
    int failed = 0;
    if (start_ins(c, op, &failed) != 0) {
        return 1;
    }
    failed = run_scenarios(c, kinds, nk, ks, op->budget_s, failed);
    bool interrupted = tl_stopped();
    soak_summary_t sum;
    int frc = finish(c, &sum);
    print_summary(c, ks, &sum, op->seed);
    if (c->log != NULL) {
        fclose(c->log);
    }
    return verdict(c, failed != 0 || frc != 0, interrupted, op);
}
