/* ecsim.h - the external-computer simulator (the EC side of interface.md):
 * private declarations shared by the files of tools/ecsim.
 *
 * ecsim is a host tool, not firmware: it may allocate and use stdio. It
 * reuses the interface library (ins_iface) for everything the interface
 * defines: pio_frame.h (frames, resynchronisation, EF names) and msg.h
 * (types, word counts, field table, decode). See docs/ecsim.md. */
#ifndef ECSIM_H
#define ECSIM_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "msg.h"
#include "pio_frame.h"
#include "tl_ec.h"
#include "toollib.h"

/* ---- scripted faults (ecsim_fault.c) ---- */

typedef enum {
    ECF_NORTR = 0,   /* @N: do not answer the N-th INS transfer's SOM/SOTM */
    ECF_NOACK,       /* @N: do not answer its EOM */
    ECF_NAK,         /* @N: answer its EOM with NAK */
    ECF_ATTN1,       /* @N: answer its EOM with ATTN1; @T: send ATTN1 */
    ECF_BADTYPE,     /* @T: select data with a wrong header type */
    ECF_BADCOUNT,    /* @T: select data with a wrong header word count */
    ECF_BADPATTERN,  /* @T: select data with a wrong test word */
    ECF_BADTEST,     /* (none): first K enabling attempts; @T: an attempt now */
    ECF_GARBAGE,     /* @T: BYTES bytes that never form a frame */
    ECF_RAWGARBAGE,  /* @T: BYTES random bytes, frames or not */
    ECF_HALFFRAME,   /* @T: the first two bytes of a frame */
    ECF_FLOOD,       /* @T: WORDS stray data words */
    ECF_EFFLOOD,     /* @T: WORDS unknown EF words */
    ECF_ATTN2,       /* @T: ATTN2, then enabling again */
    ECF_ATTN4,       /* @T: ATTN4; :T re-enable that much later */
    ECF_SELECT0,     /* @T: select data 0x0000; :T re-enable later */
    ECF_SELECT,      /* @T: select data :SEL */
    ECF_SOTM,        /* @T: restart enabling (SOTM while enabled) */
    ECF_STALL,       /* @T: select data (the selection in force) that stops after the
                      * INS's RTR: 3 words, no EOM (the INS's T_RESP runs out: ATTN1) */
    ECF_COUNT
} ecsim_fault_kind_t;

typedef struct {
    ecsim_fault_kind_t kind;
    char text[80];          /* the SPEC as written */
    bool by_index;          /* WHEN is @N */
    uint32_t index;         /* N, 1-based */
    uint32_t stride;        /* @N/S: transfers N, N+S, N+2S ... (1: N, N+1 ...) */
    uint32_t count;         /* K transfers / BYTES / WORDS / attempts */
    bool by_time;           /* WHEN is @T or @T1-T2/P */
    double t0_s;            /* seconds after the link was first enabled */
    double t1_s;            /* last time of a repetition; < 0: once */
    double every_s;         /* repetition period */
    double reenable_s;      /* ATTN4 / SELECT0: re-enable after; < 0: never */
    uint16_t sel;           /* SELECT */
    /* run state */
    double next_s;
    bool done;
    uint32_t fired;
} ecsim_fault_t;

/* Parse one SPEC (docs/ecsim.md). Returns 0, or -1 with a message in err. */
int ecsim_fault_parse(const char *spec, ecsim_fault_t *out, char *err, size_t errlen);
const char *ecsim_fault_name(ecsim_fault_kind_t k);
/* "att", "nav", "both", "none" (-> -1) or a number 0..0xFFFF. Returns the
 * value, -1 for none, -2 for an error. */
int ecsim_parse_select(const char *s);

/* ---- the link (ecsim_link.c) ---- */

typedef enum { ECL_PTY = 0, ECL_FIFO } ecsim_link_kind_t;

typedef struct {
    ecsim_link_kind_t kind;
    char path[512];         /* pty path or FIFO directory */
    char desc[1024];
    int rx_fd, tx_fd;       /* the same fd for a pty; -1 when closed */
    tl_bq_t q;              /* output queue */
    uint64_t bytes_tx, bytes_rx;
    uint64_t tx_dropped;    /* garbage/flood bytes refused: queue over its cap */
} ecsim_link_t;

#define ECSIM_QUEUE_SOFT_CAP (1u << 20)   /* garbage beyond this is not queued */

void ecsim_link_init(ecsim_link_t *l, ecsim_link_kind_t kind, const char *path);
/* Try to open once. Returns 0, -EAGAIN (not there yet: try again), or
 * another negative errno (a hard error: message in err). */
int ecsim_link_try_open(ecsim_link_t *l, char *err, size_t errlen);
void ecsim_link_close(ecsim_link_t *l);
bool ecsim_link_is_open(const ecsim_link_t *l);
/* Queue bytes (always accepted; the queue grows). */
int ecsim_link_queue(ecsim_link_t *l, const uint8_t *b, size_t n);
/* Write what the peer takes. Returns 0, or a negative errno when the peer is
 * gone (EPIPE, EIO). */
int ecsim_link_flush(ecsim_link_t *l);
size_t ecsim_link_pending(const ecsim_link_t *l);
/* Read what has arrived (up to max). Returns bytes, 0 for none now, or a
 * negative errno when the peer is gone. */
int ecsim_link_read(ecsim_link_t *l, uint8_t *buf, size_t max);

/* ---- the EC (ecsim_ec.c) ---- */

typedef enum { EC_DOWN = 0, EC_UP, EC_ENABLED, EC_DISABLED } ecsim_state_t;

/* period statistics of one periodic message type */
typedef struct {
    double nominal_ms;
    uint64_t last_ns;
    bool have_last;
    uint64_t n;             /* intervals measured */
    double sum_ms;
    double max_dev_ms;
    double *dev_ms;         /* |interval - nominal| of every interval */
    size_t ndev, capdev;
    uint32_t gaps;          /* messages missing (an interval of k >= 2 periods) */
} ecsim_period_t;

typedef enum { OT_TEST = 0, OT_SELECT, OT_BAD } ecsim_purpose_t;

typedef struct {
    ecsim_purpose_t purpose;
    uint16_t ef;            /* SOM or SOTM */
    msg_buf_t m;
    uint16_t sel;           /* OT_SELECT: the identification */
    bool expect_nak;        /* a scripted defect: the INS must NAK it */
    bool stall;             /* ECF_STALL: after RTR, 3 words and nothing more */
    const char *what;
} ecsim_xfer_t;

#define ECSIM_MAX_FAULTS 32
#define ECSIM_OUT_QUEUE 8

typedef struct {
    /* configuration */
    ecsim_link_t *link;
    int select;             /* -1: send no select data */
    bool quiet;
    uint64_t t_resp_ns;
    ecsim_fault_t fault[ECSIM_MAX_FAULTS];
    int nfaults;
    uint64_t t_start_ns;

    /* state */
    ecsim_state_t state;
    pio_dec_t dec;          /* what the INS sends us */
    pio_dec_t shadow;       /* what the INS's decoder sees of our bytes */
    uint32_t rng;
    uint64_t t_first_sotm_ns, t_enabled_first_ns, t_state_ns;
    uint64_t retry_at_ns, reenable_at_ns;
    bool got_ins_test;
    uint16_t sel_in_force;
    uint64_t sel_time_ns;   /* when the selection in force was ACKed */
    uint64_t last_msg_ns;
    uint32_t badtest_attempts_left;
    uint32_t pending_flood;

    tl_ec_in_t in;          /* the INS's transfer, the last valid message by type */
    uint32_t in_no;         /* its transfer number */
    uint64_t in_deadline_ns;    /* T_RESP for the INS's next word */
    uint32_t xfer_no;
    bool acked_last[8]; /* last[type] was answered ACK */

    enum { O_IDLE = 0, O_WAIT_RTR, O_WAIT_ACK } out;
    ecsim_xfer_t cur;
    int attempt;
    uint64_t out_deadline_ns, out_t_ef_ns;
    ecsim_xfer_t queue[ECSIM_OUT_QUEUE];
    int nqueue;

    ecsim_period_t att, nav;

    /* counters (the summary) */
    uint32_t enable_attempts, enabled_count, att_msgs, nav_msgs, ts_msgs, test_msgs;
    uint32_t naks_sent, naks_received, naks_expected, acks_sent, acks_received;
    uint32_t ec_timeouts, attn1_received, protocol_errors, invalid_msgs, range_errors;
    uint32_t retransmissions_seen, ec_retransmissions, drops, silences, disconnects;
    uint32_t unexpected_acks, words_while_disabled, ignored_words, faults_injected;
    uint32_t out_queue_full, enable_failures;
    /* T_RESP expiries of the enabling before the link was first enabled: the
     * INS may not run its frames yet (its pty comes first); no failure */
    uint32_t startup_timeouts;
    uint64_t words_rx, words_tx, garbage_bytes, flood_words, rawgarbage_bytes;
    uint64_t last_anomaly_ns, last_msg_rx_ns;
    double resp_max_ms;
    uint32_t warnings;
    /* the state when the run ended, before ecsim's own closing ATTN4 */
    bool ended;
    ecsim_state_t end_state;
    uint16_t end_sel;
    double end_sel_s;
} ecsim_t;

void ecsim_ec_init(ecsim_t *ec);
void ecsim_ec_connected(ecsim_t *ec, uint64_t now);
void ecsim_ec_disconnected(ecsim_t *ec, uint64_t now);
void ecsim_ec_rx(ecsim_t *ec, const uint8_t *b, size_t n, uint64_t now);
/* Timers, scripted faults. */
void ecsim_ec_tick(ecsim_t *ec, uint64_t now);
/* The next time tick has something to do (ns, absolute). */
uint64_t ecsim_ec_next_event(const ecsim_t *ec, uint64_t now);
/* End of the run: ATTN4 if the link is up. */
void ecsim_ec_shutdown(ecsim_t *ec, uint64_t now);
void ecsim_ec_summary(const ecsim_t *ec, FILE *f, uint64_t now);
int ecsim_ec_exit_status(const ecsim_t *ec);
/* The exit status with the reason of a 1 (the first that applies, e.g.
 * "the link was never enabled"; "" for 0) in why (cap bytes). */
int ecsim_ec_verdict(const ecsim_t *ec, char *why, size_t cap);
void ecsim_ec_free(ecsim_t *ec);

/* ---- ecsim_opts.c: the command line ---- */
typedef struct {
    const char *link;
    double duration_s;
    double connect_timeout_s;
    const char *summary;
    bool stay;          /* --stay: the INS may go away and come back */
} ecsim_opts_t;
/* The options into o and ec: 0, or -1 after saying in one line what is
 * wrong (--help and --version exit 0). */
int ecsim_parse_opts(int argc, char **argv, ecsim_opts_t *o, ecsim_t *ec);
/* --link pty:PATH or fifo:DIR as a link (not opened): 0 or -1. */
int ecsim_link_from_spec(const char *spec, ecsim_link_t *l);

#endif
