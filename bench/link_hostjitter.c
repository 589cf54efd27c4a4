/* link_hostjitter.c - the host's own timing noise, measured beside the link
 * benchmark (bench/link_bench.sh runs it during each run): a thread that
 * wakes at absolute times base + n x 2.56 ms, as the INS's frame timer
 * releases frames, and records how late each wake-up is, and how far each
 * interval of 24 periods (61.44 ms, the attitude period) and of 384 periods
 * (983.04 ms) is from nominal. Whatever of the link's period deviation this
 * already shows is the host's, not the link's.
 *
 *   link_hostjitter [--seconds N] [--rt] [--kv]
 */
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <sched.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "port_clock.h"
#include "toollib.h"

#define PERIOD_NS 2560000ll

int main(int argc, char **argv)
{
    double secs = 60;
    bool rt = false, kv = false;
    if (tl_bench_opts(argc, argv, "link_hostjitter", &secs, &rt, &kv) != 0) {
        return 2;
    }
    if (!(secs > 0)) {
        fprintf(stderr, "link_hostjitter: --seconds must be positive\n");
        return 2;
    }
    if (rt) {
        struct sched_param sp = {.sched_priority = 30};
        if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) != 0) {
            fprintf(stderr, "link_hostjitter: SCHED_FIFO refused, normal priority\n");
        }
    }
    size_t n = (size_t)(secs * 1e9 / (double)PERIOD_NS);
    int64_t *wake = malloc(n * sizeof *wake);
    double *lat = malloc(n * sizeof *lat);
    double *dev24 = malloc(n * sizeof *dev24);
    double *dev384 = malloc(n * sizeof *dev384);
    if (wake == NULL || lat == NULL || dev24 == NULL || dev384 == NULL) {
        fprintf(stderr, "link_hostjitter: out of memory\n");
        return 1;
    }
    int64_t base = (int64_t)port_clock_ns() + PERIOD_NS;
    size_t slips = 0;
    for (size_t i = 0; i < n; i++) {
        int64_t due = base + (int64_t)i * PERIOD_NS;
        struct timespec ts = {(time_t)(due / 1000000000ll), (long)(due % 1000000000ll)};
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR) {
        }
        wake[i] = (int64_t)port_clock_ns();
        lat[i] = (double)(wake[i] - due) / 1000.0;
        if (wake[i] - due > PERIOD_NS) {
            slips++;
        }
    }
    size_t n24 = 0, n384 = 0;
    for (size_t i = 0; i + 24 < n; i += 24) {
        dev24[n24++] = fabs((double)(wake[i + 24] - wake[i]) / 1e6 - 61.44);
    }
    for (size_t i = 0; i + 384 < n; i += 384) {
        dev384[n384++] = fabs((double)(wake[i + 384] - wake[i]) / 1e6 - 983.04);
    }
    double l50 = tl_pct(lat, n, 50), l99 = tl_pct(lat, n, 99), lmax = tl_pct(lat, n, 100);
    double a50 = tl_pct(dev24, n24, 50), a99 = tl_pct(dev24, n24, 99), amax = tl_pct(dev24, n24, 100);
    double v50 = tl_pct(dev384, n384, 50), v99 = tl_pct(dev384, n384, 99), vmax = tl_pct(dev384, n384, 100);
    if (kv) {
        printf("wakeups=%zu\nslips=%zu\nlat_p50_us=%.0f\nlat_p99_us=%.0f\nlat_max_us=%.0f\n",
               n, slips, l50, l99, lmax);
        printf("att_dev_p50_ms=%.4f\natt_dev_p99_ms=%.4f\natt_dev_max_ms=%.4f\n", a50, a99, amax);
        printf("nav_dev_p50_ms=%.4f\nnav_dev_p99_ms=%.4f\nnav_dev_max_ms=%.4f\n", v50, v99, vmax);
    } else {
        printf("host timer, %zu wake-ups of 2.56 ms%s: late by p50 %.0f us, p99 %.0f us, "
               "max %.0f us, %zu more than a period\n", n, rt ? " (SCHED_FIFO)" : "", l50, l99,
               lmax, slips);
        printf("  61.44 ms intervals |dev| p50 %.4f p99 %.4f max %.4f ms; 983.04 ms intervals "
               "|dev| p50 %.4f p99 %.4f max %.4f ms\n", a50, a99, amax, v50, v99, vmax);
    }
    free(wake);
    free(lat);
    free(dev24);
    free(dev384);
    return 0;
}
