/* cycles_x86_64.c - port_cycles() from the TSC (constant and invariant on
 * the machines this runs on: ~11 ns a read, against ~30 ns for
 * clock_gettime), calibrated once against CLOCK_MONOTONIC. */
#include <time.h>
#include <x86intrin.h>

#include "port_clock.h"

uint64_t port_cycles(void)
{
    return __rdtsc();
}

double port_cycles_per_us(void)
{
    static double s_rate;
    if (s_rate > 0.0) {
        return s_rate;
    }
    uint64_t n0 = port_clock_ns(), c0 = __rdtsc();
    struct timespec d = {0, 20000000};   /* 20 ms */
    while (nanosleep(&d, &d) != 0) {
    }
    uint64_t n1 = port_clock_ns(), c1 = __rdtsc();
    s_rate = (double)(c1 - c0) * 1000.0 / (double)(n1 - n0);
    if (!(s_rate > 0.0)) {
        s_rate = 1000.0;
    }
    return s_rate;
}
