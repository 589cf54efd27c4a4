/* run.c - the one start-up, background and shutdown sequence (see run.h). */
#include "run.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "cmd.h"
#include "evt.h"
#include "exec.h"
#include "linkstat.h"
#include "pio.h"
#include "port_clock.h"
#include "port_link.h"
#include "proto.h"
#include "simtime.h"
#include "trace.h"

static con_t s_con;

con_t *run_console(void)
{
    return &s_con;
}

void run_printf(const run_platform_t *pf, const char *fmt, ...)
{
    char line[256];
    va_list ap;
    va_start(ap, fmt);
    (void)vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    pf->print(pf->ctx, line);
}

/* ---- phase 1: initialization ---- */

static void param_error(const run_platform_t *pf, const run_opts_t *o,
                        const param_file_error_t *perr)
{
    const char *file = o->cfg.params_name != NULL ? o->cfg.params_name : "parameters";
    if (perr->line > 0) {
        run_printf(pf, "ins: %s:%d: %s: %s", file, perr->line, perr->name,
                   param_strerror(perr->code));
    } else {
        run_printf(pf, "ins: %s: %s", perr->name, param_strerror(perr->code));
    }
    int id = param_lookup(perr->name);
    if (perr->code == PARAM_E_RANGE && id >= 0) {
        const param_info_t *pi = param_info((param_id_t)id);
        if (perr->beyond) {
            run_printf(pf, " (a number beyond what a double holds, not in [%g, %g])", pi->min,
                       pi->max);
        } else {
            run_printf(pf, " (%.10g not in [%g, %g])", perr->value, pi->min, pi->max);
        }
    }
    pf->print(pf->ctx, "\nins: Invalid Set Parameter Change Request: the simulation does not "
                       "start\n");
}

/* The console: the screen if offered and it opens, else lines. */
static int open_console(const run_platform_t *pf, const run_opts_t *o, bool stopped)
{
    con_cfg_t ccfg = {
        .port = NULL,
        .dx_sink = stopped ? NULL : pf->dx_sink,
        .dataset_name = o->cfg.params_name,
        .link_desc = stopped ? "not opened (simulation stopped)" : port_link_describe(),
        .status_lines = !stopped && o->mode == PORT_TIMER_REAL && !o->quiet,
        .input_waits = pf->input_waits,
    };
    int rc = -ENOTTY;
    if (pf->screen != NULL) {
        ccfg.port = pf->screen;
        rc = con_init(&s_con, &ccfg);
        if (rc != 0) {
            run_printf(pf, "ins: no usable terminal for the screen (%s): line console\n",
                       strerror(-rc));
        }
    }
    if (rc != 0) {
        ccfg.port = pf->lines;
        rc = con_init(&s_con, &ccfg);
        if (rc != 0) {
            run_printf(pf, "ins: console: %s\n", strerror(-rc));
        }
    }
    return rc;
}

/* Initial BIT failed and no --ignore-bit (operator.md 6): no frame runs,
 * the link stays closed; the console shows the failed tests' alerts (ESC
 * shows the next), says why, refuses every command but QUIT. QUIT, the end
 * of the input or a stop request end the program with exit status 4; with
 * nobody there to answer (stopped_waits false) it ends at once. */
int run_bit_stopped(const run_platform_t *pf, const run_opts_t *o, uint16_t bit_word)
{
    if (open_console(pf, o, true) == 0) {
        (void)con_drain(&s_con, port_clock_ns());
        char why[64];
        (void)snprintf(why, sizeof why, "Initial BIT failed (BIT_WORD 0x%04X)", (unsigned)bit_word);
        con_set_stopped(&s_con, why, "Start the program with --ignore-bit to run anyway.");
        bool waits = pf->stopped_waits || s_con.port->screen != NULL;
        if (waits && pf->stopped_note != NULL && s_con.port->screen == NULL) {
            pf->print(pf->ctx, pf->stopped_note);
        }
        bool stop = false;
        while (waits && !stop && !con_quit_requested(&s_con) && !con_input_ended(&s_con)) {
            uint64_t now = port_clock_ns();
            con_poll_input(&s_con, now);
            con_step(&s_con, now);
            stop = pf->wait != NULL && pf->wait(pf->ctx, &s_con, false);
        }
        con_close(&s_con);
    }
    pf->print(pf->ctx, "ins: initial BIT failed; --ignore-bit starts anyway\n");
    if (pf->stats != NULL) {
        pf->stats(pf->ctx, &s_con);
    }
    return RUN_EXIT_BIT;
}

int run_start(const run_platform_t *pf, const run_opts_t *o, uint16_t bit_word)
{
    param_file_error_t perr;
    int rc = ins_init(&o->cfg, bit_word, &perr);
    if (rc == 0) {
        return RUN_GO_ON;
    }
    if (rc == INS_E_BIT) {
        return RUN_STOPPED;
    }
    if (rc == INS_E_PARAM) {
        param_error(pf, o, &perr);
        return RUN_EXIT_PARAMS;
    }
    run_printf(pf, "ins: initialization failed (%d)\n", rc);
    return RUN_EXIT_ERROR;
}

/* ---- phases 3-4: the frames and the background ---- */

/* The frame function: the INS's frame, then a QUIT executed in it stops
 * the timer after this very frame (deterministic in virtual time). */
static void run_frame(void *ctx, uint64_t frame)
{
    ins_frame(ctx, frame);
    if (cmd_quit_requested()) {
        port_timer_stop();
    }
}

/* The trace samples queued by the frame, to the platform. */
static bool trace_rows(const run_platform_t *pf, const run_opts_t *o)
{
    trace_sample_t s;
    char row[640];
    bool did = false;
    while (ins_trace_pop(&s)) {
        int n = trace_format(&s, o->trace_exact ? 1 : 0, row, sizeof row);
        if (n > 0 && pf->trace != NULL) {
            pf->trace(pf->ctx, row, (size_t)n, &s_con);
        }
        did = true;
    }
    return did;
}

/* One background pass. Returns true if it did something. */
static bool bg_pass(const run_platform_t *pf, const run_opts_t *o)
{
    uint64_t now = port_clock_ns();
    bool did = con_drain(&s_con, now) > 0u;
    did = trace_rows(pf, o) || did;
    con_poll_input(&s_con, now);
    con_step(&s_con, now);
    if (pf->step != NULL) {
        did = pf->step(pf->ctx, &s_con) || did;
    }
    return did;
}

/* The frames until the last one; returns the timer's join result. */
static int run_loop(const run_platform_t *pf, const run_opts_t *o, double *wall_s)
{
    port_timer_cfg_t tc = {
        .period_us = EXEC_FRAME_US,
        .mode = o->mode,
        .max_frames = simtime_frames(o->duration_s),
        .max_catchup = o->max_catchup,
        .rt_priority = o->rt_priority,
        .fn = run_frame,
        .ctx = NULL,
    };
    uint64_t t0 = port_clock_ns();
    int rc = port_timer_start(&tc);
    if (rc != 0) {
        return rc;
    }
    while (!port_timer_done()) {
        bool busy = bg_pass(pf, o);
        bool stop = pf->wait != NULL && pf->wait(pf->ctx, &s_con, busy);
        if (stop || con_quit_requested(&s_con)) {
            port_timer_stop();
        }
    }
    rc = port_timer_join();
    const uint64_t wall_ns = port_clock_ns() - t0;
    *wall_s = (double)wall_ns / 1e9;
    return rc;
}

/* The console's last status line. noinline: its buffer must not add to
 * the stack below the drain's deep chains (the board's stack is small). */
__attribute__((noinline)) static void end_line(void)
{
    char line[256];
    con_fmt_status_line(line, sizeof line - 6u, &s_con.snap, con_dx(&s_con));
    size_t n = strlen(line);
    (void)memcpy(line + n, " (end)", 7);
    (void)s_con.port->write_line(line);
}

/* Everything the frames posted, then the final state. */
static void run_end(const run_platform_t *pf, const run_opts_t *o)
{
    while (con_drain(&s_con, port_clock_ns()) > 0u) {
    }
    (void)trace_rows(pf, o);
    ins_snapshot_take(&s_con.snap);     /* no second copy on the stack */
    con_snapshot(&s_con, &s_con.snap);
    if (!s_con.port->screen && !o->quiet && s_con.port->write_line != NULL) {
        end_line();
    }
    con_close(&s_con);
}

/* ---- phase 5: the statistics ---- */

static double per(uint64_t total, uint64_t n, double scale)
{
    return n != 0u ? (double)total / scale / (double)n : 0.0;
}

static void stats_exec(const run_platform_t *pf)
{
    const exec_t *ex = ins_exec();
    double cpu = port_cycles_per_us();
    run_printf(pf, "executive: %.0f frames, frame time mean %.3f us max %.3f us, %.0f frames "
               "over 2.56 ms (max %.0f cycles)\n", (double)ex->frames,
               per(ex->frame_total_cyc, ex->frames, cpu), (double)ex->frame_max_cyc / cpu,
               (double)ex->frame_overruns, (double)ex->frame_max_cyc);
    run_printf(pf, "  %-13s %10s %10s %10s %9s %9s\n", "task", "runs", "mean_us", "max_us",
               "budget_us", "overruns");
    for (uint32_t i = 0; i < ex->nrows; i++) {
        const exec_task_stats_t *t = &ex->task[i];
        run_printf(pf, "  %-13s %10.0f %10.3f %10.3f %9lu %9.0f\n", ex->rows[i].name,
                   (double)t->runs, per(t->total_cyc, t->runs, cpu), (double)t->max_cyc / cpu,
                   (unsigned long)ex->rows[i].budget_us, (double)t->overruns);
    }
    port_timer_stats_t ts;
    port_timer_get_stats(&ts);
    run_printf(pf, "timer: released %.0f, run %.0f, slips %.0f, skipped %.0f, release latency "
               "mean %.1f us max %.1f us\n", (double)ts.released, (double)ts.run,
               (double)ts.slips, (double)ts.skipped, per(ts.lat_sum_ns, ts.run, 1000.0),
               (double)ts.lat_max_ns / 1000.0);
    if (ts.mask_restored != 0u) {
        run_printf(pf, "timer: the frame thread's signal mask was found changed and put back "
                   "%.0f times\n", (double)ts.mask_restored);
    }
}

static void stats_link(const run_platform_t *pf)
{
    const proto_counters_t *pc = proto_counters();
    const pio_counters_t *io = pio_counters();
    run_printf(pf, "link: %s, state %s; bytes rx %lu, words rx %lu tx %lu, link errors %lu, "
               "protocol errors %lu, ", port_link_describe(),
               proto_link_name(proto_link_state()), (unsigned long)io->rx_bytes,
               (unsigned long)io->rx_words, (unsigned long)io->tx_words,
               (unsigned long)io->link_errors, (unsigned long)pc->protocol_errors);
    run_printf(pf, "NAK rx %lu tx %lu, timeouts %lu, retransmissions %lu, drops %lu, tx "
               "overflow %lu\n", (unsigned long)pc->naks_received, (unsigned long)pc->naks_sent,
               (unsigned long)pc->timeouts, (unsigned long)pc->retransmissions,
               (unsigned long)pc->drops, (unsigned long)io->tx_overflow);
    linkstat_t st[LINKSTAT_COUNT];     /* piece by piece: no long line buffer */
    linkstat_list(pc, io, st);
    pf->print(pf->ctx, "link counters:");
    for (int i = 0; i < LINKSTAT_COUNT; i++) {
        run_printf(pf, "%s %s %lu", i > 0 ? "," : "", st[i].name, (unsigned long)st[i].value);
    }
    pf->print(pf->ctx, "\n");
    if (pc->tresp_rtr_n > 0u) {
        run_printf(pf, "link T_RESP (SOM written to the INS giving up, no RTR): %lu expiries, "
                   "min %lu us, mean %.0f us, max %lu us\n", (unsigned long)pc->tresp_rtr_n,
                   (unsigned long)pc->tresp_rtr_min_us,
                   (double)pc->tresp_rtr_sum_us / (double)pc->tresp_rtr_n,
                   (unsigned long)pc->tresp_rtr_max_us);
    }
}

static void stats_console(const run_platform_t *pf)
{
    run_printf(pf, "queues: events dropped %lu, trace dropped %lu\n",
               (unsigned long)evt_dropped(), (unsigned long)ins_trace_dropped());
    const alert_list_t *al = con_alerts(&s_con);
    run_printf(pf, "console: %s; lines submitted %lu, refused %lu; alerts raised %.0f, "
               "dropped (list full) %.0f, pending %lu\n", s_con.port->name,
               (unsigned long)s_con.lines_submitted, (unsigned long)s_con.lines_refused,
               (double)al->raised, (double)al->dropped, (unsigned long)alert_list_pending(al));
    const dx_writer_t *dxw = con_dx(&s_con);
    if (dxw->name[0] != '\0') {
        run_printf(pf, "dx: %s/%s, state %s, %.0f records written, %.0f lost%s%s\n",
                   pf->dx_dir != NULL ? pf->dx_dir : ".", dxw->name, dx_state_name(dxw->state),
                   (double)dxw->records, (double)dxw->lost,
                   dxw->state == DX_STATE_ERROR ? ", error: " : "",
                   dxw->state == DX_STATE_ERROR ? dx_strerror(dxw->err) : "");
    }
    if (cmd_script_done() < cmd_script_lines()) {
        run_printf(pf, "ins: script: %lu of %lu lines not run (after the end of the run)\n",
                   (unsigned long)(cmd_script_lines() - cmd_script_done()),
                   (unsigned long)cmd_script_lines());
    }
}

int run_frames(const run_platform_t *pf, const run_opts_t *o)
{
    int st = pf->open != NULL ? pf->open(pf->ctx) : 0;
    if (st != 0) {
        return st;
    }
    if (open_console(pf, o, false) != 0) {
        if (pf->close != NULL) {
            (void)pf->close(pf->ctx);
        }
        return RUN_EXIT_ERROR;
    }
    double wall_s = 0.0;
    int jrc = run_loop(pf, o, &wall_s);
    run_end(pf, o);
    if (jrc == -EPERM) {
        pf->print(pf->ctx, "ins: warning: SCHED_FIFO refused; ran at normal priority\n");
    } else if (jrc != 0) {
        run_printf(pf, "ins: frame timer failed: %s\n", strerror(-jrc));
        st = RUN_EXIT_ERROR;
    } else { /* otherwise nothing to do */ }
    int cst = pf->close != NULL ? pf->close(pf->ctx) : 0;
    double sim_s = simtime_s(ins_exec()->frames);
    run_printf(pf, "ins: %.3f s simulated in %.3f s wall (x%.0f)\n", sim_s, wall_s,
               wall_s > 0.0 ? sim_s / wall_s : 0.0);
    stats_exec(pf);
    stats_link(pf);
    stats_console(pf);
    if (pf->stats != NULL) {
        pf->stats(pf->ctx, &s_con);
    }
    return st != 0 ? st : cst;
}

int run_ins(const run_platform_t *pf, const run_opts_t *o, uint16_t bit_word)
{
    int st = run_start(pf, o, bit_word);
    if (st == RUN_STOPPED) {
        return run_bit_stopped(pf, o, bit_word);
    }
    return st == RUN_GO_ON ? run_frames(pf, o) : st;
}
