/* main_board.c - the ins firmware on the mps2-an385: options from the
 * semihosting command line, initial BIT, start-up, the background loop
 * and the executive's statistics at the end. Frames run in the SysTick
 * handler (timer_board.c); this loop is the background and sleeps (WFI)
 * when it has nothing to do.
 *
 * The operator console is the host's (src/con.c) on UART0 in line mode
 * (console_board.c): alerts, replies, notices, the status line once a
 * second and DX are produced by the same code as the host's headless
 * console. DX files go to the host by semihosting (dx_board.c).
 *
 * Options (QEMU: -append "..."): the host program's, where they make sense:
 *   --sea-state N  --params FILE (a host file, by semihosting)
 *   --gmt HH:MM:SS (default 00:00:00: the board has no clock)
 *   --duration SECONDS (default: until QUIT)  --ignore-bit  --quiet
 *   --dx-dir DIR (host directory of DX files; default QEMU's working one)
 *   --trace-every FRAMES: trace rows on the console, "TRACE " + the row
 *   --trace-exact: those rows in trace.h's exact format
 *   --fault-test: tests only - read unmapped memory after start-up, to
 *   exercise the HardFault report and exit (startup_board.c)
 * An initial BIT failure without --ignore-bit stops the simulation before
 * it starts; the console stays (alerts, ESC) until QUIT (operator.md 6).
 * Exit status (semihosting): 0 ok, 1 error, 2 usage, 3 bad parameter
 * file, 4 initial BIT failed, 5 fault (startup_board.c). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "alert.h"
#include "bit.h"
#include "board.h"
#include "cmd.h"
#include "con.h"
#include "evt.h"
#include "exec.h"
#include "ins.h"
#include "pio.h"
#include "port_clock.h"
#include "port_console.h"
#include "port_link.h"
#include "port_timer.h"
#include "simtime.h"

#define EXIT_USAGE 2
#define EXIT_PARAMS 3
#define EXIT_BIT 4
#define MAX_PARAM_FILE 2048u
#define CMDLINE_MAX 512u

typedef struct {
    int sea_state;
    const char *params;
    uint32_t gmt0_ms;
    double duration_s;
    uint32_t trace_every;
    int trace_exact;
    int ignore_bit;
    int quiet;
    int fault_test;
} opts_t;

#define PARAMS_PATH_MAX 128u
/* the one option string the run keeps (the console's dataset name); the
 * command line itself is on start_bit()'s stack */
static char s_params_path[PARAMS_PATH_MAX];
static size_t s_stack_startup;  /* deepest stack use before the frames started */
static con_t s_con;

static void usage(void)
{
    board_con_puts(
        "usage (QEMU -append): [--sea-state N] [--params FILE] [--gmt HH:MM:SS]\n"
        "  [--duration SECONDS] [--trace-every FRAMES] [--trace-exact]\n"
        "  [--ignore-bit] [--quiet] [--dx-dir DIR] [--fault-test]\n");
}

/* Split the command line in place; the first word is the image's name
 * when it is not an option. */
static int split(char *s, char **argv, int max)
{
    int n = 0;
    for (char *p = s; *p != '\0' && n < max;) {
        while (*p == ' ' || *p == '\t') {
            *p++ = '\0';
        }
        if (*p == '\0') {
            break;
        }
        argv[n++] = p;
        while (*p != '\0' && *p != ' ' && *p != '\t') {
            p++;
        }
    }
    return n;
}

static int parse_opts(opts_t *o)
{
    memset(o, 0, sizeof *o);
    o->sea_state = PARAM_SEA_STATE_DEFAULT;
    char cmdline[CMDLINE_MAX];
    if (board_cmdline(cmdline, sizeof cmdline) != 0) {
        return 0;    /* no command line: the defaults */
    }
    char *argv[32];
    int argc = split(cmdline, argv, 32);
    int i = argc > 0 && strncmp(argv[0], "--", 2) != 0 ? 1 : 0;
    for (; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        char *end = NULL;
        if (strcmp(a, "--ignore-bit") == 0) {
            o->ignore_bit = 1;
            continue;
        }
        if (strcmp(a, "--quiet") == 0) {
            o->quiet = 1;
            continue;
        }
        if (strcmp(a, "--trace-exact") == 0) {
            o->trace_exact = 1;
            continue;
        }
        if (strcmp(a, "--fault-test") == 0) {
            o->fault_test = 1;
            continue;
        }
        if (strcmp(a, "--help") == 0) {
            usage();
            board_exit(0);
        }
        if (v == NULL) {
            board_con_printf("ins: %s: missing value\n", a);
            return -1;
        }
        i++;
        if (strcmp(a, "--sea-state") == 0) {
            long n = strtol(v, &end, 10);
            if (*end != '\0' || n < 1 || n > 7) {
                board_con_puts("ins: --sea-state must be 1 to 7\n");
                return -1;
            }
            o->sea_state = (int)n;
        } else if (strcmp(a, "--params") == 0) {
            if (strlen(v) >= sizeof s_params_path) {
                board_con_puts("ins: --params: at most 127 characters\n");
                return -1;
            }
            strcpy(s_params_path, v);
            o->params = s_params_path;
        } else if (strcmp(a, "--gmt") == 0) {
            if (simtime_parse_gmt(v, &o->gmt0_ms) != 0) {
                board_con_puts("ins: --gmt wants HH:MM:SS\n");
                return -1;
            }
        } else if (strcmp(a, "--duration") == 0) {
            o->duration_s = strtod(v, &end);
            if (*end != '\0' || !(o->duration_s > 0.0) || o->duration_s > 1e9) {
                board_con_puts("ins: --duration must be a positive number of seconds\n");
                return -1;
            }
        } else if (strcmp(a, "--dx-dir") == 0) {
            if (board_dx_set_dir(v) != 0) {
                board_con_puts("ins: --dx-dir: at most 95 characters\n");
                return -1;
            }
        } else if (strcmp(a, "--trace-every") == 0) {
            long n = strtol(v, &end, 10);
            if (*end != '\0' || n < 1 || n > 100000000) {
                board_con_puts("ins: --trace-every must be a positive number of frames\n");
                return -1;
            }
            o->trace_every = (uint32_t)n;
        } else {
            board_con_printf("ins: unknown option '%s'\n", a);
            return -1;
        }
    }
    return 0;
}

/* ---- background ---- */

/* The frame function: the INS's frame; a QUIT executed in it stops the
 * timer after this very frame (as on the host). */
static void board_frame(void *ctx, uint64_t frame)
{
    ins_frame(ctx, frame);
    if (cmd_quit_requested()) {
        port_timer_stop();
    }
}

/* Trace rows to the console ("TRACE " + the row). Returns how many. */
static uint32_t trace_out(int exact)
{
    trace_sample_t s;
    char line[600];
    uint32_t n = 0;
    while (ins_trace_pop(&s)) {
        int k = trace_format(&s, exact, line, sizeof line);
        if (k > 0) {
            board_con_write("TRACE ", 6);
            board_con_write(line, (size_t)k);
        }
        n++;
    }
    return n;
}

/* One pass of the background; false when there was nothing to do (the
 * caller may sleep until the next interrupt: a frame or a typed key). */
static bool bg_step(int trace_exact)
{
    uint64_t now = port_clock_ns();
    bool did = con_drain(&s_con, now) > 0;
    did |= trace_out(trace_exact) > 0;
    did |= board_console_rx_pending();
    con_poll_input(&s_con, now);
    con_step(&s_con, now);
    return did;
}

/* The deepest stack use (the stack is painted at reset and again when the
 * frames start: start-up and run apart) and the heap's. */
static void print_memory(void)
{
    size_t run = board_stack_used();
    size_t all = s_stack_startup > run ? s_stack_startup : run;
    if (s_stack_startup == 0) {
        board_con_printf("board: stack used %lu of %lu bytes (no run), heap used %lu of %lu "
                         "bytes\n", (unsigned long)run, (unsigned long)board_stack_size(),
                         (unsigned long)board_heap_used(), (unsigned long)board_heap_size());
        return;
    }
    board_con_printf("board: stack used %lu of %lu bytes (start-up %lu, run %lu), heap used "
                     "%lu of %lu bytes\n", (unsigned long)all, (unsigned long)board_stack_size(),
                     (unsigned long)s_stack_startup, (unsigned long)run,
                     (unsigned long)board_heap_used(), (unsigned long)board_heap_size());
}

/* Initial BIT failed and no --ignore-bit (operator.md 6): no frame runs,
 * the link stays closed; the console shows the failed tests' alerts (ESC
 * shows the next), refuses every command but QUIT, and QUIT ends the
 * program with exit status 4. A UART has no end of input: the console
 * waits for the operator. */
__attribute__((noinline)) static int bit_stopped(uint16_t bit_word)
{
    con_drain(&s_con, port_clock_ns());
    char why[64];
    snprintf(why, sizeof why, "Initial BIT failed (BIT_WORD 0x%04X)", (unsigned)bit_word);
    con_set_stopped(&s_con, why, "Start the program with --ignore-bit to run anyway.");
    while (!con_quit_requested(&s_con)) {
        bool had = board_console_rx_pending();
        uint64_t now = port_clock_ns();
        con_poll_input(&s_con, now);
        con_step(&s_con, now);
        if (!had) {
            board_wait_for_interrupt();
        }
    }
    con_close(&s_con);
    board_con_puts("ins: initial BIT failed; --ignore-bit starts anyway\n");
    print_memory();
    return EXIT_BIT;
}

static void print_bit_report(const bit_report_t *r)
{
    if (r->bit_word & MSG_BW_REGISTER) {
        board_con_printf("bit: register test: %u-bit walk, bit %u: wrote 0x%08lx%08lx read "
                         "0x%08lx%08lx\n",
                         r->reg_width, r->reg_index, (unsigned long)(r->reg_expected >> 32),
                         (unsigned long)r->reg_expected, (unsigned long)(r->reg_read >> 32),
                         (unsigned long)r->reg_read);
    }
    if (r->bit_word & MSG_BW_ADDRESS) {
        board_con_printf("bit: address test: %lu mismatches, first in %s at 0x%08lx: wrote "
                         "0x%08lx read 0x%08lx\n",
                         (unsigned long)r->mem_failures,
                         bit_region_name((bit_region_t)r->mem_region),
                         (unsigned long)r->mem_addr, (unsigned long)r->mem_expected,
                         (unsigned long)r->mem_read);
    }
    if (r->bit_word & MSG_BW_ARITHMETIC) {
        const char *what = r->arith_which == 0 ? "sin(30 deg)"
                           : r->arith_which == 1 ? "cos(60 deg)" : "sqrt(0.25)";
        double v = r->arith_value;
        if ((v > 1e-5 && v < 1e10) || (v < -1e-5 && v > -1e10)) {
            board_con_printf("bit: arithmetic test: %s gave %.17g, not 0.5\n", what, v);
        } else {
            /* a broken result may be any double: newlib's conversion of
             * huge or tiny ones takes more heap than the firmware has */
            uint64_t b;
            memcpy(&b, &v, sizeof b);
            board_con_printf("bit: arithmetic test: %s gave IEEE-754 0x%08lx%08lx, not 0.5\n",
                             what, (unsigned long)(b >> 32), (unsigned long)b);
        }
    }
    if (r->bit_word & MSG_BW_CHECKSUM) {
        board_con_printf("bit: checksum test: %s (stored 0x%08lx, computed 0x%08lx)\n",
                         bit_crc_strerror(r->crc_status), (unsigned long)r->crc_stored,
                         (unsigned long)r->crc_computed);
    }
    board_con_printf("bit: %lu words marched, %lu bytes checksummed, BIT_WORD 0x%04x\n",
                     (unsigned long)r->mem_words, (unsigned long)r->crc_bytes, r->bit_word);
}

__attribute__((noinline)) static void print_stats(void)
{
    const exec_t *ex = ins_exec();
    double cpu = port_cycles_per_us();
    port_timer_stats_t ts;
    port_timer_get_stats(&ts);
    board_con_printf("executive: %lu frames, frame time mean %.3f us max %.3f us "
                     "(%lu cycles), %lu frames over 2.56 ms\n",
                     (unsigned long)ex->frames,
                     ex->frames ? (double)ex->frame_total_cyc / cpu / (double)ex->frames : 0.0,
                     (double)ex->frame_max_cyc / cpu, (unsigned long)ex->frame_max_cyc,
                     (unsigned long)ex->frame_overruns);
    board_con_printf("  %-13s %10s %10s %10s %9s %9s\n", "task", "runs", "mean_us", "max_us",
                     "budget_us", "overruns");
    for (uint32_t i = 0; i < ex->nrows; i++) {
        const exec_task_stats_t *t = &ex->task[i];
        board_con_printf("  %-13s %10lu %10.3f %10.3f %9lu %9lu\n", ex->rows[i].name,
                         (unsigned long)t->runs,
                         t->runs ? (double)t->total_cyc / cpu / (double)t->runs : 0.0,
                         (double)t->max_cyc / cpu, (unsigned long)ex->rows[i].budget_us,
                         (unsigned long)t->overruns);
    }
    board_con_printf("timer: released %lu, run %lu, slips %lu, "
                     "release latency mean %.1f us max %.1f us\n",
                     (unsigned long)ts.released, (unsigned long)ts.run, (unsigned long)ts.slips,
                     ts.run ? (double)ts.lat_sum_ns / 1000.0 / (double)ts.run : 0.0,
                     (double)ts.lat_max_ns / 1000.0);
    const proto_counters_t *pc = proto_counters();
    const pio_counters_t *io = pio_counters();
    board_con_printf("link: %s, state %s; words rx %lu tx %lu, link errors %lu, "
                     "protocol errors %lu, NAK rx %lu tx %lu, timeouts %lu, "
                     "retransmissions %lu, drops %lu, tx overflow %lu\n",
                     port_link_describe(), proto_link_name(proto_link_state()),
                     (unsigned long)io->rx_words, (unsigned long)io->tx_words,
                     (unsigned long)io->link_errors, (unsigned long)pc->protocol_errors,
                     (unsigned long)pc->naks_received, (unsigned long)pc->naks_sent,
                     (unsigned long)pc->timeouts, (unsigned long)pc->retransmissions,
                     (unsigned long)pc->drops, (unsigned long)io->tx_overflow);
    board_con_printf("queues: events dropped %lu, trace dropped %lu, console input dropped "
                     "%lu\n",
                     (unsigned long)evt_dropped(), (unsigned long)ins_trace_dropped(),
                     (unsigned long)board_console_rx_dropped());
    const alert_list_t *al = con_alerts(&s_con);
    board_con_printf("console: %s; lines submitted %lu, refused %lu; alerts raised %lu, "
                     "dropped (list full) %lu, pending %lu\n",
                     s_con.port->name, (unsigned long)s_con.lines_submitted,
                     (unsigned long)s_con.lines_refused, (unsigned long)al->raised,
                     (unsigned long)al->dropped, (unsigned long)alert_list_pending(al));
    const dx_writer_t *dxw = con_dx(&s_con);
    if (dxw->name[0] != '\0') {
        board_con_printf("dx: %s/%s, state %s, %lu records written, %lu lost%s%s\n",
                         board_dx_dir(), dxw->name, dx_state_name(dxw->state),
                         (unsigned long)dxw->records, (unsigned long)dxw->lost,
                         dxw->state == DX_STATE_ERROR ? ", error: " : "",
                         dxw->state == DX_STATE_ERROR ? strerror(-dxw->err) : "");
    }
    print_memory();
}

/* The final state's status line. noinline: its buffer must not add to
 * main's frame, which is on the stack for the whole run. */
__attribute__((noinline)) static void print_end_line(void)
{
    ins_snapshot_t *fin = &s_con.snap;    /* no second copy on the stack */
    ins_snapshot_take(fin);
    char line[256];
    con_fmt_status_line(line, sizeof line, fin, con_dx(&s_con));
    board_con_printf("%s (end)\n", line);
}

/* The parameter file, read onto the stack of start_ins(): it is needed only
 * while ins_init parses it, and the stack is deepest later, in the run
 * (tests/board/stack_usage.py), so the buffer costs no RAM of its own.
 * Returns 0 or the exit status. */
static int load_params(const char *path, char *text, ins_config_t *cfg)
{
    long n = board_host_read_file(path, text, MAX_PARAM_FILE);
    if (n < 0) {
        board_con_printf("ins: %s: %s\n", path,
                         n == -EFBIG ? "larger than 2048 bytes" : "cannot read");
        return EXIT_PARAMS;
    }
    text[n] = '\0';
    cfg->params_text = text;
    cfg->params_len = (size_t)n;
    cfg->params_name = path;
    return 0;
}

/* Initial BIT, the console UART, the options. noinline, as start_ins():
 * their locals leave the stack before the run. Returns 0 or an exit
 * status. */
__attribute__((noinline)) static int start_bit(opts_t *o, uint16_t *bit_word)
{
    /* Initial BIT first: nothing else has run, no interrupt is enabled
     * (it writes test patterns into every global). */
    bit_report_t rep;
    board_stopwatch_start();
    *bit_word = bit_run(&rep);
    uint32_t bit_cycles = board_stopwatch_cycles();

    board_console_init();
    board_timebase_start();
    board_con_printf("ins: board mps2-an385 (Cortex-M3, 25 MHz)\nins: %s\n", bit_banner);
    if (parse_opts(o) != 0) {
        usage();
        return EXIT_USAGE;
    }
    print_bit_report(&rep);
    board_con_printf("bit: ran in %.1f ms (%lu cycles)\n",
                     (double)bit_cycles / (double)BOARD_CPU_HZ * 1e3, (unsigned long)bit_cycles);
    return 0;
}

/* The parameter file (onto this function's stack), the console and
 * ins_init. Returns ins_init's result, or the exit status of an unreadable
 * file or a console error with *exit_st set. */
__attribute__((noinline)) static int start_ins(const opts_t *o, uint16_t bit_word,
                                                param_file_error_t *perr, int *exit_st)
{
    ins_config_t cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.sea_state = o->sea_state;
    cfg.ignore_bit = o->ignore_bit != 0;
    cfg.block_when_full = false;    /* the frame is an interrupt: it never waits */
    cfg.trace_every = o->trace_every;
    cfg.gmt0_ms = o->gmt0_ms;
    char ptext[MAX_PARAM_FILE + 1];
    *exit_st = 0;
    if (o->params != NULL) {
        *exit_st = load_params(o->params, ptext, &cfg);
        if (*exit_st != 0) {
            return 0;
        }
    }
    /* the console first: ins_init posts the start-up alerts */
    con_cfg_t ccfg = {
        .port = port_con_lines(),
        .dx_sink = board_dx_sink(),
        .dataset_name = o->params,
        .link_desc = "uart1",
        .status_lines = !o->quiet,
    };
    int rc = con_init(&s_con, &ccfg);
    if (rc != 0) {
        board_con_printf("ins: console: error %d\n", rc);
        *exit_st = 1;
        return 0;
    }
    return ins_init(&cfg, bit_word, perr);   /* the text's only reader */
}

/* The frames and the background loop, then the statistics. noinline: the
 * deepest background chains start here, not below main's start-up state. */
__attribute__((noinline)) static int run(const opts_t *o)
{
    port_timer_cfg_t tc = {
        .period_us = EXEC_FRAME_US,
        .mode = PORT_TIMER_REAL,
        .max_frames = simtime_frames(o->duration_s),
        .max_catchup = 1,
        .fn = board_frame,
        .ctx = NULL,
    };
    s_stack_startup = board_stack_restart();   /* measure the run apart */
    uint64_t t0 = port_clock_ns();
    int rc = port_timer_start(&tc);
    if (rc != 0) {
        board_con_printf("ins: frame timer: error %d\n", rc);
        return 1;
    }
    while (!port_timer_done()) {
        if (!bg_step(o->trace_exact)) {
            board_wait_for_interrupt();
        }
        if (con_quit_requested(&s_con)) {
            port_timer_stop();      /* the frame stopped already; be safe */
        }
    }
    (void)port_timer_join();
    double run_s = (double)(port_clock_ns() - t0) / 1e9;
    /* everything the frames posted, then the final state */
    while (con_drain(&s_con, port_clock_ns()) > 0) {
    }
    (void)trace_out(o->trace_exact);
    if (!o->quiet) {
        print_end_line();
    }
    con_close(&s_con);
    board_con_printf("ins: %.3f s simulated in %.3f s of board time\n",
                     simtime_s(ins_exec()->frames), run_s);
    print_stats();
    port_link_close();
    return 0;
}

int main(void)
{
    opts_t o;
    uint16_t bit_word;
    int st = start_bit(&o, &bit_word);
    if (st != 0) {
        return st;
    }
    param_file_error_t perr;
    int rc = start_ins(&o, bit_word, &perr, &st);
    if (st != 0) {
        return st;
    }
    if (rc == INS_E_BIT) {
        return bit_stopped(bit_word);
    }
    (void)con_drain(&s_con, port_clock_ns());
    if (rc == INS_E_PARAM) {
        board_con_printf("ins: %s: %s\n", perr.name, param_strerror(perr.code));
        board_con_puts("ins: Invalid Set Parameter Change Request: the simulation does not "
                       "start\n");
        return EXIT_PARAMS;
    }
    if (rc != 0) {
        board_con_printf("ins: initialization failed (%d)\n", rc);
        return 1;
    }
    rc = port_link_open("uart1");
    if (rc != 0) {
        board_con_printf("ins: link uart1: error %d\n", rc);
        return 1;
    }
    board_con_printf("ins: link %s\n", port_link_describe());
    if (o.trace_every != 0) {
        board_con_write("TRACE ", 6);
        board_con_puts(trace_header());
    }
    if (o.fault_test) {
        /* a read where the AN385 has no memory: a precise BusFault,
         * escalated to HardFault (the configurable faults stay disabled) */
        board_con_printf("ins: --fault-test: reading 0x%08lx\n", 0x30000000ul);
        board_con_printf("ins: read 0x%08lx\n",
                         (unsigned long)*(volatile uint32_t *)(uintptr_t)0x30000000u);
    }
    return run(&o);
}
