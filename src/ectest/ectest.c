/* ectest.c - the acceptance run of the external computer (see ectest.h and
 * docs/ec-acceptance.md): the cases, one state machine each, and the run's
 * interface (ectest.h).
 *
 * Frame context only. The run is in three files (ectest_int.h): this one,
 * the cases; ectest_xfer.c rebuilds the transfers each way from the
 * protocol's events and hands each finished transfer, link change and
 * received EF to the case running (ect_dispatch), with a tick once per
 * frame for its timers; ectest_judge.c judges them (the verdicts, the
 * evidence, the EC's duties over the whole run). Cases run one after the
 * other in table order; a case arms what it needs (proto_test_set) and ends
 * with a verdict, its evidence and its figures. Text is built with txt.h
 * (no stdio). */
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

#include "ectest_int.h"

ect_run_t ect_run;

/* ---- the cases ---- */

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
    [C_NAK_NAV] = {"nak_nav", "interface.md 4.3 (checks 1, 2, 3), 1.1, 3",
        "the navigation message faulted in each of the 14 ways of nak_header ... nak_check "
        "(header types, counts, test words, bad check bytes), --ec-repeat-nav times each: NAK "
        "within T_RESP, and the retransmission ACKed within T_RESP",
        "as nak_header; the EC has navigation selected (as periods needs); after periods, so "
        "that its second-long probes delay no timed case"},
    [C_RETRY_BOUND] = {"retry_bound", "interface.md 4.2 (mirrored), 4",
        "the INS NAKs the EC's select data and its retransmission: the EC retransmits once, "
        "then stops (no third attempt within 3 s)",
        "the EC retransmits its select data once, as 4.2 has the INS retransmit a message once; "
        "last before conduct: the EC is left with nothing selected"},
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

/* ---- the state of the run ---- */

static atomic_uint s_finished;
static atomic_bool s_done = true;       /* no run yet: nothing going */
static atomic_uint s_prompt_seq;        /* never reset: a watcher sees every change */
static const char *_Atomic s_prompt;
/* the run started last, and its first frame (written by whoever arms it:
 * ectest_start before the frames, else the frame) */
static atomic_uint s_run_id;
static atomic_ullong s_start_frame;
/* a run asked for while the frames run: the background writes s_req_cfg,
 * then s_req (release); the frame reads s_req_cfg after s_req (acquire)
 * and clears s_req once the run is armed. The background writes
 * s_req_cfg only while s_req is 0. */
static ectest_cfg_t s_req_cfg;
static atomic_uint s_req;
/* the run asked to stop (its number, 0 none): acted on when it is the
 * run armed, kept while it is one still to be armed, dropped when older */
static atomic_uint s_stop_id;

bool ectest_active(void)
{
    return ect_run.active;
}

static bool cfg_ok(const ectest_cfg_t *cfg)
{
    return cfg != NULL && (cfg->cases & (((uint32_t)1u << (unsigned)C_COUNT) - 1u)) != 0u &&
           cfg->period_s != 0u && cfg->repeat <= ECTEST_REPEAT_MAX &&
           cfg->repeat_nav <= ECTEST_REPEAT_MAX;
}

/* The run armed: everything of the last one forgotten. */
static void arm_run(const ectest_cfg_t *cfg, uint32_t id, uint64_t frame)
{
    (void)memset(&ect_run, 0, sizeof ect_run);
    ect_run.cfg = *cfg;
    ect_run.cfg.cases &= ((uint32_t)1u << (unsigned)C_COUNT) - 1u;
    ect_run.active = true;
    ect_run.cur = 0;
    atomic_store(&s_finished, 0);
    atomic_store(&s_done, false);
    atomic_store(&s_prompt, NULL);
    atomic_store(&s_start_frame, frame);
    atomic_store_explicit(&s_run_id, id, memory_order_release);
}

int ectest_start(const ectest_cfg_t *cfg)
{
    if (!cfg_ok(cfg)) {
        return -EINVAL;     /* no case of the table, no period, or too many probes */
    }
    arm_run(cfg, atomic_load(&s_run_id) + 1u, 0u);
    return 0;
}

uint32_t ectest_run_id(void)
{
    return atomic_load_explicit(&s_run_id, memory_order_acquire);
}

uint64_t ectest_start_frame(void)
{
    return atomic_load_explicit(&s_start_frame, memory_order_acquire);
}

/* a run asked for, or started and not done */
static bool going(void)
{
    return atomic_load_explicit(&s_req, memory_order_acquire) != 0u ||
           !atomic_load_explicit(&s_done, memory_order_acquire);
}

int ectest_request(const ectest_cfg_t *cfg, uint32_t *id)
{
    if (!cfg_ok(cfg)) {
        return -EINVAL;
    }
    if (going()) {
        return -EBUSY;
    }
    uint32_t next = ectest_run_id() + 1u;
    s_req_cfg = *cfg;
    atomic_store_explicit(&s_req, next, memory_order_release);
    if (id != NULL) {
        *id = next;
    }
    return 0;
}

int ectest_request_stop(uint32_t id)
{
    uint32_t req = atomic_load_explicit(&s_req, memory_order_acquire);
    bool armed_going = ectest_run_id() == id && !atomic_load_explicit(&s_done, memory_order_acquire);
    if (id == 0u || (req != id && !armed_going)) {
        return -ESRCH;
    }
    atomic_store_explicit(&s_stop_id, id, memory_order_release);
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
    return i < C_COUNT ? &ect_run.res[i] : NULL;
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
    if (p != ect_run.prompt) {
        ect_run.prompt = p;
        atomic_store_explicit(&s_prompt, p, memory_order_release);
        atomic_fetch_add_explicit(&s_prompt_seq, 1, memory_order_release);
    }
}

/* Reset the protocol's arms: only the event log stays on. */
void ect_arms_off(void)
{
    proto_test_t t;
    (void)memset(&t, 0, sizeof t);
    t.observe = true;
    proto_test_set(&t);
}

void ect_next_case(uint64_t t)
{
    unsigned c = ect_run.cur + 1u;
    while (c < C_COUNT && (ect_run.cfg.cases & ((uint32_t)1u << c)) == 0u) {
        c++;
    }
    atomic_store_explicit(&s_finished, c, memory_order_release);
    if (c >= C_COUNT) {
        ect_run.cur = C_COUNT;
        ect_run.finished_all = true;
        proto_test_t off;
        (void)memset(&off, 0, sizeof off);
        proto_test_set(&off);
        set_prompt(NULL);
        atomic_store_explicit(&s_done, true, memory_order_release);
        return;
    }
    ect_start_case(c, t);
}

static void phase(int p, uint64_t t)
{
    ect_run.scratch.phase = p;
    ect_run.scratch.t_phase = t;
}

static bool waited(const ce_t *e, uint64_t us)
{
    return e->kind == CE_TICK && ect_run.now - ect_run.scratch.t_phase >= us;
}

/* One step of a case: true when what it waits for came (done); the case
 * fails with `why` once wait_us have passed without it. */
static bool step(const ce_t *e, bool done, uint64_t wait_us, const char *why)
{
    if (!done && waited(e, wait_us)) {
        ect_fail(why, e->t);
    }
    return done;
}

static void arm(const proto_test_t *a)
{
    proto_test_t t = *a;
    t.observe = true;
    proto_test_set(&t);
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
    if (e->kind == CE_TICK && ect_run.link == PROTO_ENABLED && (ect_run.sel & need) == need &&
        ect_run.i.st == XI_NONE && ect_run.now - ect_run.sel_t >= SETTLE_US) {
        return true;
    }
    uint64_t wait = ect_run.ever_enabled ? PRECOND_WAIT_US : (uint64_t)ect_run.cfg.ec_wait_s * US_PER_S;
    if (waited(e, wait)) {
        char msg[ECTEST_MSG_LEN] = "";
        txt_buf_t m = ect_sb_of(msg, sizeof msg);
        txt_put_s(&m, ect_run.ever_enabled ? "precondition: the link is not back ENABLED with selection "
                                : "precondition: the EC never enabled the link with selection ");
        ect_sb_hex(&m, need);
        txt_put_s(&m, " within ");
        txt_put_u(&m, wait / US_PER_S, 1u);
        txt_put_s(&m, " s (state ");
        txt_put_s(&m, proto_link_name(ect_run.link));
        txt_put_s(&m, ", selection ");
        ect_sb_hex(&m, ect_run.sel);
        txt_put_s(&m, ")");
        ect_error(msg, e->t);       /* the case never began: nothing of its clause judged */
    }
    return false;
}

/* ---- the cases ---- */

/* Enabling, steps 2 and 3 and the end: each INS transfer of the sequence
 * as it ends (a restart or a lost link by the EC aborts the one open, and
 * is judged with it), then ENABLED. */
static void enable_steps(const ce_t *e)
{
    scratch_t *scratch = &ect_run.scratch;
    txt_buf_t fig = ect_figures();
    if (e->kind == CE_OUT) {   /* (ENABLED comes before any other output) */
        ect_sb_out(&fig, e->o);
        if (!ect_answered(e->o)) {
            ect_fail_out(scratch->phase == 2 ? "the INS's test message (step 2)"
                                   : "the time and status message (step 3)",
                     e->o, PIO_EF_ACK, e->t);
            return;
        }
        phase(scratch->phase + 1, e->t);
    } else if (step(e, enabled_now(e), STEP_WAIT_US,
                    "enabling did not complete within 3 s of the step before")) {
        txt_put_s(&fig, "enabled ");
        ect_sb_fixed(&fig, (e->t - scratch->t_mark) / 10u, 2);
        txt_put_s(&fig, " ms after the EC's SOTM\n");
        ect_pass("enabled; every answer within T_RESP", e->t);
    } else { /* otherwise nothing to do */ }
}

static void c_enable(const ce_t *e)
{
    scratch_t *scratch = &ect_run.scratch;
    if (scratch->phase >= 2) {
        enable_steps(e);
        return;
    }
    /* step 1: the EC's SOTM + test message */
    if (sotm_taken(e)) {
        scratch->t_mark = e->i->t_start;
        txt_buf_t fig = ect_figures();
        ect_sb_in(&fig, e->i);
        if (e->i->end != XIN_ACK) {
            ect_fail_in("the INS did not accept the EC's test message (step 1)", e->i, e->t);
            return;
        }
        phase(2, e->t);
    } else if (waited(e, (uint64_t)ect_run.cfg.ec_wait_s * US_PER_S)) {
        if (ect_heard_nothing()) {
            /* not an EC that failed to enable: none there (a precondition) */
            ect_error("precondition: not one byte came on the link within --ec-wait (no EC "
                      "attached, or it never started); nothing to judge", e->t);
        } else {
            ect_fail("no SOTM + test message from the EC within --ec-wait (step 1)", e->t);
        }
    } else { /* otherwise nothing to do */ }
}

enum { SEEN_ATT = 1u, SEEN_NAV = 2u, SEEN_BOTH = 4u, SEEN_OFF = 8u, SEEN_AGAIN = 16u };

static void select_log(const char *what, uint16_t id, uint64_t t)
{
    txt_buf_t fig = ect_figures();
    txt_put_s(&fig, "  ");
    ect_sb_tt(&fig, t);
    txt_put_s(&fig, "  ");
    txt_put_s(&fig, what);
    if (id != 0xFFFFu) {
        txt_put_s(&fig, " ");
        ect_sb_hex(&fig, id);
    }
    txt_put_s(&fig, "\n");
}

static void select_off(uint64_t t)
{
    ect_run.scratch.seen |= SEEN_OFF;
    ect_run.scratch.off_state = 1;
    ect_run.scratch.t_mark = t;
    ect_run.scratch.pend_types = 0;
}

static void select_in(const ce_t *e)
{
    scratch_t *scratch = &ect_run.scratch;
    if (e->i->ef == PIO_EF_SOTM && scratch->off_state == 1u) {
        scratch->off_state = 2;
        scratch->t_mark = e->t;
        select_log("SOTM: enabling again", 0xFFFFu, e->i->t_start);
    }
    if (e->i->ef != PIO_EF_SOM) {
        return;
    }
    if (e->i->end != XIN_ACK) {
        ect_fail_in("the INS did not accept the EC's select data (3.5, 4.3)", e->i, e->t);
        return;
    }
    select_log("select data", e->i->id, e->i->t_end);
    if (e->i->id == 0u) {
        select_off(e->t);
        return;
    }
    scratch->pend_sel = e->i->id;
    scratch->pend_types = e->i->id & MSG_SEL_VALID_MASK;
    scratch->pend_t = e->i->t_end;
}

static void select_rx(const ce_t *e)
{
    if (e->word == PIO_EF_ATTN4) {      /* (nothing is withheld in this case) */
        select_off(e->t);
        select_log("ATTN4", 0xFFFFu, e->t);
    } else if (ect_run.link == PROTO_DISABLED && e->word != PIO_EF_SOTM && e->word != PIO_EF_ATTN2) {
        char msg[ECTEST_MSG_LEN] = "";
        txt_buf_t m = ect_sb_of(msg, sizeof msg);
        txt_put_s(&m, "the EC sent ");
        txt_put_s(&m, ect_ef_name(e->word));
        txt_put_s(&m, " while communications were disabled (4.6)");
        ect_fail(msg, e->t);
    } else { /* otherwise nothing to do */ }
}

/* the first message of each type a selection asked for */
static void select_out(const ce_t *e)
{
    scratch_t *scratch = &ect_run.scratch;
    uint8_t bit = e->o->type == MSG_TYPE_ATTITUDE ? MSG_SEL_ATTITUDE
                  : e->o->type == MSG_TYPE_NAV    ? MSG_SEL_NAV
                                                  : 0u;
    if (bit == 0u || (scratch->pend_types & bit) == 0u || e->o->t_som < scratch->pend_t) {
        return;
    }
    if (!ect_answered(e->o)) {
        ect_fail_out("the first message the selection asked for was not accepted", e->o,
                 PIO_EF_ACK, e->t);
        return;
    }
    /* docs/ec-acceptance.md promises the first message accepted within
     * 0.5 s of the selection's ACK (1.5 s for navigation, once a second) */
    uint64_t dt = e->o->t_end - scratch->pend_t;
    uint64_t lim = bit == MSG_SEL_NAV ? (uint64_t)1500000u : (uint64_t)500000u;
    txt_buf_t fig = ect_figures();
    txt_put_s(&fig, "  the first ");
    txt_put_s(&fig, ect_type_name(e->o->type));
    txt_put_s(&fig, " message accepted ");
    ect_sb_fixed(&fig, dt / 10u, 2);
    txt_put_s(&fig, " ms after the selection's ACK\n");
    if (dt > lim) {
        char msg[ECTEST_MSG_LEN] = "the first ";
        txt_buf_t m = ect_sb_of(msg, sizeof msg);
        txt_put_s(&m, ect_type_name(e->o->type));
        txt_put_s(&m, " message was accepted ");
        ect_sb_fixed(&m, dt / 10u, 2);
        txt_put_s(&m, " ms after the selection was (within ");
        txt_put_u(&m, lim / 1000u, 1u);
        txt_put_s(&m, " ms promised)");
        ect_fail_or_held(msg, ect_held_up(scratch->pend_t, e->o->t_end), e->t);
        return;
    }
    scratch->pend_types &= ~(uint32_t)bit;
    if (scratch->pend_types != 0u) {
        return;
    }
    scratch->seen |= scratch->pend_sel == MSG_SEL_ATTITUDE ? SEEN_ATT
               : scratch->pend_sel == MSG_SEL_NAV    ? SEEN_NAV
                                               : SEEN_BOTH;
    if (scratch->off_state == 3u) {
        scratch->off_state = 0;
        scratch->seen |= SEEN_AGAIN;
    }
    select_log("took effect: its first messages accepted, selection", scratch->pend_sel, e->o->t_end);
    if (scratch->seen == (SEEN_ATT | SEEN_NAV | SEEN_BOTH | SEEN_OFF | SEEN_AGAIN)) {
        ect_pass("attitude only, navigation only, both, disabled and enabled again: each took effect",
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
    txt_buf_t m = ect_sb_of(msg, sizeof msg);
    txt_put_s(&m, "not seen within 30 s:");
    for (unsigned k = 0; k < sizeof k_what / sizeof k_what[0]; k++) {
        txt_put_s(&m, (ect_run.scratch.seen & k_what[k].bit) ? "" : k_what[k].text);
    }
    ect_fail(msg, t);
}

static void select_tick(const ce_t *e)
{
    /* (a selection the INS does not follow is the INS's failing, and the
     * window catches it) */
    scratch_t *scratch = &ect_run.scratch;
    if (scratch->off_state == 1u && ect_run.now - scratch->t_mark > RESTART_WAIT_US) {
        ect_fail("the EC did not enable again within 10 s after disabling", e->t);
    } else if ((scratch->off_state == 2u || scratch->off_state == 3u) && ect_run.now - scratch->t_mark > STEP_WAIT_US) {
        ect_fail(scratch->off_state == 2u ? "enabling after disabling did not complete within 3 s"
                               : "no selection took effect within 3 s of enabling again",
             e->t);
    } else if (ect_run.now - scratch->t_begin > SELECT_WINDOW_US) {
        select_missing(e->t);
    } else { /* otherwise nothing to do */ }
}

static void c_select(const ce_t *e)
{
    scratch_t *scratch = &ect_run.scratch;
    if (scratch->phase == 0) {
        set_prompt("select: make the EC select attitude only, navigation only, both, then "
                   "disable (select 0 or ATTN4) and enable again");
        phase(1, e->t);
    }
    switch (e->kind) {
    case CE_IN: select_in(e); break;
    case CE_RX: select_rx(e); break;
    case CE_LINK:
        if (e->word == (unsigned)PROTO_ENABLED && scratch->off_state == 2u) {
            scratch->off_state = 3;
            scratch->t_mark = e->t;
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
    scratch_t *scratch = &ect_run.scratch;
    if (scratch->phase == 0) {
        if (!ready(e, MSG_SEL_ATTITUDE)) {
            return;
        }
        phase(1, e->t);
        scratch->t_mark = e->t;
    }
    if (e->kind == CE_OUT && e->o->t_som >= scratch->t_mark &&
        (e->o->type == MSG_TYPE_ATTITUDE || e->o->type == MSG_TYPE_NAV)) {
        scratch->n++;
        ect_sample(e->o);
        if (!ect_answered(e->o)) {
            ect_note_bad(e->o);
        }
    }
    bool full = scratch->n >= RTR_ACK_TRANSFERS;
    if (!full && !waited(e, RTR_ACK_WINDOW_US)) {
        return;
    }
    txt_buf_t fig = ect_figures();
    txt_put_s(&fig, "transfers ");
    txt_put_u(&fig, scratch->n, 1u);
    txt_put_s(&fig, ", not answered within T_RESP ");
    txt_put_u(&fig, scratch->bad, 1u);
    txt_put_s(&fig, "\n");
    ect_sb_range(&fig);
    ect_sb_stats(&fig, "RTR after SOM", scratch->rtr_us, scratch->nrtr);
    ect_sb_stats(&fig, "ACK after EOM", scratch->ack_us, scratch->nack);
    char msg[ECTEST_MSG_LEN] = "";
    txt_buf_t m = ect_sb_of(msg, sizeof msg);
    if (!full) {
        txt_put_s(&m, "only ");
        txt_put_u(&m, scratch->n, 1u);
        txt_put_s(&m, " INS transfers in 30 s (selection ");
        ect_sb_hex(&m, ect_run.sel);
        txt_put_s(&m, ")");
        ect_fail(msg, e->t);
        return;
    }
    txt_put_u(&m, scratch->bad, 1u);
    txt_put_s(&m, " of ");
    txt_put_u(&m, scratch->n, 1u);
    txt_put_s(&m, " transfers not answered with RTR and ACK within T_RESP; RTR max ");
    txt_put_u(&m, scratch->max_rtr, 1u);
    txt_put_s(&m, " us, ACK max ");
    txt_put_u(&m, scratch->max_ack, 1u);
    txt_put_s(&m, " us");
    if (scratch->bad == 0u) {
        ect_pass(msg, e->t);
    } else {
        ect_fail_or_held(msg, scratch->bad == scratch->bad_held, e->t);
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
    scratch_t *scratch = &ect_run.scratch;
    if (scratch->phase == 0) {
        uint16_t need = MSG_SEL_ATTITUDE;
        if (type == (unsigned)MSG_TYPE_NAV) {
            need = MSG_SEL_NAV;
        }
        if (!ready(e, need) ||
            ect_run.now - scratch->t_phase < (uint64_t)((scratch->rep * 3u) % 22u) * PROTO_FRAME_US) {
            return false;
        }
        arm_fault(f, type);
        phase(1, e->t);
        return false;
    }
    if (scratch->phase == 1) {
        if (out_ended(e, type, 0) && e->o->fault_armed == f) {
            if (e->o->fault != f) {
                /* a bad check byte: no word of this one let the frame be lost alone */
                if (++scratch->tries >= 8u) {
                    ect_error("no message let the INS corrupt that frame alone", e->t);
                    return false;
                }
                arm_fault(f, type);
                return false;
            }
            scratch->keep = *e->o;
            txt_buf_t fig = ect_figures();
            if (scratch->rep == 0u) {
                ect_sb_out(&fig, e->o);
            }
            char what[ECTEST_MSG_LEN] = "the ";
            txt_buf_t w = ect_sb_of(what, sizeof what);
            txt_put_s(&w, ect_type_name(type));
            txt_put_s(&w, " message carrying ");
            txt_put_s(&w, ect_fault_name(f));
            if (!ect_rtr_ok(e->o) || !ect_ans_ok(e->o, want)) {
                ect_probe_bad(what, e->o, want);
                return true;
            }
            if (want == PIO_EF_ACK) {
                return true;
            }
            phase(2, e->t);
        } else if (waited(e, 2u * US_PER_S)) {
            ect_error("the INS sent no message with the fault within 2 s", e->t);
        } else { /* otherwise nothing to do */ }
        return false;
    }
    if (scratch->phase == 2) {
        if (out_ended(e, type, 1) && e->o->t_som >= scratch->keep.t_som) {
            txt_buf_t fig = ect_figures();
            if (scratch->rep == 0u) {
                ect_sb_out(&fig, e->o);
            }
            if (!ect_answered(e->o)) {
                ect_probe_bad("the INS's retransmission after the NAK", e->o, PIO_EF_ACK);
            }
            return true;
        }
        if (waited(e, US_PER_S)) {
            ect_error("the INS did not retransmit within 1 s of the NAK", e->t);
        }
    }
    return false;
}

/* The probes of each 4.3 case (docs/ec-acceptance.md), each made on every
 * message type the case covers, --ec-repeat times (nak_nav: the navigation
 * message, every kind of the others, --ec-repeat-nav times). */
#define MAX_KINDS 14u
static const struct {
    uint8_t kinds[MAX_KINDS];
    uint8_t nkinds, ntypes;
    uint8_t types[2];           /* the messages probed, in this order */
} k_probes[C_COUNT] = {
    [C_NAK_HEADER] = {{PROTO_TF_TYPE_0, PROTO_TF_TYPE_5, PROTO_TF_TYPE_6, PROTO_TF_BAD_TYPE,
                       PROTO_TF_OTHER_TYPE, 0, 0, 0, 0, 0, 0, 0, 0, 0},
                      5, 2, {MSG_TYPE_ATTITUDE, MSG_TYPE_TIME_STATUS}},
    [C_NAK_COUNT] = {{PROTO_TF_BAD_COUNT, PROTO_TF_COUNT_LESS, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
                     2, 2, {MSG_TYPE_ATTITUDE, MSG_TYPE_TIME_STATUS}},
    [C_NAK_FIRST] = {{PROTO_TF_FIRST_HI, PROTO_TF_BAD_FIRST, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
                     2, 2, {MSG_TYPE_ATTITUDE, MSG_TYPE_TIME_STATUS}},
    [C_NAK_LAST] = {{PROTO_TF_LAST_HI, PROTO_TF_BAD_LAST, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
                    2, 2, {MSG_TYPE_ATTITUDE, MSG_TYPE_TIME_STATUS}},
    [C_NAK_CHECK] = {{PROTO_TF_CHECK_FIRST, PROTO_TF_BAD_CHECK, PROTO_TF_CHECK_LAST,
                      0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
                     3, 2, {MSG_TYPE_ATTITUDE, MSG_TYPE_TIME_STATUS}},
    /* (ROLL is the attitude message's) */
    [C_RANGE] = {{PROTO_TF_RANGE, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
                 1, 1, {MSG_TYPE_ATTITUDE, 0}},
    [C_NAK_NAV] = {{PROTO_TF_TYPE_0, PROTO_TF_TYPE_5, PROTO_TF_TYPE_6, PROTO_TF_BAD_TYPE,
                    PROTO_TF_OTHER_TYPE, PROTO_TF_BAD_COUNT, PROTO_TF_COUNT_LESS,
                    PROTO_TF_FIRST_HI, PROTO_TF_BAD_FIRST, PROTO_TF_LAST_HI, PROTO_TF_BAD_LAST,
                    PROTO_TF_CHECK_FIRST, PROTO_TF_BAD_CHECK, PROTO_TF_CHECK_LAST},
                   14, 1, {MSG_TYPE_NAV, 0}},
};

static unsigned repeats(void)
{
    if (ect_run.cur == (unsigned)C_NAK_NAV) {
        return ect_run.cfg.repeat_nav != 0u ? ect_run.cfg.repeat_nav : ECTEST_REPEAT_NAV_DEFAULT;
    }
    return ect_run.cfg.repeat != 0u ? ect_run.cfg.repeat : ECTEST_REPEAT_DEFAULT;
}

/* "probes: N kinds on the attitude and the time and status message, each
 * K times (--ec-repeat)", then k/K by message and kind */
static void probe_figures(unsigned nk, unsigned nt)
{
    const uint8_t *types = k_probes[ect_run.cur].types;
    txt_buf_t fig = ect_figures();
    txt_put_s(&fig, "probes: ");
    txt_put_u(&fig, nk, 1u);
    txt_put_s(&fig, nk == 1u ? " kind on the " : " kinds on the ");
    txt_put_s(&fig, ect_type_name(types[0]));
    if (nt == 2u) {
        txt_put_s(&fig, " and the ");
        txt_put_s(&fig, ect_type_name(types[1]));
    }
    txt_put_s(&fig, nt == 2u ? " messages, each " : " message, each ");
    txt_put_u(&fig, repeats(), 1u);
    txt_put_s(&fig, ect_run.cur == (unsigned)C_NAK_NAV ? " times (--ec-repeat-nav)\n"
                                                    : " times (--ec-repeat)\n");
    for (unsigned ti = 0; ti < nt; ti++) {
        for (unsigned ki = 0; ki < nk; ki++) {
            txt_put_s(&fig, "  ");
            txt_put_s(&fig, ect_type_name(types[ti]));
            txt_put_s(&fig, ", ");
            txt_put_s(&fig, ect_fault_name(k_probes[ect_run.cur].kinds[ki]));
            txt_put_s(&fig, ": ");
            txt_put_u(&fig, repeats() - ect_run.scratch.kbad[ti][ki], 1u);
            txt_put_s(&fig, "/");
            txt_put_u(&fig, repeats(), 1u);
            txt_put_s(&fig, "\n");
        }
    }
}

static void c_fault(const ce_t *e)
{
    const uint8_t *k_type = k_probes[ect_run.cur].types;
    unsigned nk = k_probes[ect_run.cur].nkinds, nt = k_probes[ect_run.cur].ntypes;
    /* probe r: its kind, then its message type, then the repeat */
    uint8_t f = k_probes[ect_run.cur].kinds[ect_run.scratch.rep % nk];
    uint8_t type = k_type[(ect_run.scratch.rep / nk) % nt];
    uint16_t want = f == (unsigned)PROTO_TF_RANGE ? PIO_EF_ACK : PIO_EF_NAK;
    uint32_t bad0 = ect_run.scratch.bad + ect_run.scratch.bad_held;
    if (!faulted(e, f, type, want)) {
        return;
    }
    if (ect_run.scratch.bad + ect_run.scratch.bad_held != bad0) {
        ect_run.scratch.kbad[(ect_run.scratch.rep / nk) % nt][ect_run.scratch.rep % nk]++;
    }
    ect_run.scratch.rep++;
    if (ect_run.scratch.rep < repeats() * nk * nt) {
        ect_run.scratch.tries = 0;
        phase(0, e->t);
        return;
    }
    probe_figures(nk, nt);
    ect_probes_verdict(ect_run.scratch.rep, want == PIO_EF_ACK ? "ACK within T_RESP each time"
                            : "NAK within T_RESP, the retransmission ACKed within T_RESP, "
                              "each time",
                   e->t);
}

static void c_resend(const ce_t *e)
{
    scratch_t *scratch = &ect_run.scratch;
    if (scratch->phase < 10) {
        if (faulted(e, PROTO_TF_BAD_LAST, MSG_TYPE_ATTITUDE, PIO_EF_NAK)) {
            if (scratch->bad + scratch->bad_held != 0u) {
                char msg[ECTEST_MSG_LEN] = "";
                (void)txt_copy(msg, sizeof msg, scratch->first);
                ect_fail_or_held(msg, scratch->bad == 0u, e->t);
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
    if (scratch->phase == 10) {     /* the INS ignores the EC's ACK: T_RESP runs out */
        if (out_ended(e, 0, 0) && e->o->ans_withheld) {
            scratch->keep = *e->o;
            txt_buf_t fig = ect_figures();
            ect_sb_out(&fig, e->o);
            phase(11, e->t);
        } else if (waited(e, 2u * US_PER_S)) {
            ect_error("no transfer took the INS's deafness to ACK within 2 s", e->t);
        } else { /* otherwise nothing to do */ }
        return;
    }
    if (out_ended(e, scratch->keep.type, 1) && e->o->t_som >= scratch->keep.t_som) {
        txt_buf_t fig = ect_figures();
        ect_sb_out(&fig, e->o);
        if (!ect_answered(e->o)) {
            ect_fail_out("the INS's retransmission after its T_RESP expired", e->o, PIO_EF_ACK,
                     e->t);
            return;
        }
        ect_pass("both retransmissions (after a NAK, after a T_RESP expiry) answered within T_RESP",
             e->t);
    } else if (waited(e, US_PER_S)) {
        ect_error("the INS did not retransmit within 1 s of its T_RESP expiry", e->t);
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
    ect_run.i.st = XI_NONE;       /* the INS forgot a transfer of the EC's that was open */
    ect_run.scratch.t_mark = t;
    set_prompt("the INS has dropped the link: waiting for the EC to notice and enable again");
    phase(1, t);
}

static void c_nak_test(const ce_t *e)
{
    scratch_t *scratch = &ect_run.scratch;
    switch (scratch->phase) {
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
                ect_fail_in("the INS did not accept the EC's test message", e->i, e->t);
                return;
            }
            phase(2, e->t);
        } else if (waited(e, RESTART_WAIT_US)) {
            ect_fail("the EC did not start enabling over within 10 s of the link dropping", e->t);
        } else { /* otherwise nothing to do */ }
        return;
    case 2:
        if (out_ended(e, MSG_TYPE_TEST, -1)) {
            txt_buf_t fig = ect_figures();
            ect_sb_out(&fig, e->o);
            if (e->o->fault != (unsigned)PROTO_TF_BAD_TEST) {
                ect_error("the INS's test message did not carry the fault", e->t);
            } else if (!ect_rtr_ok(e->o) || !ect_ans_ok(e->o, PIO_EF_NAK)) {
                ect_fail_out("the INS's test message with word 6 = 0xFF01", e->o, PIO_EF_NAK, e->t);
            } else {
                phase(3, e->t);
            }
        } else if (waited(e, STEP_WAIT_US)) {
            ect_error("the INS's test message did not follow within 3 s", e->t);
        } else { /* otherwise nothing to do */ }
        return;
    case 3:
        if (step(e, in_ended(e, PIO_EF_SOTM), RESTART_WAIT_US,
                 "the EC did not start enabling over within 10 s of its NAK")) {
            txt_buf_t fig = ect_figures();
            ect_sb_in(&fig, e->i);
            phase(4, e->t);
        }
        return;
    case 4:
        if (step(e, enabled_now(e), STEP_WAIT_US,
                 "enabling after the NAK did not complete within 3 s")) {
            ect_pass("NAK within T_RESP; the EC started over and the link is ENABLED", e->t);
        }
        return;
    default:
        return;
    }
}

static void c_link_drop(const ce_t *e)
{
    scratch_t *scratch = &ect_run.scratch;
    txt_buf_t fig = ect_figures();
    switch (scratch->phase) {
    case 0:
        if (ready(e, MSG_SEL_ATTITUDE)) {
            drop_link(NULL, e->t);
        }
        return;
    case 1:
        if (e->kind == CE_RX && e->withheld) {
            scratch->n++;     /* what the EC said to a silent INS */
        } else if (sotm_taken(e)) {
            txt_put_s(&fig, "the EC started over ");
            ect_sb_fixed(&fig, (e->i->t_start - scratch->t_mark) / 1000u, 3);
            txt_put_s(&fig, " s after the link dropped (");
            txt_put_u(&fig, scratch->n, 1u);
            txt_put_s(&fig, " EFs from the EC went unanswered meanwhile)\n");
            ect_sb_in(&fig, e->i);
            if (e->i->end != XIN_ACK) {
                ect_fail_in("the INS did not accept the EC's test message", e->i, e->t);
                return;
            }
            phase(2, e->t);
        } else if (waited(e, RESTART_WAIT_US)) {
            ect_fail("the EC did not start enabling over within 10 s of the link dropping", e->t);
        } else { /* otherwise nothing to do */ }
        return;
    case 2:
        if (step(e, enabled_now(e), STEP_WAIT_US,
                 "enabling did not complete within 3 s of the EC's SOTM")) {
            phase(3, e->t);
        }
        return;
    case 3:
        if (step(e, in_ended_as(e, PIO_EF_SOM, XIN_ACK) && e->i->id != 0u, STEP_WAIT_US,
                 "no selection within 3 s of enabling again")) {
            ect_sb_in(&fig, e->i);
            ect_pass("the EC started over, enabled the link and selected again", e->t);
        }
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
        txt_buf_t fig = ect_figures();
        ect_sb_in(&fig, e->i);
        char msg[ECTEST_MSG_LEN] = "";
        txt_buf_t m = ect_sb_of(msg, sizeof msg);
        uint64_t dt = e->i->t_start - t0;
        if (e->i->ef != want_ef) {
            txt_put_s(&m, what);
            txt_put_s(&m, ": the EC's next transfer began with ");
            txt_put_s(&m, ect_ef_name(e->i->ef));
            txt_put_s(&m, ", want ");
            txt_put_s(&m, ect_ef_name(want_ef));
            ect_fail_in(msg, e->i, e->t);
            return -1;
        }
        if (dt < min_us) {
            txt_put_s(&m, what);
            txt_put_s(&m, ": the EC tried again after only ");
            ect_sb_dus(&m, dt);
            txt_put_s(&m, " (T_RESP 10240 us)");
            /* the INS tags a word when it reads it: held up as it read the
             * first, the interval it measures is that much short */
            uint32_t late = ect_late_near(t0);
            if (dt + late >= min_us) {
                txt_put_s(&m, "; the INS read the first ");
                ect_sb_dus(&m, late);
                txt_put_s(&m, " late at most, which could make up the difference:");
                txt_put_s(&m, NOT_JUDGED);
                txt_buf_t ev = ect_evidence();
                ect_sb_in(&ev, e->i);
                ect_error(msg, e->t);
            } else {
                ect_fail_in(msg, e->i, e->t);
            }
            return -1;
        }
        txt_put_s(&fig, "  the EC tried again ");
        ect_sb_dus(&fig, dt);
        txt_put_s(&fig, " later\n");
        if (e->i->end != XIN_ACK) {
            ect_fail_in("the INS did not accept the EC's new attempt", e->i, e->t);
            return -1;
        }
        return 1;
    }
    if (e->kind == CE_TICK && ect_run.now - t0 > RETRY_WAIT_US) {
        char msg[ECTEST_MSG_LEN] = "";
        txt_buf_t m = ect_sb_of(msg, sizeof msg);
        txt_put_s(&m, what);
        txt_put_s(&m, ": the EC did not try again within 5 s");
        ect_fail(msg, e->t);
        return -1;
    }
    return 0;
}

static void c_ins_silent(const ce_t *e)
{
    scratch_t *scratch = &ect_run.scratch;
    txt_buf_t fig = ect_figures();
    switch (scratch->phase) {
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
        /* (a SOM to the dropped link is no transfer) */
        if (step(e, in_ended_as(e, PIO_EF_SOTM, XIN_NO_RTR), RESTART_WAIT_US,
                 "the EC did not start enabling over within 10 s of the link dropping")) {
            txt_put_s(&fig, "no RTR to the EC's SOTM:\n");
            ect_sb_in(&fig, e->i);
            scratch->t_mark2 = e->i->t_start;
            phase(2, e->t);
        }
        return;
    case 2: {
        int r = retry_ok(e, PIO_EF_SOTM, scratch->t_mark2, ECTEST_T_RESP_US, "no RTR to its SOTM");
        if (r > 0) {
            phase(3, e->t);
        }
        return;
    }
    case 3:
        if (step(e, enabled_now(e), STEP_WAIT_US,
                 "enabling did not complete within 3 s")) {
            phase(4, e->t);
        }
        return;
    case 4:     /* the EC's select data, its EOM left without ACK */
        if (step(e, in_ended_as(e, PIO_EF_SOM, XIN_WITHHELD), STEP_WAIT_US,
                 "the EC sent no select data within 3 s of enabling")) {
            txt_put_s(&fig, "no ACK to the EC's select data:\n");
            ect_sb_in(&fig, e->i);
            scratch->t_mark2 = e->i->t_end;
            scratch->pend_sel = e->i->id;
            phase(5, e->t);
        }
        return;
    case 5: {
        int r = retry_ok(e, PIO_EF_SOM, scratch->t_mark2, ECTEST_T_RESP_US, "no ACK to its select data");
        if (r > 0) {
            if (e->i->id != scratch->pend_sel) {
                ect_fail_in("the retransmitted select data differ from the first", e->i, e->t);
                return;
            }
            ect_pass("each time the EC waited T_RESP, tried again and the transfer completed",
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
    scratch_t *scratch = &ect_run.scratch;
    txt_buf_t fig = ect_figures();
    switch (scratch->phase) {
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
            txt_put_s(&fig, "ATTN1 to the EOM of the EC's test message:\n");
            ect_sb_in(&fig, e->i);
            scratch->t_mark2 = e->i->t_end;
            phase(2, e->t);
        } else if (step(e, in_ended(e, PIO_EF_SOTM), RESTART_WAIT_US,
                        "the EC did not start enabling over within 10 s of the link dropping")) {
            ect_fail_in("the EC's test message transfer did not reach its EOM", e->i, e->t);
        } else { /* otherwise nothing to do */ }
        return;
    case 2:
        if (e->kind == CE_IN) {
            ect_sb_in(&fig, e->i);
            if (e->i->ef != PIO_EF_SOTM) {
                ect_fail_in("after ATTN1 the EC's next transfer was not a SOTM (test message)",
                        e->i, e->t);
                return;
            }
            txt_put_s(&fig, "  the EC started over ");
            ect_sb_dus(&fig, e->i->t_start - scratch->t_mark2);
            txt_put_s(&fig, " after the ATTN1\n");
            phase(3, e->t);
        } else if (waited(e, RETRY_WAIT_US)) {
            ect_fail("the EC did not start over within 5 s of the ATTN1", e->t);
        } else { /* otherwise nothing to do */ }
        return;
    case 3:
        if (step(e, enabled_now(e), STEP_WAIT_US,
                 "enabling after the ATTN1 did not complete within 3 s")) {
            ect_pass("after ATTN1 the EC started over with SOTM and the link is ENABLED", e->t);
        }
        return;
    default:
        return;
    }
}

/* ins_refuses, after each drop: the EC enables again (phases p, p + 1),
 * then its select data meets the INS's refusal (p + 2): true when it has */
static bool refused(const ce_t *e, int p, uint8_t end, bool eom_withheld)
{
    scratch_t *scratch = &ect_run.scratch;
    txt_buf_t fig = ect_figures();
    if (scratch->phase == p) {
        if (step(e, sotm_taken(e), RESTART_WAIT_US,
                 "the EC did not start enabling over within 10 s of the link dropping")) {
            phase(p + 1, e->t);
        }
    } else if (scratch->phase == p + 1) {
        if (step(e, enabled_now(e), STEP_WAIT_US,
                 "enabling did not complete within 3 s")) {
            phase(p + 2, e->t);
        }
    } else if (in_ended(e, PIO_EF_SOM)) {
        ect_sb_in(&fig, e->i);
        /* the EOM ignored: the INS's ATTN1 ends it, or the EC's own T_RESP
         * first, and it starts over (not sooner than T_RESP after its EOM) */
        bool restarted = eom_withheld && e->i->end == XIN_ABANDONED && e->i->eom_withheld;
        if ((e->i->end != end || e->i->eom_withheld != eom_withheld) && !restarted) {
            ect_error("the INS's refusal did not take the EC's select data", e->t);
            return false;
        }
        scratch->n = restarted ? (uint32_t)ECTEST_T_RESP_US : (uint32_t)0u;
        scratch->t_mark2 = restarted ? e->i->t_eom : e->i->t_end;
        scratch->pend_sel = e->i->id;
        scratch->pend_types = eom_withheld ? (uint32_t)0u : (uint32_t)1u; /* the INS read the words */
        return true;
    } else if (waited(e, STEP_WAIT_US)) {
        ect_fail("the EC sent no select data within 3 s of enabling", e->t);
    } else { /* otherwise nothing to do */ }
    return false;
}

/* ins_refuses: the EC's select data again after the refusal; true when it
 * came, the same, and the INS took it */
static bool sent_again(const ce_t *e, const char *what)
{
    int r = retry_ok(e, PIO_EF_SOM, ect_run.scratch.t_mark2, ect_run.scratch.n, what);
    if (r > 0 && ect_run.scratch.pend_types != 0u && e->i->id != ect_run.scratch.pend_sel) {
        ect_fail_in("the select data sent again differ from the first", e->i, e->t);
        return false;
    }
    return r > 0;
}

static void c_ins_refuses(const ce_t *e)
{
    scratch_t *scratch = &ect_run.scratch;
    proto_test_t a;
    (void)memset(&a, 0, sizeof a);
    if (scratch->phase == 0) {
        if (ready(e, MSG_SEL_ATTITUDE)) {
            a.in_fault = PROTO_TI_NAK;
            drop_link(&a, e->t);
        }
    } else if (scratch->phase <= 3) {
        if (refused(e, 1, XIN_TEST_NAK, false)) {
            phase(4, e->t);
        }
    } else if (scratch->phase == 4) {
        if (sent_again(e, "after the INS's NAK of its select data")) {
            a.in_fault = PROTO_TI_NO_EOM;
            drop_link(&a, e->t);
            phase(5, e->t);
        }
    } else if (scratch->phase <= 7) {
        if (refused(e, 5, XIN_TIMEOUT, true)) {
            phase(8, e->t);
        }
    } else if (sent_again(e, "after the INS's ATTN1 or its own T_RESP (the INS ignored the "
                             "EOM of its select data)")) {
        ect_pass("after the INS's NAK, and after its silence to the EOM, the EC sent its select data "
             "again, and the INS took it",
             e->t);
    } else { /* otherwise nothing to do */ }
}

/* retry_bound: the select data refused twice; the EC must not try a third
 * time (4.2 mirrored: one retransmission) */
static void c_retry_bound(const ce_t *e)
{
    scratch_t *scratch = &ect_run.scratch;
    if (scratch->phase == 0) {
        if (ready(e, MSG_SEL_ATTITUDE)) {
            proto_test_t a;
            (void)memset(&a, 0, sizeof a);
            a.in_fault = PROTO_TI_NAK;
            a.in_fault_n = 2;
            drop_link(&a, e->t);
        }
    } else if (scratch->phase <= 3) {
        if (refused(e, 1, XIN_TEST_NAK, false)) {
            phase(4, e->t);
        }
    } else if (scratch->phase == 4) {     /* its retransmission, refused too */
        if (in_ended(e, PIO_EF_SOTM)) {
            ect_fail_in("the EC started enabling over instead of sending its refused select "
                        "data again once (4.2 mirrored)",
                        e->i, e->t);
        } else if (in_ended(e, PIO_EF_SOM)) {
            txt_buf_t fig = ect_figures();
            ect_sb_in(&fig, e->i);
            if (e->i->end != XIN_TEST_NAK) {
                ect_error("the INS's second refusal did not take the EC's retransmission", e->t);
                return;
            }
            phase(5, e->t);
        } else if (waited(e, RETRY_WAIT_US)) {
            ect_fail("the EC did not send its select data again within 5 s of the INS's NAK", e->t);
        } else { /* otherwise nothing to do */ }
    } else if (in_ended(e, PIO_EF_SOTM)) {
        /* a new session: its select data are a new transfer, not a retry */
        ect_pass("after the INS refused its select data twice, the EC retransmitted once and "
                 "stopped (then started enabling over)",
                 e->t);
    } else if (in_ended(e, PIO_EF_SOM)) {
        ect_fail_in("the EC sent its select data a third time after the INS refused it twice, "
                    "without enabling over: more than the one retransmission of 4.2",
                    e->i, e->t);
    } else if (waited(e, STEP_WAIT_US)) {
        ect_pass("after the INS refused its select data twice, the EC retransmitted once and "
                 "stopped",
                 e->t);
    } else { /* otherwise nothing to do */ }
}

static void periods_tick(const ce_t *e)
{
    scratch_t *scratch = &ect_run.scratch;
    uint64_t len = (uint64_t)ect_run.cfg.period_s * US_PER_S;
    if (ect_run.now - scratch->t_mark < len) {
        return;
    }
    uint32_t want_att = (uint32_t)(len / 61440u);
    uint32_t want_nav = (uint32_t)(len / 983040u);
    txt_buf_t fig = ect_figures();
    txt_put_s(&fig, "over ");
    ect_sb_fixed(&fig, (ect_run.now - scratch->t_mark) / 1000u, 3);     /* as measured, not as asked */
    txt_put_s(&fig, " s (--ec-period ");
    txt_put_u(&fig, ect_run.cfg.period_s, 1u);
    txt_put_s(&fig, "): attitude messages ");
    txt_put_u(&fig, scratch->count_att, 1u);
    txt_put_s(&fig, " (expected ");
    txt_put_u(&fig, want_att, 1u);
    txt_put_s(&fig, "), navigation messages ");
    txt_put_u(&fig, scratch->count_nav, 1u);
    txt_put_s(&fig, " (expected ");
    txt_put_u(&fig, want_nav, 1u);
    txt_put_s(&fig, "), not answered within T_RESP ");
    txt_put_u(&fig, scratch->bad, 1u);
    txt_put_s(&fig, "\n");
    ect_sb_range(&fig);
    ect_sb_stats(&fig, "RTR after SOM", scratch->rtr_us, scratch->nrtr);
    ect_sb_stats(&fig, "ACK after EOM", scratch->ack_us, scratch->nack);
    char msg[ECTEST_MSG_LEN] = "";
    txt_buf_t m = ect_sb_of(msg, sizeof msg);
    txt_put_u(&m, scratch->bad, 1u);
    txt_put_s(&m, " of ");
    txt_put_u(&m, scratch->n, 1u);
    txt_put_s(&m, " transfers not answered within T_RESP; attitude ");
    txt_put_u(&m, scratch->count_att, 1u);
    txt_put_s(&m, ", navigation ");
    txt_put_u(&m, scratch->count_nav, 1u);
    if (scratch->bad != 0u) {
        ect_fail_or_held(msg, scratch->bad == scratch->bad_held, e->t);
    } else if (scratch->count_att * 10u < want_att * 9u || scratch->count_nav * 10u < want_nav * 9u) {
        /* a tenth short: the INS's own shortfall (the link was not up, or
         * its frames were held up and skipped), not the EC's */
        txt_put_s(&m, ": the INS sent fewer messages than the periods give");
        ect_error(msg, e->t);
    } else {
        ect_pass(msg, e->t);
    }
}

static void c_periods(const ce_t *e)
{
    scratch_t *scratch = &ect_run.scratch;
    uint16_t both = MSG_SEL_ATTITUDE | MSG_SEL_NAV;
    if (scratch->phase == 0) {
        if (!ready(e, both)) {
            return;
        }
        scratch->t_mark = e->t;
        set_prompt(NULL);
        phase(1, e->t);
    }
    switch (e->kind) {
    case CE_OUT:
        if (e->o->t_som < scratch->t_mark ||
            (e->o->type != MSG_TYPE_ATTITUDE && e->o->type != MSG_TYPE_NAV)) {
            return;
        }
        scratch->n++;
        if (e->o->attempt == 0u) {
            if (e->o->type == MSG_TYPE_ATTITUDE) {
                scratch->count_att++;
            } else {
                scratch->count_nav++;
            }
        }
        ect_sample(e->o);
        if (!ect_answered(e->o)) {
            ect_note_bad(e->o);
        }
        return;
    case CE_LINK:
        if (e->word != (unsigned)PROTO_ENABLED) {
            char msg[ECTEST_MSG_LEN] = "the link left ENABLED during the case";
            ect_fail_or_held(msg, ect_held_up(e->t - STALL_WINDOW_US, e->t), e->t);
        }
        return;
    case CE_IN:
        if (in_ended_as(e, PIO_EF_SOM, XIN_ACK)) {  /* the case's premise: one selection */
            ect_fail_in("the EC changed its selection during the case", e->i, e->t);
        }
        return;
    case CE_TICK:
        periods_tick(e);
        return;
    default:
        return;
    }
}

static void c_conduct(const ce_t *e)
{
    if (e->kind != CE_TICK || ect_run.now - ect_run.t0 < CONDUCT_MIN_US) {
        return;
    }
    if (ect_heard_nothing()) {
        ect_error("precondition: not one byte came on the link during the run (no EC "
                  "attached); nothing to judge", e->t);
        return;
    }
    conduct_t c;
    ect_conduct_now(&c);
    uint32_t excused = 0;
    uint32_t bad = ect_conduct_counters(&c, &excused);
    ect_conduct_duty_figures(&c);
    ect_conduct_duty_evidence();
    const duty_t *D = &ect_run.duty;
    char msg[ECTEST_MSG_LEN] = "";
    txt_buf_t m = ect_sb_of(msg, sizeof msg);
    if (bad != 0u) {
        txt_put_s(&m, "the INS counted words of the EC that interface.md does not allow");
        if (D->bad != 0u) {
            txt_put_s(&m, "; and ");
            txt_put_u(&m, D->bad, 1u);
            txt_put_s(&m, " answers the EC owed failed");
        }
        ect_fail(msg, e->t);
    } else if (D->bad != 0u) {
        txt_put_u(&m, D->bad, 1u);
        txt_put_s(&m, " answers the EC owed failed; the first: ");
        txt_put_s(&m, D->first);
        ect_fail(msg, e->t);
    } else if (D->held != 0u) {
        txt_put_u(&m, D->held, 1u);
        txt_put_s(&m, " transfers not answered in time while the host held the INS up, none "
                 "otherwise;");
        txt_put_s(&m, NOT_JUDGED);
        ect_error(msg, e->t);
    } else {
        ect_pass(excused == 0u ? "every counter of the EC's misconduct stayed 0; every answer the EC "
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
    [C_NAK_NAV] = c_fault,
    [C_RETRY_BOUND] = c_retry_bound,
    [C_CONDUCT] = c_conduct,
};

void ect_start_case(unsigned c, uint64_t t)
{
    ect_run.cur = c;
    (void)memset(&ect_run.scratch, 0, sizeof ect_run.scratch);
    ect_run.scratch.t_begin = t;
    ect_run.scratch.t_phase = t;
    ectest_result_t *r = &ect_run.res[c];
    (void)memset(r, 0, sizeof *r);
    r->t_start_us = c == C_CONDUCT ? 0u : ect_rel(t);    /* conduct: the whole run */
    ect_arms_off();
    if (c == C_ENABLE || !ect_run.ever_enabled) {
        set_prompt("waiting for the EC to enable the link (SOTM + test message)");
    } else {
        set_prompt(NULL);
    }
}

/* to the case running (events are taken only while one runs) */
void ect_dispatch(const ce_t *e)
{
    k_fn[ect_run.cur](e);
}

/* The first frame of the run: its clock, the link as it is, the counters
 * conduct starts from, the first case; a run started while the INS runs
 * then drops the link (ectest_cfg_t.drop_first), after the case's own
 * arms, so that the EC's next enabling is the one judged. */
static void first_frame(void)
{
    ect_run.started = true;
    ect_run.t0 = ect_run.now;
    ect_run.link = proto_link_state();
    ect_run.ever_enabled = ect_run.link == PROTO_ENABLED && !ect_run.cfg.drop_first;
    /* the selection in force when the run starts on an ENABLED link (its
     * select data came before the run's log) */
    ect_run.sel = ect_run.link == PROTO_ENABLED ? proto_data_id() : 0u;
    ect_run.sel_t = ect_run.now;
    ect_conduct_now(&ect_run.c0);
    ect_arms_off();
    /* the first case selected (ectest_start wants one at least) */
    ect_run.cur = 0;
    while ((ect_run.cfg.cases & (1u << ect_run.cur)) == 0u) {
        ect_run.cur++;
    }
    atomic_store_explicit(&s_finished, ect_run.cur, memory_order_release);
    ect_start_case(ect_run.cur, ect_run.now);
    if (ect_run.cfg.drop_first) {
        /* the log off, then on with the drop, in one proto_test_set: what
         * the EC said before the drop is forgotten with the transfer it
         * belonged to, never judged */
        proto_test_t a;
        (void)memset(&a, 0, sizeof a);
        proto_test_set(&a);
        a.mute = true;
        arm(&a);
        ect_run.i.st = XI_NONE;
        set_prompt("the INS dropped the link to start the run: waiting for the EC to notice "
                   "and enable it (SOTM + test message)");
    }
}

/* The case running and those not run yet: ERROR, and the run over. */
static void abandon_now(const char *why_running, const char *why_not_run)
{
    for (unsigned c = ect_run.cur; c < C_COUNT; c++) {
        if ((ect_run.cfg.cases & ((uint32_t)1u << c)) == 0u) {
            continue;
        }
        ectest_result_t *r = &ect_run.res[c];
        if (c != ect_run.cur) {
            (void)memset(r, 0, sizeof *r);
        }
        r->verdict = ECTEST_ERROR;
        r->t_end_us = ect_rel(ect_run.now);
        (void)txt_copy(r->message, sizeof r->message, c == ect_run.cur ? why_running : why_not_run);
    }
    ect_run.finished_all = true;
    ect_run.cur = C_COUNT;
    set_prompt(NULL);
    atomic_store_explicit(&s_finished, C_COUNT, memory_order_release);
    atomic_store_explicit(&s_done, true, memory_order_release);
}

/* A run asked for (ectest_request): armed now, in the frame; one asked to
 * stop: stopped, its arms off. */
static void requests(uint64_t frame)
{
    uint32_t req = atomic_load_explicit(&s_req, memory_order_acquire);
    if (req != 0u) {
        /* (none is going: ectest_request refuses while one is) */
        arm_run(&s_req_cfg, req, frame);
        atomic_store_explicit(&s_req, 0u, memory_order_release);
    }
    uint32_t stop = atomic_load_explicit(&s_stop_id, memory_order_acquire);
    uint32_t ahead = stop - atomic_load_explicit(&s_run_id, memory_order_relaxed);
    /* ahead (modulo 2^32) 0: the run armed; beyond 2^31: an older run's
     * (spent); else a run still to be armed (kept for it) */
    if (stop != 0u && (ahead - 1u) >= 0x7FFFFFFFu) {
        uint32_t want = stop;
        (void)atomic_compare_exchange_strong(&s_stop_id, &want, 0u);
        if (ahead == 0u) {      /* (a run over already: abandon_now changes nothing) */
            proto_test_t off;
            (void)memset(&off, 0, sizeof off);
            proto_test_set(&off);
            abandon_now("stopped before the case ended (EC TEST STOP)",
                        "not run: the run was stopped before its turn (EC TEST STOP)");
        }
    }
}

void ectest_frame(uint64_t frame)
{
    requests(frame);
    if (!ect_run.active || ect_run.finished_all) {
        return;
    }
    ect_frame_clock(frame);
    if (!ect_run.started) {
        first_frame();
    }
    ect_take_events();
    if (ect_run.finished_all) {
        return;
    }
    ce_t tick = {.kind = CE_TICK, .t = ect_run.now};
    ect_dispatch(&tick);
}

void ectest_abandon(void)
{
    if (!ect_run.active || ect_run.finished_all) {
        return;
    }
    abandon_now("the run stopped before the case ended", "not run: the run stopped before its turn");
}
