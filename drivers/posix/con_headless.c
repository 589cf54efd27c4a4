/* con_headless.c - the headless console back end (port_console.h): the
 * same command lines from stdin, alerts, replies and the status as plain
 * lines on stdout. For tests, pipes and scripted runs.
 *
 * stdin is polled (poll with a zero timeout, then read): it is never made
 * O_NONBLOCK, which would change the file description the shell shares.
 * Keys: '\n' or '\r' ends a line ("\r\n" counts once), BS/DEL erase, ESC
 * (0x1b) shows the next alert, a tab is a blank; other control bytes are
 * ignored. End of input stops the reading, not the program. A background
 * job's read of its terminal (EIO, SIGTTIN being ignored) is tried again.
 * The bell (an alert rings for 2 s, about four times a second; a refused
 * key once) is BEL (0x07) on stdout when stdout is a terminal; a file or a
 * pipe gets none, so that logs stay plain lines. */
#include <errno.h>
#include <poll.h>
#include <stdio.h>
#include <unistd.h>

#include "port_console.h"

static unsigned char s_buf[512];
static size_t s_n, s_pos;
static int s_eof;
static bool s_last_cr;
static bool s_tty_out;

static int hl_open(void)
{
    s_n = s_pos = 0;
    s_eof = 0;
    s_last_cr = false;
    s_tty_out = isatty(STDOUT_FILENO) != 0;
    return 0;
}

static void hl_bell(void)
{
    if (s_tty_out) {
        (void)fputc('\a', stdout);
        (void)fflush(stdout);
    }
}

static void hl_close(void)
{
    fflush(stdout);
}

static int fill(void)
{
    if (s_eof) {
        return CON_KEY_NONE;
    }
    struct pollfd p = {.fd = STDIN_FILENO, .events = POLLIN};
    int r = poll(&p, 1, 0);
    if (r <= 0) {
        return CON_KEY_NONE;
    }
    ssize_t n = read(STDIN_FILENO, s_buf, sizeof s_buf);
    if (n > 0) {
        s_n = (size_t)n;
        s_pos = 0;
        return 0;
    }
    /* EIO from a terminal: a background job reads (SIGTTIN is ignored):
     * try again, after fg the lines come */
    if (n < 0 && (errno == EINTR || errno == EAGAIN || (errno == EIO && isatty(STDIN_FILENO)))) {
        return CON_KEY_NONE;
    }
    s_eof = 1;             /* end of input, or an error reading it */
    return CON_KEY_EOF;
}

static int hl_getkey(void)
{
    for (;;) {
        if (s_pos == s_n) {
            int r = fill();
            if (r != 0) {
                return r;
            }
        }
        int key = con_edit_byte_key(&s_last_cr, s_buf[s_pos++]);
        if (key != CON_KEY_NONE) {
            return key;
        }
    }
}

static int hl_write_line(const char *line)
{
    if (fputs(line, stdout) == EOF || fputc('\n', stdout) == EOF) {
        return -EIO;
    }
    return 0;
}

static const port_con_t k_headless = {
    .name = "headless",
    .screen = NULL,
    .open = hl_open,
    .close = hl_close,
    .getkey = hl_getkey,
    .write_line = hl_write_line,
    .size = NULL,
    .draw = NULL,
    .bell = hl_bell,
};

const port_con_t *port_con_lines(void)
{
    return &k_headless;
}
