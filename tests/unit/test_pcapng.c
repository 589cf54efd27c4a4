/* test_pcapng.c - the link capture's pcapng (pcapng.h): the section
 * header, interface and enhanced packet blocks byte by byte, padding and
 * limits, a whole capture walked block by block by an independent reader,
 * and a full disk: the error reported once, on the write that failed,
 * every later packet counted as lost, nothing after it written. */
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "pcapng.h"
#include "pio_frame.h"
#include "tcheck.h"

static void bytes_are(const uint8_t *got, int n, const uint8_t *want, int wn)
{
    CHECK_EQ(n, wn);
    int first = -1;
    for (int i = 0; i < n && i < wn; i++) {
        if (got[i] != want[i] && first < 0) {
            first = i;
        }
    }
    if (first >= 0) {
        fprintf(stderr, "byte %d: 0x%02x, want 0x%02x\n", first, got[first], want[first]);
    }
    CHECK_EQ(first, -1);
}

static void test_shb(void)
{
    static const uint8_t want[] = {
        0x0A, 0x0D, 0x0D, 0x0A, 40, 0, 0, 0,                    /* type, length */
        0x4D, 0x3C, 0x2B, 0x1A, 1, 0, 0, 0,                     /* magic, 1.0 */
        0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF,         /* section length -1 */
        4, 0, 3, 0, 'i', 'n', 's', 0,                           /* shb_userappl, padded */
        0, 0, 0, 0,                                             /* opt_endofopt */
        40, 0, 0, 0,
    };
    uint8_t b[64];
    memset(b, 0xAA, sizeof b);
    bytes_are(b, pcapng_shb(b, sizeof b, "ins"), want, (int)sizeof want);
    CHECK_EQ(pcapng_shb(b, 39, "ins"), -ENOSPC);
    /* no application name: no options at all */
    CHECK_EQ(pcapng_shb(b, sizeof b, NULL), 28);
    CHECK_EQ(b[4], 28);
    CHECK_EQ(b[24], 28);
}

static void test_idb(void)
{
    static const uint8_t want[] = {
        1, 0, 0, 0, 0x34, 0, 0, 0,                              /* type, length 52 */
        147, 0, 0, 0, 64, 0, 0, 0,                              /* DLT_USER0, snaplen */
        2, 0, 7, 0, 'i', 'n', 's', 'l', 'i', 'n', 'k', 0,       /* if_name */
        3, 0, 3, 0, 'a', 'b', 'c', 0,                           /* if_description */
        9, 0, 1, 0, 6, 0, 0, 0,                                 /* if_tsresol: 10^-6 */
        0, 0, 0, 0,
        0x34, 0, 0, 0,
    };
    uint8_t b[128];
    memset(b, 0xAA, sizeof b);
    bytes_are(b, pcapng_idb(b, sizeof b, PCAPNG_LINKTYPE_USER0, PCAPNG_SNAPLEN, "inslink", "abc"),
              want, (int)sizeof want);
    CHECK_EQ(pcapng_idb(b, 51, PCAPNG_LINKTYPE_USER0, 64, "inslink", "abc"), -ENOSPC);
    /* the real description is long enough to need padding and fits */
    int n = pcapng_idb(b, sizeof b, PCAPNG_LINKTYPE_USER0, PCAPNG_SNAPLEN, PCAPNG_INSLINK_NAME,
                       PCAPNG_INSLINK_DESC);
    CHECK(n > 0 && n % 4 == 0);
    size_t dl = strlen(PCAPNG_INSLINK_DESC);
    int found = 0;
    for (size_t i = 0; i + dl <= (size_t)n; i++) {
        found |= memcmp(b + i, PCAPNG_INSLINK_DESC, dl) == 0;
    }
    CHECK(found);
}

static void test_epb(void)
{
    uint8_t f[4];
    pio_frame_encode(f, PIO_DATA, 0x1234);
    CHECK_EQ(f[3], 0x0C);
    static const uint8_t want[] = {
        6, 0, 0, 0, 48, 0, 0, 0,                                /* type, length */
        0, 0, 0, 0,                                             /* interface 0 */
        0x01, 0, 0, 0, 0x02, 0, 0, 0,                           /* ts high, low */
        4, 0, 0, 0, 4, 0, 0, 0,                                 /* captured, original */
        0xD5, 0x12, 0x34, 0x0C,                                 /* the word frame */
        2, 0, 4, 0, 1, 0, 0, 0,                                 /* epb_flags: inbound */
        0, 0, 0, 0,
        48, 0, 0, 0,
    };
    uint8_t b[128];
    memset(b, 0xAA, sizeof b);
    bytes_are(b, pcapng_epb(b, sizeof b, 0, 0x100000002ull, f, 4, PCAPNG_DIR_INBOUND), want,
              (int)sizeof want);
    /* a time stamp in microseconds since 1970 (2024-06-15 12:34:56.789012) */
    uint64_t ts = 1718454896789012ull;
    CHECK_EQ(pcapng_epb(b, sizeof b, 0, ts, f, 4, PCAPNG_DIR_OUTBOUND), 48);
    CHECK_EQ(b[12] | b[13] << 8 | b[14] << 16 | (uint32_t)b[15] << 24, (uint32_t)(ts >> 32));
    CHECK_EQ(b[16] | b[17] << 8 | b[18] << 16 | (uint32_t)b[19] << 24, (uint32_t)ts);
    CHECK_EQ(b[32], PCAPNG_OPT_EPB_FLAGS);
    CHECK_EQ(b[36], PCAPNG_DIR_OUTBOUND);
    /* discarded bytes: 3, padded to 4 with zeros; 5: padded to 8 */
    static const uint8_t junk[5] = {0x11, 0x22, 0x33, 0x44, 0x55};
    CHECK_EQ(pcapng_epb(b, sizeof b, 0, 1, junk, 3, PCAPNG_DIR_INBOUND), 48);
    CHECK_EQ(b[20], 3);
    CHECK_EQ(b[31], 0);
    CHECK_EQ(pcapng_epb(b, sizeof b, 0, 1, junk, 5, PCAPNG_DIR_INBOUND), 52);
    CHECK_EQ(b[32], 0x55);
    CHECK_EQ(b[33] | b[34] | b[35], 0);
    /* no flags: no options */
    CHECK_EQ(pcapng_epb(b, sizeof b, 0, 1, f, 4, 0), 36);
    /* limits */
    uint8_t big[PCAPNG_SNAPLEN + 1];
    memset(big, 0, sizeof big);
    CHECK_EQ(pcapng_epb(b, sizeof b, 0, 1, big, PCAPNG_SNAPLEN + 1, 1), -EINVAL);
    CHECK_EQ(pcapng_epb(b, 47, 0, 1, f, 4, 1), -ENOSPC);
    CHECK_EQ(pcapng_epb(b, sizeof b, 0, 1, NULL, 4, 1), -EINVAL);
}

/* ---- a memory "disk" of cap bytes: a write that does not fit writes
 * what fits and fails with ENOSPC, as write(2) on a full disk does ---- */

typedef struct {
    uint8_t buf[8192];
    size_t cap, used;
    unsigned calls, fails;
} disk_t;

static int disk_write(void *ctx, const uint8_t *p, size_t n)
{
    disk_t *d = ctx;
    d->calls++;
    size_t room = d->cap - d->used;
    size_t k = n < room ? n : room;
    memcpy(d->buf + d->used, p, k);
    d->used += k;
    if (k < n) {
        d->fails++;
        return -ENOSPC;
    }
    return 0;
}

static uint32_t rd32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

/* walk the blocks: returns the number of EPBs, -1 if the file is malformed */
static int walk(const uint8_t *b, size_t n, uint32_t *dirs, uint64_t *ts)
{
    size_t off = 0;
    int epbs = 0, blocks = 0;
    while (off < n) {
        if (n - off < 12) {
            return -1;
        }
        uint32_t type = rd32(b + off), len = rd32(b + off + 4);
        if (len < 12 || len % 4 != 0 || len > n - off || rd32(b + off + len - 4) != len) {
            return -1;
        }
        if (blocks == 0 && (type != PCAPNG_BT_SHB || rd32(b + off + 8) != PCAPNG_BYTE_ORDER_MAGIC)) {
            return -1;
        }
        if (blocks == 1 && (type != PCAPNG_BT_IDB || (b[off + 8] | b[off + 9] << 8) != 147)) {
            return -1;
        }
        if (type == PCAPNG_BT_EPB) {
            uint32_t cap = rd32(b + off + 20);
            if (cap != 4) {
                return -1;
            }
            /* the option after the padded data: epb_flags */
            const uint8_t *o = b + off + 28 + 4;
            if ((o[0] | o[1] << 8) != PCAPNG_OPT_EPB_FLAGS) {
                return -1;
            }
            dirs[epbs] = rd32(o + 4);
            ts[epbs] = (uint64_t)rd32(b + off + 12) << 32 | rd32(b + off + 16);
            epbs++;
        }
        blocks++;
        off += len;
    }
    return epbs;
}

static void test_writer(void)
{
    static disk_t d;
    memset(&d, 0, sizeof d);
    d.cap = sizeof d.buf;
    pcapng_writer_t w;
    CHECK_EQ(pcapng_writer_open(&w, disk_write, &d, "test_pcapng"), 0);
    uint8_t f[4];
    for (int i = 0; i < 20; i++) {
        pio_frame_encode(f, i % 3 == 0 ? PIO_EF : PIO_DATA, (uint16_t)i);
        CHECK_EQ(pcapng_writer_packet(&w, 1000u + (uint64_t)i, i % 2 ? PCAPNG_DIR_OUTBOUND
                                                                     : PCAPNG_DIR_INBOUND, f, 4), 0);
    }
    CHECK_EQ(w.packets, 20);
    CHECK_EQ(w.lost, 0);
    CHECK_EQ(w.bytes, d.used);
    uint32_t dirs[64];
    uint64_t ts[64];
    CHECK_EQ(walk(d.buf, d.used, dirs, ts), 20);
    CHECK_EQ(dirs[0], PCAPNG_DIR_INBOUND);
    CHECK_EQ(dirs[1], PCAPNG_DIR_OUTBOUND);
    CHECK_EQ(ts[19], 1019);
    /* an oversized packet: refused, counted, the file still valid */
    uint8_t big[PCAPNG_SNAPLEN + 4];
    memset(big, 0, sizeof big);
    CHECK_EQ(pcapng_writer_packet(&w, 1, 1, big, sizeof big), -EINVAL);
    CHECK_EQ(w.lost, 1);
    CHECK_EQ(w.err, 0);
    CHECK_EQ(walk(d.buf, d.used, dirs, ts), 20);
}

static void test_full_disk(void)
{
    static disk_t d;
    /* room for the header blocks and 10 packets and a half */
    pcapng_writer_t w;
    memset(&d, 0, sizeof d);
    d.cap = sizeof d.buf;
    CHECK_EQ(pcapng_writer_open(&w, disk_write, &d, "test_pcapng"), 0);
    size_t head = d.used;
    memset(&d, 0, sizeof d);
    d.cap = head + 10u * 48u + 24u;
    CHECK_EQ(pcapng_writer_open(&w, disk_write, &d, "test_pcapng"), 0);
    uint8_t f[4];
    pio_frame_encode(f, PIO_EF, PIO_EF_SOM);
    int errors = 0, first_error_at = -1;
    for (int i = 0; i < 100; i++) {
        int rc = pcapng_writer_packet(&w, (uint64_t)i, PCAPNG_DIR_INBOUND, f, 4);
        if (rc != 0) {
            CHECK_EQ(rc, -ENOSPC);
            errors++;
            first_error_at = first_error_at < 0 ? i : first_error_at;
        }
    }
    CHECK_EQ(errors, 1);            /* reported once */
    CHECK_EQ(first_error_at, 10);   /* on the write that failed */
    CHECK_EQ(w.err, -ENOSPC);
    CHECK_EQ(w.packets, 10);
    CHECK_EQ(w.lost, 90);
    CHECK_EQ(d.fails, 1);           /* nothing tried after the error */
    CHECK_EQ(d.calls, 2u + 11u);
    /* the complete part reads back: header, 10 packets, then a torn block
     * (the posix writer truncates it away, see out_posix.c) */
    uint32_t dirs[64];
    uint64_t ts[64];
    CHECK_EQ(walk(d.buf, head + 10u * 48u, dirs, ts), 10);
    CHECK_EQ(walk(d.buf, d.used, dirs, ts), -1);

    /* a disk full from the start: the open fails, every packet is lost */
    memset(&d, 0, sizeof d);
    d.cap = 10;
    CHECK_EQ(pcapng_writer_open(&w, disk_write, &d, "test_pcapng"), -ENOSPC);
    CHECK_EQ(pcapng_writer_packet(&w, 1, PCAPNG_DIR_INBOUND, f, 4), 0);
    CHECK_EQ(w.lost, 1);
    CHECK_EQ(w.packets, 0);
    CHECK_EQ(d.calls, 1);
    /* no sink */
    CHECK_EQ(pcapng_writer_open(&w, NULL, NULL, "x"), -EINVAL);
}

int main(void)
{
    test_shb();
    test_idb();
    test_epb();
    test_writer();
    test_full_disk();
    return tcheck_done();
}
