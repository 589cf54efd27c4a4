/* timer_posix.c - the frame timer on the host (port_timer.h).
 *
 * Real time: a POSIX timer on CLOCK_MONOTONIC signals the frame thread every
 * period (absolute schedule: frame n is released at base + n x period). The
 * handler is the tick interrupt: it only adds 1 + timer_getoverrun() to the
 * released count and posts a semaphore (both async-signal-safe); the frame
 * thread runs the frames. Missed expirations are caught up back to back, at
 * most max_catchup of them; beyond that frames are skipped (the counter jumps
 * so that frame n still means t = n x period) and counted.
 * Virtual time: frames run back to back, no timer. */
#include <errno.h>
#include <pthread.h>
#include <sched.h>
#include <semaphore.h>
#include <signal.h>
#include <stdatomic.h>
#include <string.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include "lockstep_posix.h"
#include "port_clock.h"
#include "port_timer.h"
#include "posix_irq.h"

#define HIST_BINS 4096u

static port_timer_cfg_t s_cfg;
static pthread_t s_thread;
static bool s_started;
static atomic_bool s_stop;
static atomic_bool s_done;
static timer_t s_timer;
static atomic_uint_fast64_t s_released;
static sem_t s_sem;
static port_timer_stats_t s_stats;
static uint64_t s_hist[HIST_BINS];
static int s_start_error;

static void tick_isr(int sig, siginfo_t *si, void *uc)
{
    (void)sig;
    (void)si;
    (void)uc;
    int saved = errno;
    int ov = timer_getoverrun(s_timer);
    atomic_fetch_add_explicit(&s_released, 1u + (ov > 0 ? (unsigned)ov : 0u),
                              memory_order_release);
    sem_post(&s_sem);
    errno = saved;
}

/* Lockstep (lockstep_posix.h): virtual time, each frame waits until the
 * background allowed it. The frame thread sleeps on the condition between
 * steps; nothing else of the INS runs then, so a paused state is still. */
static pthread_mutex_t s_ls_mu = PTHREAD_MUTEX_INITIALIZER;
static pthread_cond_t s_ls_cv = PTHREAD_COND_INITIALIZER;
static atomic_bool s_lockstep;             /* set at start-up, read by the stop thread too */
static uint64_t s_ls_allowed;            /* under s_ls_mu */
static bool s_ls_waiting;                /* under s_ls_mu: the frame thread is at the gate */
static atomic_uint_fast64_t s_ls_ran;

void posix_lockstep_enable(void)
{
    atomic_store(&s_lockstep, true);
}

bool posix_lockstep_on(void)
{
    return atomic_load(&s_lockstep);
}

void posix_lockstep_allow(uint64_t frames)
{
    (void)pthread_mutex_lock(&s_ls_mu);
    if (frames > s_ls_allowed) {
        s_ls_allowed = frames;
    }
    (void)pthread_cond_broadcast(&s_ls_cv);
    (void)pthread_mutex_unlock(&s_ls_mu);
}

bool posix_lockstep_paused(void)
{
    (void)pthread_mutex_lock(&s_ls_mu);
    bool paused = s_ls_waiting;
    (void)pthread_mutex_unlock(&s_ls_mu);
    return paused;
}

uint64_t posix_lockstep_ran(void)
{
    return atomic_load_explicit(&s_ls_ran, memory_order_acquire);
}

/* Lockstep: until frame n may run or a stop. Returns false on a stop. */
static bool lockstep_gate(uint64_t n)
{
    (void)pthread_mutex_lock(&s_ls_mu);
    if (!atomic_load(&s_stop) && n >= s_ls_allowed) {
        /* at the gate no frame runs: the background may read the state
         * and enter critical sections (crit_posix.c) until it allows more,
         * which it alone does, so never while it reads */
        s_ls_waiting = true;
        posix_crit_frames_running(false);
        while (!atomic_load(&s_stop) && n >= s_ls_allowed) {
            (void)pthread_cond_wait(&s_ls_cv, &s_ls_mu);
        }
        posix_crit_frames_running(true);
        s_ls_waiting = false;
    }
    (void)pthread_mutex_unlock(&s_ls_mu);
    return !atomic_load(&s_stop);
}

static void run_virtual(void)
{
    for (uint64_t n = 0; !atomic_load(&s_stop) &&
                         (s_cfg.max_frames == 0 || n < s_cfg.max_frames); n++) {
        if (posix_lockstep_on() && !lockstep_gate(n)) {
            break;
        }
        s_cfg.fn(s_cfg.ctx, n);
        s_stats.run++;
        s_stats.released++;
        atomic_store_explicit(&s_ls_ran, n + 1u, memory_order_release);
    }
}

static int arm_timer(uint64_t *base_ns)
{
    struct sigevent sev;
    memset(&sev, 0, sizeof sev);
    /* deliver to this thread: it is the only one that takes the signal */
    sev.sigev_notify = SIGEV_THREAD_ID;
    sev.sigev_signo = posix_timer_signal();
    sev._sigev_un._tid = (pid_t)syscall(SYS_gettid);
    if (timer_create(CLOCK_MONOTONIC, &sev, &s_timer) != 0) {
        return -errno;
    }
    uint64_t period_ns = (uint64_t)s_cfg.period_us * 1000u;
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    uint64_t first = (uint64_t)now.tv_sec * 1000000000u + (uint64_t)now.tv_nsec + period_ns;
    struct itimerspec its;
    its.it_value.tv_sec = (time_t)(first / 1000000000u);
    its.it_value.tv_nsec = (long)(first % 1000000000u);
    its.it_interval.tv_sec = 0;
    its.it_interval.tv_nsec = (long)period_ns;
    if (timer_settime(s_timer, TIMER_ABSTIME, &its, NULL) != 0) {
        int e = -errno;
        timer_delete(s_timer);
        return e;
    }
    *base_ns = first;
    return 0;
}

/* The frame thread's own signal mask (the link and tick interrupts open),
 * and the wait for the next release. The wait gives up after a few frames
 * without a tick and puts that mask back: ThreadSanitizer's runtime (gcc
 * 12's libtsan) can leave a thread with every signal blocked after it ran
 * deferred handlers that nest (seen in the TSan soak: the frame thread's
 * SigBlk all ones, the tick pending, the frames stopped for good). Without
 * TSan the kernel restores the mask on every handler return and the timeout
 * only ever finds it unchanged. */
static sigset_t s_frame_mask;

#define RELEASE_WAIT_NS 20000000L      /* 20 ms: about 8 frames */

static int wait_release(void)
{
    struct timespec until;
    if (clock_gettime(CLOCK_REALTIME, &until) != 0) {
        return sem_wait(&s_sem);
    }
    until.tv_nsec += RELEASE_WAIT_NS;
    if (until.tv_nsec >= 1000000000L) {
        until.tv_nsec -= 1000000000L;
        until.tv_sec++;
    }
    if (sem_timedwait(&s_sem, &until) == 0) {
        return 0;
    }
    if (errno == ETIMEDOUT) {
        sigset_t now;
        if (pthread_sigmask(SIG_SETMASK, &s_frame_mask, &now) == 0 &&
            (sigismember(&now, SIGIO) == 1 || sigismember(&now, posix_timer_signal()) == 1)) {
            s_stats.mask_restored++;
        }
    }
    return -1;
}

static void run_real(void)
{
    uint64_t base_ns = 0;
    int rc = arm_timer(&base_ns);
    if (rc != 0) {
        s_start_error = rc;
        return;
    }
    uint64_t period_ns = (uint64_t)s_cfg.period_us * 1000u;
    uint64_t next = 0;
    uint32_t catchup = s_cfg.max_catchup == 0 ? 1 : s_cfg.max_catchup;
    while (!atomic_load(&s_stop) && (s_cfg.max_frames == 0 || next < s_cfg.max_frames)) {
        if (wait_release() != 0) {
            continue;   /* EINTR, or the safety timeout */
        }
        uint64_t rel = atomic_load_explicit(&s_released, memory_order_acquire);
        s_stats.released = rel;
        while (next < rel && !atomic_load(&s_stop) &&
               (s_cfg.max_frames == 0 || next < s_cfg.max_frames)) {
            if (rel - next > catchup) {
                s_stats.skipped += rel - next - catchup;
                next = rel - catchup;
            }
            uint64_t now = port_clock_ns();
            uint64_t due = base_ns + next * period_ns;
            uint64_t lat = now > due ? now - due : 0;
            s_stats.lat_sum_ns += lat;
            if (lat > s_stats.lat_max_ns) {
                s_stats.lat_max_ns = lat;
            }
            uint64_t bin = lat / 1000u;
            s_hist[bin < HIST_BINS ? bin : HIST_BINS - 1]++;
            if (lat > period_ns) {
                s_stats.slips++;
            }
            s_cfg.fn(s_cfg.ctx, next);
            next++;
            s_stats.run++;
            rel = atomic_load_explicit(&s_released, memory_order_acquire);
        }
    }
    timer_delete(s_timer);
}

static void *frame_thread(void *arg)
{
    (void)arg;
    posix_crit_set_frame_thread();
    sigset_t set;
    posix_irq_sigset(&set);
    pthread_sigmask(SIG_UNBLOCK, &set, NULL);
    pthread_sigmask(SIG_SETMASK, NULL, &s_frame_mask);
    if (s_cfg.rt_priority > 0) {
        struct sched_param sp = {.sched_priority = s_cfg.rt_priority};
        if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) != 0) {
            s_start_error = -EPERM;   /* reported, the frames still run */
        }
    }
    if (s_cfg.mode == PORT_TIMER_VIRTUAL) {
        run_virtual();
    } else {
        run_real();
    }
    posix_crit_frames_running(false);
    atomic_store(&s_done, true);
    return NULL;
}

int port_timer_start(const port_timer_cfg_t *cfg)
{
    if (cfg == NULL || cfg->fn == NULL || cfg->period_us == 0 || s_started) {
        return -EINVAL;
    }
    s_cfg = *cfg;
    memset(&s_stats, 0, sizeof s_stats);
    memset(s_hist, 0, sizeof s_hist);
    atomic_store(&s_released, 0);
    atomic_store(&s_stop, false);
    atomic_store(&s_done, false);
    s_start_error = 0;
    if (sem_init(&s_sem, 0, 0) != 0) {
        return -errno;
    }
    /* The calling thread (the background) never takes the frame signals. */
    sigset_t set;
    posix_irq_sigset(&set);
    pthread_sigmask(SIG_BLOCK, &set, NULL);
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_sigaction = tick_isr;
    sa.sa_flags = SA_SIGINFO | SA_RESTART;
    sigemptyset(&sa.sa_mask);
    if (sigaction(posix_timer_signal(), &sa, NULL) != 0) {
        return -errno;
    }
    posix_crit_frames_running(true);
    int rc = pthread_create(&s_thread, NULL, frame_thread, NULL);
    if (rc != 0) {
        posix_crit_frames_running(false);
        return -rc;
    }
    s_started = true;
    return 0;
}

void port_timer_stop(void)
{
    atomic_store(&s_stop, true);
    sem_post(&s_sem);
    if (posix_lockstep_on()) {
        /* the frame thread may sleep at the gate (never a signal handler here) */
        (void)pthread_mutex_lock(&s_ls_mu);
        (void)pthread_cond_broadcast(&s_ls_cv);
        (void)pthread_mutex_unlock(&s_ls_mu);
    }
}

bool port_timer_done(void)
{
    return atomic_load(&s_done);
}

int port_timer_join(void)
{
    if (!s_started) {
        return -EINVAL;
    }
    pthread_join(s_thread, NULL);
    s_started = false;
    sem_destroy(&s_sem);
    return s_start_error;
}

void port_timer_get_stats(port_timer_stats_t *out)
{
    *out = s_stats;
}

int port_timer_latency_hist(uint64_t *bins, uint32_t nbins)
{
    uint32_t n = nbins < HIST_BINS ? nbins : HIST_BINS;
    memcpy(bins, s_hist, n * sizeof bins[0]);
    return (int)HIST_BINS;
}
