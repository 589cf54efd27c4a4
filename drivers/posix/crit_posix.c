/* crit_posix.c - critical sections on the host (port_crit.h): a soft mask.
 * Masking with sigprocmask costs two system calls per critical section; the
 * frame enters several per frame, so the mask is a counter instead and the
 * signal handler defers its body while it is set (posix_irq.h). */
#include <signal.h>
#include <stddef.h>

#include "port_crit.h"
#include "posix_irq.h"

static volatile sig_atomic_t s_depth;
static volatile sig_atomic_t s_pending[POSIX_IRQ_COUNT];
static posix_irq_body_t s_body[POSIX_IRQ_COUNT];

#define BARRIER() __asm__ __volatile__("" ::: "memory")

void posix_irq_register(int line, posix_irq_body_t body)
{
    if (line >= 0 && line < POSIX_IRQ_COUNT) {
        s_body[line] = body;
    }
}

/* Run pending bodies, masked (a signal arriving meanwhile only marks its
 * line pending and this loop picks it up). Balanced changes of s_depth by a
 * handler cannot corrupt the interrupted increment or decrement. */
static void run_pending(void)
{
    s_depth++;
    BARRIER();
    for (int i = 0; i < POSIX_IRQ_COUNT; i++) {
        while (s_pending[i]) {
            s_pending[i] = 0;
            BARRIER();
            if (s_body[i] != NULL) {
                s_body[i]();
            }
            BARRIER();
        }
    }
    s_depth--;
}

void posix_irq_raise(int line)
{
    if (line < 0 || line >= POSIX_IRQ_COUNT) {
        return;
    }
    s_pending[line] = 1;
    BARRIER();
    if (s_depth == 0) {
        run_pending();
    }
}

port_crit_t port_crit_enter(void)
{
    s_depth++;
    BARRIER();
    return 0;
}

void port_crit_exit(port_crit_t saved)
{
    (void)saved;
    BARRIER();
    if (--s_depth == 0) {
        run_pending();
    }
}

int posix_timer_signal(void)
{
    return SIGRTMIN;
}

void posix_irq_sigset(void *out)
{
    sigset_t *set = out;
    sigemptyset(set);
    sigaddset(set, SIGIO);
    sigaddset(set, SIGRTMIN);
}
