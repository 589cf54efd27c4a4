/* soak_check.c - the well-behaved EC's check after every scenario: the
 * INS alive and silent on stderr, the link enabled, the periods of a check
 * window and their time tags (docs/reliability.md), retried when the host
 * held an end up (soak.h). */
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
int soak_check_after(soak_ctx_t *c)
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
