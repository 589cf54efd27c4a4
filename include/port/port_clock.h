/* port_clock.h - clocks of the platform.
 *   port_clock_ns      monotonic nanoseconds (host CLOCK_MONOTONIC, board SysTick)
 *   port_cycles        a cheap free-running cycle counter for task timing
 *   port_gmt_ms_now    time of day, ms since 00:00:00 UTC, for GMT at frame 0
 * The simulation itself never reads these: it counts frames (simtime.h). */
#ifndef PORT_CLOCK_H
#define PORT_CLOCK_H

#include <stdint.h>

uint64_t port_clock_ns(void);
uint64_t port_cycles(void);
/* Cycles per microsecond of port_cycles(), > 0 (host: calibrated once). */
double port_cycles_per_us(void);
/* Returns 0 and the time of day in [0, 86 399 999] ms, or a negative errno
 * when the platform has no wall clock. */
int port_gmt_ms_now(uint32_t *ms_of_day);
/* Let another thread run (virtual-time back-pressure); a no-op on the board. */
void port_yield(void);

#endif
