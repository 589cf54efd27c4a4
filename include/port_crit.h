/* port_crit.h - critical sections: mask the link and frame interrupts.
 * Host: blocks SIGIO and the timer signal in the calling thread. Board: PRIMASK.
 * Nestable: exit restores exactly the state enter saved. Async-signal-safe. */
#ifndef PORT_CRIT_H
#define PORT_CRIT_H

#include <stdint.h>

typedef uint32_t port_crit_t;

port_crit_t port_crit_enter(void);
void port_crit_exit(port_crit_t saved);

#endif
