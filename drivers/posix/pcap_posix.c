/* pcap_posix.c - a pcapng capture file (pcap_posix.h). */
#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "pcap_posix.h"

static int file_write(void *ctx, const uint8_t *b, size_t n)
{
    pcap_posix_t *p = ctx;
    size_t done = 0;
    while (done < n) {
        ssize_t k = write(p->fd, b + done, n - done);
        if (k > 0) {
            done += (size_t)k;
            continue;
        }
        if (k < 0 && errno == EINTR) {
            continue;
        }
        int e = k < 0 ? errno : ENOSPC;
        /* keep the file readable: cut the torn block off (a device such as
         * /dev/full cannot be truncated, which changes nothing) */
        if (done > 0 && ftruncate(p->fd, p->good) == 0) {
            (void)lseek(p->fd, p->good, SEEK_SET);
        }
        return -e;
    }
    p->good += (off_t)n;
    return 0;
}

static int64_t clock_offset_ns(void)
{
    struct timespec m, r;
    clock_gettime(CLOCK_MONOTONIC, &m);
    clock_gettime(CLOCK_REALTIME, &r);
    return ((int64_t)r.tv_sec - (int64_t)m.tv_sec) * 1000000000 + (r.tv_nsec - m.tv_nsec);
}

int pcap_posix_open(pcap_posix_t *p, const char *path, const char *userappl)
{
    memset(p, 0, sizeof *p);
    size_t len = strlen(path);
    memcpy(p->path, path, len < sizeof p->path - 1 ? len : sizeof p->path - 1);
    p->fd = open(path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (p->fd < 0) {
        int e = errno;
        p->fd = -1;
        return -e;
    }
    p->mono_to_real_ns = clock_offset_ns();
    return pcapng_writer_open(&p->w, file_write, p, userappl);
}

int pcap_posix_packet(pcap_posix_t *p, uint64_t mono_ns, uint32_t dir, const uint8_t *b,
                      uint32_t n)
{
    int64_t real_ns = (int64_t)mono_ns + p->mono_to_real_ns;
    uint64_t us = real_ns > 0 ? (uint64_t)real_ns / 1000u : 0u;
    return pcapng_writer_packet(&p->w, us, dir, b, n);
}

int pcap_posix_close(pcap_posix_t *p)
{
    int rc = p->w.err;
    if (p->fd >= 0) {
        if (close(p->fd) != 0 && rc == 0) {
            rc = -errno;
        }
        p->fd = -1;
    }
    return rc;
}
