/* main_posix.c - the ins program on the host: the options, initial BIT,
 * and the host's side of the run (run.h): the curses screen or the line
 * console, the signals (SIGWINCH here, SIGINT/SIGTERM by the stop thread),
 * the script, the DX directory, the link, the control port, the NMEA and
 * pcap outputs, the trace file. The sequence itself is src/run/run.c, the
 * board's too. The frames run on the frame thread (timer_posix.c); this
 * thread is the background and never holds them up.
 *
 * Console: the curses screen on a terminal ins has in the foreground, else
 * (or --headless) lines: commands from stdin, the rest on stdout. */
#include <errno.h>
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
#include "ctl_posix.h"
#include "dx_posix.h"
#include "ectest_posix.h"
#include "opts_posix.h"
#include "out_posix.h"
#include "port_clock.h"
#include "port_link.h"
#include "posix_irq.h"
#include "run.h"
#include "stop_posix.h"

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
    int rc = opts_posix_load_script(o);       /* checked, then loaded */
    if (rc != 0) {
        return rc;
    }
    rc = dx_posix_open_dir(o->dx_dir);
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
        fputs(trace_header_for(ins_errors_on() ? 1 : 0), h->trace);
    }
    /* --control (--lockstep), --ec-test */
    return ctl_posix_open(o->lockstep != 0) == 0 && ectest_posix_begin() == 0 ? 0 : RUN_EXIT_ERROR;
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
    return ctl_posix_step(con);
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
    return posix_stop_requested() || ectest_posix_poll(con);   /* --ec-test over */
}

static int h_close(void *ctx)
{
    host_t *h = ctx;
    int st = 0;
    ctl_posix_close();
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
    if (st == 0) {
        st = opts_posix_script_status(h->o);    /* a refused script line */
    }
    /* --ec-test: the report, and its exit status unless every case passed
     * (1: the EC failed, 7: inconclusive) */
    const int ec = ectest_posix_finish(stdout, port_link_describe());
    return ec != RUN_EXIT_OK ? ec : st;
}

static void h_stats(void *ctx, con_t *con)
{
    (void)ctx;
    (void)con;
    out_posix_print_stats(stderr);
    ctl_posix_print_stats(stderr);
}

static void signals_setup(host_t *h)
{
    /* Before any thread exists: no thread but the frame thread takes the
     * frame and link signals; SIGINT/SIGTERM go to the stop thread
     * (stop_posix.h) and SIGWINCH (the curses screen) is taken
     * synchronously (h_wait), so no handler ever runs in the frame thread
     * but the frame's own. */
    sigset_t irq, term;
    posix_irq_sigset(&irq);
    pthread_sigmask(SIG_BLOCK, &irq, NULL);
    sigemptyset(&term);
    sigaddset(&term, SIGINT);
    sigaddset(&term, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &term, NULL);
    sigemptyset(&h->winch);
    sigaddset(&h->winch, SIGWINCH);
    pthread_sigmask(SIG_BLOCK, &h->winch, NULL);
    signal(SIGPIPE, SIG_IGN);
    /* never stopped by the terminal: a background job's reads give EIO
     * (the line console tries again) and its writes go through */
    signal(SIGTTOU, SIG_IGN);
    signal(SIGTTIN, SIG_IGN);
}

int main(int argc, char **argv)
{
    host_t h;
    memset(&h, 0, sizeof h);
    signals_setup(&h);
    setvbuf(stdout, NULL, _IOLBF, 0);

    opts_t o;
    if (opts_posix_parse(argc, argv, &o) != 0) {     /* said in one line */
        return RUN_EXIT_USAGE;
    }
    h.o = &o;
    run_opts_t r;
    char *ptext = NULL;
    int st = opts_posix_configure(&o, &r, &ptext);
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
        /* the curses screen on a terminal we have in the foreground, else lines */
        .screen = opts_posix_screen_ok(&o) ? port_con_screen() : NULL,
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
