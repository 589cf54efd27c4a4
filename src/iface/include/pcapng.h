/* pcapng.h - the link capture (ins --pcap, insmon --pcap) as pcapng: the
 * section header, one interface (link type DLT_USER0 = 147, named and
 * described as the INS-EC word link, microsecond time stamps) and one
 * enhanced packet block per word frame, its direction in the block's flags
 * (inbound = from the EC). Blocks are built little-endian (the byte-order
 * magic says so) into a caller's buffer; the writer sends them to a byte
 * sink and turns a sink error into one reported error, counting every
 * packet lost after it. Pure code: no stdio, no allocation (background). */
#ifndef PCAPNG_H
#define PCAPNG_H

#include <stddef.h>
#include <stdint.h>

#define PCAPNG_BT_SHB 0x0A0D0D0Au
#define PCAPNG_BT_IDB 0x00000001u
#define PCAPNG_BT_EPB 0x00000006u
#define PCAPNG_BYTE_ORDER_MAGIC 0x1A2B3C4Du
#define PCAPNG_LINKTYPE_USER0 147u
/* epb_flags bits 0-1: direction */
#define PCAPNG_DIR_INBOUND 1u       /* from the EC to the INS */
#define PCAPNG_DIR_OUTBOUND 2u      /* from the INS to the EC */
#define PCAPNG_SNAPLEN 64u          /* a word frame is 4 bytes; discarded bytes come in short runs */

/* option codes */
#define PCAPNG_OPT_END 0u
#define PCAPNG_OPT_SHB_USERAPPL 4u
#define PCAPNG_OPT_IF_NAME 2u
#define PCAPNG_OPT_IF_DESCRIPTION 3u
#define PCAPNG_OPT_IF_TSRESOL 9u
#define PCAPNG_OPT_EPB_FLAGS 2u

/* The interface of the link capture (name and description). */
#define PCAPNG_INSLINK_NAME "inslink"
#define PCAPNG_INSLINK_DESC "INS-EC parallel interface: 4-byte word frames (interface.md 1.1)"

/* Block builders: the block's length, or -ENOSPC when len is too small,
 * -EINVAL for a bad argument (a packet over PCAPNG_SNAPLEN bytes). */
int pcapng_shb(uint8_t *buf, size_t len, const char *userappl);
int pcapng_idb(uint8_t *buf, size_t len, uint16_t linktype, uint32_t snaplen,
               const char *name, const char *desc);
int pcapng_epb(uint8_t *buf, size_t len, uint32_t if_id, uint64_t ts_us,
               const uint8_t *data, uint32_t n, uint32_t flags);

/* A byte sink: writes all n bytes and returns 0, or a negative errno. */
typedef int (*pcapng_sink_fn)(void *ctx, const uint8_t *p, size_t n);

typedef struct {
    pcapng_sink_fn write;
    void *ctx;
    int err;              /* the first sink error, 0 while none */
    uint64_t packets;     /* packets written */
    uint64_t lost;        /* packets not written because of err */
    uint64_t bytes;       /* bytes written */
} pcapng_writer_t;

/* Write the section header and the inslink interface. Returns 0 or the
 * sink's error (the writer is then in error: every packet is lost). */
int pcapng_writer_open(pcapng_writer_t *w, pcapng_sink_fn fn, void *ctx, const char *userappl);
/* One packet (dir PCAPNG_DIR_*). Returns 0, or the sink's error once: on
 * the write that failed. Afterwards packets are counted in lost and 0 is
 * returned (the caller raised its alert once; the run goes on). A packet
 * over PCAPNG_SNAPLEN bytes is refused (-EINVAL, counted lost, nothing
 * written). */
int pcapng_writer_packet(pcapng_writer_t *w, uint64_t ts_us, uint32_t dir,
                         const uint8_t *data, uint32_t n);

#endif
