/* core_latency - frame release latency of the host frame timer in real time
 * (issue 2, item 8b). Runs the INS exactly as `ins` does (ins_init at sea
 * state 7, the POSIX frame timer, a background loop draining events every
 * 5 ms) for a number of seconds, then prints the release latency
 * percentiles from the timer's 1 us histogram (port_timer_latency_hist), the
 * slips and skipped frames, and the executive's per-frame CPU time.
 *
 *   core_latency [--seconds S] [--rt-priority P] [--dma-latency0] [--hist FILE]
 *
 * --dma-latency0 holds /dev/cpu_dma_latency at 0 during the run, as
 * cyclictest does by default, so that both are measured alike.
 * Output: one "key value" line per figure (parsed by bench/core_latency.sh). */
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "evt.h"
#include "exec.h"
#include "ins.h"
#include "msg.h"
#include "port_clock.h"
#include "port_link.h"
#include "port_timer.h"
#include "posix_irq.h"
#include "simtime.h"

#define NBINS 4096u

static uint64_t s_hist[NBINS];

/* smallest latency (us) with at least q of the samples at or below it */
static double percentile(const uint64_t *h, uint32_t n, uint64_t total, double q)
{
    uint64_t need = (uint64_t)(q * (double)total + 0.999999);
    uint64_t acc = 0;
    for (uint32_t i = 0; i < n; i++) {
        acc += h[i];
        if (acc >= need) {
            return (double)i;
        }
    }
    return (double)(n - 1);
}

typedef struct {
    double seconds;
    int prio, dma0;
    const char *hist_path;
} opts_t;

/* -1 to go on, else the exit status */
static int parse_args(int argc, char **argv, opts_t *o)
{
    o->seconds = 60.0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--seconds") == 0 && i + 1 < argc) {
            o->seconds = atof(argv[++i]);
        } else if (strcmp(argv[i], "--rt-priority") == 0 && i + 1 < argc) {
            o->prio = atoi(argv[++i]);
        } else if (strcmp(argv[i], "--dma-latency0") == 0) {
            o->dma0 = 1;
        } else if (strcmp(argv[i], "--hist") == 0 && i + 1 < argc) {
            o->hist_path = argv[++i];
        } else {
            fprintf(stderr, "usage: core_latency [--seconds S] [--rt-priority P] "
                            "[--dma-latency0] [--hist FILE]\n");
            return 2;
        }
    }
    if (!(o->seconds > 0.0)) {
        fprintf(stderr, "core_latency: --seconds must be positive\n");
        return 2;
    }
    return -1;
}

/* The INS's frames on the real-time timer for o->seconds, the background
 * draining the events: 0, or 1 after saying why. */
static int run_frames(const opts_t *o)
{
    ins_config_t cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.sea_state = 7;
    cfg.gmt0_ms = 12u * 3600000u;
    param_file_error_t perr;
    if (ins_init(&cfg, MSG_BW_IBIT_RUN, &perr) != 0 || port_link_open("none") != 0) {
        fprintf(stderr, "core_latency: init failed\n");
        return 1;
    }
    port_timer_cfg_t tc = {
        .period_us = EXEC_FRAME_US,
        .mode = PORT_TIMER_REAL,
        .max_frames = simtime_frames(o->seconds),
        .max_catchup = 8,
        .rt_priority = o->prio,
        .fn = ins_frame,
        .ctx = NULL,
    };
    int rc = port_timer_start(&tc);
    if (rc != 0) {
        fprintf(stderr, "core_latency: timer: %s\n", strerror(-rc));
        return 1;
    }
    struct timespec tick = {0, 5000000};
    while (!port_timer_done()) {
        evt_t e;
        while (evt_pop(&e)) {
        }
        port_link_poll();
        nanosleep(&tick, NULL);
    }
    int jrc = port_timer_join();
    if (jrc == -EPERM) {
        printf("warning SCHED_FIFO refused\n");
    } else if (jrc != 0) {
        fprintf(stderr, "core_latency: timer failed: %s\n", strerror(-jrc));
        return 1;
    }
    port_link_close();
    return 0;
}

/* The figures (key value lines) and the histogram file: 0 or 1. */
static int report(const opts_t *o)
{
    port_timer_stats_t ts;
    port_timer_get_stats(&ts);
    int nb = port_timer_latency_hist(s_hist, NBINS);
    if (nb < 0) {
        fprintf(stderr, "core_latency: no latency histogram\n");
        return 1;
    }
    uint32_t n = (uint32_t)nb < NBINS ? (uint32_t)nb : NBINS;
    uint64_t total = 0;
    for (uint32_t i = 0; i < n; i++) {
        total += s_hist[i];
    }
    if (o->hist_path != NULL) {
        FILE *f = fopen(o->hist_path, "w");
        if (f != NULL) {
            for (uint32_t i = 0; i < n; i++) {
                if (s_hist[i] != 0) {
                    fprintf(f, "%u %llu\n", i, (unsigned long long)s_hist[i]);
                }
            }
            fclose(f);
        }
    }
    const exec_t *ex = ins_exec();
    double cpu = port_cycles_per_us();
    printf("seconds %.3f\n", o->seconds);
    printf("rt_priority %d\n", o->prio);
    printf("frames %llu\n", (unsigned long long)ts.run);
    printf("samples %llu\n", (unsigned long long)total);
    printf("p50_us %.0f\n", percentile(s_hist, n, total, 0.50));
    printf("p99_us %.0f\n", percentile(s_hist, n, total, 0.99));
    printf("p999_us %.0f\n", percentile(s_hist, n, total, 0.999));
    printf("max_us %.1f\n", (double)ts.lat_max_ns / 1000.0);
    printf("mean_us %.1f\n", ts.run ? (double)ts.lat_sum_ns / 1000.0 / (double)ts.run : 0.0);
    printf("slips %llu\n", (unsigned long long)ts.slips);
    printf("skipped %llu\n", (unsigned long long)ts.skipped);
    printf("frame_cpu_mean_us %.3f\n",
           ex->frames ? (double)ex->frame_total_cyc / cpu / (double)ex->frames : 0.0);
    printf("frame_cpu_max_us %.3f\n", (double)ex->frame_max_cyc / cpu);
    printf("frame_overruns %llu\n", (unsigned long long)ex->frame_overruns);
    return 0;
}

int main(int argc, char **argv)
{
    opts_t o = {0};
    int rc = parse_args(argc, argv, &o);
    if (rc >= 0) {
        return rc;
    }
    /* as ins: the background never takes the frame and link signals */
    sigset_t irq;
    posix_irq_sigset(&irq);
    pthread_sigmask(SIG_BLOCK, &irq, NULL);

    int dma_fd = -1;
    if (o.dma0) {
        dma_fd = open("/dev/cpu_dma_latency", O_WRONLY);
        int32_t zero = 0;
        if (dma_fd < 0 || write(dma_fd, &zero, sizeof zero) != (ssize_t)sizeof zero) {
            fprintf(stderr, "core_latency: /dev/cpu_dma_latency: %s (going on)\n",
                    strerror(errno));
        }
    }
    if (run_frames(&o) != 0) {
        return 1;
    }
    if (dma_fd >= 0) {
        close(dma_fd);
    }
    return report(&o);
}
