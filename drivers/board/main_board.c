/* main_board.c - the ins firmware on the mps2-an385: initial BIT, the
 * options, and the board's side of the run (run.h): UART0's line console,
 * UART1's link, the trace rows on the console, WFI while idle, DX files
 * on the host by semihosting (dx_board.c), the stack's high-water marks.
 * The sequence itself - start-up, the BIT-stopped mode, the background
 * loop, the statistics - is src/run/run.c, the host's too. Frames run in the
 * SysTick handler (timer_board.c); this loop is the background.
 *
 * Options (QEMU: -append "..."): opts_board.h. Exit status (semihosting):
 * 0 ok, 1 error, 2 usage, 3 bad parameter file, 4 initial BIT failed, 5
 * fault (startup_board.c).
 *
 * The phases are separate noinline functions so that what each leaves on
 * the stack is gone before the next: the parameter file is read onto the
 * start-up's stack, which is shallower than the run's
 * (tests/board/stack_usage.py); the stack is painted again when the frames
 * start, so start-up and run are measured apart. */
#include <errno.h>
#include <string.h>

#include "bit.h"
#include "board.h"
#include "opts_board.h"
#include "port_link.h"
#include "run.h"
#include "trace.h"

#define MAX_PARAM_FILE 2048u

static size_t s_stack_startup;  /* deepest stack use before the frames started */
static opts_board_t s_opts;

/* ---- the platform (run.h) ---- */

static void b_print(void *ctx, const char *text)
{
    (void)ctx;
    board_con_puts(text);
}

/* The link, the trace header, the fault test; then the stack is painted
 * again: from here on it is the run's. */
static int b_open(void *ctx)
{
    (void)ctx;
    int rc = port_link_open("uart1");
    if (rc != 0) {
        board_con_printf("ins: link uart1: error %d\n", rc);
        return RUN_EXIT_ERROR;
    }
    board_con_printf("ins: link %s\n", port_link_describe());
    if (s_opts.trace_every != 0u) {
        board_con_write("TRACE ", 6);
        board_con_puts(trace_header_for(ins_errors_on() ? 1 : 0));
    }
    if (s_opts.fault_test != 0) {
        /* a read where the AN385 has no memory: a precise BusFault,
         * escalated to HardFault (the configurable faults stay disabled) */
        board_con_printf("ins: --fault-test: reading 0x%08lx\n", 0x30000000ul);
        board_con_printf("ins: read 0x%08lx\n",
                         (unsigned long)*(volatile uint32_t *)(uintptr_t)0x30000000u);
    }
    s_stack_startup = board_stack_restart();   /* measure the run apart */
    return 0;
}

static void b_trace(void *ctx, const char *row, size_t len, con_t *con)
{
    (void)ctx;
    (void)con;
    board_con_write("TRACE ", 6);
    board_con_write(row, len);
}

static bool b_step(void *ctx, con_t *con)
{
    (void)ctx;
    (void)con;
    return board_console_rx_pending();
}

/* Nothing to do: sleep until the next interrupt (a frame, a key). */
static bool b_wait(void *ctx, con_t *con, bool busy)
{
    (void)ctx;
    (void)con;
    if (!busy && !board_console_rx_pending()) {
        board_wait_for_interrupt();
    }
    return false;
}

/* The deepest stack use (start-up and run apart) and the heap's. */
static void b_stats(void *ctx, con_t *con)
{
    (void)ctx;
    (void)con;
    board_con_printf("board: console input dropped %lu\n",
                     (unsigned long)board_console_rx_dropped());
    size_t run = board_stack_used();
    size_t all = s_stack_startup > run ? s_stack_startup : run;
    if (s_stack_startup == 0u) {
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

static const run_platform_t k_board = {
    .ctx = NULL,
    .print = b_print,
    .screen = NULL,                 /* UART0 in line mode */
    .dx_sink = NULL,                /* set in main: board_dx_sink() */
    .input_waits = false,
    .stopped_waits = true,          /* a UART has no end of input: wait for QUIT */
    .stopped_note = NULL,
    .open = b_open,
    .trace = b_trace,
    .step = b_step,
    .wait = b_wait,
    .close = NULL,
    .stats = b_stats,
};

/* ---- the phases ---- */

/* The parameter file, read onto the stack of start(): it is needed only
 * while ins_init parses it, and the stack is deepest later, in the run
 * (tests/board/stack_usage.py), so the buffer costs no RAM of its own.
 * Returns 0 or the exit status. */
static int load_params(const char *path, char *text, ins_config_t *cfg)
{
    long n = board_host_read_file(path, text, MAX_PARAM_FILE);
    if (n < 0) {
        board_con_printf("ins: %s: %s\n", path,
                         n == -EFBIG ? "larger than 2048 bytes" : "cannot read");
        return RUN_EXIT_PARAMS;
    }
    text[n] = '\0';
    cfg->params_text = text;
    cfg->params_len = (size_t)n;
    cfg->params_name = path;
    return 0;
}

/* Initial BIT, the console UART, the options. Returns 0 or an exit status. */
__attribute__((noinline, noclone)) static int start_bit(uint16_t *bit_word)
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
    if (opts_board_parse(&s_opts) != 0) {
        opts_board_usage();
        return RUN_EXIT_USAGE;
    }
    board_print_bit_report(&rep);
    board_con_printf("bit: ran in %.1f ms (%lu cycles)\n",
                     (double)bit_cycles / (double)BOARD_CPU_HZ * 1e3, (unsigned long)bit_cycles);
    return 0;
}

/* ins_init with the parameter file on this function's stack (its only
 * reader). Returns RUN_GO_ON, RUN_STOPPED or the exit status. noclone:
 * the stack analysis knows the phases by their names. */
__attribute__((noinline, noclone)) static int start(const run_platform_t *pf, run_opts_t *r,
                                                    uint16_t bit_word)
{
    char ptext[MAX_PARAM_FILE + 1u];
    if (s_opts.params != NULL) {
        int st = load_params(s_opts.params, ptext, &r->cfg);
        if (st != 0) {
            return st;
        }
    }
    int st = run_start(pf, r, bit_word);
    r->cfg.params_text = NULL;      /* parsed; this stack goes */
    r->cfg.params_len = 0;
    return st;
}

/* The frames, the background loop and the statistics. noinline: the
 * deepest background chains start here, not below the start-up's state. */
__attribute__((noinline, noclone)) static int run(const run_platform_t *pf,
                                                  const run_opts_t *r)
{
    int st = run_frames(pf, r);
    port_link_close();
    return st;
}

/* Initial BIT failed: the stopped console, with the start-up's stack gone. */
__attribute__((noinline, noclone)) static int stopped(const run_platform_t *pf,
                                                      const run_opts_t *r, uint16_t bit_word)
{
    return run_bit_stopped(pf, r, bit_word);
}

int main(void)
{
    uint16_t bit_word;
    int st = start_bit(&bit_word);
    if (st != 0) {
        return st;
    }
    run_platform_t pf = k_board;
    pf.lines = port_con_lines();
    pf.dx_sink = board_dx_sink();
    pf.dx_dir = board_dx_dir();
    run_opts_t r;
    (void)memset(&r, 0, sizeof r);
    r.cfg.sea_state = s_opts.sea_state;
    r.cfg.ignore_bit = s_opts.ignore_bit != 0;
    r.cfg.block_when_full = false;  /* the frame is an interrupt: it never waits */
    r.cfg.real_time = true;
    r.cfg.trace_every = s_opts.trace_every;
    r.cfg.gmt0_ms = s_opts.gmt0_ms;
    r.mode = PORT_TIMER_REAL;
    r.duration_s = s_opts.duration_s;
    r.max_catchup = 1;
    r.quiet = s_opts.quiet != 0;
    r.trace_exact = s_opts.trace_exact != 0;
    st = start(&pf, &r, bit_word);
    if (st == RUN_STOPPED) {
        return stopped(&pf, &r, bit_word);
    }
    return st == RUN_GO_ON ? run(&pf, &r) : st;
}
