/* pcap_posix.h - a pcapng capture file on the host (ins --pcap, insmon
 * --pcap): the pcapng writer (pcapng.h) over write(2) of whole blocks, so
 * that a full disk is seen at once; a block torn by the failing write is
 * cut off again (ftruncate), so the file stays readable up to its last
 * whole packet. Time stamps: CLOCK_MONOTONIC nanoseconds (port_clock_ns)
 * in, microseconds since 1970 out (the offset of the two clocks taken at
 * open). Background code; host only. */
#ifndef PCAP_POSIX_H
#define PCAP_POSIX_H

#include <stdint.h>
#include <sys/types.h>

#include "pcapng.h"

typedef struct {
    int fd;
    off_t good;                 /* bytes of whole blocks written */
    int64_t mono_to_real_ns;    /* CLOCK_REALTIME - CLOCK_MONOTONIC at open */
    pcapng_writer_t w;
    char path[256];
} pcap_posix_t;

/* Create (truncate) path and write the header blocks; userappl names the
 * writer ("ins", "insmon"). Returns 0, or a negative errno: the file could
 * not be created (nothing open), or the header could not be written (the
 * file stays open in error: every packet is counted as lost). */
int pcap_posix_open(pcap_posix_t *p, const char *path, const char *userappl);
/* One packet. Returns 0, or the write error once (see pcapng.h). */
int pcap_posix_packet(pcap_posix_t *p, uint64_t mono_ns, uint32_t dir, const uint8_t *b,
                      uint32_t n);
/* Close. Returns 0, or a negative errno if the capture is incomplete
 * (a write error, or close failing). */
int pcap_posix_close(pcap_posix_t *p);

#endif
