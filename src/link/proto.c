/* proto.c - the INS side of the EF protocol (interface.md 2, 4; see proto.h).
 *
 * Two independent machines share the link: input (EC -> INS transfers: SOM
 * select data, SOTM test message) and output (INS -> EC: periodic messages,
 * time and status, the INS test message during enabling). T_RESP is counted
 * in frames: a timer started at any moment of frame n expires at the start
 * of frame n + 5, when the first task of the frame (proto_timers) runs. The
 * word that started it left after the boundary of frame n (the INS's own
 * SOM leaves from the message-output task, up to ~2.3 ms into a heavy
 * frame on the board), so the EC always gets more than 4 x 2.56 = 10.24 ms
 * from the moment the word actually left, and at most 12.80 ms plus the
 * small offset of the first task. In real time (a clock hook) a timer also
 * never expires before PROTO_T_RESP_US of real time since its word left:
 * frames the timer catches up back to back after a host stall would
 * otherwise end a T_RESP in microseconds. */
#include "proto.h"

#include <errno.h>
#include <string.h>

#include "alert.h"
#include "evt.h"
#include "port_crit.h"
#include "txt.h"

typedef enum { IN_IDLE = 0, IN_RECEIVING } in_state_t;
typedef enum { OUT_IDLE = 0, OUT_WAIT_RTR, OUT_WAIT_ACK } out_state_t;
/* enabling (4.4): step 2 = INS test message out; step 3 = time and status,
 * due (the EC ACKed step 2 in the handler; the next frame builds and sends
 * it, because only the frame reads the application's data) or open */
typedef enum { EN_NONE = 0, EN_TEST = 2, EN_TS_DUE = 4, EN_TIME_STATUS = 3 } en_step_t;

typedef enum { PEND_NONE = 0, PEND_SAMPLED, PEND_BUILT } pend_t;

/* pending output slots in priority order (4.2) */
enum { SLOT_ATT = 0, SLOT_NAV, SLOT_TS, SLOT_COUNT };
static const uint8_t k_slot_type[SLOT_COUNT] = {
    MSG_TYPE_ATTITUDE, MSG_TYPE_NAV, MSG_TYPE_TIME_STATUS};

typedef struct {
    proto_hooks_t h;
    proto_link_t link;
    uint16_t data_id;          /* selection in force */
    uint64_t sel_frame;        /* frame it took effect */
    bool sel_pending;          /* accepted, takes effect next frame */
    uint16_t sel_new;
    bool ts_request;           /* RESET GYRO: one time and status message */

    in_state_t in;
    uint16_t in_ef;            /* PIO_EF_SOM or PIO_EF_SOTM */
    uint16_t in_w[PROTO_MAX_IN_WORDS];
    uint32_t in_n;             /* words received, beyond 32 included */
    uint64_t in_deadline;
    uint64_t in_t0_us;         /* when the RTR went or the last word came */

    out_state_t out;
    msg_buf_t out_msg;         /* the transfer open, kept for retransmission */
    bool out_test;             /* sent after SOTM */
    int out_attempt;           /* 0 first, 1 retransmission */
    uint64_t out_deadline;
    uint64_t out_t0_us;        /* when the SOM/SOTM or the EOM went to the link */
    en_step_t en;

    /* a slot's message: sampled in the frame it fell due, built (at most
     * one a frame, the frame's message task), then sent */
    pend_t pend[SLOT_COUNT];
    msg_buf_t pend_msg[SLOT_COUNT];
    uint32_t drops_in_row;

    proto_counters_t c;

    /* the acceptance test (proto.h): what the frame armed, the fault the
     * open output attempt carries, the frame of the latest call (the time
     * tag of events without a clock) */
    proto_test_t t;
    uint8_t out_fault;
    uint64_t now_frame;
} proto_t;

static proto_t proto_mod;

/* the acceptance test's event log: written by the handler and the frame
 * (both masked), taken by the frame under port_crit */
static proto_event_t s_ev[PROTO_TEST_EVENTS];
static uint32_t s_ev_head, s_ev_tail, s_ev_lost;

const char *proto_link_name(proto_link_t s)
{
    switch (s) {
    case PROTO_DOWN: return "DOWN";
    case PROTO_UP: return "UP";
    case PROTO_ENABLED: return "ENABLED";
    case PROTO_DISABLED: return "DISABLED";
    default: return "?";
    }
}

void proto_init(const proto_hooks_t *hooks)
{
    (void)memset(&proto_mod, 0, sizeof proto_mod);
    proto_mod.h = *hooks;
    proto_mod.link = PROTO_DOWN;
    s_ev_head = s_ev_tail = s_ev_lost = 0;
}

/* The accessors mask the handler themselves (nestable), so that the frame
 * may call them anywhere; the handler calls them masked by nature. */
proto_link_t proto_link_state(void)
{
    port_crit_t c = port_crit_enter();
    proto_link_t s = proto_mod.link;
    port_crit_exit(c);
    return s;
}

uint16_t proto_data_id(void)
{
    port_crit_t c = port_crit_enter();
    uint16_t id = proto_mod.data_id;
    port_crit_exit(c);
    return id;
}

const proto_counters_t *proto_counters(void)
{
    return &proto_mod.c;
}

/* ---- the acceptance test's events ---- */

static uint64_t now_us(void)
{
    return proto_mod.h.now_us != NULL ? proto_mod.h.now_us(proto_mod.h.ctx) : 0u;
}

static void tev(uint8_t ev, uint16_t word, uint8_t type, uint8_t arg, uint8_t attempt)
{
    if (!proto_mod.t.observe) {
        return;
    }
    if (s_ev_head - s_ev_tail >= PROTO_TEST_EVENTS) {
        s_ev_lost++;
        return;
    }
    proto_event_t *e = &s_ev[s_ev_head & (PROTO_TEST_EVENTS - 1u)];
    e->t_us = proto_mod.h.now_us != NULL ? now_us() : proto_mod.now_frame * PROTO_FRAME_US;
    e->frame = (uint32_t)proto_mod.now_frame;
    e->word = word;
    e->ev = ev;
    e->type = type;
    e->arg = arg;
    e->attempt = attempt;
    e->alert = 0;
    e->n = 0;
    s_ev_head++;
}

/* the last event recorded (to add the details of an IN_END), or NULL */
static proto_event_t *tev_last(void)
{
    if (!proto_mod.t.observe || s_ev_head == s_ev_tail) {
        return NULL;
    }
    return &s_ev[(s_ev_head - 1u) & (PROTO_TEST_EVENTS - 1u)];
}

static uint8_t out_type(void)
{
    return (uint8_t)(proto_mod.out_msg.w[0] >> 8);
}

static void tev_out_end(proto_out_end_t how)
{
    tev(PROTO_EV_OUT_END, 0, out_type(), (uint8_t)how, (uint8_t)proto_mod.out_attempt);
}

/* ---- sending ---- */

static void send(pio_kind_t kind, uint16_t word)
{
    if (proto_mod.h.send(proto_mod.h.ctx, kind, word) != 0) {
        proto_mod.c.tx_overflow++;
    } else {
        proto_mod.c.words_sent++;
    }
}

static void send_ef_ev(uint16_t ef, uint8_t type, uint8_t arg, uint8_t attempt)
{
    send(PIO_EF, ef);
    tev(PROTO_EV_TX, ef, type, arg, attempt);
    if (ef == PIO_EF_NAK) {
        proto_mod.c.naks_sent++;
    } else if (ef == PIO_EF_ACK) {
        proto_mod.c.acks_sent++;
    } else if (ef == PIO_EF_ATTN1) {
        proto_mod.c.attn1_sent++;
    } else { /* otherwise nothing to do */ }
}

static void send_ef(uint16_t ef)
{
    send_ef_ev(ef, 0, 0, 0);
}

/* deadline of a T_RESP started now, in frame `frame`: see the file comment */
static uint64_t deadline(uint64_t frame)
{
    return frame + PROTO_T_RESP_FRAMES + 1u;
}

/* ---- link state ---- */

static void set_link(proto_link_t s)
{
    if (s == proto_mod.link) {
        return;
    }
    proto_mod.link = s;
    tev(PROTO_EV_LINK, (uint16_t)s, 0, 0, 0);
    (void)evt_dx(DX_EV_COMMS, NULL, proto_link_name(s));
}

static void clear_output_queue(void)
{
    for (int i = 0; i < SLOT_COUNT; i++) {
        proto_mod.pend[i] = PEND_NONE;
    }
    proto_mod.ts_request = false;
    proto_mod.sel_pending = false;
}

static void abort_output(void)
{
    if (proto_mod.out != OUT_IDLE) {
        tev_out_end(PROTO_OUT_ABORTED);
        proto_mod.c.aborted++;
        proto_mod.out = OUT_IDLE;
    }
    proto_mod.en = EN_NONE;
}

/* Everything stops, the selection is forgotten; the link goes to `to`.
 * "EC Communications Down" names the cause; it is raised when the link was
 * UP or ENABLED, and always when it becomes DISABLED (from DOWN too: the
 * operator must know that the INS now ignores the EC's SOMs). */
static void stop_link(proto_link_t to, const char *cause)
{
    bool was_up = proto_mod.link == PROTO_UP || proto_mod.link == PROTO_ENABLED;
    abort_output();
    clear_output_queue();
    proto_mod.data_id = 0;
    proto_mod.drops_in_row = 0;
    set_link(to);
    if (was_up || to == PROTO_DISABLED) {
        (void)evt_alert(ALERT_EC_COMMS_DOWN, cause, NULL);
    }
}

/* Link lost or reset */
static void go_down(const char *cause)
{
    stop_link(PROTO_DOWN, cause);
}

/* ATTN4 or select 0 (4.6) */
static void disable(const char *cause)
{
    proto_mod.in = IN_IDLE;
    stop_link(PROTO_DISABLED, cause);
}

/* ---- output machine ---- */

static void start_transfer(uint64_t frame)
{
    send_ef_ev(proto_mod.out_test ? PIO_EF_SOTM : PIO_EF_SOM, out_type(),
               proto_mod.out_attempt == 0 ? proto_mod.out_fault : 0u, (uint8_t)proto_mod.out_attempt);
    proto_mod.out_t0_us = now_us();
    proto_mod.out = OUT_WAIT_RTR;
    proto_mod.out_deadline = deadline(frame);
}

/* In real time, PROTO_T_RESP_US have passed since t0 (always true without a
 * clock: virtual time and tests count frames only). */
static bool real_time_up(uint64_t t0_us)
{
    return proto_mod.h.now_us == NULL || now_us() - t0_us >= PROTO_T_RESP_US;
}

/* How long the EC had, in us, for the alert's detail and the counters;
 * "" when nothing is measured. */
static void measure_expiry(char *text, size_t cap)
{
    text[0] = '\0';
    if (proto_mod.h.now_us == NULL) {
        return;
    }
    uint64_t dt = now_us() - proto_mod.out_t0_us;
    uint32_t us = dt > 0xFFFFFFFFu ? 0xFFFFFFFFu : (uint32_t)dt;
    if (proto_mod.out == OUT_WAIT_RTR) {
        if (proto_mod.c.tresp_rtr_n == 0u || us < proto_mod.c.tresp_rtr_min_us) {
            proto_mod.c.tresp_rtr_min_us = us;
        }
        if (us > proto_mod.c.tresp_rtr_max_us) {
            proto_mod.c.tresp_rtr_max_us = us;
        }
        proto_mod.c.tresp_rtr_n++;
        proto_mod.c.tresp_rtr_sum_us += us;
    }
    size_t k = txt_fmt_uint(text, cap - 3u, us);
    (void)txt_copy(text + k, cap - k, " us");
}

static void start_message(const msg_buf_t *m, bool test, uint64_t frame)
{
    proto_mod.out_msg = *m;
    proto_mod.out_test = test;
    proto_mod.out_attempt = 0;
    /* an armed fault goes with the first attempt of the transfer it names */
    proto_mod.out_fault = PROTO_TF_NONE;
    uint8_t type = out_type();
    uint8_t ftype = proto_mod.t.fault_type != 0u ? proto_mod.t.fault_type : (uint8_t)MSG_TYPE_ATTITUDE;
    if (proto_mod.t.fault == (unsigned)PROTO_TF_BAD_TEST ? test
                                       : (proto_mod.t.fault != (unsigned)PROTO_TF_NONE && !test &&
                                          type == ftype && proto_mod.en == EN_NONE)) {
        proto_mod.out_fault = proto_mod.t.fault;
        proto_mod.t.fault = PROTO_TF_NONE;
    }
    start_transfer(frame);
}

static void start_next(uint64_t frame)
{
    if (proto_mod.out != OUT_IDLE || proto_mod.link != PROTO_ENABLED) {
        return;
    }
    for (int i = 0; i < SLOT_COUNT; i++) {
        if (proto_mod.pend[i] == PEND_BUILT) {
            proto_mod.pend[i] = PEND_NONE;
            start_message(&proto_mod.pend_msg[i], false, frame);
            return;
        }
        if (proto_mod.pend[i] == PEND_SAMPLED) {
            return;         /* the next frame's message task builds it first */
        }
    }
}

/* Step 2, from the handler: the test message is a constant. */
static void start_enabling_test(uint64_t frame)
{
    msg_buf_t m;
    msg_build_test(&m);
    proto_mod.en = EN_TEST;
    start_message(&m, true, frame);
}

/* Step 3, from the frame: the time and status message carries the frame's
 * data (GMT, TGR, STATUS, BIT_WORD), which the link handler never reads. */
static void start_enabling_ts(uint64_t frame)
{
    msg_buf_t m;
    if (proto_mod.h.sample(proto_mod.h.ctx, MSG_TYPE_TIME_STATUS) != 0 ||
        proto_mod.h.build(proto_mod.h.ctx, MSG_TYPE_TIME_STATUS, &m) != 0) {
        go_down("time and status not built");
        return;
    }
    proto_mod.en = EN_TIME_STATUS;
    start_message(&m, false, frame);
}

static void output_done(uint64_t frame)
{
    uint8_t type = (uint8_t)(proto_mod.out_msg.w[0] >> 8);
    tev_out_end(PROTO_OUT_ACK);
    proto_mod.c.acks_received++;
    proto_mod.c.msgs_sent[type & 7u]++;
    proto_mod.out = OUT_IDLE;
    proto_mod.drops_in_row = 0;
    if (proto_mod.en == EN_TEST) {
        proto_mod.en = EN_TS_DUE;      /* the next frame sends it */
        return;
    }
    if (proto_mod.en == EN_TIME_STATUS) {
        proto_mod.en = EN_NONE;
        set_link(PROTO_ENABLED);
        (void)evt_alert(ALERT_EC_COMMS_ENABLED, NULL, NULL);
    }
    start_next(frame);
}

/* A failed attempt: T_RESP expiry (in_timers: the frame's first task) or
 * NAK (the handler); the alert is raised by the caller. After a drop the
 * next waiting message starts at once from the handler, but from the
 * timers only at this frame's message task, after the messages due in
 * this frame were built (a RESET GYRO's time and status message must not
 * be overtaken by an older one: found by fuzz_proto). */
static void output_failed(uint64_t frame, bool in_timers)
{
    if (proto_mod.en == EN_TEST) {
        /* 4.4 step 2: not retransmitted; the EC restarts from step 1 */
        proto_mod.out = OUT_IDLE;
        go_down("INS test message failed");
        return;
    }
    if (proto_mod.out_attempt == 0) {
        proto_mod.out_attempt = 1;
        proto_mod.c.retransmissions++;
        start_transfer(frame);
        return;
    }
    proto_mod.out = OUT_IDLE;
    proto_mod.c.drops++;
    (void)evt_alert(ALERT_RETRANSMISSION_FAILED, NULL, NULL);
    if (proto_mod.en == EN_TIME_STATUS) {
        go_down("time and status failed");   /* enabling failed at step 3 */
        return;
    }
    if (++proto_mod.drops_in_row >= 2) {
        go_down("two messages dropped");     /* in a row: link lost */
        return;
    }
    if (!in_timers) {
        start_next(frame);
    }
}

/* The header (word 1) as the acceptance test's fault f has it (proto.h). */
static uint16_t faulted_header(uint8_t f, uint16_t w)
{
    uint16_t count = (uint16_t)(w & 0x00FFu);
    uint16_t other = (w >> 8) == (unsigned)MSG_TYPE_ATTITUDE ? (uint16_t)MSG_TYPE_NAV
                                                              : (uint16_t)MSG_TYPE_ATTITUDE;
    switch (f) {
    case PROTO_TF_BAD_TYPE: return (uint16_t)(0x0700u | count);
    case PROTO_TF_TYPE_0: return count;
    case PROTO_TF_TYPE_5: return (uint16_t)(0x0500u | count);
    case PROTO_TF_TYPE_6: return (uint16_t)(0x0600u | count);
    case PROTO_TF_OTHER_TYPE: return (uint16_t)((uint16_t)(other << 8) | count);
    case PROTO_TF_BAD_COUNT: return (uint16_t)((w & 0xFF00u) | ((count + 1u) & 0x00FFu));
    case PROTO_TF_COUNT_LESS: return (uint16_t)((w & 0xFF00u) | ((count - 1u) & 0x00FFu));
    default: return w;
    }
}

/* The i-th of n words as the acceptance test's fault f has it (proto.h). */
static uint16_t faulted_word(uint8_t f, unsigned i, unsigned n, uint16_t w)
{
    if (i == 0u) {
        return faulted_header(f, w);
    }
    switch (f) {
    case PROTO_TF_BAD_FIRST:
        return i == 1u ? (uint16_t)(w ^ 0x0001u) : w;
    case PROTO_TF_FIRST_HI:
        return i == 1u ? (uint16_t)(w ^ 0x8000u) : w;
    case PROTO_TF_BAD_LAST:
        return i + 1u == n ? (uint16_t)(w ^ 0x0001u) : w;
    case PROTO_TF_LAST_HI:
        return i + 1u == n ? (uint16_t)(w ^ 0x8000u) : w;
    case PROTO_TF_RANGE:
        return i + 1u == msg_field(MSG_F_ROLL)->word ? (uint16_t)msg_encode(MSG_ENC_BAM16S, 90.0)
                                                      : w;
    case PROTO_TF_BAD_TEST:
        return i == 5u ? (uint16_t)(w ^ 0x0001u) : w;
    default:
        return w;
    }
}

static void on_rtr(uint64_t frame)
{
    if (proto_mod.out != OUT_WAIT_RTR) {
        proto_mod.c.protocol_errors++;
        return;
    }
    uint8_t f = proto_mod.out_attempt == 0 ? proto_mod.out_fault : (uint8_t)PROTO_TF_NONE;
    unsigned n = proto_mod.out_msg.n;
    /* a bad check byte: on the first (last) word, or the first word from
     * the middle on, whose bytes let the peer's resynchronisation lose that
     * frame alone */
    bool check = f == (unsigned)PROTO_TF_BAD_CHECK || f == (unsigned)PROTO_TF_CHECK_FIRST ||
                 f == (unsigned)PROTO_TF_CHECK_LAST;
    bool spoil = check && proto_mod.h.send_bad_check != NULL;
    uint8_t carried = f;
    unsigned from = f == (unsigned)PROTO_TF_CHECK_FIRST ? 0u
                    : f == (unsigned)PROTO_TF_CHECK_LAST ? n - 1u
                                                         : n / 2u;
    unsigned to = f == (unsigned)PROTO_TF_CHECK_FIRST ? 1u
                  : f == (unsigned)PROTO_TF_CHECK_LAST ? n
                                                       : n - 1u;
    for (unsigned i = 0; i < n; i++) {
        uint16_t w = faulted_word(f, i, n, proto_mod.out_msg.w[i]);
        if (spoil && i >= from && i < to) {
            int rc = proto_mod.h.send_bad_check(proto_mod.h.ctx, PIO_DATA, w);
            if (rc == 0) {
                proto_mod.c.words_sent++;
                spoil = false;
                continue;
            }
            if (rc != -EINVAL) {
                proto_mod.c.tx_overflow++;
                spoil = false;
                continue;
            }
        }
        send(PIO_DATA, w);
    }
    if (spoil || (check && proto_mod.h.send_bad_check == NULL)) {
        carried = PROTO_TF_NONE;    /* no word of this message could carry it */
    }
    send_ef_ev(PIO_EF_EOM, out_type(), carried, (uint8_t)proto_mod.out_attempt);
    proto_mod.out_t0_us = now_us();
    proto_mod.out = OUT_WAIT_ACK;
    proto_mod.out_deadline = deadline(frame);
}

/* ---- input machine ---- */

static void start_input(uint16_t ef, uint64_t frame)
{
    if (proto_mod.in == IN_RECEIVING) {
        proto_mod.c.protocol_errors++;      /* the open transfer is abandoned */
    }
    proto_mod.in = IN_RECEIVING;
    proto_mod.in_ef = ef;
    proto_mod.in_n = 0;
    send_ef(PIO_EF_RTR);
    proto_mod.in_deadline = deadline(frame);
    proto_mod.in_t0_us = now_us();
}

/* 4.3: true if the message passes; else false with the alert of the first
 * failed check in *bad */
static bool validate(alert_id_t *bad)
{
    const uint16_t *w = proto_mod.in_w;
    uint32_t n = proto_mod.in_n;
    uint8_t want = proto_mod.in_ef == PIO_EF_SOTM ? MSG_TYPE_TEST : MSG_TYPE_SELECT;
    unsigned N = msg_type_words(want);
    if (n < 1u || (w[0] >> 8) != want ||
        (want == (unsigned)MSG_TYPE_SELECT && n >= 3u && (w[2] & ~MSG_SEL_VALID_MASK) != 0u)) {
        *bad = ALERT_INVALID_MSG_TYPE;
        return false;
    }
    if ((w[0] & 0xFFu) != N || n != N) {
        *bad = ALERT_INVALID_WORD_COUNT;
        return false;
    }
    if (w[1] != MSG_TEST_WORD_FIRST || w[N - 1u] != MSG_TEST_WORD_LAST) {
        *bad = ALERT_INVALID_TEST_PATTERN;
        return false;
    }
    if (want == MSG_TYPE_TEST) {
        for (unsigned i = 0; i < N; i++) {
            if (w[i] != msg_test_word(i)) {
                *bad = ALERT_INVALID_TEST_PATTERN;
                return false;
            }
        }
    }
    return true;
}

static void accept_select(uint16_t id)
{
    uint16_t current = proto_mod.sel_pending ? proto_mod.sel_new : proto_mod.data_id;
    send_ef(PIO_EF_ACK);
    proto_mod.c.msgs_received[MSG_TYPE_SELECT]++;
    if (id == 0u) {
        disable("select data 0x0000");  /* 3.5: always, even with none in force */
        return;
    }
    if (id == current) {
        return;                     /* same selection: ignored */
    }
    proto_mod.sel_new = id;
    proto_mod.sel_pending = true;
    /* a type no longer selected is not sent */
    if (!(id & MSG_SEL_ATTITUDE)) {
        proto_mod.pend[SLOT_ATT] = PEND_NONE;
    }
    if (!(id & MSG_SEL_NAV)) {
        proto_mod.pend[SLOT_NAV] = PEND_NONE;
    }
    (void)evt_alert_value(ALERT_SELECT_RECEIVED, "DATA_ID", id);
}

/* The acceptance test's record of an input transfer's end (proto.h). */
static void tev_in_end(proto_in_end_t how, int alert)
{
    tev(PROTO_EV_IN_END, proto_mod.in_n >= 3u ? proto_mod.in_w[2] : 0u, proto_mod.in_n >= 1u ? (uint8_t)(proto_mod.in_w[0] >> 8) : 0u,
        (uint8_t)how, 0);
    proto_event_t *e = tev_last();
    if (e != NULL && e->ev == (unsigned)PROTO_EV_IN_END) {
        e->alert = (uint8_t)alert;
        e->n = (uint8_t)(proto_mod.in_n > 255u ? 255u : proto_mod.in_n);
    }
}

static void on_eom(uint64_t frame)
{
    if (proto_mod.in != IN_RECEIVING) {
        proto_mod.c.protocol_errors++;
        return;
    }
    proto_mod.in = IN_IDLE;
    if (proto_mod.t.no_ack != 0u && proto_mod.t.no_ack == proto_mod.in_ef) {
        /* the acceptance test: the EOM goes unanswered, the transfer forgotten */
        proto_mod.t.no_ack = 0;
        proto_mod.c.test_withheld++;
        tev_in_end(PROTO_IN_WITHHELD, 0);
        return;
    }
    if (proto_mod.t.in_fault == (unsigned)PROTO_TI_NAK && proto_mod.in_ef == PIO_EF_SOM) {
        /* the acceptance test: refused as if invalid (in_fault_n times) */
        if (proto_mod.t.in_fault_n > 1u) {
            proto_mod.t.in_fault_n--;
        } else {
            proto_mod.t.in_fault = PROTO_TI_NONE;
        }
        proto_mod.c.test_withheld++;
        tev_in_end(PROTO_IN_TEST_NAK, 0);
        send_ef(PIO_EF_NAK);
        return;
    }
    if (proto_mod.t.attn1 != 0u && proto_mod.t.attn1 == proto_mod.in_ef) {
        /* the acceptance test: the transfer abandoned, as on a T_RESP expiry */
        proto_mod.t.attn1 = 0;
        tev_in_end(PROTO_IN_ATTN1, 0);
        send_ef(PIO_EF_ATTN1);
        return;
    }
    alert_id_t bad = ALERT_INVALID_MSG_TYPE;
    if (!validate(&bad)) {
        tev_in_end(PROTO_IN_NAK, (int)bad);
        send_ef(PIO_EF_NAK);
        (void)evt_alert(bad, proto_mod.in_ef == PIO_EF_SOTM ? "test message" : "select data", NULL);
        return;
    }
    /* a select that comes too late is NAKed below: its record says so */
    tev_in_end(proto_mod.in_ef != PIO_EF_SOTM && proto_mod.link != PROTO_ENABLED ? PROTO_IN_NAK : PROTO_IN_ACK, 0);
    if (proto_mod.in_ef == PIO_EF_SOTM) {
        send_ef(PIO_EF_ACK);
        proto_mod.c.msgs_received[MSG_TYPE_TEST]++;
        set_link(PROTO_UP);
        (void)evt_alert(ALERT_EC_COMMS_UP, NULL, NULL);
        start_enabling_test(frame);
        return;
    }
    if (proto_mod.link != PROTO_ENABLED) {
        /* enabling was restarted during the transfer */
        send_ef(PIO_EF_NAK);
        return;
    }
    accept_select(proto_mod.in_w[2]);
}

/* SOTM in any state restarts enabling from step 1 (4.4) */
static void on_sotm(uint64_t frame)
{
    go_down("SOTM restarts enabling");
    start_input(PIO_EF_SOTM, frame);
}

static void on_attn1(void)
{
    /* step 3 due counts as open: the enabling sequence is in progress */
    bool any = proto_mod.in == IN_RECEIVING || proto_mod.out != OUT_IDLE || proto_mod.en == EN_TS_DUE;
    if (!any) {
        proto_mod.c.protocol_errors++;
        return;
    }
    proto_mod.in = IN_IDLE;
    bool enabling = proto_mod.en != EN_NONE;
    if (proto_mod.out != OUT_IDLE) {
        tev_out_end(PROTO_OUT_ABORTED);
        proto_mod.c.aborted++;
        proto_mod.out = OUT_IDLE;
    }
    (void)evt_alert(ALERT_ATTN1_RECEIVED, NULL, NULL);
    if (enabling) {
        go_down("ATTN1 during enabling");
    }
}

/* The acceptance test keeps this word from the protocol (proto.h). */
static bool test_withholds(pio_kind_t kind, uint16_t word)
{
    if (kind == PIO_DATA) {
        return proto_mod.t.mute;
    }
    if ((word == PIO_EF_SOM || word == PIO_EF_SOTM) && proto_mod.t.no_rtr == word) {
        proto_mod.t.no_rtr = 0;
        return true;
    }
    if (word == PIO_EF_EOM && proto_mod.t.in_fault == (unsigned)PROTO_TI_NO_EOM && proto_mod.in == IN_RECEIVING &&
        proto_mod.in_ef == PIO_EF_SOM) {
        proto_mod.t.in_fault = PROTO_TI_NONE;
        return true;
    }
    if (proto_mod.t.mute) {
        if (word != PIO_EF_SOTM) {
            return true;
        }
        proto_mod.t.mute = false;       /* the EC starts over: the link is back */
        return false;
    }
    /* the first attempt of a periodic message (not enabling) */
    bool periodic = !proto_mod.out_test && proto_mod.en == EN_NONE && proto_mod.out_attempt == 0;
    if (proto_mod.t.deaf != 0u && proto_mod.t.deaf == word && periodic &&
        ((word == PIO_EF_RTR && proto_mod.out == OUT_WAIT_RTR) ||
         (word == PIO_EF_ACK && proto_mod.out == OUT_WAIT_ACK))) {
        proto_mod.t.deaf = 0;
        return true;
    }
    return false;
}

static bool known_ef(uint16_t word)
{
    return pio_ef_name(word) != NULL;
}

static void on_data(uint16_t word, uint64_t frame)
{
    if (proto_mod.link == PROTO_DISABLED) {
        proto_mod.c.ignored++;
    } else if (proto_mod.in == IN_RECEIVING) {
        if (proto_mod.in_n < PROTO_MAX_IN_WORDS) {
            proto_mod.in_w[proto_mod.in_n] = word;
        } else {
            proto_mod.c.excess_words++;
        }
        proto_mod.in_n++;
        proto_mod.in_deadline = deadline(frame);
        proto_mod.in_t0_us = now_us();
    } else {
        proto_mod.c.stray_data++;
    }
}

/* The acceptance test's part of a received word: the event, and true when
 * an arm keeps the word from the protocol (counted). */
static bool test_took(pio_kind_t kind, uint16_t word)
{
    bool withheld = (proto_mod.t.mute || proto_mod.t.no_rtr != 0u || proto_mod.t.deaf != 0u || proto_mod.t.in_fault != 0u) &&
                    test_withholds(kind, word);
    if (kind == PIO_EF && known_ef(word)) {
        tev(PROTO_EV_RX, word, 0, withheld ? 1u : 0u, 0);
    }
    if (withheld) {
        proto_mod.c.test_withheld++;
    }
    return withheld;
}

void proto_on_word(pio_kind_t kind, uint16_t word, uint64_t frame)
{
    proto_mod.c.words_received++;
    proto_mod.now_frame = frame;
    if (test_took(kind, word)) {
        return;
    }
    if (kind == PIO_DATA) {
        on_data(word, frame);
        return;
    }
    if (proto_mod.link == PROTO_DISABLED && word != PIO_EF_ATTN2 && word != PIO_EF_SOTM) {
        proto_mod.c.ignored++;
        return;
    }
    switch (word) {
    case PIO_EF_SOM:
        if (proto_mod.link != PROTO_ENABLED) {
            if (proto_mod.in == IN_RECEIVING) {
                proto_mod.c.protocol_errors++;
                proto_mod.in = IN_IDLE;
            }
            send_ef(PIO_EF_NAK);
        } else {
            start_input(PIO_EF_SOM, frame);
        }
        break;
    case PIO_EF_SOTM:
        on_sotm(frame);
        break;
    case PIO_EF_EOM:
        on_eom(frame);
        break;
    case PIO_EF_RTR:
        on_rtr(frame);
        break;
    case PIO_EF_ACK:
        if (proto_mod.out == OUT_WAIT_ACK) {
            output_done(frame);
        } else {
            proto_mod.c.protocol_errors++;
        }
        break;
    case PIO_EF_NAK:
        if (proto_mod.out != OUT_IDLE) {
            tev_out_end(PROTO_OUT_NAK);
            proto_mod.c.naks_received++;
            (void)evt_alert(ALERT_NAK_RECEIVED, NULL, NULL);
            output_failed(frame, false);
        } else {
            proto_mod.c.protocol_errors++;
        }
        break;
    case PIO_EF_ATTN1:
        proto_mod.c.attn1_received++;
        on_attn1();
        break;
    case PIO_EF_ATTN2:
        proto_mod.c.attn2_received++;
        proto_mod.in = IN_IDLE;
        go_down("ATTN2");
        break;
    case PIO_EF_ATTN4:
        proto_mod.c.attn4_received++;
        disable("ATTN4");
        break;
    default:
        proto_mod.c.unknown_ef++;
        proto_mod.c.protocol_errors++;
        break;
    }
}

/* ---- frame ---- */

/* The data is taken in the frame the message falls due (4.5) */
static void make_due(int slot)
{
    if (proto_mod.h.sample(proto_mod.h.ctx, k_slot_type[slot]) != 0) {
        return;
    }
    if (proto_mod.pend[slot] != PEND_NONE) {
        proto_mod.c.replaced++;             /* the newest data wins */
    }
    proto_mod.pend[slot] = PEND_SAMPLED;
}

/* Builds the first sampled message in priority order, once a frame: on the
 * board a build is about 100 us, and the attitude and navigation messages
 * fall due together every 384 frames (docs/protocol.md). */
static void build_one(void)
{
    for (int i = 0; i < SLOT_COUNT; i++) {
        if (proto_mod.pend[i] == PEND_SAMPLED) {
            msg_buf_t m;
            if (proto_mod.h.build(proto_mod.h.ctx, k_slot_type[i], &m) != 0) {
                proto_mod.pend[i] = PEND_NONE;
                return;
            }
            proto_mod.pend_msg[i] = m;
            proto_mod.pend[i] = PEND_BUILT;
            return;
        }
    }
}

void proto_timers(uint64_t frame)
{
    proto_mod.now_frame = frame;
    if (proto_mod.in == IN_RECEIVING && frame >= proto_mod.in_deadline && real_time_up(proto_mod.in_t0_us)) {
        proto_mod.in = IN_IDLE;
        proto_mod.c.timeouts++;
        send_ef(PIO_EF_ATTN1);
        (void)evt_alert(ALERT_EC_RESPONSE_TIMEOUT, "no EOM", NULL);
    }
    if (proto_mod.out != OUT_IDLE && frame >= proto_mod.out_deadline && real_time_up(proto_mod.out_t0_us)) {
        proto_mod.c.timeouts++;
        char took[16];
        measure_expiry(took, sizeof took);
        (void)evt_alert(ALERT_EC_RESPONSE_TIMEOUT, proto_mod.out == OUT_WAIT_RTR ? "no RTR" : "no ACK",
                        took[0] != '\0' ? took : NULL);
        tev_out_end(proto_mod.out == OUT_WAIT_RTR ? PROTO_OUT_NO_RTR : PROTO_OUT_NO_ACK);
        output_failed(frame, true);
    }
}

void proto_frame(uint64_t frame, bool may_build)
{
    proto_mod.now_frame = frame;
    bool build = may_build;
    if (proto_mod.en == EN_TS_DUE && proto_mod.out == OUT_IDLE) {
        start_enabling_ts(frame);   /* builds one: this frame's */
        build = false;
    }
    if (proto_mod.link == PROTO_ENABLED) {
        if (proto_mod.sel_pending) {
            proto_mod.data_id = proto_mod.sel_new;
            proto_mod.sel_frame = frame;
            proto_mod.sel_pending = false;
        }
        uint64_t k = frame - proto_mod.sel_frame;
        if ((proto_mod.data_id & MSG_SEL_ATTITUDE) && k % PROTO_ATT_PERIOD == 0u) {
            make_due(SLOT_ATT);
        }
        if ((proto_mod.data_id & MSG_SEL_NAV) && k % PROTO_NAV_PERIOD == 0u) {
            make_due(SLOT_NAV);
        }
        if (proto_mod.ts_request) {
            proto_mod.ts_request = false;
            make_due(SLOT_TS);
        }
        if (build) {
            build_one();
        }
        start_next(frame);
    }
}

void proto_request_time_status(void)
{
    port_crit_t c = port_crit_enter();
    if (proto_mod.link == PROTO_ENABLED) {
        proto_mod.ts_request = true;
    }
    port_crit_exit(c);
}

/* ---- the acceptance test (proto.h) ---- */

void proto_test_set(const proto_test_t *t)
{
    port_crit_t c = port_crit_enter();
    bool drop = t->mute && !proto_mod.t.mute;
    if (t->observe && !proto_mod.t.observe) {
        s_ev_head = s_ev_tail = s_ev_lost = 0;
    }
    proto_mod.t = *t;
    if (proto_mod.t.fault >= (unsigned)PROTO_TF_COUNT) {
        proto_mod.t.fault = PROTO_TF_NONE;
    }
    if (proto_mod.t.in_fault >= (unsigned)PROTO_TI_COUNT) {
        proto_mod.t.in_fault = PROTO_TI_NONE;
    }
    if (proto_mod.t.fault_type > (unsigned)MSG_TYPE_TIME_STATUS) {
        proto_mod.t.fault_type = 0;     /* (the test message: PROTO_TF_BAD_TEST) */
    }
    if (drop) {
        proto_mod.in = IN_IDLE;
        go_down("ectest: link dropped");
    }
    port_crit_exit(c);
}

void proto_test_get(proto_test_t *t)
{
    port_crit_t c = port_crit_enter();
    *t = proto_mod.t;
    port_crit_exit(c);
}

unsigned proto_test_take(proto_event_t *out, unsigned max, uint32_t *lost)
{
    port_crit_t c = port_crit_enter();
    unsigned k = 0;
    while (k < max && s_ev_tail != s_ev_head) {
        out[k++] = s_ev[s_ev_tail & (PROTO_TEST_EVENTS - 1u)];
        s_ev_tail++;
    }
    if (lost != NULL) {
        *lost = s_ev_lost;
    }
    s_ev_lost = 0;
    port_crit_exit(c);
    return k;
}
