/* run.h - the one start-up, background and shutdown sequence of the INS,
 * the same on every platform (issue 10: both mains only wire their port):
 *   1. initialization (ins_init): a bad parameter file (exit 3, the line,
 *      the parameter and its range said), initial BIT failed without
 *      --ignore-bit (operator.md 6: the console stays with the failed
 *      tests' alerts and only QUIT is accepted, exit 4);
 *   2. the platform opens what the run needs (link, DX directory, script,
 *      outputs) - run_platform_t.open;
 *   3. the console: the full screen when the platform offers one and it
 *      opens, else lines;
 *   4. the frames (port_timer.h) and the background loop: the console, the
 *      trace rows, the platform's own pass and its wait, until the last
 *      frame, QUIT or a stop request;
 *   5. the final state, the console closed, the executive's statistics.
 * The platform's main parses its options, runs initial BIT (nothing may
 * run beside it), fills run_opts_t and run_platform_t, and calls run_ins()
 * or, where each phase must keep its own stack (the board), the phases one
 * by one. Background context throughout (formats text). */
#ifndef RUN_H
#define RUN_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "con.h"
#include "dx.h"
#include "ins.h"
#include "port_console.h"
#include "port_timer.h"

#define RUN_EXIT_OK 0
#define RUN_EXIT_ERROR 1
#define RUN_EXIT_USAGE 2
#define RUN_EXIT_PARAMS 3
#define RUN_EXIT_BIT 4
/* 5: the board's HardFault (drivers/board/startup_board.c) */
#define RUN_EXIT_SCRIPT 6        /* the INS refused a --script line as it ran */
/* --ec-test: no case failed, but at least one could not judge (an ERROR:
 * the host held the INS up, a precondition never came, the run stopped), or
 * none ran; 1 is an EC failure (docs/ec-acceptance.md, "Exit status") */
#define RUN_EXIT_INCONCLUSIVE 7

/* What the run is asked to do (the platform's options). */
typedef struct {
    ins_config_t cfg;            /* the INS's configuration (params text included) */
    port_timer_mode_t mode;      /* real or virtual time */
    double duration_s;           /* 0: until QUIT or a stop request */
    uint32_t max_catchup;        /* late frames run back to back (port_timer.h) */
    int rt_priority;             /* host: SCHED_FIFO of the frame thread, 0 none */
    bool quiet;                  /* no status line (lines console) */
    bool trace_exact;            /* trace rows in trace.h's exact form */
} run_opts_t;

/* What the platform provides. Every hook but print may be NULL. */
typedef struct {
    void *ctx;
    /* Messages and statistics (host: stderr; board: UART0), as is. */
    void (*print)(void *ctx, const char *text);
    const port_con_t *screen;    /* the full screen, offered and wanted; or NULL */
    const port_con_t *lines;     /* the line console */
    const dx_sink_t *dx_sink;    /* where DX files go (NULL: DX ON fails) */
    const char *dx_dir;          /* named in the statistics */
    bool input_waits;            /* con_cfg_t.input_waits (input from a pipe) */
    /* Initial BIT failed: is anybody there to answer (a terminal, a UART)?
     * If not, the failed tests' alerts are shown and the program ends. */
    bool stopped_waits;
    const char *stopped_note;    /* printed when waiting so (why it waits), or NULL */
    /* After ins_init, before the console: open the link, the DX
     * directory, the outputs, load the script. 0 or an exit status. */
    int (*open)(void *ctx);
    /* A trace row (trace_format's text, with its newline). */
    void (*trace)(void *ctx, const char *row, size_t len, con_t *con);
    /* The platform's part of a background pass (the link's housekeeping,
     * other outputs). Returns true if it did something. */
    bool (*step)(void *ctx, con_t *con);
    /* Between passes: wait a little (host: 5 ms, taking SIGWINCH; board:
     * WFI when the pass was idle). Returns true when a stop was asked for
     * (a signal). */
    bool (*wait)(void *ctx, con_t *con, bool busy);
    /* After the last frame: close what open opened. 0 or an exit status. */
    int (*close)(void *ctx);
    /* The platform's own lines at the end of the statistics. */
    void (*stats)(void *ctx, con_t *con);
} run_platform_t;

/* The whole sequence. Returns the exit status (RUN_EXIT_*). */
int run_ins(const run_platform_t *pf, const run_opts_t *o, uint16_t bit_word);

/* ---- the phases, for a platform that calls them one by one ---- */
#define RUN_GO_ON (-1)      /* run_start: initialized, run_frames next */
#define RUN_STOPPED (-2)    /* run_start: initial BIT failed, run_bit_stopped next */
/* Phase 1: ins_init; on a failure its messages. Returns RUN_GO_ON,
 * RUN_STOPPED, or the exit status (a bad parameter file, an error). */
int run_start(const run_platform_t *pf, const run_opts_t *o, uint16_t bit_word);
/* Initial BIT failed and no --ignore-bit (operator.md 6): the console with
 * the failed tests' alerts, only QUIT accepted. Returns RUN_EXIT_BIT. */
int run_bit_stopped(const run_platform_t *pf, const run_opts_t *o, uint16_t bit_word);
/* Phases 2-5 after a successful run_start. Returns the exit status. */
int run_frames(const run_platform_t *pf, const run_opts_t *o);

/* The console of the run (one instance; large, so not on a stack). */
con_t *run_console(void);
/* printf to pf->print (a line of up to 255 characters at a time). */
void run_printf(const run_platform_t *pf, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

#endif
