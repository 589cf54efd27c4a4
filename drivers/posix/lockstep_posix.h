/* lockstep_posix.h - lockstep virtual time on the host (ins --lockstep,
 * docs/control.md): the frames of --virtual-time run only as far as the
 * control port allowed (STEP, RUN UNTIL, RUN FOR). Frame 0 waits until the
 * first allowance. Background context, but the frame thread's gate. */
#ifndef LOCKSTEP_POSIX_H
#define LOCKSTEP_POSIX_H

#include <stdbool.h>
#include <stdint.h>

/* Before port_timer_start with PORT_TIMER_VIRTUAL. */
void posix_lockstep_enable(void);
bool posix_lockstep_on(void);
/* Frames 0 .. frames-1 may run (an allowance never shrinks). */
void posix_lockstep_allow(uint64_t frames);
/* Every frame allowed has run and the frame thread waits at its gate: no
 * frame runs until the background allows more, so it may read the state
 * (and take critical sections) meanwhile. */
bool posix_lockstep_paused(void);
/* Frames run so far (the next frame's number). */
uint64_t posix_lockstep_ran(void);

#endif
