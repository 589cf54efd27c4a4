/* ecsim_link.c - ecsim's end of the byte stream: the INS's pty slave (or any
 * tty: a socat or QEMU pty) in raw mode, or the FIFO pair of `ins --link
 * fifo:DIR`, and a non-blocking output queue.
 *
 * FIFO pair: ins2ec is opened O_RDWR, so ecsim never reads end-of-file while
 * the INS restarts and the INS's non-blocking open for writing succeeds as
 * soon as ecsim is there; ec2ins is opened O_WRONLY|O_NONBLOCK, which fails
 * (ENXIO) until the INS holds its read end. */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include "ecsim.h"

void ecsim_link_init(ecsim_link_t *l, ecsim_link_kind_t kind, const char *path)
{
    memset(l, 0, sizeof *l);
    l->kind = kind;
    snprintf(l->path, sizeof l->path, "%s", path);
    l->rx_fd = l->tx_fd = -1;
}

bool ecsim_link_is_open(const ecsim_link_t *l)
{
    return l->rx_fd >= 0;
}

static int open_tty(ecsim_link_t *l, char *err, size_t errlen)
{
    int fd = open(l->path, O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (fd < 0) {
        int e = errno;
        if (e == ENOENT || e == EIO || e == ENXIO) {
            return -EAGAIN;     /* not there (yet), or a stale link */
        }
        snprintf(err, errlen, "%s: %s", l->path, strerror(e));
        return -e;
    }
    if (!isatty(fd)) {
        close(fd);
        snprintf(err, errlen, "%s: not a terminal (pty:PATH wants a pty or tty)", l->path);
        return -ENOTTY;
    }
    const char *failed;
    int rc = tl_tty_raw(fd, &failed);
    if (rc != 0) {
        close(fd);
        snprintf(err, errlen, "%s: %s: %s", l->path, failed, strerror(-rc));
        return rc;
    }
    /* what the INS sent while nobody listened is not for us */
    tcflush(fd, TCIOFLUSH);
    char real[256] = "";
    char *rp = realpath(l->path, NULL);
    if (rp != NULL) {
        snprintf(real, sizeof real, "%s", rp);
        free(rp);
    }
    l->rx_fd = l->tx_fd = fd;
    if (real[0] != '\0' && strcmp(real, l->path) != 0) {
        snprintf(l->desc, sizeof l->desc, "pty %s -> %s", l->path, real);
    } else {
        snprintf(l->desc, sizeof l->desc, "pty %s", l->path);
    }
    return 0;
}

static int open_fifos(ecsim_link_t *l, char *err, size_t errlen)
{
    char rx[600], tx[600];
    snprintf(rx, sizeof rx, "%s/ins2ec", l->path);
    snprintf(tx, sizeof tx, "%s/ec2ins", l->path);
    struct stat st;
    if (stat(rx, &st) != 0 || stat(tx, &st) != 0) {
        return -EAGAIN;
    }
    if (stat(rx, &st) == 0 && !S_ISFIFO(st.st_mode)) {
        snprintf(err, errlen, "%s: not a FIFO", rx);
        return -EINVAL;
    }
    if (stat(tx, &st) == 0 && !S_ISFIFO(st.st_mode)) {
        snprintf(err, errlen, "%s: not a FIFO", tx);
        return -EINVAL;
    }
    int r = open(rx, O_RDWR | O_NONBLOCK);
    if (r < 0) {
        int e = errno;
        snprintf(err, errlen, "%s: %s", rx, strerror(e));
        return -e;
    }
    int w = open(tx, O_WRONLY | O_NONBLOCK);
    if (w < 0) {
        int e = errno;
        close(r);
        if (e == ENXIO) {
            return -EAGAIN;     /* no INS reading ec2ins yet */
        }
        snprintf(err, errlen, "%s: %s", tx, strerror(e));
        return -e;
    }
    /* stale bytes of an earlier session, if any */
    uint8_t junk[4096];
    while (read(r, junk, sizeof junk) > 0) {
    }
    l->rx_fd = r;
    l->tx_fd = w;
    snprintf(l->desc, sizeof l->desc, "fifo %s (ec2ins, ins2ec)", l->path);
    return 0;
}

int ecsim_link_try_open(ecsim_link_t *l, char *err, size_t errlen)
{
    err[0] = '\0';
    if (ecsim_link_is_open(l)) {
        return 0;
    }
    tl_bq_clear(&l->q);         /* nothing of a lost session is sent */
    return l->kind == ECL_PTY ? open_tty(l, err, errlen) : open_fifos(l, err, errlen);
}

void ecsim_link_close(ecsim_link_t *l)
{
    if (l->tx_fd >= 0 && l->tx_fd != l->rx_fd) {
        close(l->tx_fd);
    }
    if (l->rx_fd >= 0) {
        close(l->rx_fd);
    }
    l->rx_fd = l->tx_fd = -1;
    tl_bq_clear(&l->q);
}

int ecsim_link_queue(ecsim_link_t *l, const uint8_t *b, size_t n)
{
    return tl_bq_put(&l->q, b, n);
}

size_t ecsim_link_pending(const ecsim_link_t *l)
{
    return l->q.len;
}

int ecsim_link_flush(ecsim_link_t *l)
{
    if (l->tx_fd < 0) {
        return 0;
    }
    size_t before = l->q.len;
    int rc = tl_bq_flush(&l->q, l->tx_fd);
    l->bytes_tx += before - l->q.len;
    return rc;
}

int ecsim_link_read(ecsim_link_t *l, uint8_t *buf, size_t max)
{
    if (l->rx_fd < 0) {
        return -EBADF;
    }
    for (;;) {
        ssize_t n = read(l->rx_fd, buf, max);
        if (n > 0) {
            l->bytes_rx += (uint64_t)n;
            return (int)n;
        }
        if (n < 0 && errno == EINTR) {
            continue;
        }
        if (n < 0 && errno == EAGAIN) {
            return 0;
        }
        /* 0 (end of file) or EIO: the other side hung up */
        return n == 0 ? -EPIPE : -errno;
    }
}
