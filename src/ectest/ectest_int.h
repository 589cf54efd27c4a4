/* ectest_int.h - inside the acceptance run (src/ectest/ectest*.c only; the rest
 * of the INS sees ectest.h): its constants, the transfers as rebuilt, the
 * case's scratch, the state of the run, and what each of its three files
 * gives the others. Frame context, all of it. */
#ifndef ECTEST_INT_H
#define ECTEST_INT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "ectest.h"
#include "proto.h"
#include "txt.h"

#define US_PER_S 1000000ULL
#define PRECOND_WAIT_US (10u * US_PER_S)   /* the link back after a case */
#define RESTART_WAIT_US (10u * US_PER_S)   /* the EC starts over after a drop */
#define RETRY_WAIT_US (5u * US_PER_S)      /* the EC tries again after no answer */
#define STEP_WAIT_US (3u * US_PER_S)       /* a step of enabling, a selection */
#define SELECT_WINDOW_US (30u * US_PER_S)  /* the select case altogether */
#define RTR_ACK_TRANSFERS 100u
#define RTR_ACK_WINDOW_US (30u * US_PER_S)
#define CONDUCT_MIN_US (10u * US_PER_S)
#define MAX_SAMPLES 1200u                  /* response times kept for percentiles */
#define MAX_EVIDENCE_ITEMS 6u              /* bad transfers shown in full */
#define EV_BATCH 64u
/* frames further apart than this: the host held the INS up, and the 10 ms
 * deadlines of the case may have been missed in transit, not by the EC */
#define STALL_US 5000u
#define SETTLE_US 100000u
#define STALL_RING 16u
#define STALL_WINDOW_US 200000u    /* a lost link: two failed transfers just before */
#define HELD_MARGIN_US 2000u
#define GAP_RING 32u               /* frames whose lateness is kept (82 ms) */
#define NOT_JUDGED " [not judged: the host held the INS up when the EC's answer was due]"

/* the cases, in the order they run (ectest.c's table) */
enum {
    C_ENABLE = 0, C_SELECT, C_RTR_ACK, C_NAK_HEADER, C_NAK_COUNT, C_NAK_FIRST, C_NAK_LAST,
    C_NAK_CHECK, C_RANGE, C_RESEND, C_NAK_TEST, C_LINK_DROP, C_INS_SILENT, C_ATTN1,
    C_INS_REFUSES, C_PERIODS, C_NAK_NAV, C_RETRY_BOUND, C_CONDUCT, C_COUNT
};

/* text without stdio: txt_buf_t (txt.h), ect_sb_* below for its forms */

/* An output attempt of the INS, as seen on the link. */
typedef struct {
    bool open;
    uint32_t no;            /* attempts since the run started, 1-based */
    uint8_t type, attempt;
    uint8_t fault_armed;    /* the fault the attempt took (its SOM) */
    uint8_t fault;          /* the fault its words carried (its EOM) */
    bool rtr, eom, ans_withheld;  /* (no case withholds an RTR of the EC's) */
    uint16_t ans;           /* PIO_EF_ACK, PIO_EF_NAK, PIO_EF_ATTN1 or 0 */
    uint8_t end;            /* proto_out_end_t */
    uint64_t t_som, t_rtr, t_eom, t_ans, t_end;
    uint64_t t_ask;         /* the word an answer answers: the SOM, then the EOM */
} xout_t;

/* how an input transfer of the EC ended, as ectest sees it */
enum {
    XIN_ACK = PROTO_IN_ACK, XIN_NAK = PROTO_IN_NAK, XIN_WITHHELD = PROTO_IN_WITHHELD,
    XIN_ATTN1 = PROTO_IN_ATTN1, XIN_TEST_NAK = PROTO_IN_TEST_NAK,
    XIN_NO_RTR = 10,        /* the test did not answer its SOM/SOTM */
    XIN_REFUSED,            /* NAK at once: not ENABLED (4.1) */
    XIN_TIMEOUT,            /* the INS's T_RESP ran out: ATTN1 */
    XIN_ABANDONED,          /* a new SOM/SOTM, the EC's ATTN1/2/4, the link dropped */
};

typedef struct {
    enum { XI_NONE = 0, XI_WAIT_RTR, XI_OPEN } st;
    uint32_t no;
    uint16_t ef;            /* SOM or SOTM */
    uint8_t end;
    uint8_t alert, type, n;
    uint16_t id;            /* word 3 (select data: the identification) */
    bool eom;
    bool eom_withheld;      /* the INS ignored the EOM (the test: its T_RESP runs out) */
    uint64_t t_start, t_rtr, t_eom, t_end;
} xin_t;

typedef enum { CE_TICK = 0, CE_OUT, CE_IN, CE_LINK, CE_RX } ce_kind_t;

typedef struct {
    ce_kind_t kind;
    const xout_t *o;
    const xin_t *i;
    uint16_t word;          /* CE_LINK: the state; CE_RX: the EF */
    bool withheld;          /* CE_RX: a test arm kept it from the protocol */
    uint64_t t;
} ce_t;

typedef struct {
    uint32_t link_errors, unknown_ef, protocol_errors, stray_data, excess_words, naks_sent,
        ignored, attn2, attn4, withheld, timeouts, retransmissions, attn1_sent;
    uint32_t rx_bytes;      /* every byte the link brought: 0 since the start, no EC at all */
} conduct_t;

/* What the EC owed and did not do, over the whole run: each kind a line of
 * conduct's evidence (docs/ec-acceptance.md, "What counts against conduct") */
enum {
    D_NO_RTR = 0, D_LATE_RTR, D_NO_ANS, D_LATE_ANS, D_NAK_VALID, D_ATTN1, D_IN_TIMEOUT, D_KINDS
};

typedef struct {
    uint32_t judged;        /* transfers judged (output attempts and input transfers) */
    uint32_t provoked;      /* failures a case provoked on purpose (not the EC's) */
    uint32_t bad, held;     /* the EC's failures; those the host's hold-up leaves open */
    uint32_t test_naks;     /* NAKs the INS sent on purpose (PROTO_TI_NAK) */
    uint32_t k[D_KINDS];
    char first[ECTEST_MSG_LEN];     /* the first failure, one line */
    char ev[ECTEST_TEXT_LEN];       /* the first few, in full */
} duty_t;

/* the scratch of the case running (reset when a case starts) */
typedef struct {
    int phase;
    uint64_t t_begin, t_phase, t_mark, t_mark2;
    uint32_t n, bad, tries, count_att, count_nav;
    uint32_t seen, pend_types, off_state;
    uint16_t pend_sel;
    uint64_t pend_t;
    xout_t keep;            /* the transfer the case is about */
    xin_t keep_in;
    uint32_t nrtr, nack;
    uint32_t rtr_us[MAX_SAMPLES], ack_us[MAX_SAMPLES];
    uint64_t max_gap_us;    /* the longest time between two frames of the case */
    uint32_t first_no, last_no;     /* INS transfer numbers judged */
    uint32_t bad_held;      /* bad transfers during which the host held the INS up */
    uint32_t max_rtr, max_ack;  /* the slowest answers, us */
    uint32_t rep;           /* probes done (the 4.3 cases: --ec-repeat) */
    uint16_t kbad[2][14];   /* probes failed (or not judged), by message type and kind */
    char first[ECTEST_MSG_LEN];     /* the first probe that failed, one line */
} scratch_t;

typedef struct {
    bool active;
    ectest_cfg_t cfg;
    bool started;           /* the first frame ran */
    bool finished_all;
    unsigned cur;           /* the case running, C_COUNT when done */
    uint64_t t0;            /* run start (us of the clock) */
    uint64_t now;           /* this frame's time */
    uint64_t last_now;      /* the previous frame's */
    uint64_t run_max_gap_us;    /* the longest time between two frames of the run */
    uint64_t frame;
    xout_t o;
    xin_t i;
    uint32_t out_no, in_no;
    proto_link_t link;
    uint16_t sel;           /* the selection the INS accepted, 0 when none / not ENABLED */
    uint64_t sel_t;         /* when it was accepted */
    bool ever_enabled;
    conduct_t c0;
    ectest_result_t res[C_COUNT];
    scratch_t scratch;
    struct {
        uint64_t from, to;
    } stall[STALL_RING];    /* the host's recent hold-ups of the INS */
    unsigned nstall;
    /* EFs the INS counts as protocol errors (an answer with nothing
     * awaiting it, a transfer restarted), and those of them that came
     * while the host held the INS up (their transfer had timed out in
     * the INS meanwhile) */
    uint32_t unexpected, unexpected_held;
    /* SOMs that restarted a transfer whose EOM the test withheld (the EC's
     * own T_RESP ran out first): protocol errors the run provoked */
    uint32_t restarts_provoked;
    duty_t duty;            /* the EC's answers over the whole run (conduct) */
    struct {
        uint64_t t;         /* the frame's time */
        uint32_t late_us;   /* how much later than nominal it came after the one before */
    } gaps[GAP_RING];
    unsigned ngaps;
    const char *prompt;
} ect_run_t;

/* the run (ectest.c): one, frame context only */
extern ect_run_t ect_run;

/* ---- the cases (ectest.c) ---- */
void ect_arms_off(void);
void ect_next_case(uint64_t t);
void ect_start_case(unsigned c, uint64_t t);
void ect_dispatch(const ce_t *e);

/* ---- the verdicts and their text (ectest_judge.c) ---- */
txt_buf_t ect_sb_of(char *p, size_t cap);
void ect_sb_hex(txt_buf_t *b, uint16_t v);
void ect_sb_fixed(txt_buf_t *b, uint64_t v, unsigned digits);
uint64_t ect_rel(uint64_t t);
void ect_sb_tt(txt_buf_t *b, uint64_t t);
void ect_sb_dus(txt_buf_t *b, uint64_t dt);
const char *ect_type_name(uint8_t type);
const char *ect_fault_name(uint8_t f);
const char *ect_ef_name(uint16_t ef);
void ect_sb_out(txt_buf_t *b, const xout_t *o);
void ect_sb_in(txt_buf_t *b, const xin_t *i);
txt_buf_t ect_evidence(void);
txt_buf_t ect_figures(void);
void ect_pass(const char *why, uint64_t t);
void ect_fail(const char *why, uint64_t t);
void ect_error(const char *why, uint64_t t);
bool ect_rtr_ok(const xout_t *o);
bool ect_ans_ok(const xout_t *o, uint16_t want);
bool ect_answered(const xout_t *o);
bool ect_held_up(uint64_t t0, uint64_t t1);
uint32_t ect_late_near(uint64_t t);
void ect_fail_or_held(char *msg, bool held, uint64_t t);
void ect_fail_out(const char *what, const xout_t *o, uint16_t want, uint64_t t);
void ect_fail_in(const char *msg, const xin_t *i, uint64_t t);
void ect_sample(const xout_t *o);
void ect_sb_range(txt_buf_t *b);
void ect_sb_stats(txt_buf_t *b, const char *what, uint32_t *v, uint32_t n);
void ect_note_bad(const xout_t *o);
void ect_duty_out(const xout_t *o);
void ect_duty_in(const xin_t *i);
void ect_probe_bad(const char *what, const xout_t *o, uint16_t want);
void ect_probes_verdict(unsigned k, const char *good, uint64_t t);
/* Not one byte came on the link since the run started: no EC to judge. */
bool ect_heard_nothing(void);
void ect_conduct_now(conduct_t *c);
void ect_conduct_duty_figures(const conduct_t *c);
void ect_conduct_duty_evidence(void);
uint32_t ect_conduct_counters(const conduct_t *c, uint32_t *excused);

/* ---- the transfers (ectest_xfer.c) ---- */
void ect_frame_clock(uint64_t frame);
void ect_take_events(void);

#endif
