/* port_crit.h - critical sections: mask the link handler (and the frame
 * tick) from the frame context.
 *
 * The contract, the same on every port:
 *  - Only the frame context (the cyclic executive's frame and the link
 *    handler that preempts it) may enter. The background (console, DX,
 *    trace writers) never does: it reads the frame's results through the
 *    SPSC rings, atomics, the sequence-locked clock (simtime.h) and the
 *    snapshot (ins.h). Before the frames start and after they stopped,
 *    any context may (nothing runs concurrently then). Debug builds assert
 *    this.
 *  - Nestable: exit restores exactly the state enter saved.
 *  - Async-signal-safe / callable from an interrupt handler.
 * Host (drivers/posix): the frame thread takes the link and timer signals
 * alone; the mask is that thread's depth counter and a signal arriving
 * inside it is deferred to the outermost exit, like a pending IRQ. Board:
 * PRIMASK. Test: a depth counter (single-threaded tests). */
#ifndef PORT_CRIT_H
#define PORT_CRIT_H

#include <stdint.h>

typedef uint32_t port_crit_t;

port_crit_t port_crit_enter(void);
void port_crit_exit(port_crit_t saved);

#endif
