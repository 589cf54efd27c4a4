/* posix_irq.h - interrupt emulation for the host port (private to drivers/posix).
 * A signal handler "raises" an interrupt line; if the frame context is inside
 * a critical section (port_crit) the body is deferred and runs when the
 * outermost critical section exits, exactly like a masked IRQ becoming
 * pending. Only the frame thread takes these signals. */
#ifndef POSIX_IRQ_H
#define POSIX_IRQ_H

enum { POSIX_IRQ_LINK = 0, POSIX_IRQ_COUNT };

typedef void (*posix_irq_body_t)(void);

void posix_irq_register(int line, posix_irq_body_t body);
/* From a signal handler (or the frame thread): run now or mark pending. */
void posix_irq_raise(int line);
/* The signals the frame thread takes (SIGIO, the timer signal): all other
 * threads must block them. */
void posix_irq_sigset(void *sigset_out);
int posix_timer_signal(void);

#endif
