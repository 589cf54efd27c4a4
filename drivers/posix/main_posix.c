/* main_posix.c - the ins program on the host: options, start-up, the
 * background loop (the operator console with its alert list and DX writer,
 * the trace writer), shutdown and the executive's statistics. The frames
 * run on the frame thread (timer_posix.c); this thread is the background
 * and never holds them up.
 *
 * Console: the curses screen when stdin and stdout are a terminal, else
 * (or with --headless) plain lines: commands from stdin, alerts, replies
 * and the status on stdout. Scripts (--script) are executed by the frame
 * context at their frames (cmd.h), so virtual-time runs repeat exactly. */
#include <errno.h>
#include <getopt.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "alert.h"
#include "bit.h"
#include "cmd.h"
#include "con.h"
#include "con_screen.h"
#include "dx_posix.h"
#include "ectest_posix.h"
#include "evt.h"
#include "exec.h"
#include "ins.h"
#include "out_posix.h"
#include "pio.h"
#include "port_clock.h"
#include "port_console.h"
#include "port_link.h"
#include "port_timer.h"
#include "posix_irq.h"
#include "simtime.h"
#include "stop_posix.h"

#define EXIT_USAGE 2
#define EXIT_PARAMS 3
#define EXIT_BIT 4
#define MAX_PARAM_FILE 65536
#define MAX_SCRIPT_FILE (1 << 20)

typedef struct {
    int sea_state;
    const char *params;
    const char *gmt;
    int virtual_time;
    double duration_s;
    const char *trace;
    long trace_every;
    int trace_exact;
    const char *link;
    int rt_priority;
    int ignore_bit;
    int quiet;
    int headless;
    const char *script;
    const char *dx_dir;
} opts_t;

static void usage(FILE *f)
{
    fprintf(f,
        "usage: ins [options]\n"
        "  --sea-state N         sea state 1-7 of the defaults (default 3)\n"
        "  --params FILE         parameter file (operator.md 4)\n"
        "  --gmt HH:MM:SS        GMT at frame 0 (default: the host clock)\n"
        "  --virtual-time        release frames back to back, as fast as possible\n"
        "  --duration SECONDS    stop after this much simulation time\n"
        "  --trace FILE          CSV trace of the motion (see --trace-every)\n"
        "  --trace-every FRAMES  frames between trace rows (default 384)\n"
        "  --trace-exact         trace values as IEEE-754 bits, 16 hex digits\n"
        "  --link SPEC           pty:PATH | fifo:DIR | none (default none)\n"
        "  --nmea SPEC           NMEA 0183 out: pty:PATH | udp:HOST:PORT (up to 4)\n"
        "  --pcap FILE           pcapng capture of every link word (Wireshark)\n"
        "  --rt-priority N       run the frame thread SCHED_FIFO at priority N\n"
        "  --ignore-bit          start even if initial BIT failed\n"
        "  --quiet               no status line\n"
        "  --headless            no curses screen: commands from stdin, alerts and\n"
        "                        status as lines on stdout (the default when stdin\n"
        "                        or stdout is not a terminal)\n"
        "  --script FILE         timed commands, one '@<sim seconds> <command>' a line\n"
        "  --dx-dir DIR          directory of DX files (default: the working directory)\n"
        "  --ec-test list|all|NAME,NAME  acceptance run of the EC (docs/ec-acceptance.md)\n"
        "  --junit FILE          its JUnit XML report\n"
        "  --ec-wait S           wait this long for the EC to enable the link (default 30)\n"
        "  --ec-period S         length of the periods case (default 60)\n"
        "  --help                this text\n"
        "exit status: 0 ok, 2 usage, 3 bad parameter file, 4 initial BIT failed,\n"
        "1 other errors (with --ec-test: 1 also when a case did not pass)\n");
}

static int parse_opts(int argc, char **argv, opts_t *o)
{
    static const struct option lo[] = {
        {"sea-state", required_argument, NULL, 's'},
        {"params", required_argument, NULL, 'p'},
        {"gmt", required_argument, NULL, 'g'},
        {"virtual-time", no_argument, NULL, 'v'},
        {"duration", required_argument, NULL, 'd'},
        {"trace", required_argument, NULL, 't'},
        {"trace-every", required_argument, NULL, 'e'},
        {"trace-exact", no_argument, NULL, 'x'},
        {"link", required_argument, NULL, 'l'},
        {"nmea", required_argument, NULL, 'N'},
        {"pcap", required_argument, NULL, 'P'},
        {"rt-priority", required_argument, NULL, 'r'},
        {"ignore-bit", no_argument, NULL, 'i'},
        {"quiet", no_argument, NULL, 'q'},
        {"headless", no_argument, NULL, 'H'},
        {"script", required_argument, NULL, 'S'},
        {"dx-dir", required_argument, NULL, 'D'},
        {"ec-test", required_argument, NULL, 'E'},
        {"junit", required_argument, NULL, 'E'},
        {"ec-wait", required_argument, NULL, 'E'},
        {"ec-period", required_argument, NULL, 'E'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    memset(o, 0, sizeof *o);
    o->sea_state = PARAM_SEA_STATE_DEFAULT;
    o->trace_every = 384;
    o->link = "none";
    o->dx_dir = ".";
    int c, li = 0;
    char *end;
    while ((c = getopt_long(argc, argv, "", lo, &li)) != -1) {
        switch (c) {
        case 's':
            o->sea_state = (int)strtol(optarg, &end, 10);
            if (*end != '\0' || o->sea_state < 1 || o->sea_state > 7) {
                fprintf(stderr, "ins: --sea-state must be 1 to 7\n");
                return -1;
            }
            break;
        case 'p': o->params = optarg; break;
        case 'g': o->gmt = optarg; break;
        case 'v': o->virtual_time = 1; break;
        case 'd':
            o->duration_s = strtod(optarg, &end);
            if (*end != '\0' || !(o->duration_s > 0.0) || o->duration_s > 1e9) {
                fprintf(stderr, "ins: --duration must be a positive number of seconds\n");
                return -1;
            }
            break;
        case 't': o->trace = optarg; break;
        case 'e':
            o->trace_every = strtol(optarg, &end, 10);
            if (*end != '\0' || o->trace_every < 1 || o->trace_every > 100000000) {
                fprintf(stderr, "ins: --trace-every must be a positive number of frames\n");
                return -1;
            }
            break;
        case 'x': o->trace_exact = 1; break;
        case 'l': o->link = optarg; break;
        case 'N':
            if (out_posix_add_nmea(optarg) != 0) {
                fprintf(stderr, "ins: --nmea wants pty:PATH or udp:HOST:PORT, at most %d\n",
                        OUT_POSIX_MAX_NMEA);
                return -1;
            }
            break;
        case 'P': out_posix_set_pcap(optarg); break;
        case 'r':
            o->rt_priority = (int)strtol(optarg, &end, 10);
            if (*end != '\0' || o->rt_priority < 1 || o->rt_priority > 99) {
                fprintf(stderr, "ins: --rt-priority must be 1 to 99\n");
                return -1;
            }
            break;
        case 'i': o->ignore_bit = 1; break;
        case 'q': o->quiet = 1; break;
        case 'H': o->headless = 1; break;
        case 'S': o->script = optarg; break;
        case 'D': o->dx_dir = optarg; break;
        case 'E':
            if (ectest_posix_option(lo[li].name, optarg) != 0) {
                return -1;
            }
            break;
        case 'h': usage(stdout); exit(0);
        default: return -1;
        }
    }
    if (optind != argc) {
        fprintf(stderr, "ins: unexpected argument '%s'\n", argv[optind]);
        return -1;
    }
    if (o->virtual_time && o->duration_s == 0.0) {
        fprintf(stderr, "ins: --virtual-time needs --duration\n");
        return -1;
    }
    return ectest_posix_check(o->link, o->virtual_time != 0);
}

static char *read_file(const char *path, size_t *len, size_t max)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        fprintf(stderr, "ins: %s: %s\n", path, strerror(errno));
        return NULL;
    }
    char *buf = malloc(max + 1);
    size_t n = buf != NULL ? fread(buf, 1, max + 1, f) : 0;
    int err = ferror(f);
    fclose(f);
    if (buf == NULL || err) {
        fprintf(stderr, "ins: %s: read error\n", path);
        free(buf);
        return NULL;
    }
    if (n > max) {
        fprintf(stderr, "ins: %s: larger than %zu bytes\n", path, max);
        free(buf);
        return NULL;
    }
    buf[n] = '\0';
    *len = n;
    return buf;
}

/* The frame function: the INS's frame, then a QUIT executed in it stops
 * the timer after this very frame (deterministic in virtual time). */
static void host_frame(void *ctx, uint64_t frame)
{
    ins_frame(ctx, frame);
    if (cmd_quit_requested()) {
        port_timer_stop();
    }
}

/* ---- background ---- */

typedef struct {
    FILE *trace;
    int trace_error;
    int trace_exact;
    con_t con;
} bg_t;

static void bg_warn(bg_t *bg, const char *text)
{
    if (bg->con.port != NULL && bg->con.port->screen) {
        con_notice(&bg->con, text);
    } else {
        fprintf(stderr, "ins: %s\n", text);
    }
}

static void drain(bg_t *bg)
{
    con_drain(&bg->con, port_clock_ns());
    trace_sample_t s;
    char line[1024];
    while (ins_trace_pop(&s)) {
        int n = trace_format(&s, bg->trace_exact, line, sizeof line);
        if (bg->trace != NULL && n > 0 && !bg->trace_error &&
            fwrite(line, 1, (size_t)n, bg->trace) != (size_t)n) {
            bg->trace_error = errno != 0 ? errno : EIO;
            char msg[160];
            snprintf(msg, sizeof msg, "trace write error: %s (trace stopped, simulation goes on)",
                     strerror(bg->trace_error));
            bg_warn(bg, msg);
        }
    }
    char omsg[ALERT_DETAIL_LEN];
    if (out_posix_drain(omsg, sizeof omsg) != 0) {
        con_raise(&bg->con, ALERT_DX_WRITE_ERROR, omsg, port_clock_ns());
    }
}

static void bg_step(bg_t *bg)
{
    drain(bg);
    uint64_t now = port_clock_ns();
    con_poll_input(&bg->con, now);
    con_step(&bg->con, now);
    port_link_poll();
    fflush(stdout);
}

static void ectest_say(void *ctx, const char *line)
{
    bg_warn(ctx, line);
}

static void print_stats(void)
{
    const exec_t *ex = ins_exec();
    double cpu = port_cycles_per_us();
    port_timer_stats_t ts;
    port_timer_get_stats(&ts);
    fprintf(stderr, "executive: %llu frames, frame time mean %.3f us max %.3f us, "
            "%llu frames over 2.56 ms\n",
            (unsigned long long)ex->frames,
            ex->frames ? (double)ex->frame_total_cyc / cpu / (double)ex->frames : 0.0,
            (double)ex->frame_max_cyc / cpu, (unsigned long long)ex->frame_overruns);
    fprintf(stderr, "  %-13s %10s %10s %10s %9s %9s\n", "task", "runs", "mean_us",
            "max_us", "budget_us", "overruns");
    for (uint32_t i = 0; i < ex->nrows; i++) {
        const exec_task_stats_t *t = &ex->task[i];
        fprintf(stderr, "  %-13s %10llu %10.3f %10.3f %9u %9llu\n", ex->rows[i].name,
                (unsigned long long)t->runs,
                t->runs ? (double)t->total_cyc / cpu / (double)t->runs : 0.0,
                (double)t->max_cyc / cpu, ex->rows[i].budget_us,
                (unsigned long long)t->overruns);
    }
    fprintf(stderr, "timer: released %llu, run %llu, slips %llu, skipped %llu, "
            "release latency mean %.1f us max %.1f us\n",
            (unsigned long long)ts.released, (unsigned long long)ts.run,
            (unsigned long long)ts.slips, (unsigned long long)ts.skipped,
            ts.run ? (double)ts.lat_sum_ns / 1000.0 / (double)ts.run : 0.0,
            (double)ts.lat_max_ns / 1000.0);
    const proto_counters_t *pc = proto_counters();
    const pio_counters_t *io = pio_counters();
    fprintf(stderr, "link: %s, state %s; bytes rx %u, words rx %u tx %u, link errors %u, "
            "protocol errors %u, NAK rx %u tx %u, timeouts %u, retransmissions %u, "
            "drops %u, tx overflow %u\n",
            port_link_describe(), proto_link_name(proto_link_state()), io->rx_bytes,
            io->rx_words, io->tx_words, io->link_errors, pc->protocol_errors,
            pc->naks_received, pc->naks_sent, pc->timeouts, pc->retransmissions,
            pc->drops, io->tx_overflow);
    char counters[1024];
    con_fmt_link_counters(counters, sizeof counters, pc, io);
    fprintf(stderr, "%s\n", counters);
    if (pc->tresp_rtr_n > 0) {
        fprintf(stderr, "link T_RESP (SOM written to the INS giving up, no RTR): %u expiries, "
                "min %u us, mean %.0f us, max %u us\n", pc->tresp_rtr_n, pc->tresp_rtr_min_us,
                (double)pc->tresp_rtr_sum_us / (double)pc->tresp_rtr_n, pc->tresp_rtr_max_us);
    }
    fprintf(stderr, "queues: events dropped %u, trace dropped %u\n", evt_dropped(),
            ins_trace_dropped());
}

/* Initial BIT failed and no --ignore-bit (operator.md 6): the simulation
 * does not start (no frame, no link), but the console opens as it would
 * for a run - the screen on a terminal, else lines - with the failed
 * tests' alerts (ESC shows the next), says why in the status area, and
 * refuses every command but QUIT. QUIT, the end of the input, SIGINT or
 * SIGTERM end the program with exit status 4 (stop_posix.h: within a
 * second, even if the terminal does not take output). Headless with stdin not a
 * terminal (a pipe, a file, /dev/null) nobody is there to answer: the
 * alerts are printed and the program ends at once. */
static int bit_stopped(const opts_t *o, uint16_t bit_word, const sigset_t *winch)
{
    static con_t c;    /* static: the console is large, the stack need not be */
    con_cfg_t ccfg = {
        .port = NULL,
        .dx_sink = NULL,
        .dataset_name = o->params,
        .link_desc = "not opened (simulation stopped)",
        .status_lines = false,
    };
    bool tty_in = isatty(STDIN_FILENO) != 0;
    int rc = -ENOTTY;
    if (!o->headless && port_con_screen() != NULL && tty_in && isatty(STDOUT_FILENO)) {
        ccfg.port = port_con_screen();
        rc = con_init(&c, &ccfg);
        if (rc != 0) {
            fprintf(stderr, "ins: no usable terminal for the screen (%s): headless console\n",
                    strerror(-rc));
        }
    }
    if (rc != 0) {
        ccfg.port = port_con_lines();
        rc = con_init(&c, &ccfg);
    }
    if (rc == 0) {
        con_drain(&c, port_clock_ns());
        char why[64];
        snprintf(why, sizeof why, "Initial BIT failed (BIT_WORD 0x%04X)", (unsigned)bit_word);
        con_set_stopped(&c, why, "Start the program with --ignore-bit to run anyway.");
        bool interactive = c.port->screen || tty_in;
        if (interactive && !c.port->screen && !isatty(STDOUT_FILENO)) {
            /* the lines go to a file or pipe: say on the terminal why it waits */
            fprintf(stderr, "ins: initial BIT failed: the simulation is stopped; "
                    "QUIT, ^D or ^C ends the program\n");
        }
        struct timespec tick = {0, 5000000};
        while (interactive && !con_quit_requested(&c) && !con_input_ended(&c) &&
               !posix_stop_requested()) {
            uint64_t now = port_clock_ns();
            con_poll_input(&c, now);
            con_step(&c, now);
            fflush(stdout);
            int sig = sigtimedwait(winch, NULL, &tick);
            if (sig == SIGWINCH) {
                con_key(&c, CON_KEY_RESIZE, port_clock_ns());
            }
        }
        con_close(&c);
        fflush(stdout);
    } else {
        fprintf(stderr, "ins: console: %s\n", strerror(-rc));
    }
    fprintf(stderr, "ins: initial BIT failed; --ignore-bit starts anyway\n");
    fflush(stderr);
    posix_stop_finished();
    return EXIT_BIT;
}

int main(int argc, char **argv)
{
    /* Before any thread exists: no thread but the frame thread takes the
     * frame and link signals; SIGINT/SIGTERM go to the stop thread
     * (stop_posix.h) and SIGWINCH (the curses screen) is taken
     * synchronously below, so no handler ever runs in the frame thread
     * but the frame's own. */
    sigset_t irq, term, winch;
    posix_irq_sigset(&irq);
    pthread_sigmask(SIG_BLOCK, &irq, NULL);
    sigemptyset(&term);
    sigaddset(&term, SIGINT);
    sigaddset(&term, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &term, NULL);
    sigemptyset(&winch);
    sigaddset(&winch, SIGWINCH);
    pthread_sigmask(SIG_BLOCK, &winch, NULL);
    signal(SIGPIPE, SIG_IGN);
    setvbuf(stdout, NULL, _IOLBF, 0);

    opts_t o;
    if (parse_opts(argc, argv, &o) != 0) {
        usage(stderr);
        return EXIT_USAGE;
    }
    if (ectest_posix_listing()) {
        ectest_posix_list(stdout);
        return 0;
    }

    ins_config_t cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.sea_state = o.sea_state;
    cfg.ignore_bit = o.ignore_bit != 0;
    cfg.block_when_full = o.virtual_time != 0;
    cfg.real_time = o.virtual_time == 0;
    cfg.trace_every = o.trace != NULL ? (uint32_t)o.trace_every : 0;
    char *ptext = NULL;
    if (o.params != NULL) {
        ptext = read_file(o.params, &cfg.params_len, MAX_PARAM_FILE);
        if (ptext == NULL) {
            return EXIT_PARAMS;
        }
        cfg.params_text = ptext;
        cfg.params_name = o.params;
    }
    if (o.gmt != NULL) {
        if (simtime_parse_gmt(o.gmt, &cfg.gmt0_ms) != 0) {
            fprintf(stderr, "ins: --gmt wants HH:MM:SS\n");
            return EXIT_USAGE;
        }
    } else if (port_gmt_ms_now(&cfg.gmt0_ms) != 0) {
        cfg.gmt0_ms = 0;
    }

    uint16_t bit_word = bit_run(NULL);   /* initial BIT (bit.h), before anything runs */
    /* only now: the RAM march of BIT holds patterns in .data and .bss, so
     * no other thread may run before it is done (a signal that came
     * meanwhile is pending and taken now) */
    int src = posix_stop_start();
    if (src != 0) {
        fprintf(stderr, "ins: stop thread: %s\n", strerror(-src));
        return 1;
    }
    param_file_error_t perr;
    int rc = ins_init(&cfg, bit_word, &perr);
    if (rc == INS_E_PARAM) {
        if (perr.line > 0) {
            fprintf(stderr, "ins: %s:%d: %s: %s", o.params, perr.line, perr.name,
                    param_strerror(perr.code));
        } else {
            fprintf(stderr, "ins: %s: %s", perr.name, param_strerror(perr.code));
        }
        if (perr.code == PARAM_E_RANGE) {
            const param_info_t *pi = param_info((param_id_t)param_lookup(perr.name));
            if (perr.beyond) {
                fprintf(stderr, " (a number beyond what a double holds, not in [%g, %g])",
                        pi->min, pi->max);
            } else {
                fprintf(stderr, " (%.10g not in [%g, %g])", perr.value, pi->min, pi->max);
            }
        }
        fprintf(stderr, "\nins: Invalid Set Parameter Change Request: the simulation does not start\n");
        free(ptext);
        return EXIT_PARAMS;
    }
    if (rc == INS_E_BIT) {
        free(ptext);
        return bit_stopped(&o, bit_word, &winch);
    }
    if (rc != 0) {
        fprintf(stderr, "ins: initialization failed (%d)\n", rc);
        free(ptext);
        return 1;
    }

    /* the script: loaded now (after ins_init, which clears the table),
     * executed by the frame context at its frames */
    if (o.script != NULL) {
        size_t slen = 0;
        char *stext = read_file(o.script, &slen, MAX_SCRIPT_FILE);
        if (stext == NULL) {
            free(ptext);
            return EXIT_USAGE;
        }
        cmd_script_error_t serr;
        rc = cmd_script_load(stext, slen, &serr);
        free(stext);
        if (rc != 0) {
            fprintf(stderr, "ins: %s:%d: %s\n", o.script, serr.line, cmd_script_strerror(rc));
            free(ptext);
            return EXIT_USAGE;
        }
    }
    rc = dx_posix_open_dir(o.dx_dir);
    if (rc != 0) {
        fprintf(stderr, "ins: --dx-dir %s: %s\n", o.dx_dir, strerror(-rc));
        free(ptext);
        return EXIT_USAGE;
    }

    rc = port_link_open(o.link);
    if (rc != 0) {
        fprintf(stderr, "ins: --link %s: %s\n", o.link, strerror(-rc));
        dx_posix_close_dir();
        free(ptext);
        return rc == -EINVAL ? EXIT_USAGE : 1;
    }
    printf("ins: link %s\n", port_link_describe());
    char oerr[400];
    if (out_posix_open(oerr, sizeof oerr) != 0) {
        fprintf(stderr, "ins: %s\n", oerr);
        port_link_close();
        dx_posix_close_dir();
        free(ptext);
        return 1;
    }

    bg_t bg;
    memset(&bg, 0, sizeof bg);
    bg.trace_exact = o.trace_exact;
    if (o.trace != NULL) {
        bg.trace = fopen(o.trace, "w");
        if (bg.trace == NULL) {
            fprintf(stderr, "ins: --trace %s: %s\n", o.trace, strerror(errno));
            port_link_close();
            dx_posix_close_dir();
            free(ptext);
            return 1;
        }
        fputs(trace_header(), bg.trace);
    }

    /* the console: the curses screen on a terminal, else plain lines */
    con_cfg_t ccfg = {
        .port = NULL,
        .dx_sink = dx_posix_sink(),
        .dataset_name = o.params,
        .link_desc = port_link_describe(),
        .status_lines = !o.virtual_time && !o.quiet,
        .input_waits = isatty(STDIN_FILENO) == 0,   /* a pipe or a file: lose no line */
    };
    rc = -ENOTTY;
    if (!o.headless && port_con_screen() != NULL && isatty(STDIN_FILENO) &&
        isatty(STDOUT_FILENO)) {
        ccfg.port = port_con_screen();
        rc = con_init(&bg.con, &ccfg);
        if (rc != 0) {
            fprintf(stderr, "ins: no usable terminal for the screen (%s): headless console\n",
                    strerror(-rc));
        }
    }
    if (rc != 0) {
        ccfg.port = port_con_lines();
        rc = con_init(&bg.con, &ccfg);
        if (rc != 0) {
            fprintf(stderr, "ins: console: %s\n", strerror(-rc));
            port_link_close();
            dx_posix_close_dir();
            free(ptext);
            return 1;
        }
    }
    bool screen = bg.con.port->screen;

    port_timer_cfg_t tc = {
        .period_us = EXEC_FRAME_US,
        .mode = o.virtual_time ? PORT_TIMER_VIRTUAL : PORT_TIMER_REAL,
        .max_frames = simtime_frames(o.duration_s),
        .max_catchup = 8,
        .rt_priority = o.rt_priority,
        .fn = host_frame,
        .ctx = NULL,
    };
    uint64_t wall0 = port_clock_ns();
    rc = ectest_posix_begin();
    if (rc == 0) {
        rc = port_timer_start(&tc);
    }
    if (rc != 0) {
        con_close(&bg.con);
        fprintf(stderr, "ins: frame timer: %s\n", strerror(-rc));
        port_link_close();
        dx_posix_close_dir();
        free(ptext);
        return 1;
    }

    struct timespec tick = {0, 5000000};   /* background period: 5 ms */
    while (!port_timer_done()) {
        bg_step(&bg);
        if (con_quit_requested(&bg.con) || posix_stop_requested() ||
            ectest_posix_poll(ectest_say, &bg)) {
            port_timer_stop();
        }
        int sig = sigtimedwait(&winch, NULL, &tick);
        if (sig == SIGWINCH) {
            con_key(&bg.con, CON_KEY_RESIZE, port_clock_ns());
        }
    }
    int jrc = port_timer_join();
    double wall_s = (double)(port_clock_ns() - wall0) / 1e9;
    /* everything the frames posted, then the final state */
    while (con_drain(&bg.con, port_clock_ns()) > 0) {
    }
    drain(&bg);
    ins_snapshot_t fin;
    ins_snapshot_take(&fin);
    con_snapshot(&bg.con, &fin);
    if (!screen && !o.quiet) {
        char line[256];
        con_fmt_status_line(line, sizeof line, &fin, con_dx(&bg.con));
        printf("%s (end)\n", line);
    }
    con_close(&bg.con);
    fflush(stdout);
    if (jrc == -EPERM) {
        fprintf(stderr, "ins: warning: SCHED_FIFO refused; ran at normal priority\n");
    } else if (jrc != 0) {
        fprintf(stderr, "ins: frame timer failed: %s\n", strerror(-jrc));
    }
    int exit_code = 0;
    if (bg.trace != NULL) {
        if (fclose(bg.trace) != 0 || bg.trace_error) {
            fprintf(stderr, "ins: trace file incomplete\n");
            exit_code = 1;
        }
    }
    if (out_posix_close() != 0) {
        fprintf(stderr, "ins: pcap file incomplete\n");
        exit_code = 1;
    }
    const exec_t *ex = ins_exec();
    fprintf(stderr, "ins: %.3f s simulated in %.3f s wall (x%.0f)\n",
            simtime_s(ex->frames), wall_s, wall_s > 0 ? simtime_s(ex->frames) / wall_s : 0.0);
    print_stats();
    out_posix_print_stats(stderr);
    const dx_writer_t *dxw = con_dx(&bg.con);
    const alert_list_t *al = con_alerts(&bg.con);
    fprintf(stderr, "console: %s; lines submitted %u, refused %u; alerts raised %llu, "
            "dropped (list full) %llu, pending %u\n",
            bg.con.port->name, bg.con.lines_submitted, bg.con.lines_refused,
            (unsigned long long)al->raised, (unsigned long long)al->dropped,
            (unsigned)alert_list_pending(al));
    if (dxw->name[0] != '\0') {
        fprintf(stderr, "dx: %s/%s, state %s, %llu records written, %llu lost%s%s\n",
                dx_posix_dir(), dxw->name, dx_state_name(dxw->state),
                (unsigned long long)dxw->records, (unsigned long long)dxw->lost,
                dxw->state == DX_STATE_ERROR ? ", error: " : "",
                dxw->state == DX_STATE_ERROR ? dx_strerror(dxw->err) : "");
    }
    if (ectest_posix_finish(stdout, port_link_describe()) != 0) {
        exit_code = 1;
    }
    if (o.script != NULL && cmd_script_done() < cmd_script_lines()) {
        fprintf(stderr, "ins: script: %u of %u lines not run (after the end of the run)\n",
                cmd_script_lines() - cmd_script_done(), cmd_script_lines());
    }
    port_link_close();
    dx_posix_close_dir();
    free(ptext);
    fflush(stdout);
    fflush(stderr);
    posix_stop_finished();
    return exit_code;
}
