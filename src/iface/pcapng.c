/* pcapng.c - pcapng blocks and the writer (see pcapng.h). */
#include "pcapng.h"

#include <errno.h>
#include <string.h>

typedef struct {
    uint8_t *p, *end;
} wr_t;

static void le16(uint8_t *p, uint16_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
}

static void le32(uint8_t *p, uint32_t v)
{
    for (unsigned i = 0u; i < 4u; i++) {
        p[i] = (uint8_t)(v >> (8u * i));
    }
}

static size_t pad4(size_t n)
{
    return (n + 3u) & ~(size_t)3u;
}

/* an option: code, length, value, zero padding to 32 bits */
static size_t opt_size(size_t n)
{
    return 4u + pad4(n);
}

static void put_opt(wr_t *w, uint16_t code, const void *val, size_t n)
{
    le16(w->p, code);
    le16(w->p + 2, (uint16_t)n);
    (void)memset(w->p + 4, 0, pad4(n));
    if (n > 0u) {
        (void)memcpy(w->p + 4, val, n);
    }
    w->p += opt_size(n);
}

static size_t str_opt_size(const char *s)
{
    return s != NULL && s[0] != '\0' ? opt_size(strlen(s)) : 0u;
}

static void put_str_opt(wr_t *w, uint16_t code, const char *s)
{
    if (s != NULL && s[0] != '\0') {
        put_opt(w, code, s, strlen(s));
    }
}

/* the block's type and length at the start, its length again at the end */
static int frame_block(uint8_t *buf, size_t len, uint32_t type, size_t total, wr_t *w)
{
    if (buf == NULL || total > len) {
        return -ENOSPC;
    }
    le32(buf, type);
    le32(buf + 4, (uint32_t)total);
    le32(buf + total - 4u, (uint32_t)total);
    w->p = buf + 8;
    w->end = buf + total - 4u;
    return 0;
}

int pcapng_shb(uint8_t *buf, size_t len, const char *userappl)
{
    size_t opts = str_opt_size(userappl);
    size_t total = 8u + 16u + (opts > 0u ? opts + 4u : 0u) + 4u;
    wr_t w;
    if (frame_block(buf, len, PCAPNG_BT_SHB, total, &w) != 0) {
        return -ENOSPC;
    }
    le32(w.p, PCAPNG_BYTE_ORDER_MAGIC);
    le16(w.p + 4, 1);               /* version 1.0 */
    le16(w.p + 6, 0);
    (void)memset(w.p + 8, 0xFF, 8);       /* section length: not given (-1) */
    w.p += 16;
    if (opts > 0u) {
        put_str_opt(&w, PCAPNG_OPT_SHB_USERAPPL, userappl);
        put_opt(&w, PCAPNG_OPT_END, NULL, 0);
    }
    return (int)total;
}

int pcapng_idb(uint8_t *buf, size_t len, uint16_t linktype, uint32_t snaplen,
               const char *name, const char *desc)
{
    size_t opts = str_opt_size(name) + str_opt_size(desc) + opt_size(1) + 4u;
    size_t total = 8u + 8u + opts + 4u;
    wr_t w;
    if (frame_block(buf, len, PCAPNG_BT_IDB, total, &w) != 0) {
        return -ENOSPC;
    }
    le16(w.p, linktype);
    le16(w.p + 2, 0);
    le32(w.p + 4, snaplen);
    w.p += 8;
    put_str_opt(&w, PCAPNG_OPT_IF_NAME, name);
    put_str_opt(&w, PCAPNG_OPT_IF_DESCRIPTION, desc);
    const uint8_t tsresol = 6;      /* 10^-6 s: microseconds */
    put_opt(&w, PCAPNG_OPT_IF_TSRESOL, &tsresol, 1);
    put_opt(&w, PCAPNG_OPT_END, NULL, 0);
    return (int)total;
}

int pcapng_epb(uint8_t *buf, size_t len, uint32_t if_id, uint64_t ts_us,
               const uint8_t *data, uint32_t n, uint32_t flags)
{
    if (n > PCAPNG_SNAPLEN || (n > 0u && data == NULL)) {
        return -EINVAL;
    }
    size_t opts = flags != 0u ? opt_size(4) + 4u : 0u;
    size_t total = 8u + 20u + pad4(n) + opts + 4u;
    wr_t w;
    if (frame_block(buf, len, PCAPNG_BT_EPB, total, &w) != 0) {
        return -ENOSPC;
    }
    le32(w.p, if_id);
    le32(w.p + 4, (uint32_t)(ts_us >> 32));
    le32(w.p + 8, (uint32_t)ts_us);
    le32(w.p + 12, n);              /* captured */
    le32(w.p + 16, n);              /* original */
    w.p += 20;
    (void)memset(w.p, 0, pad4(n));
    if (n > 0u) {
        (void)memcpy(w.p, data, n);
    }
    w.p += pad4(n);
    if (flags != 0u) {
        uint8_t f[4];
        le32(f, flags);
        put_opt(&w, PCAPNG_OPT_EPB_FLAGS, f, 4);
        put_opt(&w, PCAPNG_OPT_END, NULL, 0);
    }
    return (int)total;
}

/* ---- writer ---- */

static int sink(pcapng_writer_t *w, const uint8_t *p, size_t n)
{
    int rc = w->write(w->ctx, p, n);
    if (rc != 0) {
        w->err = rc < 0 ? rc : -EIO;
        return w->err;
    }
    w->bytes += n;
    return 0;
}

int pcapng_writer_open(pcapng_writer_t *w, pcapng_sink_fn fn, void *ctx, const char *userappl)
{
    (void)memset(w, 0, sizeof *w);
    w->write = fn;
    w->ctx = ctx;
    if (fn == NULL) {
        w->err = -EINVAL;
        return w->err;
    }
    uint8_t b[256];
    int n = pcapng_shb(b, sizeof b, userappl);
    if (n < 0) {
        w->err = n;
        return n;
    }
    int rc = sink(w, b, (size_t)n);
    if (rc != 0) {
        return rc;
    }
    n = pcapng_idb(b, sizeof b, PCAPNG_LINKTYPE_USER0, PCAPNG_SNAPLEN, PCAPNG_INSLINK_NAME,
                   PCAPNG_INSLINK_DESC);
    if (n < 0) {
        w->err = n;
        return n;
    }
    return sink(w, b, (size_t)n);
}

int pcapng_writer_packet(pcapng_writer_t *w, uint64_t ts_us, uint32_t dir,
                         const uint8_t *data, uint32_t n)
{
    if (w->err != 0) {
        w->lost++;
        return 0;
    }
    uint8_t b[8u + 20u + PCAPNG_SNAPLEN + 16u + 4u];
    int len = pcapng_epb(b, sizeof b, 0, ts_us, data, n, dir & 3u);
    if (len < 0) {
        w->lost++;          /* a bad packet: nothing written, the file stays valid */
        return len;
    }
    int rc = sink(w, b, (size_t)len);
    if (rc != 0) {
        w->lost++;
        return rc;
    }
    w->packets++;
    return 0;
}
