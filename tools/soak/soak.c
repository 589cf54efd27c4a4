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

/* The INS started and its pty link up, the machinery checked before any
 * attack. *failed: that check's result. 0, or 1 (the INS did not start). */
static int start_ins(soak_ctx_t *c, soak_opts_t *op, int *failed)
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
        soak_say(c, "ins pid %d, pty %s", (int)c->ins.pid, c->ins.pty_path);
        if (c->dx_always) {
            soak_ins_console(&c->ins, "DX ON soak.dx");
        }
        *failed = soak_check_after(c);     /* the machinery works before any attack */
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
        r = soak_check_after(c);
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
            soak_say(c, "%u scenarios done", c->scen_no);
        }
    }
    return failed;
}

int main(int argc, char **argv)
{
    static soak_ctx_t ctx;
    static soak_opts_t opts;
    soak_ctx_t *c = &ctx;
    soak_opts_t *op = &opts;
    op->budget_s = 60.0;
    c->check_s = 4.0;
    c->scen_max_s = 3.0;
    bool on[64];
    int rc = soak_parse_opts(argc, argv, c, op);
    if (rc < 0) {
        rc = soak_prepare(argc, c, op, on);
    }
    if (rc >= 0) {
        return rc;
    }
    tl_catch_stop_signals();
    soak_t0_ns = soak_now_ns();
    unsigned kinds[64], nk = 0;
    for (unsigned i = 0; i < soak_nscenarios; i++) {
        if (on[i]) {
            kinds[nk++] = i;
        }
    }
    soak_say(c, "seed %llu, ins %s, budget %.0f s, check window %.1f s, scenarios up to %.1f s, "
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
    int frc = soak_finish(c, &sum);
    soak_print_summary(c, ks, &sum, op->seed);
    if (c->log != NULL) {
        fclose(c->log);
    }
    return soak_verdict(c, failed != 0 || frc != 0, interrupted, op);
}
