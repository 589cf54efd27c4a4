/* stop_posix.c - see stop_posix.h. */
#include "stop_posix.h"

#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <semaphore.h>
#include <signal.h>
#include <stdatomic.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "link_posix.h"
#include "port_timer.h"

static pthread_t s_thread;
static atomic_int s_signal;
static atomic_bool s_finished;
static sem_t s_done;

static void put_err(const char *text)
{
    /* stderr may be the stopped terminal too: try once, never wait */
    int fl = fcntl(STDERR_FILENO, F_GETFL);
    if (fl >= 0) {
        (void)fcntl(STDERR_FILENO, F_SETFL, fl | O_NONBLOCK);
    }
    ssize_t n = write(STDERR_FILENO, text, strlen(text));
    (void)n;
}

static void *stop_thread(void *arg)
{
    (void)arg;
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    int sig = 0;
    while (sigwait(&set, &sig) != 0) {
    }
    atomic_store(&s_signal, sig);
    port_timer_stop();
    struct timespec dl;
    clock_gettime(CLOCK_REALTIME, &dl);
    dl.tv_nsec += (long)POSIX_STOP_GRACE_MS * 1000000L;
    dl.tv_sec += dl.tv_nsec / 1000000000L;
    dl.tv_nsec %= 1000000000L;
    for (;;) {
        if (sem_timedwait(&s_done, &dl) == 0 || atomic_load(&s_finished)) {
            return NULL;          /* the normal shutdown made it */
        }
        if (errno == ETIMEDOUT) {
            break;
        }
    }
    posix_link_unlink_path();
    put_err(sig == SIGINT ? "ins: SIGINT: the background is blocked (output not drained); "
                            "forced exit without the statistics\n"
                          : "ins: SIGTERM: the background is blocked (output not drained); "
                            "forced exit without the statistics\n");
    _exit(POSIX_STOP_FORCED_EXIT);
}

int posix_stop_start(void)
{
    atomic_store(&s_signal, 0);
    atomic_store(&s_finished, false);
    if (sem_init(&s_done, 0, 0) != 0) {
        return -errno;
    }
    int rc = pthread_create(&s_thread, NULL, stop_thread, NULL);
    if (rc != 0) {
        return -rc;
    }
    return pthread_detach(s_thread) == 0 ? 0 : -EINVAL;
}

bool posix_stop_requested(void)
{
    return atomic_load(&s_signal) != 0;
}

int posix_stop_signal(void)
{
    return atomic_load(&s_signal);
}

void posix_stop_finished(void)
{
    atomic_store(&s_finished, true);
    (void)sem_post(&s_done);
}
