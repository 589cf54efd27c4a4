/* tl_queue.c - the tools' growable byte queue (toollib.h). */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "toollib.h"

int tl_bq_put(tl_bq_t *q, const uint8_t *p, size_t n)
{
    if (q->off > 0 && q->off + q->len + n > q->cap) {
        memmove(q->b, q->b + q->off, q->len);
        q->off = 0;
    }
    if (q->len + n > q->cap) {
        size_t cap = q->cap ? q->cap : 4096;
        while (cap < q->len + n) {
            cap *= 2;
        }
        uint8_t *nb = realloc(q->b, cap);
        if (nb == NULL) {
            return -ENOMEM;
        }
        q->b = nb;
        q->cap = cap;
    }
    memcpy(q->b + q->off + q->len, p, n);
    q->len += n;
    return 0;
}

int tl_bq_flush(tl_bq_t *q, int fd)
{
    while (q->len > 0) {
        ssize_t n = write(fd, q->b + q->off, q->len);
        if (n > 0) {
            q->off += (size_t)n;
            q->len -= (size_t)n;
            continue;
        }
        if (n < 0 && errno == EINTR) {
            continue;
        }
        if (n < 0 && errno == EAGAIN) {
            return 0;
        }
        return n < 0 ? -errno : -EIO;
    }
    q->off = 0;
    return 0;
}

void tl_bq_clear(tl_bq_t *q)
{
    q->off = q->len = 0;
}

void tl_bq_free(tl_bq_t *q)
{
    free(q->b);
    memset(q, 0, sizeof *q);
}
