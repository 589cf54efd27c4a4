/* test_run.c - the one start-up, background and shutdown sequence (run.h)
 * with a platform made of hooks and a frame timer of this test's own (the
 * test port has none): the timer runs one frame each time the background
 * loop asks whether it is done, so frames and background passes alternate
 * deterministically. Covered:
 *  - a whole run: the platform opened and closed once, the trace rows
 *    (decimal and exact), the platform's step, wait and statistics hooks,
 *    the last status line, the statistics of the executive, the timer, the
 *    link, the queues, the console and the DX file;
 *  - the ways a run ends: its duration, a QUIT (scripted: the lines not
 *    run are reported), a stop request of the platform;
 *  - failures: the platform's open, the screen (the line console instead),
 *    every console, the timer's start, SCHED_FIFO refused, the platform's
 *    close status;
 *  - initialization: a bad parameter file (the file, line, parameter and
 *    range said; exit 3), initial BIT failed (exit 4): the stopped console
 *    ends at once with nobody to answer, else waits for QUIT, the end of
 *    the input or a stop request;
 *  - real time: T_RESP expiries of an EC that never answers, measured (the
 *    statistics line with at least 10.24 ms each). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "con_testkit.h"
#include "echarness.h"
#include "msg.h"
#include "port_link.h"
#include "port_timer.h"
#include "run.h"
#include "test_port.h"

/* ---- the frame timer ---- */
static port_timer_cfg_t s_tc;
static bool s_stopped;
static uint64_t s_first, s_next;
static int s_start_rc, s_join_rc;
#define SAFETY_FRAMES 100000u

int port_timer_start(const port_timer_cfg_t *cfg)
{
    if (s_start_rc != 0) {
        return s_start_rc;
    }
    s_tc = *cfg;
    s_stopped = false;
    s_next = s_first;
    return 0;
}

void port_timer_stop(void)
{
    s_stopped = true;
}

static bool all_run(void)
{
    uint64_t n = s_next - s_first;
    return (s_tc.max_frames != 0 && n >= s_tc.max_frames) || n >= SAFETY_FRAMES;
}

bool port_timer_done(void)
{
    if (!s_stopped && !all_run()) {
        s_tc.fn(s_tc.ctx, s_next++);
    }
    return s_stopped || all_run();
}

int port_timer_join(void)
{
    return s_join_rc;
}

void port_timer_get_stats(port_timer_stats_t *out)
{
    memset(out, 0, sizeof *out);
    out->released = out->run = s_next - s_first;
    out->slips = 1;
    out->skipped = 2;
    out->lat_sum_ns = 3000;
    out->lat_max_ns = 2000;
}

int port_timer_latency_hist(uint64_t *bins, uint32_t nbins)
{
    (void)bins;
    (void)nbins;
    return -ENOTSUP;
}

/* ---- the platform ---- */
static char s_out[1 << 16];
static size_t s_outn;
static int s_opens, s_closes, s_open_rc, s_close_rc, s_steps, s_waits, s_stats, s_traces;
static int s_exact_rows;
static int s_stop_at_wait;          /* the wait hook asks to stop at this call (0: never) */
static long s_wait_ns;              /* and sleeps this long (real time) */
static int s_long_wait_at;          /* ... but 30 ms at this call (0: never) */
static const char *s_script;

static void pf_print(void *ctx, const char *text)
{
    (void)ctx;
    size_t n = strlen(text);
    if (s_outn + n < sizeof s_out) {
        memcpy(s_out + s_outn, text, n + 1);
        s_outn += n;
    }
}

static int pf_open(void *ctx)
{
    (void)ctx;
    s_opens++;
    if (s_open_rc != 0) {
        return s_open_rc;
    }
    CHECK_EQ(port_link_open("loop"), 0);
    if (s_script != NULL) {
        CHECK_EQ(cmd_script_load(s_script, strlen(s_script), NULL), 0);
    }
    return 0;
}

static int pf_close(void *ctx)
{
    (void)ctx;
    s_closes++;
    return s_close_rc;
}

static void pf_trace(void *ctx, const char *row, size_t len, con_t *con)
{
    (void)ctx;
    CHECK(con == run_console());
    CHECK(len == strlen(row) && len > 0 && row[len - 1] == '\n');
    s_traces++;
    /* the exact form: frame, then 16 hex digits */
    const char *c = strchr(row, ',');
    if (c != NULL && strspn(c + 1, "0123456789abcdef") == 16) {
        s_exact_rows++;
    }
}

static int s_quit_at_step;          /* the step posts a console QUIT at this call */
static int s_disk_full_at_step;     /* the step fills the disk and raises an alert */

static bool pf_step(void *ctx, con_t *con)
{
    (void)ctx;
    (void)con;
    s_steps++;
    if (s_quit_at_step != 0 && s_steps == s_quit_at_step) {
        CHECK(evt_simple(EVT_CONSOLE, EVT_CON_QUIT, NULL));
    }
    if (s_disk_full_at_step != 0 && s_steps == s_disk_full_at_step) {
        kit_write_room = 0;
        con_raise(con, ALERT_INVALID_ENTRY, "late", 0);    /* a record to write */
    }
    return (s_steps & 1) != 0;          /* busy every other pass */
}

static bool pf_wait(void *ctx, con_t *con, bool busy)
{
    (void)ctx;
    (void)con;
    (void)busy;
    s_waits++;
    if (s_wait_ns > 0) {
        struct timespec ts = {0, s_waits == s_long_wait_at ? 30000000L : s_wait_ns};
        nanosleep(&ts, NULL);
    }
    return s_stop_at_wait != 0 && s_waits >= s_stop_at_wait;
}

static void pf_stats(void *ctx, con_t *con)
{
    (void)ctx;
    CHECK(con == run_console());
    s_stats++;
    pf_print(NULL, "platform stats\n");
}

static run_platform_t s_pf;
static run_opts_t s_o;

static void fresh(void)
{
    s_outn = 0;
    s_out[0] = '\0';
    s_opens = s_closes = s_open_rc = s_close_rc = 0;
    s_steps = s_waits = s_stats = s_traces = s_exact_rows = 0;
    s_stop_at_wait = 0;
    s_quit_at_step = 0;
    s_disk_full_at_step = 0;
    s_wait_ns = 0;
    s_long_wait_at = 0;
    s_start_rc = s_join_rc = 0;
    s_first = 0;
    s_script = NULL;
    kit_reset_term();
    kit_reset_sink();
    memset(&s_pf, 0, sizeof s_pf);
    s_pf.print = pf_print;
    s_pf.lines = &kit_lines_port;
    s_pf.dx_sink = &kit_sink;
    s_pf.dx_dir = "/tmp/dx";
    s_pf.open = pf_open;
    s_pf.close = pf_close;
    s_pf.trace = pf_trace;
    s_pf.step = pf_step;
    s_pf.wait = pf_wait;
    s_pf.stats = pf_stats;
    memset(&s_o, 0, sizeof s_o);
    s_o.cfg.sea_state = 3;
    s_o.cfg.gmt0_ms = 12u * 3600000u;
    s_o.mode = PORT_TIMER_VIRTUAL;
}

static bool out_has(const char *piece)
{
    if (strstr(s_out, piece) != NULL) {
        return true;
    }
    fprintf(stderr, "not in the output: \"%s\"\n--- output:\n%s---\n", piece, s_out);
    return false;
}

static int kit_open_fail_tty(void)
{
    return -ENOTTY;
}

/* ---- whole runs ---- */

static void test_whole_run(void)
{
    fresh();
    s_o.duration_s = 0.1;               /* 39 frames */
    s_o.cfg.trace_every = 10;
    s_o.cfg.params_name = "trial.params";
    s_script = "@0.02 DX ON run.csv\n";
    CHECK_EQ(run_ins(&s_pf, &s_o, MSG_BW_IBIT_RUN), RUN_EXIT_OK);
    CHECK_EQ(s_opens, 1);
    CHECK_EQ(s_closes, 1);
    CHECK_EQ(s_stats, 1);
    CHECK_EQ(s_traces, 4);              /* frames 0, 10, 20, 30 */
    CHECK_EQ(s_exact_rows, 0);
    CHECK(s_steps >= 38 && s_waits == s_steps);   /* a pass between frames */
    CHECK_EQ(ins_exec()->frames, 39u);
    CHECK(out_has("ins: 0.100 s simulated in "));
    CHECK(out_has("executive: 39 frames, frame time mean "));
    CHECK(out_has("  link_timers "));
    CHECK(out_has("  snapshot "));
    CHECK(out_has("timer: released 39, run 39, slips 1, skipped 2, release latency mean 0.1 us "
                  "max 2.0 us\n"));
    CHECK(out_has("link: loop, state DOWN; bytes rx 0, words rx 0 tx 0, link errors 0, "
                  "protocol errors 0, NAK rx 0 tx 0, timeouts 0, retransmissions 0, drops 0, "
                  "tx overflow 0\n"));
    CHECK(out_has("link counters: "));
    CHECK(strstr(s_out, "link T_RESP") == NULL);
    CHECK(out_has("queues: events dropped 0, trace dropped 0\n"));
    CHECK(out_has("console: kit-lines; lines submitted 0, refused 0; alerts raised "));
    CHECK(out_has("dx: /tmp/dx/run.csv, state OFF, "));
    CHECK(out_has(" records written, 0 lost\n"));
    CHECK(strstr(s_out, "ins: script:") == NULL);
    CHECK(out_has("platform stats\n"));
    /* the DX file under the parameter file's name; the last status line */
    CHECK(strstr(kit_file, ",DATASET,trial.params,") != NULL);
    CHECK(kit_find_line(" t=0.10 ", " (end)") >= 0);
}

static void test_quit_ends_run(void)
{
    fresh();
    s_o.quiet = true;
    s_o.cfg.trace_every = 1;
    s_o.trace_exact = true;
    s_script = "@0.01 QUIT\n@1 SHOW ALL\n@2 SHOW ALL\n";
    s_pf.dx_dir = NULL;
    CHECK_EQ(run_ins(&s_pf, &s_o, MSG_BW_IBIT_RUN), RUN_EXIT_OK);
    CHECK_EQ(ins_exec()->frames, 5u);   /* QUIT at 0.01 s: frame 4, the last */
    CHECK_EQ(s_traces, 5);
    CHECK_EQ(s_exact_rows, 5);
    CHECK(out_has("ins: script: 2 of 3 lines not run (after the end of the run)\n"));
    CHECK(strstr(s_out, "dx: ") == NULL);        /* no DX file this run */
    CHECK(kit_find_line(" (end)", NULL) < 0);    /* quiet: no last status line */
}

static void test_stop_request(void)
{
    fresh();
    s_stop_at_wait = 3;
    s_pf.step = NULL;
    s_pf.trace = NULL;
    s_o.cfg.trace_every = 1;
    s_script = "@0 DX ON x.csv\n";
    s_pf.dx_dir = NULL;
    CHECK_EQ(run_ins(&s_pf, &s_o, MSG_BW_IBIT_RUN), RUN_EXIT_OK);
    CHECK_EQ(ins_exec()->frames, 3u);   /* a frame before each of the 3 waits */
    CHECK_EQ(s_traces, 0);              /* rows formatted, no hook to take them */
    CHECK(out_has("dx: ./x.csv, state OFF"));
}

static void test_run_failures(void)
{
    /* the platform's open */
    fresh();
    s_open_rc = 6;
    CHECK_EQ(run_ins(&s_pf, &s_o, MSG_BW_IBIT_RUN), 6);
    CHECK_EQ(s_closes, 0);
    CHECK_EQ(s_outn, 0u);

    /* a screen that does not open: the line console */
    fresh();
    static const port_con_t k_tty_screen = {.name = "tty-screen", .screen = &kit_screen_buf,
                                            .open = kit_open_fail_tty};
    s_pf.screen = &k_tty_screen;
    s_o.duration_s = 0.01;
    CHECK_EQ(run_ins(&s_pf, &s_o, MSG_BW_IBIT_RUN), RUN_EXIT_OK);
    CHECK(out_has("ins: no usable terminal for the screen (Inappropriate ioctl for device): "
                  "line console\n"));
    CHECK(out_has("console: kit-lines;"));

    /* no console at all: exit 1, the platform closed */
    fresh();
    static const port_con_t k_tty_lines = {.name = "tty-lines", .open = kit_open_fail_tty};
    s_pf.screen = &k_tty_screen;
    s_pf.lines = &k_tty_lines;
    CHECK_EQ(run_ins(&s_pf, &s_o, MSG_BW_IBIT_RUN), RUN_EXIT_ERROR);
    CHECK(out_has("ins: console: Inappropriate ioctl for device\n"));
    CHECK_EQ(s_closes, 1);
    CHECK_EQ(s_stats, 0);
    fresh();
    s_pf.lines = &k_tty_lines;
    s_pf.close = NULL;
    CHECK_EQ(run_ins(&s_pf, &s_o, MSG_BW_IBIT_RUN), RUN_EXIT_ERROR);

    /* the timer does not start */
    fresh();
    s_start_rc = -EAGAIN;
    CHECK_EQ(run_ins(&s_pf, &s_o, MSG_BW_IBIT_RUN), RUN_EXIT_ERROR);
    CHECK(out_has("ins: frame timer failed: Resource temporarily unavailable\n"));
    CHECK_EQ(s_closes, 1);

    /* SCHED_FIFO refused: a warning, the run is good */
    fresh();
    s_o.duration_s = 0.01;
    s_join_rc = -EPERM;
    CHECK_EQ(run_ins(&s_pf, &s_o, MSG_BW_IBIT_RUN), RUN_EXIT_OK);
    CHECK(out_has("ins: warning: SCHED_FIFO refused; ran at normal priority\n"));

    /* the platform's close reports a status: the run's */
    fresh();
    s_o.duration_s = 0.01;
    s_close_rc = 5;
    s_pf.open = NULL;
    s_pf.stats = NULL;
    CHECK_EQ(run_ins(&s_pf, &s_o, MSG_BW_IBIT_RUN), 5);
}

/* the screen console, a lines console without write_line, no wait or close
 * hook, a console QUIT, a DX file that failed, real time quiet */
static void test_run_variants(void)
{
    fresh();
    s_pf.screen = &kit_screen_port;
    s_pf.wait = NULL;
    s_pf.close = NULL;
    s_quit_at_step = 5;
    CHECK_EQ(run_ins(&s_pf, &s_o, MSG_BW_IBIT_RUN), RUN_EXIT_OK);
    CHECK_EQ(ins_exec()->frames, 6u);   /* the QUIT of pass 5 stops after frame 5 */
    CHECK(out_has("console: kit-screen;"));
    CHECK(kit_draws >= 1);
    CHECK_EQ(kit_nlines, 0);

    /* the last write of the DX file fails as the run ends: said in the
     * statistics */
    fresh();
    s_script = "@0 DX ON y.csv\n";
    s_disk_full_at_step = 5;
    s_stop_at_wait = 5;
    CHECK_EQ(run_ins(&s_pf, &s_o, MSG_BW_IBIT_RUN), RUN_EXIT_OK);
    CHECK(out_has("dx: /tmp/dx/y.csv, state ERROR, "));
    CHECK(out_has(" lost, error: No space left on device\n"));

    fresh();
    static const port_con_t k_mute = {.name = "mute"};
    s_pf.lines = &k_mute;
    s_o.duration_s = 0.01;
    s_o.mode = PORT_TIMER_REAL;
    s_o.quiet = true;
    CHECK_EQ(run_ins(&s_pf, &s_o, MSG_BW_IBIT_RUN), RUN_EXIT_OK);
    CHECK(!run_console()->cfg.status_lines);
    CHECK(out_has("console: mute;"));
    fresh();
    s_pf.lines = &k_mute;
    s_o.duration_s = 0.01;
    s_o.mode = PORT_TIMER_REAL;
    CHECK_EQ(run_ins(&s_pf, &s_o, MSG_BW_IBIT_RUN), RUN_EXIT_OK);
    CHECK(run_console()->cfg.status_lines);
}

/* ---- initialization ---- */

static void run_params(const char *text, const char *name, int sea_state, const char *want1,
                       const char *want2)
{
    fresh();
    s_o.cfg.params_text = text;
    s_o.cfg.params_len = text != NULL ? strlen(text) : 0;
    s_o.cfg.params_name = name;
    s_o.cfg.sea_state = sea_state;
    CHECK_EQ(run_ins(&s_pf, &s_o, MSG_BW_IBIT_RUN), RUN_EXIT_PARAMS);
    CHECK(out_has(want1));
    CHECK(want2 == NULL || out_has(want2));
    CHECK(out_has("\nins: Invalid Set Parameter Change Request: the simulation does not start\n"));
    CHECK_EQ(s_opens, 0);               /* nothing opened */
}

static void test_params(void)
{
    char want[200];
    snprintf(want, sizeof want, "ins: bad.params:2: ROLL_AMP: %s (99 not in [0, 28.6])",
             param_strerror(PARAM_E_RANGE));
    run_params("# x\nROLL_AMP = 99\n", "bad.params", 3, want, NULL);
    snprintf(want, sizeof want, "ins: parameters:1: ROLL_AMP: %s (a number beyond what a "
             "double holds, not in [0, 28.6])", param_strerror(PARAM_E_RANGE));
    run_params("ROLL_AMP = 1e999\n", NULL, 3, want, NULL);
    snprintf(want, sizeof want, "ins: p:1: NO_SUCH: %s\n", param_strerror(PARAM_E_NAME));
    run_params("NO_SUCH = 1\n", "p", 3, want, NULL);
    /* no file, a sea state out of range: no line to name */
    snprintf(want, sizeof want, "ins: SEA_STATE: %s\n", param_strerror(PARAM_E_SEA));
    run_params(NULL, NULL, 9, want, NULL);
}

static void test_bit_failed(void)
{
    const uint16_t bw = MSG_BW_IBIT_RUN | MSG_BW_REGISTER;
    /* nobody to answer: the alerts shown, the end at once */
    fresh();
    CHECK_EQ(run_ins(&s_pf, &s_o, bw), RUN_EXIT_BIT);
    CHECK(kit_find_line("SIMULATION STOPPED: Initial BIT failed (BIT_WORD 0x8001). ", NULL) >= 0);
    CHECK(kit_find_line("ALERT ", NULL) >= 0);
    CHECK(out_has("ins: initial BIT failed; --ignore-bit starts anyway\n"));
    CHECK_EQ(s_opens, 0);
    CHECK_EQ(s_stats, 1);
    CHECK_EQ(s_waits, 0);

    /* somebody there (lines): refused lines, then QUIT; the note said once */
    fresh();
    s_pf.stopped_waits = true;
    s_pf.stopped_note = "ins: waiting for QUIT\n";
    kit_type("SHOW ALL\nquit\n");
    CHECK_EQ(run_ins(&s_pf, &s_o, bw), RUN_EXIT_BIT);
    CHECK(out_has("ins: waiting for QUIT\n"));
    CHECK(strstr(strstr(s_out, "waiting for QUIT") + 1, "waiting for QUIT") == NULL);
    CHECK(kit_find_line("refused: the simulation is stopped", NULL) >= 0);
    CHECK(s_waits >= 1);

    /* the end of the input ends it too */
    fresh();
    s_pf.stopped_waits = true;
    kit_type("SHOW ALL\n");
    kit_key(CON_KEY_EOF);
    CHECK_EQ(run_ins(&s_pf, &s_o, bw), RUN_EXIT_BIT);
    CHECK(s_waits >= 1);

    /* a screen always waits (without a note); a stop request ends it */
    fresh();
    s_pf.screen = &kit_screen_port;
    s_pf.stopped_note = "ins: waiting for QUIT\n";
    s_stop_at_wait = 2;
    CHECK_EQ(run_ins(&s_pf, &s_o, bw), RUN_EXIT_BIT);
    CHECK_EQ(s_waits, 2);
    CHECK(strstr(s_out, "waiting for QUIT") == NULL);
    CHECK(kit_draws >= 1);

    /* waiting without a wait hook: until QUIT */
    fresh();
    s_pf.stopped_waits = true;
    s_pf.wait = NULL;
    s_pf.stats = NULL;
    kit_type("QUIT\n");
    CHECK_EQ(run_ins(&s_pf, &s_o, bw), RUN_EXIT_BIT);

    /* no console: only the message */
    fresh();
    static const port_con_t k_tty_lines = {.name = "tty-lines", .open = kit_open_fail_tty};
    s_pf.lines = &k_tty_lines;
    CHECK_EQ(run_ins(&s_pf, &s_o, bw), RUN_EXIT_BIT);
    CHECK(out_has("ins: console: Inappropriate ioctl for device\n"
                  "ins: initial BIT failed; --ignore-bit starts anyway\n"));

    /* --ignore-bit: the run goes on */
    fresh();
    s_o.cfg.ignore_bit = true;
    CHECK_EQ(run_start(&s_pf, &s_o, bw), -1);
}

/* ---- real time: an EC that never answers ---- */

static void test_real_time_tresp(void)
{
    fresh();
    s_o.mode = PORT_TIMER_REAL;
    s_o.cfg.real_time = true;
    s_o.duration_s = 0.2;               /* 78 frames */
    s_wait_ns = 1000000;                /* 1 ms of real time per pass, */
    s_long_wait_at = 2;                 /* the first expiry waited for longer */
    CHECK_EQ(run_start(&s_pf, &s_o, MSG_BW_IBIT_RUN), -1);
    CHECK_EQ(port_link_open("loop"), 0);
    ENABLE(MSG_SEL_ATTITUDE);           /* the harness runs the first frames itself */
    s_first = h_now() + 1;
    s_pf.open = NULL;
    CHECK_EQ(run_frames(&s_pf, &s_o), RUN_EXIT_OK);
    /* the EC never answers: timeouts, retransmissions, then the link falls */
    CHECK(out_has("link: loop, state DOWN;"));
    const char *t = strstr(s_out, "link T_RESP (SOM written to the INS giving up, no RTR): ");
    CHECK(t != NULL);
    if (t != NULL) {
        unsigned long n = 0, mn = 0, mx = 0;
        double mean = 0;
        int k = sscanf(t, "link T_RESP (SOM written to the INS giving up, no RTR): %lu expiries, "
                          "min %lu us, mean %lf us, max %lu us", &n, &mn, &mean, &mx);
        CHECK_EQ(k, 4);
        CHECK(n >= 1);
        CHECK(mn >= 10240u && mean >= (double)mn && (double)mx >= mean);
        CHECK(mx >= 30000u);            /* the long one */
    }
    /* the status lines of real time (not quiet) */
    CHECK(kit_find_line(" link ENABLED dx OFF status 0x", NULL) >= 0);
}

int main(void)
{
    test_whole_run();
    test_quit_ends_run();
    test_stop_request();
    test_run_failures();
    test_run_variants();
    test_params();
    test_bit_failed();
    test_real_time_tresp();
    return tcheck_done();
}
