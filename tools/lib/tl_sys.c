/* tl_sys.c - raw terminals and the stop signals of the tools (toollib.h). */
#include <errno.h>
#include <signal.h>
#include <string.h>
#include <termios.h>

#include "toollib.h"

static volatile sig_atomic_t s_stop;

int tl_tty_raw(int fd, const char **failed)
{
    struct termios tio;
    const char *step = "tcgetattr";
    if (tcgetattr(fd, &tio) == 0) {
        cfmakeraw(&tio);
        tio.c_cc[VMIN] = 1;
        tio.c_cc[VTIME] = 0;
        step = "tcsetattr";
        if (tcsetattr(fd, TCSANOW, &tio) == 0) {
            return 0;
        }
    }
    if (failed != NULL) {
        *failed = step;
    }
    return -errno;
}

static void on_stop_signal(int sig)
{
    (void)sig;
    s_stop = 1;
}

void tl_catch_stop_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL);
    signal(SIGPIPE, SIG_IGN);
}

bool tl_stopped(void)
{
    return s_stop != 0;
}
