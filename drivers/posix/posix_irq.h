/* posix_irq.h - interrupt emulation for the host port (private to drivers/posix).
 * A signal handler "raises" an interrupt line; if the frame context is inside
 * a critical section (port_crit) the body is deferred and runs when the
 * outermost critical section exits, exactly like a masked IRQ becoming
 * pending. Only the frame thread takes these signals. */
#ifndef POSIX_IRQ_H
#define POSIX_IRQ_H

#include <stdbool.h>

enum { POSIX_IRQ_LINK = 0, POSIX_IRQ_COUNT };

typedef void (*posix_irq_body_t)(void);

void posix_irq_register(int line, posix_irq_body_t body);
/* From a signal handler (or the frame thread): run now or mark pending. */
void posix_irq_raise(int line);
/* The signals the frame thread takes (SIGIO, the timer signal): all other
 * threads must block them. */
void posix_irq_sigset(void *sigset_out);
int posix_timer_signal(void);
/* The timer says when frames start (true, before the frame thread exists)
 * and end (false, by the frame thread after its last frame); the frame
 * thread marks itself. While frames run only it may enter port_crit
 * (checked in debug builds). */
void posix_crit_frames_running(bool running);
void posix_crit_set_frame_thread(void);
/* True where port_crit may be entered now (the frame thread, or any thread
 * while no frame thread runs). */
bool posix_crit_allowed(void);

#endif
