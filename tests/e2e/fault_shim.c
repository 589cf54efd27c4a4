/* fault_shim.c - a preload beside libfiu's POSIX wrappers (fiu-run -x) for
 * tests/e2e/fault_syscalls.sh. Test code only: never linked into the INS.
 *
 * libfiu 1.1 wraps open() but not openat(), which the DX writer uses (its
 * directory is held open as a descriptor): this adds the failure point
 * "posix/io/oc/openat" (errno: the failinfo, else EACCES).
 *
 * Faults that must spare the start-up (the script file, the capture's
 * header, the trace's header, getaddrinfo's allocations) are armed when the
 * INS arms its frame timer: the first timer_settime() runs the libfiu
 * control commands of INS_FIU_AFTER_START (';' between them, the syntax of
 * fiu-run -c), after seeding libfiu's generator with INS_FIU_SEED. Arming
 * here rather than from a libfiu control thread (fiu-ctrl) keeps a foreign
 * thread with the frame signals unblocked out of the process. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* without it fiu.h makes fiu_fail() and the seed no-ops */
#define FIU_ENABLE 1
#include <fiu-control.h>
#include <fiu.h>

typedef int (*openat_fn)(int, const char *, int, ...);
typedef int (*settime_fn)(timer_t, int, const struct itimerspec *, struct itimerspec *);

int openat(int dirfd, const char *path, int flags, ...)
{
    mode_t mode = 0;
    if ((flags & O_CREAT) != 0 || (flags & O_TMPFILE) == O_TMPFILE) {
        va_list ap;
        va_start(ap, flags);
        mode = (mode_t)va_arg(ap, int);
        va_end(ap);
    }
    if (fiu_fail("posix/io/oc/openat") != 0) {
        intptr_t e = (intptr_t)fiu_failinfo();
        errno = e > 0 ? (int)e : EACCES;
        return -1;
    }
    static openat_fn real;
    if (real == NULL) {
        real = (openat_fn)dlsym(RTLD_NEXT, "openat");
    }
    return real(dirfd, path, flags, mode);
}

static void arm(void)
{
    const char *seed = getenv("INS_FIU_SEED");
    if (seed != NULL) {
        fiu_set_prng_seed((unsigned)strtoul(seed, NULL, 10));
    }
    const char *cmds = getenv("INS_FIU_AFTER_START");
    if (cmds == NULL) {
        return;
    }
    char buf[1024];
    snprintf(buf, sizeof buf, "%s", cmds);
    char *save = NULL;
    for (char *c = strtok_r(buf, ";", &save); c != NULL; c = strtok_r(NULL, ";", &save)) {
        char *err = NULL;
        if (fiu_rc_string(c, &err) != 0) {
            fprintf(stderr, "fault_shim: '%s': %s\n", c, err != NULL ? err : "refused");
            _exit(97);
        }
    }
    fprintf(stderr, "fault_shim: armed at the frame timer's start: %s\n", cmds);
}

int timer_settime(timer_t t, int flags, const struct itimerspec *v, struct itimerspec *old)
{
    static int armed;
    if (!armed) {
        armed = 1;
        arm();
    }
    static settime_fn real;
    if (real == NULL) {
        real = (settime_fn)dlsym(RTLD_NEXT, "timer_settime");
    }
    return real(t, flags, v, old);
}
