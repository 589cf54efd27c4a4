/* ectest.c - the acceptance run of the external computer (see ectest.h and
 * docs/ec-acceptance.md).
 *
 * Frame context only. Each frame it takes the protocol's events
 * (proto_test_take), rebuilds from them the transfers each way (an output
 * attempt of the INS: SOM, RTR, words + EOM, the answer, its end; an input
 * transfer of the EC: SOM/SOTM, RTR, EOM, the INS's verdict) and hands each
 * finished transfer, link change and received EF to the case running; once
 * per frame the case also gets a tick for its timers. Cases run one after
 * the other in table order; a case arms what it needs (proto_test_set) and
 * ends with a verdict, its evidence and its figures. Text is built with
 * txt.h (no stdio). */
#include "ectest.h"

#include <errno.h>
#include <stdatomic.h>
#include <string.h>

#include "alert.h"
#include "msg.h"
#include "pio.h"
#include "pio_frame.h"
#include "port_crit.h"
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

/* ---- the cases ---- */

enum {
    C_ENABLE = 0, C_SELECT, C_RTR_ACK, C_NAK_HEADER, C_NAK_COUNT, C_NAK_FIRST, C_NAK_LAST,
    C_NAK_CHECK, C_RANGE, C_RESEND, C_NAK_TEST, C_LINK_DROP, C_INS_SILENT, C_ATTN1,
    C_INS_REFUSES, C_PERIODS, C_CONDUCT, C_COUNT
};

static const ectest_case_t k_cases[C_COUNT] = {
    [C_ENABLE] = {"enable", "interface.md 4.4, 4.1, 4.2",
        "the EC enables the link: SOTM + a test message the INS accepts; RTR and ACK within "
        "T_RESP to the INS's test message and to the time and status message",
        "the EC starts enabling by itself within --ec-wait; its first attempt is judged"},
    [C_SELECT] = {"select", "interface.md 3.5, 4.5, 4.6",
        "the EC selects attitude only, navigation only, both, and 0 (select data 0x0000 or "
        "ATTN4); each selection is accepted and takes effect (the EC accepts the first messages "
        "it selected); after disabling, the EC enables again and selects",
        "the EC makes these selections itself during the case (its operator or its script, "
        "docs/ec-acceptance.md), within 30 s; after disabling it enables again within 10 s"},
    [C_RTR_ACK] = {"rtr_ack", "interface.md 4.2, 4",
        "100 INS output transfers: every SOM answered with RTR and every EOM with ACK within "
        "T_RESP (10.24 ms); the EC's response times min / p50 / p99 / max",
        "T_RESP binds the EC's answers as it binds the INS's (4); measured by the INS from its "
        "word written to the answer read"},
    [C_NAK_HEADER] = {"nak_header", "interface.md 4.3 (check 1), 3",
        "attitude and time and status messages with header type 0x00, 0x05, 0x06, 0x07, and "
        "another message's type with this one's count, each --ec-repeat times (default 10): "
        "NAK within T_RESP, then ACK of the INS's retransmission (the message as built); k/K "
        "per kind and message",
        "the EC validates what it receives as 4.3 has the INS validate; that it does not use a "
        "rejected message cannot be seen on the link"},
    [C_NAK_COUNT] = {"nak_count", "interface.md 4.3 (check 2), 3",
        "attitude and time and status messages whose header counts one word more, and one "
        "fewer, than the N sent, each --ec-repeat times: NAK within T_RESP, then ACK of the "
        "retransmission",
        "as nak_header"},
    [C_NAK_FIRST] = {"nak_first", "interface.md 4.3 (check 3), 3",
        "attitude and time and status messages with word 2 wrong in its first bit (0x2AAA) and "
        "in its last (0xAAAB), each --ec-repeat times: NAK within T_RESP, then ACK of the "
        "retransmission",
        "as nak_header"},
    [C_NAK_LAST] = {"nak_last", "interface.md 4.3 (check 3), 3",
        "attitude and time and status messages with word N wrong in its first bit (0xD555) and "
        "in its last (0x5554), each --ec-repeat times: NAK within T_RESP, then ACK of the "
        "retransmission",
        "as nak_header"},
    [C_NAK_CHECK] = {"nak_check", "interface.md 1.1, 4.3 (check 2)",
        "attitude and time and status messages with a bad check byte on the first frame, one in "
        "the middle, the last, each --ec-repeat times: the EC's resynchronisation discards that "
        "frame, the message is a word short: NAK within T_RESP, then ACK of the retransmission",
        "as nak_header"},
    [C_RANGE] = {"range_field", "interface.md 3.2, 4.3, 6",
        "an attitude message with ROLL = 90 deg (valid range [-31, 31]), valid by 4.3, "
        "--ec-repeat times: the EC answers ACK within T_RESP",
        "4.3 lists the only grounds for NAK; a field's valid range is what the INS's runtime "
        "BIT checks (6): the EC accepts the message and may flag the value itself"},
    [C_RESEND] = {"resend", "interface.md 4.2",
        "the INS retransmits once after the EC's NAK (word N = 0x5554) and once after a T_RESP "
        "expiry (the INS ignores the EC's ACK): the EC answers both retransmissions with RTR "
        "and ACK within T_RESP",
        "a retransmission carries the same words and the EC takes it again; whether the EC "
        "counts it twice cannot be seen on the link"},
    [C_NAK_TEST] = {"nak_test", "interface.md 4.4 (step 2), 3.5",
        "the INS drops the link; when the EC enables again, the INS's test message has word 6 "
        "= 0xFF01: the EC answers NAK within T_RESP, starts enabling over (SOTM) and completes it",
        "the EC notices the dropped link and starts over within 10 s, each time"},
    [C_LINK_DROP] = {"link_drop", "interface.md 4.4, 4.2",
        "the INS drops the link (DOWN, answers nothing): the EC starts enabling over from step "
        "1, completes it and selects again",
        "interface.md gives the EC no sign of a dropped link but the silence (4.2: the INS goes "
        "DOWN and says nothing): the EC must notice within 10 s"},
    [C_INS_SILENT] = {"ins_silent", "interface.md 4.2, 4.4 (mirrored), 4",
        "the INS withholds RTR to the EC's SOTM, then ACK to the EC's select data: each time the "
        "EC waits at least T_RESP and tries again within 5 s (SOTM; SOM + the select data), and "
        "the transfer then completes",
        "the EC's T_RESP is the INS's, 10.24 ms, with no allowance (a retry the INS's own late "
        "reading could explain is not judged); the "
        "EC retransmits its select data once as 4.2 has the INS do, and starts enabling over "
        "for its test message as 4.4 does for the INS's"},
    [C_ATTN1] = {"attn1", "interface.md 2, 4.1, 4.4",
        "the INS answers the EOM of the EC's test message with ATTN1 (the INS abandoned the "
        "transfer): the EC starts over with SOTM within 5 s, sends no select data before, and "
        "enabling completes",
        "ATTN1 from the receiver ends the sender's transfer unaccepted (2): the EC takes its "
        "test message as not delivered"},
    [C_INS_REFUSES] = {"ins_refuses", "interface.md 4.2 (mirrored), 2, 4.1",
        "the INS NAKs the EC's select data (as if invalid): the EC sends it again within 5 s and "
        "the INS takes it; later the INS ignores the EOM of the EC's select data, its T_RESP "
        "runs out and it sends ATTN1: the EC starts the transfer over within 5 s and the INS "
        "takes it",
        "the EC retransmits its select data once after a NAK, as 4.2 has the INS do; an ATTN1 "
        "from the receiver ends the sender's transfer unaccepted (2), so the EC sends it again; "
        "the link is dropped before each, so that the EC selects again"},
    [C_PERIODS] = {"periods", "interface.md 4.5, 4.2",
        "with attitude and navigation selected, for --ec-period (60 s): every attitude message "
        "(61.44 ms) and navigation message (983.04 ms) answered with RTR and ACK within T_RESP; "
        "no NAK, no timeout, no ATTN1",
        NULL},
    [C_CONDUCT] = {"conduct", "interface.md 1.1, 2, 4.1, 4.2, 4.3, 4.6",
        "through the whole run, in every case and between cases, every answer the EC owes came "
        "in time (RTR to each SOM/SOTM, ACK or NAK to each EOM, its words after the INS's RTR: no "
        "INS response timeout, ATTN1 or retransmission it caused); it sends only valid frames, "
        "only EFs of section 2 that its state calls for, no data words outside its transfers, "
        "only messages the INS accepts, no SOM before enabling completed and nothing but SOTM "
        "or ATTN2 while disabled",
        "what a case provokes on purpose is not the EC's; the INS's counters judge the rest: "
        "link errors, unknown EFs, protocol errors, stray data, words beyond 32, NAKs sent, "
        "words ignored while disabled all stay 0 (at least 10 s observed)"},
};

unsigned ectest_count(void)
{
    return C_COUNT;
}

const ectest_case_t *ectest_case(unsigned i)
{
    return i < C_COUNT ? &k_cases[i] : NULL;
}

int ectest_find(const char *name, size_t len)
{
    for (unsigned i = 0; i < C_COUNT; i++) {
        if (strlen(k_cases[i].name) == len && strncmp(k_cases[i].name, name, len) == 0) {
            return (int)i;
        }
    }
    return -1;
}

int ectest_parse(const char *spec, uint32_t *mask, char *bad, size_t cap)
{
    *mask = 0;
    if (strcmp(spec, "all") == 0) {
        *mask = ((uint32_t)1u << (unsigned)C_COUNT) - 1u;
        return 0;
    }
    const char *p = spec;
    for (;;) {
        const char *comma = strchr(p, ',');
        size_t len = strcspn(p, ",");   /* up to comma, or the whole rest */
        int i = ectest_find(p, len);
        if (i < 0) {
            size_t k = len < cap - 1u ? len : cap - 1u;
            (void)memcpy(bad, p, k);
            bad[k] = '\0';
            *mask = 0;
            return ECTEST_E_NAME;
        }
        *mask |= 1u << (unsigned)i;
        if (comma == NULL) {
            return 0;
        }
        p = comma + 1;
    }
}

/* ---- text without stdio ---- */

typedef struct {
    char *p;
    size_t cap, len;
} ect_sb_t;

static ect_sb_t sb_of(char *p, size_t cap)
{
    ect_sb_t b = {p, cap, strlen(p)};
    return b;
}

/* txt_copy truncates: len stays below cap */
static void sb_s(ect_sb_t *b, const char *s)
{
    b->len += txt_copy(b->p + b->len, b->cap - b->len, s);
}

static void sb_u(ect_sb_t *b, uint64_t v)
{
    char t[24];
    (void)txt_fmt_uint(t, sizeof t, v);
    sb_s(b, t);
}

static void sb_hex(ect_sb_t *b, uint16_t v)
{
    static const char k_hex[] = "0123456789ABCDEF";
    char t[7] = {'0', 'x', k_hex[v >> 12], k_hex[(v >> 8) & 15u], k_hex[(v >> 4) & 15u],
                 k_hex[v & 15u], '\0'};
    sb_s(b, t);
}

/* v with `digits` (1 to 6) decimals of fraction, from an integer in
 * 10^-digits units */
static void sb_fixed(ect_sb_t *b, uint64_t v, unsigned digits)
{
    uint64_t scale = 1;
    for (unsigned i = 0; i < digits; i++) {
        scale *= 10u;
    }
    sb_u(b, v / scale);
    char t[24];
    uint64_t f = v % scale;
    t[digits] = '\0';
    for (unsigned i = digits; i > 0u; i--) {
        t[i - 1u] = (char)('0' + f % 10u);
        f /= 10u;
    }
    sb_s(b, ".");
    sb_s(b, t);
}

/* ---- the state of the run ---- */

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
    uint16_t kbad[2][5];    /* probes failed (or not judged), by message type and kind */
    char first[ECTEST_MSG_LEN];     /* the first probe that failed, one line */
} scratch_t;

static struct {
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
    scratch_t S;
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
} T;

static atomic_uint s_finished;
static atomic_bool s_done;
static atomic_uint s_prompt_seq;
static const char *_Atomic s_prompt;

bool ectest_active(void)
{
    return T.active;
}

int ectest_start(const ectest_cfg_t *cfg)
{
    if (cfg == NULL || (cfg->cases & (((uint32_t)1u << (unsigned)C_COUNT) - 1u)) == 0u ||
        cfg->period_s == 0u || cfg->repeat > ECTEST_REPEAT_MAX) {
        return -EINVAL;     /* no case of the table, no period, or too many probes */
    }
    (void)memset(&T, 0, sizeof T);
    T.cfg = *cfg;
    T.cfg.cases &= ((uint32_t)1u << (unsigned)C_COUNT) - 1u;
    T.active = true;
    T.cur = 0;
    atomic_store(&s_finished, 0);
    atomic_store(&s_done, false);
    atomic_store(&s_prompt_seq, 0);
    atomic_store(&s_prompt, NULL);
    return 0;
}

bool ectest_done(void)
{
    return atomic_load_explicit(&s_done, memory_order_acquire);
}

unsigned ectest_finished(void)
{
    return atomic_load_explicit(&s_finished, memory_order_acquire);
}

const ectest_result_t *ectest_result(unsigned i)
{
    return i < C_COUNT ? &T.res[i] : NULL;
}

const char *ectest_prompt(uint32_t *seq)
{
    if (seq != NULL) {
        *seq = atomic_load_explicit(&s_prompt_seq, memory_order_acquire);
    }
    return atomic_load_explicit(&s_prompt, memory_order_acquire);
}

static void set_prompt(const char *p)
{
    if (p != T.prompt) {
        T.prompt = p;
        atomic_store_explicit(&s_prompt, p, memory_order_release);
        atomic_fetch_add_explicit(&s_prompt_seq, 1, memory_order_release);
    }
}

static uint64_t clock_now(uint64_t frame)
{
    return T.cfg.now_us != NULL ? T.cfg.now_us(T.cfg.ctx) : frame * PROTO_FRAME_US;
}

/* since the run started (every event is recorded after its first frame) */
static uint64_t rel(uint64_t t)
{
    return t - T.t0;
}

/* a time tag: seconds since the run started, to the microsecond */
static void sb_tt(ect_sb_t *b, uint64_t t)
{
    sb_fixed(b, rel(t), 6);
    sb_s(b, " s");
}

static void sb_dus(ect_sb_t *b, uint64_t dt)
{
    sb_u(b, dt);
    sb_s(b, " us");
}

/* the INS's messages (types 1 to 4) */
static const char *type_name(uint8_t type)
{
    static const char *const k_name[8] = {
        [MSG_TYPE_ATTITUDE] = "attitude", [MSG_TYPE_NAV] = "navigation",
        [MSG_TYPE_TIME_STATUS] = "time and status", [MSG_TYPE_TEST] = "test message",
    };
    return k_name[type & 7u];
}

static const char *fault_name(uint8_t f)
{
    static const char *const k_name[PROTO_TF_COUNT] = {
        [PROTO_TF_NONE] = "",
        [PROTO_TF_BAD_TYPE] = "header type 0x07",
        [PROTO_TF_BAD_COUNT] = "header count N + 1 (N words sent)",
        [PROTO_TF_BAD_FIRST] = "word 2 = 0xAAAB",
        [PROTO_TF_BAD_LAST] = "word N = 0x5554",
        [PROTO_TF_BAD_CHECK] = "one frame in the middle with a bad check byte",
        [PROTO_TF_RANGE] = "ROLL = 90 deg",
        [PROTO_TF_BAD_TEST] = "test word 6 = 0xFF01",
        [PROTO_TF_TYPE_0] = "header type 0x00",
        [PROTO_TF_TYPE_5] = "header type 0x05",
        [PROTO_TF_TYPE_6] = "header type 0x06",
        [PROTO_TF_OTHER_TYPE] = "the header type of another message with this one's count",
        [PROTO_TF_COUNT_LESS] = "header count N - 1 (N words sent)",
        [PROTO_TF_FIRST_HI] = "word 2 = 0x2AAA",
        [PROTO_TF_LAST_HI] = "word N = 0xD555",
        [PROTO_TF_CHECK_FIRST] = "the first frame (the header) with a bad check byte",
        [PROTO_TF_CHECK_LAST] = "the last frame (word N) with a bad check byte",
    };
    return k_name[f % (unsigned)PROTO_TF_COUNT];
}

/* (the events carry codes of section 2 only; sb_s takes NULL as "") */
static const char *ef_name(uint16_t ef)
{
    return pio_ef_name(ef);
}

/* the lines of an output attempt: what the INS sent, what came back */
static void sb_out(ect_sb_t *b, const xout_t *o)
{
    sb_s(b, "  ");
    sb_tt(b, o->t_som);
    sb_s(b, o->type == MSG_TYPE_TEST ? "  INS>EC SOTM  (" : "  INS>EC SOM   (");
    sb_s(b, type_name(o->type));
    sb_s(b, ", INS transfer #");
    sb_u(b, o->no);
    sb_s(b, o->attempt ? ", retransmission)\n" : ")\n");
    if (o->rtr) {
        sb_s(b, "  ");
        sb_tt(b, o->t_rtr);
        sb_s(b, "  EC>INS RTR   after ");
        sb_dus(b, o->t_rtr - o->t_som);
        sb_s(b, "\n");
    } else {
        sb_s(b, "  (no RTR)\n");
    }
    if (o->eom) {
        sb_s(b, "  ");
        sb_tt(b, o->t_eom);
        sb_s(b, "  INS>EC the words and EOM");
        if (o->fault != (unsigned)PROTO_TF_NONE) {
            sb_s(b, ", carrying ");
            sb_s(b, fault_name(o->fault));
        }
        sb_s(b, "\n");
    }
    if (o->ans != 0u) {
        sb_s(b, "  ");
        sb_tt(b, o->t_ans);
        sb_s(b, "  EC>INS ");
        sb_s(b, ef_name(o->ans));
        sb_s(b, o->ans == PIO_EF_ATTN1 ? " " : "   ");
        sb_s(b, "after ");
        sb_dus(b, o->t_ans - o->t_ask);
        sb_s(b, o->ans_withheld ? " (the INS ignored it: the test)\n" : "\n");
    } else if (o->eom) {
        sb_s(b, "  (no answer to EOM)\n");
    } else { /* otherwise nothing to do */ }
    sb_s(b, "  ");
    sb_tt(b, o->t_end);
    switch (o->end) {
    case PROTO_OUT_ACK: sb_s(b, "  the transfer is complete\n"); break;
    case PROTO_OUT_NAK: sb_s(b, "  the INS takes the NAK\n"); break;
    case PROTO_OUT_NO_RTR: sb_s(b, "  the INS's T_RESP expired waiting for RTR\n"); break;
    case PROTO_OUT_NO_ACK: sb_s(b, "  the INS's T_RESP expired waiting for ACK\n"); break;
    default: sb_s(b, "  the transfer was abandoned\n"); break;
    }
}

static void sb_in(ect_sb_t *b, const xin_t *i)
{
    sb_s(b, "  ");
    sb_tt(b, i->t_start);
    sb_s(b, "  EC>INS ");
    sb_s(b, ef_name(i->ef));
    sb_s(b, i->ef == PIO_EF_SOTM ? "  (EC transfer #" : "   (EC transfer #");
    sb_u(b, i->no);
    sb_s(b, ")\n");
    if (i->end == XIN_NO_RTR) {
        sb_s(b, "  (the INS did not answer it: the test)\n");
        return;
    }
    if (i->end == XIN_REFUSED) {
        sb_s(b, "  INS>EC NAK at once: communications not ENABLED (4.1)\n");
        return;
    }
    sb_s(b, "  ");          /* (the INS answers a SOM/SOTM it takes at once) */
    sb_tt(b, i->t_rtr);
    sb_s(b, "  INS>EC RTR\n");
    if (i->eom) {
        sb_s(b, "  ");
        sb_tt(b, i->t_eom);
        sb_s(b, "  EC>INS ");
        sb_u(b, i->n);
        sb_s(b, " words (header type ");
        sb_hex(b, i->type);
        if (i->type == MSG_TYPE_SELECT) {
            sb_s(b, ", identification ");
            sb_hex(b, i->id);
        }
        sb_s(b, "), EOM\n");
    }
    sb_s(b, "  ");
    sb_tt(b, i->t_end);
    switch (i->end) {
    case XIN_ACK: sb_s(b, "  INS>EC ACK\n"); break;
    case XIN_NAK:
        sb_s(b, "  INS>EC NAK: ");
        sb_s(b, i->alert != 0u ? alert_text((alert_id_t)i->alert)
                              : "the link was no longer ENABLED");
        sb_s(b, "\n");
        break;
    case XIN_WITHHELD: sb_s(b, "  (the INS did not answer the EOM: the test)\n"); break;
    case XIN_TEST_NAK: sb_s(b, "  INS>EC NAK (the test: as if invalid)\n"); break;
    case XIN_ATTN1: sb_s(b, "  INS>EC ATTN1 (the test)\n"); break;
    case XIN_TIMEOUT:
        sb_s(b, i->eom_withheld ? "  INS>EC ATTN1: the INS's T_RESP expired (it ignored the EOM: "
                                  "the test)\n"
                                : "  INS>EC ATTN1: the INS's T_RESP expired (no EOM)\n");
        break;
    default: sb_s(b, "  the transfer was abandoned\n"); break;
    }
}

/* ---- verdicts ---- */

static ectest_result_t *R(void)
{
    return &T.res[T.cur];
}

static ect_sb_t EV(void)
{
    return sb_of(R()->evidence, sizeof R()->evidence);
}

static ect_sb_t FIG(void)
{
    return sb_of(R()->figures, sizeof R()->figures);
}

static void start_case(unsigned c, uint64_t t);

/* Reset the protocol's arms: only the event log stays on. */
static void arms_off(void)
{
    proto_test_t t;
    (void)memset(&t, 0, sizeof t);
    t.observe = true;
    proto_test_set(&t);
}

static void next_case(uint64_t t)
{
    unsigned c = T.cur + 1u;
    while (c < C_COUNT && (T.cfg.cases & ((uint32_t)1u << c)) == 0u) {
        c++;
    }
    atomic_store_explicit(&s_finished, c, memory_order_release);
    if (c >= C_COUNT) {
        T.cur = C_COUNT;
        T.finished_all = true;
        proto_test_t off;
        (void)memset(&off, 0, sizeof off);
        proto_test_set(&off);
        set_prompt(NULL);
        atomic_store_explicit(&s_done, true, memory_order_release);
        return;
    }
    start_case(c, t);
}

static void verdict(ectest_verdict_t v, const char *why, uint64_t t)
{
    ectest_result_t *r = R();
    r->verdict = (uint8_t)v;
    r->t_end_us = rel(t);
    (void)txt_copy(r->message, sizeof r->message, why);
    /* the host's part: how long the INS itself was held up (conduct: in the
     * whole run) */
    uint64_t gap = T.cur == C_CONDUCT ? T.run_max_gap_us : T.S.max_gap_us;
    ect_sb_t fig = FIG();
    sb_s(&fig, "the INS's frames: the longest time between two ");
    sb_fixed(&fig, gap / 10u, 2);
    sb_s(&fig, " ms (nominal 2.56 ms)\n");
    if (v != ECTEST_PASS && gap > STALL_US) {
        ect_sb_t m = sb_of(r->message, sizeof r->message);
        sb_s(&m, " [the host held the INS up ");
        sb_fixed(&m, gap / 10u, 2);
        sb_s(&m, " ms during the case]");
    }
    arms_off();
    next_case(t);
}

static void pass(const char *why, uint64_t t)
{
    verdict(ECTEST_PASS, why, t);
}

static void fail(const char *why, uint64_t t)
{
    verdict(ECTEST_FAIL, why, t);
}

static void error(const char *why, uint64_t t)
{
    verdict(ECTEST_ERROR, why, t);
}

static void phase(int p, uint64_t t)
{
    T.S.phase = p;
    T.S.t_phase = t;
}

static bool waited(const ce_t *e, uint64_t us)
{
    return e->kind == CE_TICK && T.now - T.S.t_phase >= us;
}

static void arm(const proto_test_t *a)
{
    proto_test_t t = *a;
    t.observe = true;
    proto_test_set(&t);
}

/* ---- judging a transfer ---- */

static bool rtr_ok(const xout_t *o)
{
    return o->rtr && o->t_rtr - o->t_som <= ECTEST_T_RESP_US;
}

static bool ans_ok(const xout_t *o, uint16_t want)
{
    return o->eom && o->ans == want && o->t_ans - o->t_eom <= ECTEST_T_RESP_US;
}

/* RTR and ACK within T_RESP, and the transfer complete */
static bool answered(const xout_t *o)
{
    return rtr_ok(o) && ans_ok(o, PIO_EF_ACK) && o->end == (unsigned)PROTO_OUT_ACK;
}

/* one line saying what went wrong with a transfer that was not answered */
static void why_not(ect_sb_t *b, const xout_t *o, uint16_t want)
{
    if (!o->rtr) {
        sb_s(b, "no RTR to the SOM");
    } else if (!rtr_ok(o)) {
        sb_s(b, "RTR after ");
        sb_dus(b, o->t_rtr - o->t_som);
        sb_s(b, " (T_RESP 10240 us)");
    } else if (!o->eom) {
        sb_s(b, "the transfer ended before the words were sent");
    } else if (o->ans == 0u) {
        sb_s(b, "no answer to EOM (want ");
        sb_s(b, ef_name(want));
        sb_s(b, ")");
    } else if (o->ans != want) {
        sb_s(b, ef_name(o->ans));
        sb_s(b, " to EOM, want ");
        sb_s(b, ef_name(want));
    } else {
        sb_s(b, ef_name(o->ans));
        sb_s(b, " after ");
        sb_dus(b, o->t_ans - o->t_eom);
        sb_s(b, " (T_RESP 10240 us)");
    }
}

/* Did the host hold the INS up (frames more than STALL_US apart) at some
 * moment of [t0, t1]? Its receive handler runs on the frame's thread: an
 * answer that came meanwhile was read late, and its time tag says nothing
 * about the EC. */
static bool held_up(uint64_t t0, uint64_t t1)
{
    unsigned n = T.nstall < STALL_RING ? T.nstall : STALL_RING;
    for (unsigned k = 0; k < n; k++) {
        if (T.stall[k].from <= t1 + HELD_MARGIN_US && T.stall[k].to + HELD_MARGIN_US >= t0) {
            return true;
        }
    }
    return false;
}

/* How late, at most, the INS's frames came around time t (the frames
 * released in the 2.56 ms either side of it): as late, at most, may the INS
 * have read a word it tagged t. */
static uint32_t late_near(uint64_t t)
{
    unsigned n = T.ngaps < GAP_RING ? T.ngaps : GAP_RING;
    uint32_t late = 0;
    for (unsigned k = 0; k < n; k++) {
        if (T.gaps[k].t + PROTO_FRAME_US >= t && T.gaps[k].t <= t + (uint64_t)2u * PROTO_FRAME_US &&
            T.gaps[k].late_us > late) {
            late = T.gaps[k].late_us;
        }
    }
    return late;
}

static bool out_held_up(const xout_t *o)
{
    return held_up(o->t_som, o->t_end);
}

/* FAIL, or ERROR when the host held the INS up while the EC's answer was due */
static void fail_or_held(char *msg, bool held, uint64_t t)
{
    if (held) {
        ect_sb_t m = sb_of(msg, ECTEST_MSG_LEN);
        sb_s(&m, NOT_JUDGED);
        error(msg, t);
    } else {
        fail(msg, t);
    }
}

/* fail the case over one transfer: the message and the transfer's lines */
static void fail_out(const char *what, const xout_t *o, uint16_t want, uint64_t t)
{
    char msg[ECTEST_MSG_LEN] = "";
    ect_sb_t m = sb_of(msg, sizeof msg);
    sb_s(&m, what);
    sb_s(&m, ": ");
    why_not(&m, o, want);
    ect_sb_t ev = EV();
    sb_out(&ev, o);
    fail_or_held(msg, out_held_up(o), t);
}

static void fail_in(const char *msg, const xin_t *i, uint64_t t)
{
    ect_sb_t ev = EV();
    sb_in(&ev, i);
    fail(msg, t);
}

/* sort (shell sort: a few thousand compares for a thousand samples) */
static void sort_u32(uint32_t *v, uint32_t n)
{
    static const uint32_t k_gaps[] = {701, 301, 132, 57, 23, 10, 4, 1};
    for (unsigned g = 0; g < sizeof k_gaps / sizeof k_gaps[0]; g++) {
        uint32_t gap = k_gaps[g];
        for (uint32_t i = gap; i < n; i++) {
            uint32_t x = v[i];
            uint32_t j = i;
            while (j >= gap && v[j - gap] > x) {
                v[j] = v[j - gap];
                j -= gap;
            }
            v[j] = x;
        }
    }
}

/* p-th percentile (nearest rank) of a sorted array */
static uint32_t pct(const uint32_t *v, uint32_t n, uint32_t p)
{
    return v[(p * n + 99u) / 100u - 1u];   /* n > 0, p > 0: the rank is 1 .. n */
}

static void sample(const xout_t *o)
{
    if (T.S.first_no == 0u) {
        T.S.first_no = o->no;
    }
    T.S.last_no = o->no;
    uint32_t rtr = (uint32_t)(o->t_rtr - o->t_som), ack = (uint32_t)(o->t_ans - o->t_eom);
    if (o->rtr && T.S.nrtr < MAX_SAMPLES) {
        T.S.rtr_us[T.S.nrtr++] = rtr;
        T.S.max_rtr = rtr > T.S.max_rtr ? rtr : T.S.max_rtr;
    }
    if (o->eom && o->ans != 0u && T.S.nack < MAX_SAMPLES) {
        T.S.ack_us[T.S.nack++] = ack;
        T.S.max_ack = ack > T.S.max_ack ? ack : T.S.max_ack;
    }
}

static void sb_range(ect_sb_t *b)
{
    sb_s(b, "INS transfers #");
    sb_u(b, T.S.first_no);
    sb_s(b, " to #");
    sb_u(b, T.S.last_no);
    sb_s(b, " (numbered as ecsim numbers them when no word was lost)\n");
}

static void sb_stats(ect_sb_t *b, const char *what, uint32_t *v, uint32_t n)
{
    sort_u32(v, n);
    sb_s(b, what);
    sb_s(b, ": n ");
    sb_u(b, n);
    if (n > 0u) {
        sb_s(b, ", min ");
        sb_u(b, v[0]);
        sb_s(b, " us, p50 ");
        sb_u(b, pct(v, n, 50));
        sb_s(b, " us, p99 ");
        sb_u(b, pct(v, n, 99));
        sb_s(b, " us, max ");
        sb_u(b, v[n - 1u]);
        sb_s(b, " us");
    }
    sb_s(b, "\n");
}

/* A bad transfer among many: counted, the first few shown in full. */
static void note_bad(const xout_t *o)
{
    T.S.bad++;
    T.S.bad_held += out_held_up(o) ? 1u : 0u;
    if (T.S.bad <= MAX_EVIDENCE_ITEMS) {
        ect_sb_t ev = EV();
        sb_s(&ev, "- ");
        why_not(&ev, o, PIO_EF_ACK);
        sb_s(&ev, ":\n");
        sb_out(&ev, o);
    }
}

/* ---- the EC's duties over the whole run (conduct) ---- */

static const char *const k_duty[D_KINDS] = {
    [D_NO_RTR] = "EC Response Timeout: no RTR to the INS's SOM or SOTM (4.2)",
    [D_LATE_RTR] = "RTR to the INS's SOM or SOTM later than T_RESP (4, 4.2)",
    [D_NO_ANS] = "EC Response Timeout: no ACK or NAK to the INS's EOM (4.2)",
    [D_LATE_ANS] = "ACK or NAK to the INS's EOM later than T_RESP (4, 4.2)",
    [D_NAK_VALID] = "NAK to a valid message: the INS retransmitted it (4.2, 4.3)",
    [D_ATTN1] = "ATTN1 to the INS's transfer: the message not accepted (2, 4.2)",
    [D_IN_TIMEOUT] = "the INS's ATTN1: the EC's transfer stopped after RTR, T_RESP ran out (4.1)",
};

/* the 4.3 faults call for NAK; no fault and an out-of-range field for ACK */
static bool fault_wants_nak(uint8_t f)
{
    return f != (unsigned)PROTO_TF_NONE && f != (unsigned)PROTO_TF_RANGE;
}

/* The duty the answers to an INS output attempt show broken, D_KINDS when
 * none: an answer a test arm withheld, or the NAK a fault calls for, is
 * not the EC's failing. */
static unsigned duty_of_answers(const xout_t *o)
{
    unsigned d = D_KINDS;
    if (!o->rtr) {
        d = D_NO_RTR;
    } else if (o->t_rtr - o->t_som > ECTEST_T_RESP_US) {
        d = D_LATE_RTR;
    } else if (o->eom && !o->ans_withheld) {
        if (o->ans == 0u) {
            d = D_NO_ANS;
        } else if (o->t_ans - o->t_eom > ECTEST_T_RESP_US) {
            d = D_LATE_ANS;
        } else if (o->ans == PIO_EF_NAK && !fault_wants_nak(o->fault)) {
            d = D_NAK_VALID;
        } else { /* otherwise every answer came, in time */ }
    } else { /* the words were never sent, or the answer was withheld: nothing owed */ }
    return d;
}

/* The duty an INS output attempt shows broken, D_KINDS when none. An
 * attempt the EC's SOTM, ATTN2 or ATTN4 (its rights) or a dropped link
 * aborted is not judged. */
static unsigned duty_of_out(const xout_t *o)
{
    unsigned d = D_KINDS;
    if (o->ans == PIO_EF_ATTN1) {
        d = D_ATTN1;
    } else if (o->end != (unsigned)PROTO_OUT_ABORTED) {
        d = duty_of_answers(o);
    } else { /* aborted: not judged */ }
    return d;
}

/* one failure of a duty: counted, the first few shown with their transfer */
static void duty_note(unsigned d, bool held, const xout_t *o, const xin_t *i)
{
    duty_t *D = &T.duty;
    if (held) {
        D->held++;          /* the host's hold-up decides it: not judged */
        return;
    }
    D->bad++;
    D->k[d]++;
    if (D->bad == 1u) {
        ect_sb_t m = sb_of(D->first, sizeof D->first);
        sb_s(&m, k_duty[d]);
        sb_s(&m, o != NULL ? ", INS transfer #" : ", EC transfer #");
        sb_u(&m, o != NULL ? o->no : i->no);
        sb_s(&m, " at ");
        sb_tt(&m, o != NULL ? o->t_som : i->t_start);
    }
    if (D->bad <= MAX_EVIDENCE_ITEMS) {
        ect_sb_t ev = sb_of(D->ev, sizeof D->ev);
        sb_s(&ev, "- ");
        sb_s(&ev, k_duty[d]);
        sb_s(&ev, ":\n");
        if (o != NULL) {
            sb_out(&ev, o);
        } else {
            sb_in(&ev, i);
        }
    }
}

/* every INS output attempt, whichever case runs (or none) */
static void duty_out(const xout_t *o)
{
    if (o->end == (unsigned)PROTO_OUT_ABORTED && o->ans != PIO_EF_ATTN1) {
        return;
    }
    T.duty.judged++;
    bool provoked = o->ans_withheld || (o->ans == PIO_EF_NAK && fault_wants_nak(o->fault));
    T.duty.provoked += provoked ? 1u : 0u;
    unsigned d = duty_of_out(o);
    if (d != D_KINDS) {
        duty_note(d, out_held_up(o), o, NULL);
    }
}

/* every input transfer of the EC the INS opened with its RTR */
static void duty_in(const xin_t *i)
{
    if (i->end == XIN_NO_RTR || i->end == XIN_REFUSED) {
        return;
    }
    T.duty.judged++;
    bool provoked = i->end == XIN_WITHHELD || i->end == XIN_ATTN1 || i->end == XIN_TEST_NAK ||
                    (i->end == XIN_TIMEOUT && i->eom_withheld);
    T.duty.provoked += provoked ? 1u : 0u;
    T.duty.test_naks += i->end == XIN_TEST_NAK ? 1u : 0u;
    if (i->end == XIN_TIMEOUT && !provoked) {
        duty_note(D_IN_TIMEOUT, held_up(i->t_rtr, i->t_end), NULL, i);
    }
}

/* ---- what an event is ---- */

/* the EC's transfer opened by ef ended */
static bool in_ended(const ce_t *e, uint16_t ef)
{
    return e->kind == CE_IN && e->i->ef == ef;
}

static bool in_ended_as(const ce_t *e, uint16_t ef, uint8_t end)
{
    return in_ended(e, ef) && e->i->end == end;
}

/* a SOTM of the EC's that the INS took (answered with RTR) */
static bool sotm_taken(const ce_t *e)
{
    return in_ended(e, PIO_EF_SOTM) && e->i->end != XIN_NO_RTR;
}

static bool enabled_now(const ce_t *e)
{
    return e->kind == CE_LINK && e->word == (unsigned)PROTO_ENABLED;
}

/* an INS output attempt ended, of this type (0: any), this attempt (-1: any) */
static bool out_ended(const ce_t *e, uint8_t type, int attempt)
{
    return e->kind == CE_OUT && (type == 0u || e->o->type == type) &&
           (attempt < 0 || (int)e->o->attempt == attempt);
}

/* The common first phase: the link ENABLED with `need` selected. Returns
 * true when it is (the case then arms and goes on). */
static bool ready(const ce_t *e, uint16_t need)
{
    /* only at a tick: the events of this frame are taken, so what the case
     * arms next applies to what comes after; and with no transfer of the EC
     * open and its selection settled (an EC may act on its ACK) */
    if (e->kind == CE_TICK && T.link == PROTO_ENABLED && (T.sel & need) == need &&
        T.i.st == XI_NONE && T.now - T.sel_t >= SETTLE_US) {
        return true;
    }
    uint64_t wait = T.ever_enabled ? PRECOND_WAIT_US : (uint64_t)T.cfg.ec_wait_s * US_PER_S;
    if (waited(e, wait)) {
        char msg[ECTEST_MSG_LEN] = "";
        ect_sb_t m = sb_of(msg, sizeof msg);
        sb_s(&m, T.ever_enabled ? "precondition: the link is not back ENABLED with selection "
                                : "precondition: the EC never enabled the link with selection ");
        sb_hex(&m, need);
        sb_s(&m, " within ");
        sb_u(&m, wait / US_PER_S);
        sb_s(&m, " s (state ");
        sb_s(&m, proto_link_name(T.link));
        sb_s(&m, ", selection ");
        sb_hex(&m, T.sel);
        sb_s(&m, ")");
        error(msg, e->t);       /* the case never began: nothing of its clause judged */
    }
    return false;
}

/* ---- the cases ---- */

/* Enabling, steps 2 and 3 and the end: each INS transfer of the sequence
 * as it ends (a restart or a lost link by the EC aborts the one open, and
 * is judged with it), then ENABLED. */
static void enable_steps(const ce_t *e)
{
    scratch_t *S = &T.S;
    ect_sb_t fig = FIG();
    if (e->kind == CE_OUT) {   /* (ENABLED comes before any other output) */
        sb_out(&fig, e->o);
        if (!answered(e->o)) {
            fail_out(S->phase == 2 ? "the INS's test message (step 2)"
                                   : "the time and status message (step 3)",
                     e->o, PIO_EF_ACK, e->t);
            return;
        }
        phase(S->phase + 1, e->t);
    } else if (enabled_now(e)) {
        sb_s(&fig, "enabled ");
        sb_fixed(&fig, (e->t - S->t_mark) / 10u, 2);
        sb_s(&fig, " ms after the EC's SOTM\n");
        pass("enabled; every answer within T_RESP", e->t);
    } else if (waited(e, STEP_WAIT_US)) {
        fail("enabling did not complete within 3 s of the step before", e->t);
    } else { /* otherwise nothing to do */ }
}

static void c_enable(const ce_t *e)
{
    scratch_t *S = &T.S;
    if (S->phase >= 2) {
        enable_steps(e);
        return;
    }
    /* step 1: the EC's SOTM + test message */
    if (sotm_taken(e)) {
        S->t_mark = e->i->t_start;
        ect_sb_t fig = FIG();
        sb_in(&fig, e->i);
        if (e->i->end != XIN_ACK) {
            fail_in("the INS did not accept the EC's test message (step 1)", e->i, e->t);
            return;
        }
        phase(2, e->t);
    } else if (waited(e, (uint64_t)T.cfg.ec_wait_s * US_PER_S)) {
        fail("no SOTM + test message from the EC within --ec-wait (step 1)", e->t);
    } else { /* otherwise nothing to do */ }
}

enum { SEEN_ATT = 1u, SEEN_NAV = 2u, SEEN_BOTH = 4u, SEEN_OFF = 8u, SEEN_AGAIN = 16u };

static void select_log(const char *what, uint16_t id, uint64_t t)
{
    ect_sb_t fig = FIG();
    sb_s(&fig, "  ");
    sb_tt(&fig, t);
    sb_s(&fig, "  ");
    sb_s(&fig, what);
    if (id != 0xFFFFu) {
        sb_s(&fig, " ");
        sb_hex(&fig, id);
    }
    sb_s(&fig, "\n");
}

static void select_off(uint64_t t)
{
    T.S.seen |= SEEN_OFF;
    T.S.off_state = 1;
    T.S.t_mark = t;
    T.S.pend_types = 0;
}

static void select_in(const ce_t *e)
{
    scratch_t *S = &T.S;
    if (e->i->ef == PIO_EF_SOTM && S->off_state == 1u) {
        S->off_state = 2;
        S->t_mark = e->t;
        select_log("SOTM: enabling again", 0xFFFFu, e->i->t_start);
    }
    if (e->i->ef != PIO_EF_SOM) {
        return;
    }
    if (e->i->end != XIN_ACK) {
        fail_in("the INS did not accept the EC's select data (3.5, 4.3)", e->i, e->t);
        return;
    }
    select_log("select data", e->i->id, e->i->t_end);
    if (e->i->id == 0u) {
        select_off(e->t);
        return;
    }
    S->pend_sel = e->i->id;
    S->pend_types = e->i->id & MSG_SEL_VALID_MASK;
    S->pend_t = e->i->t_end;
}

static void select_rx(const ce_t *e)
{
    if (e->word == PIO_EF_ATTN4) {      /* (nothing is withheld in this case) */
        select_off(e->t);
        select_log("ATTN4", 0xFFFFu, e->t);
    } else if (T.link == PROTO_DISABLED && e->word != PIO_EF_SOTM && e->word != PIO_EF_ATTN2) {
        char msg[ECTEST_MSG_LEN] = "";
        ect_sb_t m = sb_of(msg, sizeof msg);
        sb_s(&m, "the EC sent ");
        sb_s(&m, ef_name(e->word));
        sb_s(&m, " while communications were disabled (4.6)");
        fail(msg, e->t);
    } else { /* otherwise nothing to do */ }
}

/* the first message of each type a selection asked for */
static void select_out(const ce_t *e)
{
    scratch_t *S = &T.S;
    uint8_t bit = e->o->type == MSG_TYPE_ATTITUDE ? MSG_SEL_ATTITUDE
                  : e->o->type == MSG_TYPE_NAV    ? MSG_SEL_NAV
                                                  : 0u;
    if (bit == 0u || (S->pend_types & bit) == 0u || e->o->t_som < S->pend_t) {
        return;
    }
    if (!answered(e->o)) {
        fail_out("the first message the selection asked for was not accepted", e->o,
                 PIO_EF_ACK, e->t);
        return;
    }
    /* docs/ec-acceptance.md promises the first message accepted within
     * 0.5 s of the selection's ACK (1.5 s for navigation, once a second) */
    uint64_t dt = e->o->t_end - S->pend_t;
    uint64_t lim = bit == MSG_SEL_NAV ? (uint64_t)1500000u : (uint64_t)500000u;
    ect_sb_t fig = FIG();
    sb_s(&fig, "  the first ");
    sb_s(&fig, type_name(e->o->type));
    sb_s(&fig, " message accepted ");
    sb_fixed(&fig, dt / 10u, 2);
    sb_s(&fig, " ms after the selection's ACK\n");
    if (dt > lim) {
        char msg[ECTEST_MSG_LEN] = "the first ";
        ect_sb_t m = sb_of(msg, sizeof msg);
        sb_s(&m, type_name(e->o->type));
        sb_s(&m, " message was accepted ");
        sb_fixed(&m, dt / 10u, 2);
        sb_s(&m, " ms after the selection was (within ");
        sb_u(&m, lim / 1000u);
        sb_s(&m, " ms promised)");
        fail_or_held(msg, held_up(S->pend_t, e->o->t_end), e->t);
        return;
    }
    S->pend_types &= ~(uint32_t)bit;
    if (S->pend_types != 0u) {
        return;
    }
    S->seen |= S->pend_sel == MSG_SEL_ATTITUDE ? SEEN_ATT
               : S->pend_sel == MSG_SEL_NAV    ? SEEN_NAV
                                               : SEEN_BOTH;
    if (S->off_state == 3u) {
        S->off_state = 0;
        S->seen |= SEEN_AGAIN;
    }
    select_log("took effect: its first messages accepted, selection", S->pend_sel, e->o->t_end);
    if (S->seen == (SEEN_ATT | SEEN_NAV | SEEN_BOTH | SEEN_OFF | SEEN_AGAIN)) {
        pass("attitude only, navigation only, both, disabled and enabled again: each took effect",
             e->t);
    }
}

static void select_missing(uint64_t t)
{
    static const struct {
        uint32_t bit;
        const char *text;
    } k_what[] = {
        {SEEN_ATT, " attitude only (0x0001);"}, {SEEN_NAV, " navigation only (0x0002);"},
        {SEEN_BOTH, " both (0x0003);"}, {SEEN_OFF, " select 0x0000 or ATTN4;"},
        {SEEN_AGAIN, " enabling again and selecting after disabling;"},
    };
    char msg[ECTEST_MSG_LEN] = "";
    ect_sb_t m = sb_of(msg, sizeof msg);
    sb_s(&m, "not seen within 30 s:");
    for (unsigned k = 0; k < sizeof k_what / sizeof k_what[0]; k++) {
        sb_s(&m, (T.S.seen & k_what[k].bit) ? "" : k_what[k].text);
    }
    fail(msg, t);
}

static void select_tick(const ce_t *e)
{
    /* (a selection the INS does not follow is the INS's failing, and the
     * window catches it) */
    scratch_t *S = &T.S;
    if (S->off_state == 1u && T.now - S->t_mark > RESTART_WAIT_US) {
        fail("the EC did not enable again within 10 s after disabling", e->t);
    } else if ((S->off_state == 2u || S->off_state == 3u) && T.now - S->t_mark > STEP_WAIT_US) {
        fail(S->off_state == 2u ? "enabling after disabling did not complete within 3 s"
                               : "no selection took effect within 3 s of enabling again",
             e->t);
    } else if (T.now - S->t_begin > SELECT_WINDOW_US) {
        select_missing(e->t);
    } else { /* otherwise nothing to do */ }
}

static void c_select(const ce_t *e)
{
    scratch_t *S = &T.S;
    if (S->phase == 0) {
        set_prompt("select: make the EC select attitude only, navigation only, both, then "
                   "disable (select 0 or ATTN4) and enable again");
        phase(1, e->t);
    }
    switch (e->kind) {
    case CE_IN: select_in(e); break;
    case CE_RX: select_rx(e); break;
    case CE_LINK:
        if (e->word == (unsigned)PROTO_ENABLED && S->off_state == 2u) {
            S->off_state = 3;
            S->t_mark = e->t;
            select_log("ENABLED", 0xFFFFu, e->t);
        }
        break;
    case CE_OUT: select_out(e); break;
    case CE_TICK: select_tick(e); break;
    default: break;
    }
}

static void c_rtr_ack(const ce_t *e)
{
    scratch_t *S = &T.S;
    if (S->phase == 0) {
        if (!ready(e, MSG_SEL_ATTITUDE)) {
            return;
        }
        phase(1, e->t);
        S->t_mark = e->t;
    }
    if (e->kind == CE_OUT && e->o->t_som >= S->t_mark &&
        (e->o->type == MSG_TYPE_ATTITUDE || e->o->type == MSG_TYPE_NAV)) {
        S->n++;
        sample(e->o);
        if (!answered(e->o)) {
            note_bad(e->o);
        }
    }
    bool full = S->n >= RTR_ACK_TRANSFERS;
    if (!full && !waited(e, RTR_ACK_WINDOW_US)) {
        return;
    }
    ect_sb_t fig = FIG();
    sb_s(&fig, "transfers ");
    sb_u(&fig, S->n);
    sb_s(&fig, ", not answered within T_RESP ");
    sb_u(&fig, S->bad);
    sb_s(&fig, "\n");
    sb_range(&fig);
    sb_stats(&fig, "RTR after SOM", S->rtr_us, S->nrtr);
    sb_stats(&fig, "ACK after EOM", S->ack_us, S->nack);
    char msg[ECTEST_MSG_LEN] = "";
    ect_sb_t m = sb_of(msg, sizeof msg);
    if (!full) {
        sb_s(&m, "only ");
        sb_u(&m, S->n);
        sb_s(&m, " INS transfers in 30 s (selection ");
        sb_hex(&m, T.sel);
        sb_s(&m, ")");
        fail(msg, e->t);
        return;
    }
    sb_u(&m, S->bad);
    sb_s(&m, " of ");
    sb_u(&m, S->n);
    sb_s(&m, " transfers not answered with RTR and ACK within T_RESP; RTR max ");
    sb_u(&m, S->max_rtr);
    sb_s(&m, " us, ACK max ");
    sb_u(&m, S->max_ack);
    sb_s(&m, " us");
    if (S->bad == 0u) {
        pass(msg, e->t);
    } else {
        fail_or_held(msg, S->bad == S->bad_held, e->t);
    }
}

/* A probe's failure: counted (or, when the host held the INS up while the
 * answer was due, left open), the first one's line kept for the verdict,
 * the first few shown in full. */
static void probe_bad(const char *what, const xout_t *o, uint16_t want)
{
    scratch_t *S = &T.S;
    if (out_held_up(o)) {
        S->bad_held++;
    } else {
        S->bad++;
    }
    char line[ECTEST_MSG_LEN] = "";
    ect_sb_t m = sb_of(line, sizeof line);
    sb_s(&m, what);
    sb_s(&m, ": ");
    why_not(&m, o, want);
    if (S->bad + S->bad_held == 1u) {
        (void)txt_copy(S->first, sizeof S->first, line);
    }
    if (S->bad + S->bad_held <= MAX_EVIDENCE_ITEMS) {
        ect_sb_t ev = EV();
        sb_s(&ev, "- probe ");
        sb_u(&ev, S->rep + 1u);
        sb_s(&ev, ": ");
        sb_s(&ev, line);
        sb_s(&ev, out_held_up(o) ? " (the host held the INS up: not judged)\n" : "\n");
        sb_out(&ev, o);
    }
}

/* the fault on the next message of this type (the time and status
 * message: one more, asked for now, as RESET GYRO does) */
static void arm_fault(uint8_t f, uint8_t type)
{
    proto_test_t a;
    (void)memset(&a, 0, sizeof a);
    a.fault = f;
    a.fault_type = type;
    arm(&a);
    if (type == (unsigned)MSG_TYPE_TIME_STATUS) {
        proto_request_time_status();
    }
}

/* nak_header ... range_field, and the first half of resend: one probe, an
 * attitude transfer carrying fault f; want NAK (then the retransmission
 * ACKed) or ACK. Returns true when the probe is over, its failure counted
 * (probe_bad); a probe that could not be made ends the case as an ERROR.
 * Each probe after the first waits a few frames more than the one before
 * (0 to 21), so that the probes fall on different messages and at
 * different times after the EC's last answer. */
static bool faulted(const ce_t *e, uint8_t f, uint8_t type, uint16_t want)
{
    scratch_t *S = &T.S;
    if (S->phase == 0) {
        if (!ready(e, MSG_SEL_ATTITUDE) ||
            T.now - S->t_phase < (uint64_t)((S->rep * 3u) % 22u) * PROTO_FRAME_US) {
            return false;
        }
        arm_fault(f, type);
        phase(1, e->t);
        return false;
    }
    if (S->phase == 1) {
        if (out_ended(e, type, 0) && e->o->fault_armed == f) {
            if (e->o->fault != f) {
                /* a bad check byte: no word of this one let the frame be lost alone */
                if (++S->tries >= 8u) {
                    error("no message let the INS corrupt that frame alone", e->t);
                    return false;
                }
                arm_fault(f, type);
                return false;
            }
            S->keep = *e->o;
            ect_sb_t fig = FIG();
            if (S->rep == 0u) {
                sb_out(&fig, e->o);
            }
            char what[ECTEST_MSG_LEN] = "the ";
            ect_sb_t w = sb_of(what, sizeof what);
            sb_s(&w, type_name(type));
            sb_s(&w, " message carrying ");
            sb_s(&w, fault_name(f));
            if (!rtr_ok(e->o) || !ans_ok(e->o, want)) {
                probe_bad(what, e->o, want);
                return true;
            }
            if (want == PIO_EF_ACK) {
                return true;
            }
            phase(2, e->t);
        } else if (waited(e, 2u * US_PER_S)) {
            error("the INS sent no message with the fault within 2 s", e->t);
        } else { /* otherwise nothing to do */ }
        return false;
    }
    if (S->phase == 2) {
        if (out_ended(e, type, 1) && e->o->t_som >= S->keep.t_som) {
            ect_sb_t fig = FIG();
            if (S->rep == 0u) {
                sb_out(&fig, e->o);
            }
            if (!answered(e->o)) {
                probe_bad("the INS's retransmission after the NAK", e->o, PIO_EF_ACK);
            }
            return true;
        }
        if (waited(e, US_PER_S)) {
            error("the INS did not retransmit within 1 s of the NAK", e->t);
        }
    }
    return false;
}

/* the verdict of K probes: each failure the EC's, or left open by the host */
static void probes_verdict(unsigned k, const char *good, uint64_t t)
{
    scratch_t *S = &T.S;
    char msg[ECTEST_MSG_LEN] = "";
    ect_sb_t m = sb_of(msg, sizeof msg);
    sb_u(&m, k - S->bad - S->bad_held);
    sb_s(&m, "/");
    sb_u(&m, k);
    sb_s(&m, " probes passed");
    ect_sb_t fig = FIG();
    sb_s(&fig, "probes: ");
    sb_s(&fig, msg);
    sb_s(&fig, " (failed ");
    sb_u(&fig, S->bad);
    sb_s(&fig, ", not judged ");
    sb_u(&fig, S->bad_held);
    sb_s(&fig, ")\n");
    if (S->bad + S->bad_held == 0u) {
        sb_s(&m, ": ");
        sb_s(&m, good);
        pass(msg, t);
        return;
    }
    sb_s(&m, "; the first failure: ");
    sb_s(&m, S->first);
    fail_or_held(msg, S->bad == 0u, t);
}

static unsigned repeats(void)
{
    return T.cfg.repeat != 0u ? T.cfg.repeat : ECTEST_REPEAT_DEFAULT;
}

/* The probes of each 4.3 case (docs/ec-acceptance.md), each made on every
 * message type the case covers, --ec-repeat times. */
#define MAX_KINDS 5u
static const struct {
    uint8_t kinds[MAX_KINDS];
    uint8_t nkinds, ntypes;     /* ntypes 2: attitude, then time and status */
} k_probes[C_COUNT] = {
    [C_NAK_HEADER] = {{PROTO_TF_TYPE_0, PROTO_TF_TYPE_5, PROTO_TF_TYPE_6, PROTO_TF_BAD_TYPE,
                       PROTO_TF_OTHER_TYPE}, 5, 2},
    [C_NAK_COUNT] = {{PROTO_TF_BAD_COUNT, PROTO_TF_COUNT_LESS, 0, 0, 0}, 2, 2},
    [C_NAK_FIRST] = {{PROTO_TF_FIRST_HI, PROTO_TF_BAD_FIRST, 0, 0, 0}, 2, 2},
    [C_NAK_LAST] = {{PROTO_TF_LAST_HI, PROTO_TF_BAD_LAST, 0, 0, 0}, 2, 2},
    [C_NAK_CHECK] = {{PROTO_TF_CHECK_FIRST, PROTO_TF_BAD_CHECK, PROTO_TF_CHECK_LAST, 0, 0}, 3, 2},
    [C_RANGE] = {{PROTO_TF_RANGE, 0, 0, 0, 0}, 1, 1},   /* (ROLL is the attitude message's) */
};

static void c_fault(const ce_t *e)
{
    static const uint8_t k_type[2] = {MSG_TYPE_ATTITUDE, MSG_TYPE_TIME_STATUS};
    unsigned nk = k_probes[T.cur].nkinds, nt = k_probes[T.cur].ntypes;
    /* probe r: its kind, then its message type, then the repeat */
    uint8_t f = k_probes[T.cur].kinds[T.S.rep % nk];
    uint8_t type = k_type[(T.S.rep / nk) % nt];
    uint16_t want = f == (unsigned)PROTO_TF_RANGE ? PIO_EF_ACK : PIO_EF_NAK;
    uint32_t bad0 = T.S.bad + T.S.bad_held;
    if (!faulted(e, f, type, want)) {
        return;
    }
    if (T.S.bad + T.S.bad_held != bad0) {
        T.S.kbad[(T.S.rep / nk) % nt][T.S.rep % nk]++;
    }
    T.S.rep++;
    if (T.S.rep < repeats() * nk * nt) {
        T.S.tries = 0;
        phase(0, e->t);
        return;
    }
    ect_sb_t fig = FIG();
    sb_s(&fig, "probes: ");
    sb_u(&fig, nk);
    sb_s(&fig, nk == 1u ? " kind" : " kinds");
    sb_s(&fig, nt == 2u ? " on the attitude and the time and status message"
                        : " on the attitude message");
    sb_s(&fig, ", each ");
    sb_u(&fig, repeats());
    sb_s(&fig, " times (--ec-repeat)\n");
    for (unsigned ti = 0; ti < nt; ti++) {
        for (unsigned ki = 0; ki < nk; ki++) {
            sb_s(&fig, "  ");
            sb_s(&fig, type_name(k_type[ti]));
            sb_s(&fig, ", ");
            sb_s(&fig, fault_name(k_probes[T.cur].kinds[ki]));
            sb_s(&fig, ": ");
            sb_u(&fig, repeats() - T.S.kbad[ti][ki]);
            sb_s(&fig, "/");
            sb_u(&fig, repeats());
            sb_s(&fig, "\n");
        }
    }
    probes_verdict(T.S.rep, want == PIO_EF_ACK ? "ACK within T_RESP each time"
                            : "NAK within T_RESP, the retransmission ACKed within T_RESP, "
                              "each time",
                   e->t);
}

static void c_resend(const ce_t *e)
{
    scratch_t *S = &T.S;
    if (S->phase < 10) {
        if (faulted(e, PROTO_TF_BAD_LAST, MSG_TYPE_ATTITUDE, PIO_EF_NAK)) {
            if (S->bad + S->bad_held != 0u) {
                char msg[ECTEST_MSG_LEN] = "";
                (void)txt_copy(msg, sizeof msg, S->first);
                fail_or_held(msg, S->bad == 0u, e->t);
                return;
            }
            proto_test_t a;
            (void)memset(&a, 0, sizeof a);
            a.deaf = PIO_EF_ACK;
            arm(&a);
            phase(10, e->t);
        }
        return;
    }
    if (S->phase == 10) {     /* the INS ignores the EC's ACK: T_RESP runs out */
        if (out_ended(e, 0, 0) && e->o->ans_withheld) {
            S->keep = *e->o;
            ect_sb_t fig = FIG();
            sb_out(&fig, e->o);
            phase(11, e->t);
        } else if (waited(e, 2u * US_PER_S)) {
            error("no transfer took the INS's deafness to ACK within 2 s", e->t);
        } else { /* otherwise nothing to do */ }
        return;
    }
    if (out_ended(e, S->keep.type, 1) && e->o->t_som >= S->keep.t_som) {
        ect_sb_t fig = FIG();
        sb_out(&fig, e->o);
        if (!answered(e->o)) {
            fail_out("the INS's retransmission after its T_RESP expired", e->o, PIO_EF_ACK,
                     e->t);
            return;
        }
        pass("both retransmissions (after a NAK, after a T_RESP expiry) answered within T_RESP",
             e->t);
    } else if (waited(e, US_PER_S)) {
        error("the INS did not retransmit within 1 s of its T_RESP expiry", e->t);
    } else { /* otherwise nothing to do */ }
}

/* the link dropped with these arms; phase 1 then waits for the EC to start
 * over (a SOTM the INS takes) */
static void drop_link(const proto_test_t *extra, uint64_t t)
{
    proto_test_t a;
    if (extra != NULL) {
        a = *extra;
    } else {
        (void)memset(&a, 0, sizeof a);
    }
    a.mute = true;
    arm(&a);
    T.i.st = XI_NONE;       /* the INS forgot a transfer of the EC's that was open */
    T.S.t_mark = t;
    set_prompt("the INS has dropped the link: waiting for the EC to notice and enable again");
    phase(1, t);
}

static void c_nak_test(const ce_t *e)
{
    scratch_t *S = &T.S;
    switch (S->phase) {
    case 0: {
        if (!ready(e, MSG_SEL_ATTITUDE)) {
            return;
        }
        proto_test_t a;
        (void)memset(&a, 0, sizeof a);
        a.fault = PROTO_TF_BAD_TEST;
        drop_link(&a, e->t);
        return;
    }
    case 1:
        if (sotm_taken(e)) {
            if (e->i->end != XIN_ACK) {
                fail_in("the INS did not accept the EC's test message", e->i, e->t);
                return;
            }
            phase(2, e->t);
        } else if (waited(e, RESTART_WAIT_US)) {
            fail("the EC did not start enabling over within 10 s of the link dropping", e->t);
        } else { /* otherwise nothing to do */ }
        return;
    case 2:
        if (out_ended(e, MSG_TYPE_TEST, -1)) {
            ect_sb_t fig = FIG();
            sb_out(&fig, e->o);
            if (e->o->fault != (unsigned)PROTO_TF_BAD_TEST) {
                error("the INS's test message did not carry the fault", e->t);
            } else if (!rtr_ok(e->o) || !ans_ok(e->o, PIO_EF_NAK)) {
                fail_out("the INS's test message with word 6 = 0xFF01", e->o, PIO_EF_NAK, e->t);
            } else {
                phase(3, e->t);
            }
        } else if (waited(e, STEP_WAIT_US)) {
            error("the INS's test message did not follow within 3 s", e->t);
        } else { /* otherwise nothing to do */ }
        return;
    case 3:
        if (in_ended(e, PIO_EF_SOTM)) {
            ect_sb_t fig = FIG();
            sb_in(&fig, e->i);
            phase(4, e->t);
        } else if (waited(e, RESTART_WAIT_US)) {
            fail("the EC did not start enabling over within 10 s of its NAK", e->t);
        } else { /* otherwise nothing to do */ }
        return;
    case 4:
        if (enabled_now(e)) {
            pass("NAK within T_RESP; the EC started over and the link is ENABLED", e->t);
        } else if (waited(e, STEP_WAIT_US)) {
            fail("enabling after the NAK did not complete within 3 s", e->t);
        } else { /* otherwise nothing to do */ }
        return;
    default:
        return;
    }
}

static void c_link_drop(const ce_t *e)
{
    scratch_t *S = &T.S;
    ect_sb_t fig = FIG();
    switch (S->phase) {
    case 0:
        if (ready(e, MSG_SEL_ATTITUDE)) {
            drop_link(NULL, e->t);
        }
        return;
    case 1:
        if (e->kind == CE_RX && e->withheld) {
            S->n++;     /* what the EC said to a silent INS */
        } else if (sotm_taken(e)) {
            sb_s(&fig, "the EC started over ");
            sb_fixed(&fig, (e->i->t_start - S->t_mark) / 1000u, 3);
            sb_s(&fig, " s after the link dropped (");
            sb_u(&fig, S->n);
            sb_s(&fig, " EFs from the EC went unanswered meanwhile)\n");
            sb_in(&fig, e->i);
            if (e->i->end != XIN_ACK) {
                fail_in("the INS did not accept the EC's test message", e->i, e->t);
                return;
            }
            phase(2, e->t);
        } else if (waited(e, RESTART_WAIT_US)) {
            fail("the EC did not start enabling over within 10 s of the link dropping", e->t);
        } else { /* otherwise nothing to do */ }
        return;
    case 2:
        if (enabled_now(e)) {
            phase(3, e->t);
        } else if (waited(e, STEP_WAIT_US)) {
            fail("enabling did not complete within 3 s of the EC's SOTM", e->t);
        } else { /* otherwise nothing to do */ }
        return;
    case 3:
        if (in_ended_as(e, PIO_EF_SOM, XIN_ACK) && e->i->id != 0u) {
            sb_in(&fig, e->i);
            pass("the EC started over, enabled the link and selected again", e->t);
        } else if (waited(e, STEP_WAIT_US)) {
            fail("no selection within 3 s of enabling again", e->t);
        } else { /* otherwise nothing to do */ }
        return;
    default:
        return;
    }
}

/* the EC's next transfer after one the INS did not answer or refused (at
 * t0): not sooner than min_us (T_RESP after no answer, 0 after a NAK or
 * ATTN1), within 5 s, of the kind expected. Returns 1 ok, 0 wait, -1 failed
 * (verdict given). */
static int retry_ok(const ce_t *e, uint16_t want_ef, uint64_t t0, uint64_t min_us,
                    const char *what)
{
    if (e->kind == CE_IN) {
        ect_sb_t fig = FIG();
        sb_in(&fig, e->i);
        char msg[ECTEST_MSG_LEN] = "";
        ect_sb_t m = sb_of(msg, sizeof msg);
        uint64_t dt = e->i->t_start - t0;
        if (e->i->ef != want_ef) {
            sb_s(&m, what);
            sb_s(&m, ": the EC's next transfer began with ");
            sb_s(&m, ef_name(e->i->ef));
            sb_s(&m, ", want ");
            sb_s(&m, ef_name(want_ef));
            fail_in(msg, e->i, e->t);
            return -1;
        }
        if (dt < min_us) {
            sb_s(&m, what);
            sb_s(&m, ": the EC tried again after only ");
            sb_dus(&m, dt);
            sb_s(&m, " (T_RESP 10240 us)");
            /* the INS tags a word when it reads it: held up as it read the
             * first, the interval it measures is that much short */
            uint32_t late = late_near(t0);
            if (dt + late >= min_us) {
                sb_s(&m, "; the INS read the first ");
                sb_dus(&m, late);
                sb_s(&m, " late at most, which could make up the difference:");
                sb_s(&m, NOT_JUDGED);
                ect_sb_t ev = EV();
                sb_in(&ev, e->i);
                error(msg, e->t);
            } else {
                fail_in(msg, e->i, e->t);
            }
            return -1;
        }
        sb_s(&fig, "  the EC tried again ");
        sb_dus(&fig, dt);
        sb_s(&fig, " later\n");
        if (e->i->end != XIN_ACK) {
            fail_in("the INS did not accept the EC's new attempt", e->i, e->t);
            return -1;
        }
        return 1;
    }
    if (e->kind == CE_TICK && T.now - t0 > RETRY_WAIT_US) {
        char msg[ECTEST_MSG_LEN] = "";
        ect_sb_t m = sb_of(msg, sizeof msg);
        sb_s(&m, what);
        sb_s(&m, ": the EC did not try again within 5 s");
        fail(msg, e->t);
        return -1;
    }
    return 0;
}

static void c_ins_silent(const ce_t *e)
{
    scratch_t *S = &T.S;
    ect_sb_t fig = FIG();
    switch (S->phase) {
    case 0:
        if (ready(e, MSG_SEL_ATTITUDE)) {
            proto_test_t a;
            (void)memset(&a, 0, sizeof a);
            a.no_rtr = PIO_EF_SOTM;
            a.no_ack = PIO_EF_SOM;
            drop_link(&a, e->t);
        }
        return;
    case 1:     /* the EC's SOTM, left without RTR */
        if (in_ended_as(e, PIO_EF_SOTM, XIN_NO_RTR)) {
            sb_s(&fig, "no RTR to the EC's SOTM:\n");
            sb_in(&fig, e->i);
            S->t_mark2 = e->i->t_start;
            phase(2, e->t);
        } else if (waited(e, RESTART_WAIT_US)) {    /* (a SOM to the dropped link is no transfer) */
            fail("the EC did not start enabling over within 10 s of the link dropping", e->t);
        } else { /* otherwise nothing to do */ }
        return;
    case 2: {
        int r = retry_ok(e, PIO_EF_SOTM, S->t_mark2, ECTEST_T_RESP_US, "no RTR to its SOTM");
        if (r > 0) {
            phase(3, e->t);
        }
        return;
    }
    case 3:
        if (enabled_now(e)) {
            phase(4, e->t);
        } else if (waited(e, STEP_WAIT_US)) {
            fail("enabling did not complete within 3 s", e->t);
        } else { /* otherwise nothing to do */ }
        return;
    case 4:     /* the EC's select data, its EOM left without ACK */
        if (in_ended_as(e, PIO_EF_SOM, XIN_WITHHELD)) {
            sb_s(&fig, "no ACK to the EC's select data:\n");
            sb_in(&fig, e->i);
            S->t_mark2 = e->i->t_end;
            S->pend_sel = e->i->id;
            phase(5, e->t);
        } else if (waited(e, STEP_WAIT_US)) {
            fail("the EC sent no select data within 3 s of enabling", e->t);
        } else { /* otherwise nothing to do */ }
        return;
    case 5: {
        int r = retry_ok(e, PIO_EF_SOM, S->t_mark2, ECTEST_T_RESP_US, "no ACK to its select data");
        if (r > 0) {
            if (e->i->id != S->pend_sel) {
                fail_in("the retransmitted select data differ from the first", e->i, e->t);
                return;
            }
            pass("each time the EC waited T_RESP, tried again and the transfer completed",
                 e->t);
        }
        return;
    }
    default:
        return;
    }
}

static void c_attn1(const ce_t *e)
{
    scratch_t *S = &T.S;
    ect_sb_t fig = FIG();
    switch (S->phase) {
    case 0:
        if (ready(e, MSG_SEL_ATTITUDE)) {
            proto_test_t a;
            (void)memset(&a, 0, sizeof a);
            a.attn1 = PIO_EF_SOTM;
            drop_link(&a, e->t);
        }
        return;
    case 1:
        if (in_ended_as(e, PIO_EF_SOTM, XIN_ATTN1)) {
            sb_s(&fig, "ATTN1 to the EOM of the EC's test message:\n");
            sb_in(&fig, e->i);
            S->t_mark2 = e->i->t_end;
            phase(2, e->t);
        } else if (in_ended(e, PIO_EF_SOTM)) {
            fail_in("the EC's test message transfer did not reach its EOM", e->i, e->t);
        } else if (waited(e, RESTART_WAIT_US)) {
            fail("the EC did not start enabling over within 10 s of the link dropping", e->t);
        } else { /* otherwise nothing to do */ }
        return;
    case 2:
        if (e->kind == CE_IN) {
            sb_in(&fig, e->i);
            if (e->i->ef != PIO_EF_SOTM) {
                fail_in("after ATTN1 the EC's next transfer was not a SOTM (test message)",
                        e->i, e->t);
                return;
            }
            sb_s(&fig, "  the EC started over ");
            sb_dus(&fig, e->i->t_start - S->t_mark2);
            sb_s(&fig, " after the ATTN1\n");
            phase(3, e->t);
        } else if (waited(e, RETRY_WAIT_US)) {
            fail("the EC did not start over within 5 s of the ATTN1", e->t);
        } else { /* otherwise nothing to do */ }
        return;
    case 3:
        if (enabled_now(e)) {
            pass("after ATTN1 the EC started over with SOTM and the link is ENABLED", e->t);
        } else if (waited(e, STEP_WAIT_US)) {
            fail("enabling after the ATTN1 did not complete within 3 s", e->t);
        } else { /* otherwise nothing to do */ }
        return;
    default:
        return;
    }
}

/* ins_refuses, after each drop: the EC enables again (phases p, p + 1),
 * then its select data meets the INS's refusal (p + 2): true when it has */
static bool refused(const ce_t *e, int p, uint8_t end, bool eom_withheld)
{
    scratch_t *S = &T.S;
    ect_sb_t fig = FIG();
    if (S->phase == p) {
        if (sotm_taken(e)) {
            phase(p + 1, e->t);
        } else if (waited(e, RESTART_WAIT_US)) {
            fail("the EC did not start enabling over within 10 s of the link dropping", e->t);
        } else { /* otherwise nothing to do */ }
    } else if (S->phase == p + 1) {
        if (enabled_now(e)) {
            phase(p + 2, e->t);
        } else if (waited(e, STEP_WAIT_US)) {
            fail("enabling did not complete within 3 s", e->t);
        } else { /* otherwise nothing to do */ }
    } else if (in_ended(e, PIO_EF_SOM)) {
        sb_in(&fig, e->i);
        /* the EOM ignored: the INS's ATTN1 ends it, or the EC's own T_RESP
         * first, and it starts over (not sooner than T_RESP after its EOM) */
        bool restarted = eom_withheld && e->i->end == XIN_ABANDONED && e->i->eom_withheld;
        if ((e->i->end != end || e->i->eom_withheld != eom_withheld) && !restarted) {
            error("the INS's refusal did not take the EC's select data", e->t);
            return false;
        }
        S->n = restarted ? (uint32_t)ECTEST_T_RESP_US : (uint32_t)0u;
        S->t_mark2 = restarted ? e->i->t_eom : e->i->t_end;
        S->pend_sel = e->i->id;
        S->pend_types = eom_withheld ? (uint32_t)0u : (uint32_t)1u; /* the INS read the words */
        return true;
    } else if (waited(e, STEP_WAIT_US)) {
        fail("the EC sent no select data within 3 s of enabling", e->t);
    } else { /* otherwise nothing to do */ }
    return false;
}

/* ins_refuses: the EC's select data again after the refusal; true when it
 * came, the same, and the INS took it */
static bool sent_again(const ce_t *e, const char *what)
{
    int r = retry_ok(e, PIO_EF_SOM, T.S.t_mark2, T.S.n, what);
    if (r > 0 && T.S.pend_types != 0u && e->i->id != T.S.pend_sel) {
        fail_in("the select data sent again differ from the first", e->i, e->t);
        return false;
    }
    return r > 0;
}

static void c_ins_refuses(const ce_t *e)
{
    scratch_t *S = &T.S;
    proto_test_t a;
    (void)memset(&a, 0, sizeof a);
    if (S->phase == 0) {
        if (ready(e, MSG_SEL_ATTITUDE)) {
            a.in_fault = PROTO_TI_NAK;
            drop_link(&a, e->t);
        }
    } else if (S->phase <= 3) {
        if (refused(e, 1, XIN_TEST_NAK, false)) {
            phase(4, e->t);
        }
    } else if (S->phase == 4) {
        if (sent_again(e, "after the INS's NAK of its select data")) {
            a.in_fault = PROTO_TI_NO_EOM;
            drop_link(&a, e->t);
            phase(5, e->t);
        }
    } else if (S->phase <= 7) {
        if (refused(e, 5, XIN_TIMEOUT, true)) {
            phase(8, e->t);
        }
    } else if (sent_again(e, "after the INS's ATTN1 or its own T_RESP (the INS ignored the "
                             "EOM of its select data)")) {
        pass("after the INS's NAK, and after its silence to the EOM, the EC sent its select data "
             "again, and the INS took it",
             e->t);
    } else { /* otherwise nothing to do */ }
}

static void periods_tick(const ce_t *e)
{
    scratch_t *S = &T.S;
    uint64_t len = (uint64_t)T.cfg.period_s * US_PER_S;
    if (T.now - S->t_mark < len) {
        return;
    }
    uint32_t want_att = (uint32_t)(len / 61440u);
    uint32_t want_nav = (uint32_t)(len / 983040u);
    ect_sb_t fig = FIG();
    sb_s(&fig, "over ");
    sb_fixed(&fig, (T.now - S->t_mark) / 1000u, 3);     /* as measured, not as asked */
    sb_s(&fig, " s (--ec-period ");
    sb_u(&fig, T.cfg.period_s);
    sb_s(&fig, "): attitude messages ");
    sb_u(&fig, S->count_att);
    sb_s(&fig, " (expected ");
    sb_u(&fig, want_att);
    sb_s(&fig, "), navigation messages ");
    sb_u(&fig, S->count_nav);
    sb_s(&fig, " (expected ");
    sb_u(&fig, want_nav);
    sb_s(&fig, "), not answered within T_RESP ");
    sb_u(&fig, S->bad);
    sb_s(&fig, "\n");
    sb_range(&fig);
    sb_stats(&fig, "RTR after SOM", S->rtr_us, S->nrtr);
    sb_stats(&fig, "ACK after EOM", S->ack_us, S->nack);
    char msg[ECTEST_MSG_LEN] = "";
    ect_sb_t m = sb_of(msg, sizeof msg);
    sb_u(&m, S->bad);
    sb_s(&m, " of ");
    sb_u(&m, S->n);
    sb_s(&m, " transfers not answered within T_RESP; attitude ");
    sb_u(&m, S->count_att);
    sb_s(&m, ", navigation ");
    sb_u(&m, S->count_nav);
    if (S->bad != 0u) {
        fail_or_held(msg, S->bad == S->bad_held, e->t);
    } else if (S->count_att * 10u < want_att * 9u || S->count_nav * 10u < want_nav * 9u) {
        /* a tenth short: the INS's own shortfall (the link was not up, or
         * its frames were held up and skipped), not the EC's */
        sb_s(&m, ": the INS sent fewer messages than the periods give");
        error(msg, e->t);
    } else {
        pass(msg, e->t);
    }
}

static void c_periods(const ce_t *e)
{
    scratch_t *S = &T.S;
    uint16_t both = MSG_SEL_ATTITUDE | MSG_SEL_NAV;
    if (S->phase == 0) {
        if (!ready(e, both)) {
            return;
        }
        S->t_mark = e->t;
        set_prompt(NULL);
        phase(1, e->t);
    }
    switch (e->kind) {
    case CE_OUT:
        if (e->o->t_som < S->t_mark ||
            (e->o->type != MSG_TYPE_ATTITUDE && e->o->type != MSG_TYPE_NAV)) {
            return;
        }
        S->n++;
        if (e->o->attempt == 0u) {
            if (e->o->type == MSG_TYPE_ATTITUDE) {
                S->count_att++;
            } else {
                S->count_nav++;
            }
        }
        sample(e->o);
        if (!answered(e->o)) {
            note_bad(e->o);
        }
        return;
    case CE_LINK:
        if (e->word != (unsigned)PROTO_ENABLED) {
            char msg[ECTEST_MSG_LEN] = "the link left ENABLED during the case";
            fail_or_held(msg, held_up(e->t - STALL_WINDOW_US, e->t), e->t);
        }
        return;
    case CE_IN:
        if (in_ended_as(e, PIO_EF_SOM, XIN_ACK)) {  /* the case's premise: one selection */
            fail_in("the EC changed its selection during the case", e->i, e->t);
        }
        return;
    case CE_TICK:
        periods_tick(e);
        return;
    default:
        return;
    }
}

static void conduct_now(conduct_t *c)
{
    port_crit_t k = port_crit_enter();
    const proto_counters_t *p = proto_counters();
    const pio_counters_t *io = pio_counters();
    c->link_errors = io->link_errors;
    c->unknown_ef = p->unknown_ef;
    c->protocol_errors = p->protocol_errors;
    c->stray_data = p->stray_data;
    c->excess_words = p->excess_words;
    c->naks_sent = p->naks_sent;
    c->ignored = p->ignored;
    c->attn2 = p->attn2_received;
    c->attn4 = p->attn4_received;
    c->withheld = p->test_withheld;
    c->timeouts = p->timeouts;
    c->retransmissions = p->retransmissions;
    c->attn1_sent = p->attn1_sent;
    port_crit_exit(k);
}

/* conduct's figures: the duties judged and the INS's own counters of what
 * the EC's failures make it do (T_RESP expiries, retransmissions, ATTN1) */
static void conduct_duty_figures(const conduct_t *c)
{
    const duty_t *D = &T.duty;
    ect_sb_t fig = FIG();
    sb_s(&fig, "transfers judged over the whole run (RTR, the answer to EOM, the EC's words "
               "after RTR): ");
    sb_u(&fig, D->judged);
    sb_s(&fig, "; failures of the EC's: ");
    sb_u(&fig, D->bad);
    sb_s(&fig, "; not judged, the host held the INS up: ");
    sb_u(&fig, D->held);
    sb_s(&fig, "; provoked by the cases: ");
    sb_u(&fig, D->provoked);
    sb_s(&fig, "\n");
    for (unsigned k = 0; k < (unsigned)D_KINDS; k++) {
        sb_s(&fig, "  ");
        sb_s(&fig, k_duty[k]);
        sb_s(&fig, ": ");
        sb_u(&fig, D->k[k]);
        sb_s(&fig, "\n");
    }
    sb_s(&fig, "the INS's counters over the run: T_RESP expiries ");
    sb_u(&fig, c->timeouts - T.c0.timeouts);
    sb_s(&fig, ", retransmissions ");
    sb_u(&fig, c->retransmissions - T.c0.retransmissions);
    sb_s(&fig, ", ATTN1 sent ");
    sb_u(&fig, c->attn1_sent - T.c0.attn1_sent);
    sb_s(&fig, "\n");
}

/* the duties' part of conduct's evidence: a line per kind broken, then the
 * first few failures in full */
static void conduct_duty_evidence(void)
{
    const duty_t *D = &T.duty;
    ect_sb_t ev = EV();
    for (unsigned k = 0; k < (unsigned)D_KINDS; k++) {
        if (D->k[k] != 0u) {
            sb_s(&ev, k_duty[k]);
            sb_s(&ev, ": ");
            sb_u(&ev, D->k[k]);
            sb_s(&ev, "\n");
        }
    }
    sb_s(&ev, D->ev);
}

/* The counters of the EC's misconduct since the run started, a line each
 * in the figures (and the evidence when not 0). Returns how many are not 0. */
static uint32_t conduct_counters(const conduct_t *c, uint32_t *excused)
{
    static const char *const k_names[] = {
        "link errors (1.1)", "unknown EFs (2)", "protocol errors (2, 4.7)",
        "stray data words (2)", "words beyond 32 (4.1)", "NAKs the INS sent (4.1, 4.3)",
        "words ignored while disabled (4.6)",
    };
    /* an answer the INS read late because the host held it up is not the
     * EC's misconduct (its transfer is not judged either) */
    uint32_t pe = c->protocol_errors - T.c0.protocol_errors;
    pe -= pe < T.restarts_provoked ? pe : T.restarts_provoked;
    *excused = pe < T.unexpected_held ? pe : T.unexpected_held;
    const uint32_t d[] = {
        c->link_errors - T.c0.link_errors, c->unknown_ef - T.c0.unknown_ef, pe - *excused,
        c->stray_data - T.c0.stray_data, c->excess_words - T.c0.excess_words,
        c->naks_sent - T.c0.naks_sent - T.duty.test_naks, c->ignored - T.c0.ignored,
    };
    ect_sb_t fig = FIG();
    ect_sb_t ev = EV();
    uint32_t bad = 0;
    for (unsigned k = 0; k < sizeof d / sizeof d[0]; k++) {
        sb_s(&fig, k_names[k]);
        sb_s(&fig, ": ");
        sb_u(&fig, d[k]);
        sb_s(&fig, "\n");
        if (d[k] != 0u) {
            bad++;
            sb_s(&ev, k_names[k]);
            sb_s(&ev, ": ");
            sb_u(&ev, d[k]);
            sb_s(&ev, "\n");
        }
    }
    sb_s(&fig, "protocol errors while the host held the INS up (answers it read after its "
               "T_RESP ran out): ");
    sb_u(&fig, T.unexpected_held);
    sb_s(&fig, " of ");
    sb_u(&fig, T.unexpected);
    sb_s(&fig, " seen\nATTN2 received: ");
    sb_u(&fig, c->attn2 - T.c0.attn2);
    sb_s(&fig, ", ATTN4 received: ");
    sb_u(&fig, c->attn4 - T.c0.attn4);
    sb_s(&fig, ", words the test withheld: ");
    sb_u(&fig, c->withheld - T.c0.withheld);
    sb_s(&fig, "\nobserved for ");
    sb_fixed(&fig, (T.now - T.t0) / 1000u, 3);
    sb_s(&fig, " s\n");
    return bad;
}

static void c_conduct(const ce_t *e)
{
    if (e->kind != CE_TICK || T.now - T.t0 < CONDUCT_MIN_US) {
        return;
    }
    conduct_t c;
    conduct_now(&c);
    uint32_t excused = 0;
    uint32_t bad = conduct_counters(&c, &excused);
    conduct_duty_figures(&c);
    conduct_duty_evidence();
    const duty_t *D = &T.duty;
    char msg[ECTEST_MSG_LEN] = "";
    ect_sb_t m = sb_of(msg, sizeof msg);
    if (bad != 0u) {
        sb_s(&m, "the INS counted words of the EC that interface.md does not allow");
        if (D->bad != 0u) {
            sb_s(&m, "; and ");
            sb_u(&m, D->bad);
            sb_s(&m, " answers the EC owed failed");
        }
        fail(msg, e->t);
    } else if (D->bad != 0u) {
        sb_u(&m, D->bad);
        sb_s(&m, " answers the EC owed failed; the first: ");
        sb_s(&m, D->first);
        fail(msg, e->t);
    } else if (D->held != 0u) {
        sb_u(&m, D->held);
        sb_s(&m, " transfers not answered in time while the host held the INS up, none "
                 "otherwise;");
        sb_s(&m, NOT_JUDGED);
        error(msg, e->t);
    } else {
        pass(excused == 0u ? "every counter of the EC's misconduct stayed 0; every answer the EC "
                             "owed came, in time"
                          : "every counter of the EC's misconduct stayed 0 (protocol errors "
                            "the host caused, reading answers late, excused); every answer "
                            "the EC owed came, in time",
             e->t);
    }
}

typedef void (*case_fn_t)(const ce_t *e);

static const case_fn_t k_fn[C_COUNT] = {
    [C_ENABLE] = c_enable, [C_SELECT] = c_select, [C_RTR_ACK] = c_rtr_ack,
    [C_NAK_HEADER] = c_fault, [C_NAK_COUNT] = c_fault, [C_NAK_FIRST] = c_fault,
    [C_NAK_LAST] = c_fault, [C_NAK_CHECK] = c_fault, [C_RANGE] = c_fault,
    [C_RESEND] = c_resend, [C_NAK_TEST] = c_nak_test, [C_LINK_DROP] = c_link_drop,
    [C_INS_SILENT] = c_ins_silent, [C_ATTN1] = c_attn1, [C_INS_REFUSES] = c_ins_refuses,
    [C_PERIODS] = c_periods,
    [C_CONDUCT] = c_conduct,
};

static void start_case(unsigned c, uint64_t t)
{
    T.cur = c;
    (void)memset(&T.S, 0, sizeof T.S);
    T.S.t_begin = t;
    T.S.t_phase = t;
    ectest_result_t *r = &T.res[c];
    (void)memset(r, 0, sizeof *r);
    r->t_start_us = c == C_CONDUCT ? 0u : rel(t);    /* conduct: the whole run */
    arms_off();
    if (c == C_ENABLE || !T.ever_enabled) {
        set_prompt("waiting for the EC to enable the link (SOTM + test message)");
    } else {
        set_prompt(NULL);
    }
}

/* to the case running (events are taken only while one runs) */
static void dispatch(const ce_t *e)
{
    k_fn[T.cur](e);
}

/* ---- the transfers, rebuilt from the events ---- */

static void in_end(uint8_t how, uint64_t t)
{
    if (T.i.st == XI_NONE) {
        return;
    }
    T.i.end = how;
    T.i.t_end = t;
    T.i.st = XI_NONE;
    xin_t done = T.i;
    duty_in(&done);
    ce_t e = {.kind = CE_IN, .i = &done, .t = t};
    dispatch(&e);
}

static void on_tx(const proto_event_t *ev, uint64_t t)
{
    switch (ev->word) {
    case PIO_EF_SOM:
    case PIO_EF_SOTM:   /* the INS's output starts */
        (void)memset(&T.o, 0, sizeof T.o);
        T.o.open = true;
        T.o.no = ++T.out_no;
        T.o.type = ev->type;
        T.o.attempt = ev->attempt;
        T.o.fault_armed = ev->arg;
        T.o.t_som = t;
        T.o.t_ask = t;
        break;
    case PIO_EF_EOM:        /* (after the RTR to the open attempt's SOM) */
        T.o.eom = true;
        T.o.t_eom = t;
        T.o.t_ask = t;
        T.o.fault = ev->arg;
        break;
    case PIO_EF_RTR:        /* (only to a SOM/SOTM the INS took: rx_start) */
        T.i.st = XI_OPEN;
        T.i.t_rtr = t;
        break;
    case PIO_EF_NAK:
        if (T.i.st == XI_WAIT_RTR) {
            in_end(XIN_REFUSED, t);
        }
        break;
    case PIO_EF_ATTN1:
        if (T.i.st == XI_OPEN) {
            in_end(XIN_TIMEOUT, t);
        }
        break;
    default:
        break;
    }
}

/* the EC starts a transfer (SOM or SOTM) */
static void rx_start(uint16_t ef, bool withheld, uint64_t t)
{
    if (ef == PIO_EF_SOM &&
        ((withheld && T.link != PROTO_ENABLED) || T.link == PROTO_DISABLED)) {
        /* a SOM to a dropped or disabled link: the INS takes no transfer
         * from it, it is only a word said */
        return;
    }
    if (T.i.st == XI_OPEN && T.i.eom_withheld) {
        T.restarts_provoked++;
    }
    in_end(XIN_ABANDONED, t);
    (void)memset(&T.i, 0, sizeof T.i);
    T.i.st = XI_WAIT_RTR;
    T.i.no = ++T.in_no;
    T.i.ef = ef;
    T.i.t_start = t;
    if (withheld) {
        in_end(XIN_NO_RTR, t);
    }
}

/* An answer the INS counts as a protocol error (4.7: RTR, ACK or NAK with
 * no transfer of its own awaiting it), as the transfers rebuilt here see
 * it: after a hold-up, answers to transfers the INS gave up meanwhile. */
static bool unexpected(uint16_t ef)
{
    switch (ef) {
    case PIO_EF_RTR: return !(T.o.open && !T.o.rtr);
    case PIO_EF_ACK: return !(T.o.open && T.o.eom);
    case PIO_EF_NAK: return !T.o.open;
    default: return false;
    }
}

static void on_rx(const proto_event_t *ev, uint64_t t)
{
    bool withheld = ev->arg != 0u;
    if (!withheld && T.link != PROTO_DISABLED && unexpected(ev->word)) {
        T.unexpected++;
        T.unexpected_held += held_up(t - STALL_WINDOW_US, t) ? 1u : 0u;
    }
    switch (ev->word) {
    case PIO_EF_RTR:
        if (T.o.open && !T.o.rtr) {
            T.o.rtr = true;
            T.o.t_rtr = t;
        }
        break;
    case PIO_EF_ACK:
    case PIO_EF_NAK:
        if (T.o.open) {         /* (the first answer ends the transfer) */
            T.o.ans = ev->word;
            T.o.ans_withheld = withheld;
            T.o.t_ans = t;
        }
        break;
    case PIO_EF_ATTN1:
        if (T.o.open) {
            T.o.ans = PIO_EF_ATTN1;
            T.o.t_ans = t;
        }
        in_end(XIN_ABANDONED, t);   /* (nothing open while the link is dropped) */
        break;
    case PIO_EF_SOM:
    case PIO_EF_SOTM:
        rx_start(ev->word, withheld, t);
        break;
    case PIO_EF_EOM:
        if (T.i.st == XI_OPEN) {
            T.i.eom = true;
            T.i.t_eom = t;
            T.i.eom_withheld = withheld;
        }
        break;
    case PIO_EF_ATTN2:
    case PIO_EF_ATTN4:
        in_end(XIN_ABANDONED, t);
        break;
    default:
        break;
    }
    ce_t e = {.kind = CE_RX, .word = ev->word, .withheld = withheld, .t = t};
    dispatch(&e);
}

/* (an input the INS judged was opened by a SOM/SOTM it took: T.i) */
static void on_in_end(const proto_event_t *ev, uint64_t t)
{
    T.i.eom = true;         /* its time: the RX EOM before */
    T.i.alert = ev->alert;
    T.i.type = ev->type;
    T.i.n = ev->n;
    T.i.id = ev->word;
    if (ev->arg == (unsigned)PROTO_IN_ACK && ev->type == (unsigned)MSG_TYPE_SELECT) {
        T.sel = ev->word;
        T.sel_t = t;
    }
    in_end(ev->arg, t);
}

static void on_event(const proto_event_t *ev)
{
    uint64_t t = ev->t_us;
    switch (ev->ev) {
    case PROTO_EV_TX:
        on_tx(ev, t);
        return;
    case PROTO_EV_RX:
        on_rx(ev, t);
        return;
    case PROTO_EV_IN_END:
        on_in_end(ev, t);
        return;
    case PROTO_EV_OUT_END: {  /* (of the attempt whose SOM opened T.o) */
        T.o.open = false;
        T.o.end = ev->arg;
        T.o.t_end = t;
        xout_t done = T.o;
        duty_out(&done);
        ce_t e = {.kind = CE_OUT, .o = &done, .t = t};
        dispatch(&e);
        return;
    }
    case PROTO_EV_LINK: {
        /* an input transfer open goes on: the EC's SOTM itself takes the
         * link DOWN before its transfer opens */
        T.link = (proto_link_t)ev->word;
        if (T.link != PROTO_ENABLED) {
            T.sel = 0;
        } else {
            T.ever_enabled = true;
        }
        ce_t e = {.kind = CE_LINK, .word = ev->word, .t = t};
        dispatch(&e);
        return;
    }
    default:
        return;
    }
}

void ectest_frame(uint64_t frame)
{
    if (!T.active || T.finished_all) {
        return;
    }
    T.frame = frame;
    T.last_now = T.now;
    T.now = clock_now(frame);
    if (!T.started) {
        T.started = true;
        T.t0 = T.now;
        T.link = proto_link_state();
        T.ever_enabled = T.link == PROTO_ENABLED;
        conduct_now(&T.c0);
        arms_off();
        /* the first case selected (ectest_start wants one at least) */
        T.cur = 0;
        while ((T.cfg.cases & (1u << T.cur)) == 0u) {
            T.cur++;
        }
        atomic_store_explicit(&s_finished, T.cur, memory_order_release);
        start_case(T.cur, T.now);
    } else {
        uint64_t gap = T.now - T.last_now;
        if (gap > T.S.max_gap_us) {
            T.S.max_gap_us = gap;
        }
        if (gap > T.run_max_gap_us) {
            T.run_max_gap_us = gap;
        }
        unsigned g = T.ngaps++ % GAP_RING;
        T.gaps[g].t = T.now;
        T.gaps[g].late_us = gap > PROTO_FRAME_US ? (uint32_t)(gap - PROTO_FRAME_US) : 0u;
        if (gap > STALL_US) {
            unsigned k = T.nstall++ % STALL_RING;
            T.stall[k].from = T.last_now;
            T.stall[k].to = T.now;
        }
    }
    proto_event_t batch[EV_BATCH];
    uint32_t lost = 0;
    unsigned n;
    do {
        uint32_t l = 0;
        n = proto_test_take(batch, EV_BATCH, &l);
        lost += l;
        for (unsigned k = 0; k < n && !T.finished_all; k++) {
            on_event(&batch[k]);
        }
    } while (n == EV_BATCH && !T.finished_all);
    if (T.finished_all) {
        return;
    }
    if (lost != 0u) {
        char msg[ECTEST_MSG_LEN] = "";
        ect_sb_t m = sb_of(msg, sizeof msg);
        sb_u(&m, lost);
        sb_s(&m, " protocol events lost (the log was full): the evidence is incomplete");
        error(msg, T.now);
        if (T.finished_all) {
            return;
        }
    }
    ce_t tick = {.kind = CE_TICK, .t = T.now};
    dispatch(&tick);
}

void ectest_abandon(void)
{
    if (!T.active || T.finished_all) {
        return;
    }
    for (unsigned c = T.cur; c < C_COUNT; c++) {
        if ((T.cfg.cases & ((uint32_t)1u << c)) == 0u) {
            continue;
        }
        ectest_result_t *r = &T.res[c];
        if (c != T.cur) {
            (void)memset(r, 0, sizeof *r);
        }
        r->verdict = ECTEST_ERROR;
        r->t_end_us = rel(T.now);
        (void)txt_copy(r->message, sizeof r->message,
                       c == T.cur ? "the run stopped before the case ended"
                                                   : "not run: the run stopped before its turn");
    }
    T.finished_all = true;
    atomic_store_explicit(&s_finished, C_COUNT, memory_order_release);
    atomic_store_explicit(&s_done, true, memory_order_release);
}
