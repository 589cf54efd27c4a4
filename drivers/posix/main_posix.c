/* main_posix.c - the ins program on the host: the options, initial BIT,
 * and the host's side of the run (run.h): the curses screen or the line
 * console, the signals (SIGWINCH here, SIGINT/SIGTERM by the stop thread),
 * the script, the DX directory, the link, the NMEA and pcap outputs, the
 * trace file. The sequence itself - start-up, the BIT-stopped mode, the
 * background loop, the statistics - is src/run.c, the board's too. The
 * frames run on the frame thread (timer_posix.c); this thread is the
 * background and never holds them up.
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
#include "run.h"
#include "simtime.h"
#include "stop_posix.h"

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
        "  --help                this text\n"
        "exit status: 0 ok, 2 usage, 3 bad parameter file, 4 initial BIT failed,\n"
        "1 other errors\n");
}

/* "N" in [lo, hi] for option name. Returns 0 or -1 (said on stderr). */
static int int_opt(const char *name, const char *arg, long lo, long hi, long *out)
{
    char *end;
    long v = strtol(arg, &end, 10);
    if (*end != '\0' || arg[0] == '\0' || v < lo || v > hi) {
        fprintf(stderr, "ins: --%s must be %ld to %ld\n", name, lo, hi);
        return -1;
    }
    *out = v;
    return 0;
}

/* One option (getopt's code c and its argument). Returns 0 or -1. */
static int apply_opt(opts_t *o, int c, const char *arg)
{
    long v = 0;
    char *end;
    switch (c) {
    case 's':
        if (int_opt("sea-state", arg, 1, 7, &v) != 0) {
            return -1;
        }
        o->sea_state = (int)v;
        return 0;
    case 'p': o->params = arg; return 0;
    case 'g': o->gmt = arg; return 0;
    case 'v': o->virtual_time = 1; return 0;
    case 'd':
        o->duration_s = strtod(arg, &end);
        if (*end != '\0' || !(o->duration_s > 0.0) || o->duration_s > 1e9) {
            fprintf(stderr, "ins: --duration must be a positive number of seconds\n");
            return -1;
        }
        return 0;
    case 't': o->trace = arg; return 0;
    case 'e': return int_opt("trace-every", arg, 1, 100000000, &o->trace_every);
    case 'x': o->trace_exact = 1; return 0;
    case 'l': o->link = arg; return 0;
    case 'N':
        if (out_posix_add_nmea(arg) != 0) {
            fprintf(stderr, "ins: --nmea wants pty:PATH or udp:HOST:PORT, at most %d\n",
                    OUT_POSIX_MAX_NMEA);
            return -1;
        }
        return 0;
    case 'P': out_posix_set_pcap(arg); return 0;
    case 'r':
        if (int_opt("rt-priority", arg, 1, 99, &v) != 0) {
            return -1;
        }
        o->rt_priority = (int)v;
        return 0;
    case 'i': o->ignore_bit = 1; return 0;
    case 'q': o->quiet = 1; return 0;
    case 'H': o->headless = 1; return 0;
    case 'S': o->script = arg; return 0;
    case 'D': o->dx_dir = arg; return 0;
    case 'h': usage(stdout); exit(0);
    default: return -1;
    }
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
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    memset(o, 0, sizeof *o);
    o->sea_state = PARAM_SEA_STATE_DEFAULT;
    o->trace_every = 384;
    o->link = "none";
    o->dx_dir = ".";
    int c;
    while ((c = getopt_long(argc, argv, "", lo, NULL)) != -1) {
        if (apply_opt(o, c, optarg) != 0) {
            return -1;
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
    return 0;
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

/* ---- the platform (run.h) ---- */

typedef struct {
    const opts_t *o;
    sigset_t winch;
    FILE *trace;
    int trace_error;
} host_t;

static void h_print(void *ctx, const char *text)
{
    (void)ctx;
    fputs(text, stderr);
}

/* After ins_init (which clears the script table): the script, the DX
 * directory, the link, the outputs, the trace file. */
static int h_open(void *ctx)
{
    host_t *h = ctx;
    const opts_t *o = h->o;
    if (o->script != NULL) {
        size_t slen = 0;
        char *stext = read_file(o->script, &slen, MAX_SCRIPT_FILE);
        if (stext == NULL) {
            return RUN_EXIT_USAGE;
        }
        cmd_script_error_t serr;
        int rc = cmd_script_load(stext, slen, &serr);
        free(stext);
        if (rc != 0) {
            fprintf(stderr, "ins: %s:%d: %s\n", o->script, serr.line, cmd_script_strerror(rc));
            return RUN_EXIT_USAGE;
        }
    }
    int rc = dx_posix_open_dir(o->dx_dir);
    if (rc != 0) {
        fprintf(stderr, "ins: --dx-dir %s: %s\n", o->dx_dir, strerror(-rc));
        return RUN_EXIT_USAGE;
    }
    rc = port_link_open(o->link);
    if (rc != 0) {
        fprintf(stderr, "ins: --link %s: %s\n", o->link, strerror(-rc));
        return rc == -EINVAL ? RUN_EXIT_USAGE : RUN_EXIT_ERROR;
    }
    printf("ins: link %s\n", port_link_describe());
    char oerr[400];
    if (out_posix_open(oerr, sizeof oerr) != 0) {
        fprintf(stderr, "ins: %s\n", oerr);
        return RUN_EXIT_ERROR;
    }
    if (o->trace != NULL) {
        h->trace = fopen(o->trace, "w");
        if (h->trace == NULL) {
            fprintf(stderr, "ins: --trace %s: %s\n", o->trace, strerror(errno));
            return RUN_EXIT_ERROR;
        }
        fputs(trace_header(), h->trace);
    }
    return 0;
}

static void h_trace(void *ctx, const char *row, size_t len, con_t *con)
{
    host_t *h = ctx;
    if (h->trace == NULL || h->trace_error != 0 || fwrite(row, 1, len, h->trace) == len) {
        return;
    }
    h->trace_error = errno != 0 ? errno : EIO;
    char msg[160];
    snprintf(msg, sizeof msg, "trace write error: %s (trace stopped, simulation goes on)",
             strerror(h->trace_error));
    if (con->port != NULL && con->port->screen) {
        con_notice(con, msg);
    } else {
        fprintf(stderr, "ins: %s\n", msg);
    }
}

static bool h_step(void *ctx, con_t *con)
{
    (void)ctx;
    char omsg[ALERT_DETAIL_LEN];
    if (out_posix_drain(omsg, sizeof omsg) != 0) {
        con_raise(con, ALERT_DX_WRITE_ERROR, omsg, port_clock_ns());
    }
    port_link_poll();
    return false;
}

/* 5 ms between passes; SIGWINCH resizes the screen; SIGINT/SIGTERM come
 * through the stop thread (stop_posix.h). */
static bool h_wait(void *ctx, con_t *con, bool busy)
{
    host_t *h = ctx;
    (void)busy;
    fflush(stdout);
    struct timespec tick = {0, 5000000};
    if (sigtimedwait(&h->winch, NULL, &tick) == SIGWINCH) {
        con_key(con, CON_KEY_RESIZE, port_clock_ns());
    }
    return posix_stop_requested();
}

static int h_close(void *ctx)
{
    host_t *h = ctx;
    int st = 0;
    fflush(stdout);
    if (h->trace != NULL && (fclose(h->trace) != 0 || h->trace_error != 0)) {
        fprintf(stderr, "ins: trace file incomplete\n");
        st = RUN_EXIT_ERROR;
    }
    h->trace = NULL;
    if (out_posix_close() != 0) {
        fprintf(stderr, "ins: pcap file incomplete\n");
        st = RUN_EXIT_ERROR;
    }
    return st;
}

static void h_stats(void *ctx, con_t *con)
{
    (void)ctx;
    (void)con;
    out_posix_print_stats(stderr);
}

/* The options into the run's configuration. Returns 0 or an exit status;
 * *ptext is the parameter file's text (the caller frees it). */
static int configure(const opts_t *o, run_opts_t *r, char **ptext)
{
    memset(r, 0, sizeof *r);
    ins_config_t *cfg = &r->cfg;
    cfg->sea_state = o->sea_state;
    cfg->ignore_bit = o->ignore_bit != 0;
    cfg->block_when_full = o->virtual_time != 0;
    cfg->real_time = o->virtual_time == 0;
    cfg->trace_every = o->trace != NULL ? (uint32_t)o->trace_every : 0;
    if (o->params != NULL) {
        *ptext = read_file(o->params, &cfg->params_len, MAX_PARAM_FILE);
        if (*ptext == NULL) {
            return RUN_EXIT_PARAMS;
        }
        cfg->params_text = *ptext;
        cfg->params_name = o->params;
    }
    if (o->gmt != NULL) {
        if (simtime_parse_gmt(o->gmt, &cfg->gmt0_ms) != 0) {
            fprintf(stderr, "ins: --gmt wants HH:MM:SS\n");
            return RUN_EXIT_USAGE;
        }
    } else if (port_gmt_ms_now(&cfg->gmt0_ms) != 0) {
        cfg->gmt0_ms = 0;
    }
    r->mode = o->virtual_time ? PORT_TIMER_VIRTUAL : PORT_TIMER_REAL;
    r->duration_s = o->duration_s;
    r->max_catchup = 8;
    r->rt_priority = o->rt_priority;
    r->quiet = o->quiet != 0;
    r->trace_exact = o->trace_exact != 0;
    return 0;
}

int main(int argc, char **argv)
{
    /* Before any thread exists: no thread but the frame thread takes the
     * frame and link signals; SIGINT/SIGTERM go to the stop thread
     * (stop_posix.h) and SIGWINCH (the curses screen) is taken
     * synchronously (h_wait), so no handler ever runs in the frame thread
     * but the frame's own. */
    host_t h;
    memset(&h, 0, sizeof h);
    sigset_t irq, term;
    posix_irq_sigset(&irq);
    pthread_sigmask(SIG_BLOCK, &irq, NULL);
    sigemptyset(&term);
    sigaddset(&term, SIGINT);
    sigaddset(&term, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &term, NULL);
    sigemptyset(&h.winch);
    sigaddset(&h.winch, SIGWINCH);
    pthread_sigmask(SIG_BLOCK, &h.winch, NULL);
    signal(SIGPIPE, SIG_IGN);
    setvbuf(stdout, NULL, _IOLBF, 0);

    opts_t o;
    if (parse_opts(argc, argv, &o) != 0) {
        usage(stderr);
        return RUN_EXIT_USAGE;
    }
    h.o = &o;
    run_opts_t r;
    char *ptext = NULL;
    int st = configure(&o, &r, &ptext);
    if (st != 0) {
        free(ptext);
        return st;
    }

    uint16_t bit_word = bit_run(NULL);   /* initial BIT (bit.h), before anything runs */
    /* only now: the RAM march of BIT holds patterns in .data and .bss, so
     * no other thread may run before it is done (a signal that came
     * meanwhile is pending and taken now) */
    int rc = posix_stop_start();
    if (rc != 0) {
        fprintf(stderr, "ins: stop thread: %s\n", strerror(-rc));
        free(ptext);
        return RUN_EXIT_ERROR;
    }
    bool tty_in = isatty(STDIN_FILENO) != 0, tty_out = isatty(STDOUT_FILENO) != 0;
    run_platform_t pf = {
        .ctx = &h,
        .print = h_print,
        /* the curses screen on a terminal, else plain lines */
        .screen = !o.headless && tty_in && tty_out ? port_con_screen() : NULL,
        .lines = port_con_lines(),
        .dx_sink = dx_posix_sink(),
        .dx_dir = o.dx_dir,
        .input_waits = !tty_in,               /* a pipe or a file: lose no line */
        .stopped_waits = tty_in,              /* headless from a pipe: nobody answers */
        .stopped_note = tty_out ? NULL
                                : "ins: initial BIT failed: the simulation is stopped; "
                                  "QUIT, ^D or ^C ends the program\n",
        .open = h_open,
        .trace = h_trace,
        .step = h_step,
        .wait = h_wait,
        .close = h_close,
        .stats = h_stats,
    };
    st = run_ins(&pf, &r, bit_word);
    if (h.trace != NULL) {
        fclose(h.trace);        /* a failed start: nothing written yet */
    }
    port_link_close();
    dx_posix_close_dir();
    free(ptext);
    fflush(stdout);
    fflush(stderr);
    posix_stop_finished();
    return st;
}
