/* clock_posix.c - host clocks (port_clock.h). port_cycles() comes from
 * cycles_<arch>.c, chosen by CMake. */
#include <errno.h>
#include <sched.h>
#include <time.h>

#include "port_clock.h"

uint64_t port_clock_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

int port_gmt_ms_now(uint32_t *ms_of_day)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_REALTIME, &ts) != 0) {
        return -errno;
    }
    uint64_t ms = (uint64_t)ts.tv_sec * 1000u + (uint64_t)ts.tv_nsec / 1000000u;
    *ms_of_day = (uint32_t)(ms % 86400000u);
    return 0;
}

void port_yield(void)
{
    sched_yield();
}
