/* crit_posix.c - critical sections on the host (port_crit.h): a soft mask.
 *
 * The frame thread is the host's CPU: it runs the frames, and the link and
 * timer signals are delivered to it alone (every other thread blocks them,
 * posix_irq_sigset). Masking with sigprocmask would cost two system calls
 * per critical section, so the mask is a depth counter of that one thread
 * instead: a signal arriving while it is set only marks its line pending,
 * and the outermost port_crit_exit runs the body, like a pending IRQ.
 *
 * Because only the frame thread (and the signal handlers that interrupt
 * it) ever touch s_depth and s_pending, a plain volatile sig_atomic_t is
 * enough: there is no second thread to lose an update. Any other thread
 * entering here would break that, so a debug build asserts it: the
 * critical section is allowed in the frame thread, and in any thread while
 * no frame thread runs (start-up before the timer, shutdown after join). */
#include <assert.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdbool.h>
#include <stddef.h>

#include "port_crit.h"
#include "posix_irq.h"

static volatile sig_atomic_t s_depth;
static volatile sig_atomic_t s_pending[POSIX_IRQ_COUNT];
static posix_irq_body_t s_body[POSIX_IRQ_COUNT];

/* frame-context bookkeeping for the debug check */
static _Thread_local bool t_frame_thread;
static atomic_bool s_frames_running;

#define BARRIER() __asm__ __volatile__("" ::: "memory")

void posix_irq_register(int line, posix_irq_body_t body)
{
    if (line >= 0 && line < POSIX_IRQ_COUNT) {
        s_body[line] = body;
    }
}

void posix_crit_frames_running(bool running)
{
    atomic_store(&s_frames_running, running);
}

void posix_crit_set_frame_thread(void)
{
    t_frame_thread = true;
}

bool posix_crit_allowed(void)
{
    return t_frame_thread || !atomic_load(&s_frames_running);
}

/* Run pending bodies, masked (a signal arriving meanwhile only marks its
 * line pending and this loop picks it up). A handler that interrupts an
 * increment or decrement of s_depth leaves it balanced: it only ever
 * raises and lowers it by the same amount in this same thread. */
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
    assert(posix_crit_allowed() && "port_crit outside the frame context");
    s_depth++;
    BARRIER();
    return 0;
}

void port_crit_exit(port_crit_t saved)
{
    (void)saved;
    assert(s_depth > 0 && "port_crit_exit without enter");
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
