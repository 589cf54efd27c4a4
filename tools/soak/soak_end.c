/* soak_end.c - the end of a soak run: ATTN4 and SIGTERM to the INS, its
 * exact counters checked, the per-scenario table, the summary and the exit
 * status (soak.h). */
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

/* ---- the end: ATTN4, SIGTERM, the exit summary ---- */

int soak_finish(soak_ctx_t *c, soak_summary_t *sum)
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
                soak_say(c, "note: %zu bytes of ours never left (not counted)", ec->outq.len);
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
            soak_say(c, "the INS exited %.3f s after SIGTERM", took);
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
    soak_say(c, "counters: INS words rx %lu, link errors %lu; model %llu bytes -> %llu words "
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
        soak_say(c, "counters exact: link errors = bad bytes sent (%u), words rx = good words sent (%u)",
            want_le, want_w);
    }
    return rc;
}

void soak_print_table(const soak_kind_stats_t *ks, FILE *f)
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

void soak_print_summary(const soak_ctx_t *c, const soak_kind_stats_t *ks,
                          const soak_summary_t *sum, uint64_t seed)
{
    double secs = (double)(soak_now_ns() - soak_t0_ns) / 1e9;
    printf("soak: seed %llu, %u scenarios in %.1f s (%.1f min), %u check windows (%u retried), "
           "%u enabling attempts (longest %.0f ms)\n", (unsigned long long)seed,
           c->scen_no, secs, secs / 60.0, c->checks, c->check_retries, c->enable_attempts,
           c->enable_ms_max);
    soak_print_table(ks, stdout);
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
        soak_print_table(ks, c->log);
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
int soak_verdict(const soak_ctx_t *c, bool failed, bool interrupted, const soak_opts_t *op)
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
