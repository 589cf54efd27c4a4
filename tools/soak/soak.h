/* soak.h - the adversarial soak of the real ins process (docs/reliability.md):
 * private declarations shared by the files of tools/soak.
 *
 * soak starts `ins --link pty:PATH --headless` in real time and plays an
 * external computer (EC) over the real pty that attacks the link scenario
 * after scenario; after every scenario a well-behaved EC must enable the
 * link and receive both periodic messages on time. Every byte a write() to
 * the pty accepted, from soak or from a child EC it forked, goes through a
 * reference model of the INS's word decoder (soak_model.c, written from
 * interface.md 1.1 alone), so that the INS's exit counters can be checked
 * exactly: link errors = bytes the model discarded, words received = words
 * the model decoded.
 *
 * A host tool: it allocates, uses stdio and forks. */
#ifndef SOAK_H
#define SOAK_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <sys/types.h>

#include "msg.h"
#include "pio_frame.h"
#include "tl_ec.h"
#include "toollib.h"

#define NS_PER_MS 1000000ull
#define NS_PER_S 1000000000ull

uint64_t soak_now_ns(void);
void soak_sleep_ns(uint64_t ns);

/* ---- PRNG (soak_log.c): splitmix64, so a seed replays the same choices ---- */

typedef struct {
    uint64_t s;
} soak_rng_t;

uint64_t soak_rnd(soak_rng_t *r);
/* uniform in [lo, hi] */
uint32_t soak_rnd_range(soak_rng_t *r, uint32_t lo, uint32_t hi);
/* true with probability p */
bool soak_rnd_chance(soak_rng_t *r, double p);

/* ---- the reference model of the INS's decoder (soak_model.c) ---- */

typedef struct {
    uint8_t win[4];         /* bytes received and not yet consumed, oldest first */
    unsigned nwin;          /* 0..3 between calls */
    uint64_t bytes;         /* every byte fed */
    uint64_t errors;        /* bytes discarded: the INS's "link errors" */
    uint64_t words;         /* frames decoded: the INS's "words rx" */
    uint64_t data_words, ef_words;
} soak_model_t;

void soak_model_init(soak_model_t *m);
void soak_model_feed(soak_model_t *m, const uint8_t *b, size_t n);
/* Would feeding b now complete a frame? (m is not changed) */
bool soak_model_would_frame(const soak_model_t *m, uint8_t b);

/* ---- the EC end of the link (soak_ec.c) ---- */

#define SOAK_TRACE 2500

typedef enum {
    XF_NONE = 0,     /* no transfer of ours open */
    XF_WAIT_RTR,
    XF_WAIT_ACK,
    XF_ACK,          /* results */
    XF_NAK,          /* NAK after our EOM */
    XF_NAK_EARLY,    /* NAK instead of RTR (SOM while not ENABLED) */
    XF_TIMEOUT,
    XF_ATTN1,
} soak_xf_t;

/* one periodic message received and ACKed */
typedef struct {
    uint8_t type;
    uint64_t t_ns;          /* arrival of its SOM */
    uint32_t tag_ms;        /* TIME_TAG */
} soak_sample_t;

typedef struct {
    /* link */
    char path[512];
    int fd;                 /* -1: closed */
    soak_model_t *model;    /* every byte write() accepted goes here */
    tl_bq_t *capture;       /* and here (a child EC reports them to soak) */
    tl_bq_t outq;           /* frames waiting for the pty to take them */
    pio_dec_t rx;           /* what the INS sends */
    uint64_t tx_bytes, rx_bytes, tx_refused;

    /* behaviour */
    bool answer;            /* answer the INS's transfers (RTR, ACK/NAK) */
    bool record;            /* record periodic messages as samples */
    bool event, stop_on_event;  /* soak_ec_poll returns early on an event */

    /* input machine (INS -> EC) */
    tl_ec_in_t in;          /* the INS's transfer, the last message ACKed by type */

    /* output machine (EC -> INS): one transfer of ours */
    soak_xf_t xf;
    uint16_t xf_ef;
    msg_buf_t xf_msg;
    uint64_t xf_deadline_ns;
    unsigned xf_extra;      /* data words to send after the message (then 0) */
    uint64_t t_resp_ns;     /* how long we wait for the INS's answer */

    /* enabling as the EC sees it */
    bool got_test;          /* the INS's test message, after our test ACKed */
    bool got_ts;            /* then its time and status */

    /* records */
    soak_sample_t *samples;
    size_t nsamples, capsamples;
    uint32_t msgs[8];       /* valid messages by type */
    uint32_t invalid;       /* messages that failed 4.3 (mirrored) */
    uint32_t range_errors;  /* fields outside interface.md 6 */
    uint32_t retrans_seen;  /* a message identical to the last one ACKed */
    uint32_t attn1_rx, naks_rx, unexpected, stray;
    uint32_t starts, delivered;  /* the INS's SOM/SOTM answered; of them, messages ACKed */
    uint64_t max_late_ns;   /* our own poll wake-ups, beyond what was asked */
    char last_invalid[160];

    /* the INS ignoring a timely answer of ours: a SOM again with no word
     * between after our RTR, or a message again after our ACK; _rt: the
     * second SOM came >= 9 ms after the answer (the INS's T_RESP ran in
     * real time, so the answer was in its hands long before it expired) */
    uint64_t prev_som_ns, prev_rtr_ns;
    bool prev_rtr;
    unsigned words_since_som;
    uint64_t last_ack_ns[8];
    uint32_t rtr_ignored, rtr_ignored_rt, ack_ignored_rt;
    double ignored_gap_ms_max;

    /* the last words both ways, for the log when a check fails */
    bool trace_on;
    struct {
        uint64_t t_ns;
        uint8_t tx, kind;
        uint16_t w;
    } trace[SOAK_TRACE];
    unsigned ntrace;        /* total recorded (ring index = ntrace % SOAK_TRACE) */
} soak_ec_t;

/* the trace, oldest first, one line each, to f */
void soak_ec_dump_trace(const soak_ec_t *ec, FILE *f, uint64_t t0_ns);

void soak_ec_init(soak_ec_t *ec, const char *path, soak_model_t *model);
/* Open the pty slave (raw, INS output so far flushed). 0 or -errno. */
int soak_ec_open(soak_ec_t *ec);
void soak_ec_close(soak_ec_t *ec);
/* Forget transfers and the frames waiting (not sent, so not counted). */
void soak_ec_reset(soak_ec_t *ec);
/* Queue one word and write what the pty takes. */
void soak_ec_word(soak_ec_t *ec, pio_kind_t kind, uint16_t w);
void soak_ec_msg_words(soak_ec_t *ec, const msg_buf_t *m);
/* Write bytes now, as far as the pty takes them (waiting frames first);
 * the rest is dropped, never sent. frame_atomic: a frame the pty took in
 * part is completed from the queue. Returns the bytes taken: accepted now
 * or queued to complete a frame. */
size_t soak_ec_raw(soak_ec_t *ec, const uint8_t *b, size_t n, bool frame_atomic);
/* Write queued frames; returns the bytes still waiting. */
size_t soak_ec_flush(soak_ec_t *ec);
/* Wait until the queue is empty (false: still not after timeout). */
bool soak_ec_drain_out(soak_ec_t *ec, uint64_t timeout_ns);
/* Bring the INS's decoder to a frame boundary: bytes that cannot start or
 * complete a frame until the model holds nothing (each a link error). */
void soak_ec_align(soak_ec_t *ec);
/* Poll until `until` (absolute ns): read, decode, answer, time out. */
void soak_ec_poll(soak_ec_t *ec, uint64_t until_ns, bool read_input);
/* Start a transfer of ours: EF (SOM/SOTM), then the words after RTR. */
void soak_ec_xfer_start(soak_ec_t *ec, uint16_t ef, const msg_buf_t *m);
/* Start it and poll until it ends; returns the result. */
soak_xf_t soak_ec_xfer(soak_ec_t *ec, uint16_t ef, const msg_buf_t *m);
const char *soak_xf_name(soak_xf_t x);
/* Clear the samples and the counters of a check window. */
void soak_ec_clear_records(soak_ec_t *ec);
/* The well-behaved enabling of 4.4 (ATTN2, SOTM + test message, the INS's
 * test message and time and status) and the selection `sel`. Returns 0 or
 * a negative value with why in err. */
int soak_ec_enable(soak_ec_t *ec, uint16_t sel, uint64_t timeout_ns, char *err, size_t errlen);

/* ---- the INS process (soak_ins.c) ---- */

typedef struct {
    pid_t pid;
    int stdin_fd;           /* a pipe: the console's commands */
    char err_path[600], out_path[600], pty_path[600];
    long err_scanned;       /* stderr bytes already scanned */
    bool stopped;           /* SIGSTOPped by us */
    int status;             /* waitpid status once exited */
    bool exited;
} soak_ins_t;

typedef struct {
    bool have_link, have_timer, have_exec;
    unsigned long words_rx, words_tx, link_errors, protocol_errors, naks_rx, naks_tx;
    unsigned long timeouts, retransmissions, drops, tx_overflow;
    char state[16];
    unsigned long long frames, frames_over, released, slips, skipped;
    double lat_max_us;
    unsigned long events_dropped;
} soak_summary_t;

int soak_ins_start(soak_ins_t *ins, const char *bin, const char *dir, char **extra, int nextra);
/* Exited by itself? (reaps it, sets status) */
bool soak_ins_dead(soak_ins_t *ins);
/* A sanitizer report (or other fatal line) on stderr since the last call:
 * copies the first such line into line and returns true. */
bool soak_ins_scan_stderr(soak_ins_t *ins, char *line, size_t len);
int soak_ins_signal(soak_ins_t *ins, int sig);
/* SIGTERM; waits up to timeout. Returns 0 if it exited, -ETIMEDOUT (then
 * killed with SIGKILL). */
int soak_ins_terminate(soak_ins_t *ins, uint64_t timeout_ns, double *took_s);
int soak_ins_console(soak_ins_t *ins, const char *line);
int soak_ins_parse_summary(const soak_ins_t *ins, soak_summary_t *s);
/* Lines of stdout from byte offset `from` containing `text`. */
unsigned soak_ins_count_out(const soak_ins_t *ins, long from, const char *text);
long soak_ins_out_size(const soak_ins_t *ins);
void soak_describe_status(int status, char *buf, size_t len);

/* ---- scenarios (soak_scen.c) ---- */

typedef struct soak_ctx soak_ctx_t;

typedef struct {
    const char *name;
    const char *what;
    /* Returns 0, or -1 after soak_fail() (a check of the INS failed). */
    int (*run)(soak_ctx_t *c);
} soak_scen_t;

extern const soak_scen_t soak_scenarios[];
extern const unsigned soak_nscenarios;

/* per-kind figures (the end of run table) */
typedef struct {
    unsigned runs, retries, failures;
    uint64_t bytes, good_words, bad_bytes;
    double secs;
    unsigned naks_expected, naks_seen, host_skips;
} soak_kind_stats_t;

struct soak_ctx {
    soak_rng_t rng;
    soak_ec_t ec;
    soak_model_t model;
    soak_ins_t ins;
    FILE *log;
    const char *ins_bin;
    char dir[512];
    unsigned scen_no;
    const soak_scen_t *cur;
    soak_kind_stats_t *cur_stats;
    double check_s;         /* the well-behaved EC's window after each scenario */
    double scen_max_s;      /* a scenario's longest duration */
    bool verbose;
    bool dx_always;         /* DX ON for the whole run (more background work) */
    char failure[600];      /* the first failure */
    bool fail_is_host;      /* soak_fail: timing, with signs of host hold-ups */
    unsigned nfail, nfail_hard;
    unsigned unexplained;   /* timing failures of windows without host signs */
    bool keep_going;
    uint32_t rtr_ignored_rt, ack_ignored_rt;   /* all check windows */
    /* per-run totals */
    unsigned checks, check_retries, enable_attempts;
    double enable_ms_max;
    double att_sum_ms, nav_sum_ms;  /* all check windows: sum of intervals */
    uint64_t att_k, nav_k;          /* and of periods spanned */
    uint32_t att_gaps, nav_gaps;
    uint32_t att_not_made, nav_not_made;   /* gaps with no failed transfer: frames skipped */
    double hold_max_ms;     /* largest arrival hold-up seen in a window */
    uint64_t late_max_ns;
};

/* Log a line (log file; stderr too with --verbose). */
void soak_log(soak_ctx_t *c, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Record the (first) failure: "FAIL: scenario #N NAME: ...". Returns -1. */
int soak_fail(soak_ctx_t *c, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* The scenario's duration, random in [lo, min(hi, --scenario-seconds)]. */
uint64_t soak_scen_ns(soak_ctx_t *c, double lo_s, double hi_s);
/* The EC well-behaved and enabled with selection sel (both: 3); -1 after
 * soak_fail if the INS does not enable within a few attempts. */
int soak_enable(soak_ctx_t *c, uint16_t sel);


/* ---- soak's figures (shared by soak's files) ---- */

#define EXIT_USAGE 2
#define ATT_MS 61.44
#define NAV_MS 983.04
#define TAG_TOL_MS 1.5          /* a time tag is GMT rounded to 1 ms */
#define HOLD_NS (20 * NS_PER_MS)  /* the hold-up one arrival may have (host) */
#define STALL_SIGN_NS (10 * NS_PER_MS)
#define CHECK_ATTEMPTS 3         /* windows in a row, one without host signs among them */
#define CHECK_ATTEMPTS_HOST 5    /* windows in a row, all with host signs */
#define ENABLE_ATTEMPTS 4
#define TERM_TIMEOUT_NS (2 * NS_PER_S)
#define MAX_EXTRA 32
#define DAY_MS 86400000u

extern uint64_t soak_t0_ns;     /* when the run started */
/* A line on stdout (and in the log). */
void soak_say(soak_ctx_t *c, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* ---- soak_check.c ---- */
/* After every scenario: the INS alive, no sanitizer report, and a check
 * window passed. 0, or -1 after soak_fail. */
int soak_check_after(soak_ctx_t *c);

/* ---- soak_opts.c ---- */
/* the options of a run */
typedef struct {
    const char *ins_bin, *list, *log_path, *workdir;
    double budget_s;
    bool have_seed;
    uint64_t seed;
    char *extra[MAX_EXTRA];
    int nextra;
} soak_opts_t;
void soak_usage(FILE *f);
/* getopt's loop: -1 to go on, else the exit status. */
int soak_parse_opts(int argc, char **argv, soak_ctx_t *c, soak_opts_t *op);
/* The checks of the options, the seed, the work directory and the log:
 * -1 to go on, else the exit status. */
int soak_prepare(int argc, soak_ctx_t *c, soak_opts_t *op, bool on[64]);

/* ---- soak_end.c ---- */
/* ATTN4, SIGTERM, the INS's exact counters against the model's: 0 or -1. */
int soak_finish(soak_ctx_t *c, soak_summary_t *sum);
void soak_print_table(const soak_kind_stats_t *ks, FILE *f);
void soak_print_summary(const soak_ctx_t *c, const soak_kind_stats_t *ks,
                        const soak_summary_t *sum, uint64_t seed);
/* The exit status, and the work directory removed after a PASS of soak's
 * own making. */
int soak_verdict(const soak_ctx_t *c, bool failed, bool interrupted, const soak_opts_t *op);

#endif
