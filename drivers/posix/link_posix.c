/* link_posix.c - the parallel-interface byte stream on the host
 * (port_link.h): a pty, a FIFO pair, or nothing.
 *
 * Receive is interrupt driven: the descriptors are O_ASYNC, SIGIO is the
 * link interrupt, its body (posix_irq.h) reads what is available (up to a
 * budget) and hands it to pio_rx_isr(). Transmit is non-blocking; a full peer returns 0.
 *
 * pty: the INS keeps the slave open itself, so a peer that closes and
 * reopens the slave finds the link as it left it (and the master never
 * reads EIO); a peer should flush the slave's input when it opens it.
 * FIFO pair: ec2ins is opened O_RDONLY (the SIGIO fd) and once more
 * O_WRONLY (never written: the INS is always one of its writers, so an EC
 * that closes never causes end-of-file storms). Not one O_RDWR fd: Linux
 * signals a pipe's O_ASYNC writers after every read, even one that returns
 * EAGAIN, so an O_RDWR O_ASYNC fd raises SIGIO forever. ins2ec is opened
 * O_WRONLY|O_NONBLOCK, which fails while no EC reads it. Until an EC opens
 * it, and again after a write finds the reader gone (EPIPE), the writer
 * gets -ENOTCONN: the words are discarded and counted by the word driver,
 * and the next write (or the background) tries the open again. */
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "link_posix.h"
#include "port_link.h"
#include "posix_irq.h"
#include "pty_posix.h"

typedef enum { LINK_NONE = 0, LINK_PTY, LINK_FIFO } link_kind_t;

static link_kind_t s_kind;
static int s_rx_fd = -1;
static atomic_int s_tx_fd = -1;
static atomic_int s_dead_fd = -1;     /* tx fd found dead, closed by the background */
static int s_slave_fd = -1;
static int s_fifo_keep_fd = -1;       /* ec2ins held open for writing, never written */
static char s_link_path[512];         /* pty symlink we made */
static char s_tx_path[512];
static char s_desc[1200];

/* The link interrupt's budget: at most this many bytes between two of the
 * frame's service calls. An EC that writes as fast as the INS reads would
 * otherwise keep the frame thread in the handler (each read lets the EC
 * write more and raise SIGIO again) and starve the frames: seen in a TSan
 * soak, where every read's interceptor delivers the next SIGIO, so the
 * pending loop never ended. Past the budget the handler leaves the bytes in
 * the kernel's buffer (backpressure on the EC, like an RX interrupt kept
 * disabled until the frame looks), and port_link_service, which resets the
 * budget, reads them. Both run in the frame thread (the handler interrupts
 * it), so a plain counter is enough. 4 KiB per frame is 1.6 MB/s, far
 * above anything a well-behaved EC sends. */
#define LINK_RX_BUDGET_BYTES 4096u

static volatile sig_atomic_t s_rx_taken;   /* bytes read since the frame's service */

static void rx_body(void)
{
    uint8_t buf[512];
    if (s_rx_fd < 0) {
        return;
    }
    while ((unsigned)s_rx_taken < LINK_RX_BUDGET_BYTES) {
        size_t room = LINK_RX_BUDGET_BYTES - (unsigned)s_rx_taken;
        ssize_t n = read(s_rx_fd, buf, room < sizeof buf ? room : sizeof buf);
        if (n > 0) {
            s_rx_taken += (sig_atomic_t)n;
            pio_rx_isr(buf, (size_t)n);
            continue;
        }
        if (n < 0 && errno == EINTR) {
            continue;
        }
        return;   /* EAGAIN: drained; 0/other errors: nothing to read now */
    }
}

static void sigio_isr(int sig)
{
    (void)sig;
    int saved = errno;
    posix_irq_raise(POSIX_IRQ_LINK);
    errno = saved;
}

static int set_async(int fd)
{
    int fl = fcntl(fd, F_GETFL);
    /* F_SETSIG names the signal explicitly (and gives the handler si_fd) */
    if (fl < 0 || fcntl(fd, F_SETFL, fl | O_NONBLOCK | O_ASYNC) != 0 ||
        fcntl(fd, F_SETOWN, getpid()) != 0 || fcntl(fd, F_SETSIG, SIGIO) != 0) {
        return -errno;
    }
    return 0;
}

static int install_isr(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = sigio_isr;
    sa.sa_flags = SA_RESTART;
    sigemptyset(&sa.sa_mask);
    posix_irq_register(POSIX_IRQ_LINK, rx_body);
    return sigaction(SIGIO, &sa, NULL) == 0 ? 0 : -errno;
}

static int open_pty(const char *path)
{
    pty_posix_t p;
    int rc = pty_posix_open(&p, path);
    if (rc != 0) {
        return rc;
    }
    if (path != NULL && path[0] != '\0') {
        snprintf(s_link_path, sizeof s_link_path, "%s", path);
    }
    rc = set_async(p.master);
    if (rc != 0) {
        close(p.slave);
        close(p.master);
        return rc;
    }
    s_slave_fd = p.slave;
    s_rx_fd = p.master;
    atomic_store(&s_tx_fd, p.master);
    snprintf(s_desc, sizeof s_desc, "pty %s%s%s", p.slave_name,
             s_link_path[0] ? " <- " : "", s_link_path);
    return 0;
}

static int make_fifo(const char *path)
{
    struct stat st;
    if (stat(path, &st) == 0) {
        return S_ISFIFO(st.st_mode) ? 0 : -EEXIST;
    }
    return mkfifo(path, 0600) == 0 ? 0 : -errno;
}

/* Open ins2ec if an EC reads it now. Called by the background and by the
 * writer (frame or handler: open and close are async-signal-safe and do not
 * block with O_NONBLOCK), so the first answer to a new EC goes out at once;
 * whoever opens second closes its descriptor. */
static void try_open_tx(void)
{
    if (atomic_load(&s_tx_fd) >= 0 || s_kind != LINK_FIFO) {
        return;
    }
    int fd = open(s_tx_path, O_WRONLY | O_NONBLOCK);
    if (fd < 0) {
        return;
    }
    int none = -1;
    if (!atomic_compare_exchange_strong(&s_tx_fd, &none, fd)) {
        close(fd);
    }
}

static int open_fifo(const char *dir)
{
    char rx[512];
    struct stat st;
    if (stat(dir, &st) != 0) {
        if (mkdir(dir, 0700) != 0) {
            return -errno;
        }
    } else if (!S_ISDIR(st.st_mode)) {
        return -ENOTDIR;
    }
    if (snprintf(rx, sizeof rx, "%s/ec2ins", dir) >= (int)sizeof rx ||
        snprintf(s_tx_path, sizeof s_tx_path, "%s/ins2ec", dir) >= (int)sizeof s_tx_path) {
        return -ENAMETOOLONG;
    }
    int rc = make_fifo(rx);
    if (rc == 0) {
        rc = make_fifo(s_tx_path);
    }
    if (rc != 0) {
        return rc;
    }
    int fd = open(rx, O_RDONLY | O_NONBLOCK);
    if (fd < 0) {
        return -errno;
    }
    int keep = open(rx, O_WRONLY | O_NONBLOCK);   /* succeeds: fd is a reader */
    if (keep < 0) {
        rc = -errno;
        close(fd);
        return rc;
    }
    rc = set_async(fd);
    if (rc != 0) {
        close(keep);
        close(fd);
        return rc;
    }
    s_rx_fd = fd;
    s_fifo_keep_fd = keep;
    try_open_tx();
    snprintf(s_desc, sizeof s_desc, "fifo %s (ec2ins, ins2ec)", dir);
    return 0;
}

int port_link_open(const char *spec)
{
    if (spec == NULL || strcmp(spec, "none") == 0) {
        s_kind = LINK_NONE;
        snprintf(s_desc, sizeof s_desc, "none");
        return 0;
    }
    int rc = install_isr();
    if (rc != 0) {
        return rc;
    }
    if (strncmp(spec, "pty:", 4) == 0) {
        s_kind = LINK_PTY;
        return open_pty(spec + 4);
    }
    if (strncmp(spec, "fifo:", 5) == 0 && spec[5] != '\0') {
        s_kind = LINK_FIFO;
        return open_fifo(spec + 5);
    }
    return -EINVAL;
}

void port_link_close(void)
{
    int fd = atomic_exchange(&s_tx_fd, -1);
    if (fd >= 0 && fd != s_rx_fd) {
        close(fd);
    }
    if (s_rx_fd >= 0) {
        close(s_rx_fd);
        s_rx_fd = -1;
    }
    if (s_slave_fd >= 0) {
        close(s_slave_fd);
        s_slave_fd = -1;
    }
    if (s_fifo_keep_fd >= 0) {
        close(s_fifo_keep_fd);
        s_fifo_keep_fd = -1;
    }
    if (s_link_path[0] != '\0') {
        unlink(s_link_path);
        s_link_path[0] = '\0';
    }
    s_kind = LINK_NONE;
}

int port_link_write(const uint8_t *buf, size_t len)
{
    if (s_kind == LINK_NONE) {
        return (int)len;     /* nothing attached: the words go nowhere */
    }
    int fd = atomic_load(&s_tx_fd);
    if (fd < 0) {
        try_open_tx();
        fd = atomic_load(&s_tx_fd);
    }
    if (fd < 0) {
        return -ENOTCONN;    /* no EC reads ins2ec: the words are discarded */
    }
    ssize_t n = write(fd, buf, len);
    if (n >= 0) {
        return (int)n;
    }
    if (errno == EAGAIN || errno == EINTR) {
        return 0;
    }
    if (errno == EPIPE && s_kind == LINK_FIFO) {
        /* the EC closed its end: hand the fd to the background to close */
        atomic_store(&s_dead_fd, atomic_exchange(&s_tx_fd, -1));
        return -ENOTCONN;
    }
    return -errno;
}

/* The frame's safety net: what arrived, and what the peer now takes of
 * the transmit queue (a peer that was full gets its words without waiting
 * for the INS's next word: found by fuzz_proto). */
void port_link_service(void)
{
    s_rx_taken = 0;    /* a new budget: masked here, the handler cannot be in rx_body */
    rx_body();
    pio_tx_kick();
}

void port_link_poll(void)
{
    int dead = atomic_exchange(&s_dead_fd, -1);
    if (dead >= 0) {
        close(dead);
    }
    try_open_tx();
}

void posix_link_unlink_path(void)
{
    if (s_link_path[0] != '\0') {
        (void)unlink(s_link_path);
    }
}

const char *port_link_describe(void)
{
    return s_desc[0] ? s_desc : "none";
}
