/* link_ptyecho.c - the floor of the link benchmark's latencies on this host:
 * the round trip of one 4-byte frame through a pty pair to a process that
 * answers at once (poll, read, write) and back, every 10 ms, as sporadic as
 * the protocol's EFs. bench/link_bench.sh runs it beside each run. Through
 * tools/insmon the INS's response latency crosses a pty twice (insmon -> INS,
 * INS -> insmon): what this shows is the share of the path, not of the INS.
 *
 *   link_ptyecho [--seconds N] [--rt] [--kv]
 */
#include <errno.h>
#include <math.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "port_clock.h"
#include "pty_posix.h"
#include "toollib.h"

static void set_rt(bool rt)
{
    if (rt) {
        struct sched_param sp = {.sched_priority = 20};
        (void)sched_setscheduler(0, SCHED_FIFO, &sp);
    }
}

/* read exactly n bytes (blocking in poll) */
static int read_n(int fd, uint8_t *b, size_t n)
{
    size_t got = 0;
    while (got < n) {
        struct pollfd pf = {fd, POLLIN, 0};
        if (poll(&pf, 1, 1000) <= 0) {
            return -1;
        }
        ssize_t r = read(fd, b + got, n - got);
        if (r > 0) {
            got += (size_t)r;
        } else if (r < 0 && errno != EAGAIN && errno != EINTR) {
            return -1;
        } else if (r == 0) {
            return -1;
        }
    }
    return 0;
}

int main(int argc, char **argv)
{
    double secs = 60;
    bool rt = false, kv = false;
    if (tl_bench_opts(argc, argv, "link_ptyecho", &secs, &rt, &kv) != 0) {
        return 2;
    }
    pty_posix_t pty;
    int rc = pty_posix_open(&pty, NULL);
    if (rc != 0) {
        fprintf(stderr, "link_ptyecho: pty: %s\n", strerror(-rc));
        return 1;
    }
    int m = pty.master, s = pty.slave;
    pid_t echo = fork();
    if (echo < 0) {
        perror("link_ptyecho: fork");
        return 1;
    }
    if (echo == 0) {
        /* the peer: answers every frame at once */
        set_rt(rt);
        close(m);
        uint8_t b[4];
        while (read_n(s, b, sizeof b) == 0) {
            if (write(s, b, sizeof b) != (ssize_t)sizeof b) {
                break;
            }
        }
        _exit(0);
    }
    close(s);
    set_rt(rt);
    size_t n = (size_t)(secs * 100.0);
    double *rtt = malloc((n ? n : 1) * sizeof *rtt);
    if (rtt == NULL) {
        return 1;
    }
    size_t k = 0;
    static const uint8_t frame[4] = {0xE5, 0x00, 0x03, 0x19};   /* RTR */
    int64_t next = (int64_t)port_clock_ns() + 10000000ll;
    for (size_t i = 0; i < n; i++) {
        struct timespec ts = {(time_t)(next / 1000000000ll), (long)(next % 1000000000ll)};
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR) {
        }
        next += 10000000ll;
        int64_t t0 = (int64_t)port_clock_ns();
        uint8_t b[4];
        if (write(m, frame, sizeof frame) != (ssize_t)sizeof frame || read_n(m, b, sizeof b) != 0) {
            break;
        }
        rtt[k++] = (double)((int64_t)port_clock_ns() - t0) / 1000.0;
    }
    kill(echo, SIGTERM);
    waitpid(echo, NULL, 0);
    double p50 = tl_pct(rtt, k, 50), p99 = tl_pct(rtt, k, 99), mx = tl_pct(rtt, k, 100);
    if (kv) {
        printf("rtt_n=%zu\nrtt_p50_us=%.0f\nrtt_p99_us=%.0f\nrtt_max_us=%.0f\n", k, p50, p99, mx);
    } else {
        printf("pty round trip (4 bytes there and back, every 10 ms%s): n=%zu p50 %.0f us, "
               "p99 %.0f us, max %.0f us\n", rt ? ", SCHED_FIFO" : "", k, p50, p99, mx);
    }
    free(rtt);
    return k == n ? 0 : 1;
}
