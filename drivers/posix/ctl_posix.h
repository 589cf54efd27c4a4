/* ctl_posix.h - the control port on the host (ins --control, docs/control.md):
 * a Unix or TCP socket the background context owns. Clients send lines
 * (the console's commands, ?queries, STEP / RUN in lockstep); each line
 * gets one JSON reply in order; ?WATCH streams the INS's events. Every
 * socket is non-blocking and served from the background loop's pass; the
 * frames are never held up by a client (a client whose bounded output
 * queue fills is dropped). Host only: the board keeps its line console. */
#ifndef CTL_POSIX_H
#define CTL_POSIX_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "con.h"
#include "evt.h"

#define CTL_POSIX_MAX_CLIENTS 16         /* clients at once; one more is told and closed */
#define CTL_POSIX_OUTQ 65536u            /* bytes queued to one client before it is dropped */

/* Options (before ctl_posix_open): the SPEC of --control
 * (unix:PATH or tcp:ADDR:PORT), --control-any-address. Returns 0 or -1
 * after saying why on stderr. */
int ctl_posix_option(const char *spec, bool any_address);
bool ctl_posix_wanted(void);
/* Create the socket (after ins_init); lockstep: the frames wait for the
 * port (lockstep_posix.h; before the timer starts). 0 or -errno (said on
 * stderr). */
int ctl_posix_open(bool lockstep);
/* One background pass: accept, read, answer, write. Returns true if it did something. */
bool ctl_posix_step(con_t *con);
/* An event the console drains (ins_observer_t.event; ctl_posix_open sets it). */
void ctl_posix_tap(const evt_t *e);
/* After the frames: an END object to every client, then closed; the Unix
 * socket removed. */
void ctl_posix_close(void);
/* Clients accepted, dropped for not reading, lines refused (the statistics). */
void ctl_posix_stats(uint32_t *accepted, uint32_t *dropped, uint32_t *refused);
/* Those as one "control:" line, when --control was given. */
void ctl_posix_print_stats(FILE *f);

#endif
