/* port_timer.h - the minor-frame timer: the system's periodic interrupt.
 *
 * The port releases frames and calls the frame function in "frame context",
 * which preempts the background (console, DX writer):
 *   host real time  - a POSIX timer (CLOCK_MONOTONIC) signal per period wakes a
 *                     dedicated frame thread; missed expirations are detected
 *                     with timer_getoverrun() and caught up (bounded).
 *   host virtual    - frames are released back to back, as fast as the CPU runs.
 *   board           - the SysTick interrupt.
 *   test            - frames run only when the test steps them.
 * Frame numbers start at 0 and are the only source of simulation time.
 */
#ifndef PORT_TIMER_H
#define PORT_TIMER_H

#include <stdbool.h>
#include <stdint.h>

typedef void (*port_frame_fn_t)(void *ctx, uint64_t frame);

typedef enum {
    PORT_TIMER_REAL = 0,
    PORT_TIMER_VIRTUAL = 1,
} port_timer_mode_t;

typedef struct {
    uint32_t period_us;       /* minor frame, 2560 */
    port_timer_mode_t mode;
    uint64_t max_frames;      /* stop after this many frames; 0 = run until stopped */
    uint32_t max_catchup;     /* real time: frames run back to back after a delay */
    int rt_priority;          /* host: SCHED_FIFO priority of the frame thread, 0 = none */
    port_frame_fn_t fn;
    void *ctx;
} port_timer_cfg_t;

typedef struct {
    uint64_t released;        /* timer expirations seen (incl. overruns) */
    uint64_t run;             /* frames executed */
    uint64_t slips;           /* frames started more than one period late */
    uint64_t skipped;         /* frames not run: backlog beyond max_catchup */
    uint64_t lat_max_ns;      /* worst release latency (real time) */
    uint64_t lat_sum_ns;      /* sum of release latencies */
    uint64_t mask_restored;   /* host: ticks awaited in vain with the frame thread's
                               * signal mask found changed (a TSan runtime), put back */
} port_timer_stats_t;

/* Start releasing frames. Returns 0 or a negative errno. */
int port_timer_start(const port_timer_cfg_t *cfg);
/* Ask the frame context to stop after the current frame; safe from any context. */
void port_timer_stop(void);
/* True once the timer has stopped (stop requested and honoured, or max_frames run). */
bool port_timer_done(void);
/* Wait (background) until done; returns 0 or a negative errno. */
int port_timer_join(void);
/* Copy the statistics. The frame context owns them: call after
 * port_timer_join() (or from the frame context), not while frames run. */
void port_timer_get_stats(port_timer_stats_t *out);
/* Release latency histogram, 1 us bins, the last bin collecting the rest:
 * copies up to nbins bins and returns how many the port keeps, or -ENOTSUP. */
int port_timer_latency_hist(uint64_t *bins, uint32_t nbins);

#endif
