/* insmon.h - what insmon.c (the relay) takes from insmon_log.c (the word
 * log and the capture of one direction). */
#ifndef INSMON_H
#define INSMON_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "msg.h"
#include "pcap_posix.h"
#include "pio_frame.h"
#include "pty_posix.h"
#include "toollib.h"

/* one direction's decoder and message tracker */
typedef struct {
    const char *name;        /* "I>E" or "E>I" */
    uint32_t pcap_dir;       /* PCAPNG_DIR_OUTBOUND (from the INS) or _INBOUND */
    pio_dec_t dec;
    uint8_t junk[8];         /* discarded bytes not yet in the capture */
    unsigned njunk;
    bool open;               /* between SOM/SOTM and EOM */
    unsigned idx;            /* words of the open transfer so far */
    uint8_t type;
    msg_buf_t m;
    uint64_t words, bad_bytes;
} insmon_dir_t;

/* the capture (NULL: none) and its first write error, reported once */
extern pcap_posix_t *insmon_pcap;
extern int insmon_pcap_err;

/* Bytes passed in one direction at time t: log every completed word (and
 * capture them, and the bytes the resynchronisation discarded). */
void insmon_log_bytes(FILE *log, insmon_dir_t *d, const uint8_t *b, size_t n, uint64_t t_ns);

/* ---- insmon_relay.c ---- */

/* the options */
typedef struct {
    bool stay;
    const char *ins_path, *ec_path, *log_path, *pcap_path;
    double duration_s, connect_s;
} insmon_opts_t;

/* the relay's state */
typedef struct {
    const insmon_opts_t *o;
    FILE *log;
    int ins_fd;             /* -1: the INS side is closed */
    pty_posix_t ec;
    insmon_dir_t ie, ei;
    tl_bq_t to_ec, to_ins;
    uint64_t bytes_ie, bytes_ei, ins_reopens, ec_dropped;
    int exit_code;
    const char *why;        /* why exit_code is 1 */
} insmon_relay_t;

/* The INS's pty, waited for up to --connect-timeout from t0: the fd, or a
 * negative errno (-EAGAIN: it did not appear). */
int insmon_connect_ins(const insmon_opts_t *o, uint64_t t0);
/* One round of the relay: false to stop (exit_code says why; -1: out of
 * memory). */
bool insmon_relay_step(insmon_relay_t *r, uint64_t now);
/* The end: the totals (log, stderr), the capture closed. */
void insmon_wind_up(insmon_relay_t *r);

#endif
