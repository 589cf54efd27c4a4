/* cycles_generic.c - port_cycles() as nanoseconds of CLOCK_MONOTONIC, for
 * hosts without a known cycle counter. */
#include "port_clock.h"

uint64_t port_cycles(void)
{
    return port_clock_ns();
}

double port_cycles_per_us(void)
{
    return 1000.0;
}
