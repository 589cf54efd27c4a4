/* fuzz_proto - libFuzzer target for the word decoder (pio_frame.c, pio.c
 * pio_rx_isr), the word driver's transmit queue (pio.c) and the EF protocol
 * (proto.c), with the whole INS running in virtual time over the test
 * port's loopback link (as tests/common/echarness.c does).
 *
 * The input is a script of operations (see the op table below): raw bytes,
 * EF and data word frames, frames with a bad check, frames split across
 * handler calls, whole EC messages, a well-behaved EC answering for a few
 * rounds, frame boundaries, a full or absent peer, RESET GYRO.
 *
 * Two hand-overs are observed with the linker's --wrap (nothing is changed,
 * the real functions are called): decoder -> protocol (proto_on_word) and
 * protocol -> word driver (pio_tx_word), so every word the protocol
 * receives and every word it decides to send is seen in order, at the
 * moment it happens, together with its context (link handler or frame).
 * A shadow model of interface.md 2 and 4 (and docs/protocol.md where the
 * ICD is silent) follows both streams and aborts on the first violation of:
 *   - decoder: the words and the link errors equal those of an independent
 *     decoder of the bytes injected; rx bytes = 4 x words + link errors +
 *     the 0..3 bytes still held;
 *   - transmit queue: the bytes reaching the peer are exactly the frames
 *     the queue accepted, in order, except whole-queue discards while no
 *     peer reads (counted); pending = accepted - written - discarded;
 *   - input machine: every EC word gets exactly the answer of 4.1/4.3
 *     (RTR, ACK, NAK or nothing) as its first output, validation as 4.3;
 *   - output machine: data words and EOM only in answer to an RTR for the
 *     open SOM/SOTM, the whole message then at once; one transfer at a
 *     time; at most one retransmission per message, from SOM, with the
 *     same contents; the INS's test message never retransmitted; att/nav
 *     time tags strictly increase (equal only for the retransmission), are
 *     never older than one period at the SOM, and only selected types go;
 *     time and status only for enabling step 3 or a RESET GYRO;
 *   - T_RESP: a timer started in frame n never expires before the first
 *     boundary 10.24 ms later (n+4 from a boundary, n+5 from the handler)
 *     and always by n+5 (12.80 ms);
 *   - nothing at all is sent while DISABLED;
 *   - the link state is one of the four and changes only as 4.4-4.6 allow,
 *     each change with its DX COMMS record and its alert; the protocol
 *     alerts raised equal the model's;
 *   - counters: naks/acks sent and received, timeouts, retransmissions,
 *     drops, ATTN1/2/4, ignored, unknown EFs, stray and excess words,
 *     messages sent and received by type, words received equal the model's
 *     exactly; protocol errors and aborted transfers within the model's
 *     bounds; words sent + refused = words the protocol handed over.
 * Timings that interface.md leaves to the implementation (when the next
 * message or the retransmission starts, the exact T_RESP frame within its
 * range) are not asserted. */
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "alert.h"
#include "evt.h"
#include "ins.h"
#include "msg.h"
#include "pio.h"
#include "pio_frame.h"
#include "port_link.h"
#include "proto.h"
#include "simtime.h"
#include "test_port.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
void __real_proto_on_word(pio_kind_t kind, uint16_t word, uint64_t frame);
void __wrap_proto_on_word(pio_kind_t kind, uint16_t word, uint64_t frame);
int __real_pio_tx_word(pio_kind_t kind, uint16_t word);
int __wrap_pio_tx_word(pio_kind_t kind, uint16_t word);

#define MAX_OPS 768u
#define MAX_FRAMES 6000u
#define GMT0_MS (12u * 3600u * 1000u)
#define SEA 3

/* ---- failure report ---- */

static uint64_t s_now;          /* frame now (running, or last run) */
static unsigned s_op;           /* index of the operation running */

static int s_trace = -1;        /* FUZZ_PROTO_TRACE=1: print every word */

static void trace_word(const char *dir, pio_kind_t k, uint16_t w)
{
    if (s_trace > 0) {
        const char *n = k == PIO_EF ? pio_ef_name(w) : NULL;
        fprintf(stderr, "%6llu %s %s %04X %s  [%s]\n", (unsigned long long)s_now, dir,
                k == PIO_EF ? "EF  " : "data", w, n ? n : "", proto_link_name(proto_link_state()));
    }
}

static void fail(const char *what, int line)
{
    fprintf(stderr, "fuzz_proto: invariant violated (line %d, op %u, frame %llu): %s\n",
            line, s_op, (unsigned long long)s_now, what);
    abort();
}
#define CHECK(c) do { if (!(c)) fail(#c, __LINE__); } while (0)
#define CHECKM(c, m) do { if (!(c)) fail(m, __LINE__); } while (0)

/* ---- the spec's constants, written again here (independent of src/) ---- */

static const uint16_t k_test_msg[11] = {0x040B, 0xAAAA, 0x0000, 0xFFFF, 0x00FF, 0xFF00,
                                        0x0F0F, 0xF0F0, 0x3333, 0xCCCC, 0x5555};

static unsigned type_words(unsigned t)
{
    switch (t) {
    case 1: return 14;
    case 2: return 15;
    case 3: return 10;
    case 4: return 11;
    case 5: return 4;
    default: return 0;
    }
}

static uint8_t frame_check(uint8_t b0, uint8_t b1, uint8_t b2)
{
    return (uint8_t)~(b0 ^ b1 ^ b2);
}

static void encode(uint8_t f[4], pio_kind_t k, uint16_t w)
{
    f[0] = k == PIO_EF ? 0xE5 : 0xD5;
    f[1] = (uint8_t)(w >> 8);
    f[2] = (uint8_t)w;
    f[3] = frame_check(f[0], f[1], f[2]);
}

/* ---- reference decoder (interface.md 1.1) ---- */

typedef struct {
    pio_kind_t kind;
    uint16_t word;
} word_t;

static uint8_t r_buf[4];
static unsigned r_n;
static uint32_t r_errors, r_words, r_bytes;

#define EXPQ 256u
static word_t s_exp[EXPQ];      /* words the INS decoder must hand over */
static unsigned s_exp_h, s_exp_t;

static void ref_push(uint8_t b)
{
    r_bytes++;
    r_buf[r_n++] = b;
    while (r_n > 0) {
        if (r_buf[0] != 0xD5 && r_buf[0] != 0xE5) {
            r_errors++;
        } else if (r_n < 4) {
            return;
        } else if (frame_check(r_buf[0], r_buf[1], r_buf[2]) == r_buf[3]) {
            CHECK(s_exp_h - s_exp_t < EXPQ);
            s_exp[s_exp_h++ % EXPQ] = (word_t){r_buf[0] == 0xE5 ? PIO_EF : PIO_DATA,
                                               (uint16_t)(r_buf[1] << 8 | r_buf[2])};
            r_words++;
            r_n = 0;
            return;
        } else {
            r_errors++;
        }
        memmove(r_buf, r_buf + 1, --r_n);
    }
}

/* ---- the shadow model ---- */

typedef enum { O_IDLE = 0, O_WAIT_RTR, O_SENDING, O_WAIT_ACK, O_RETRANS_DUE } ostate_t;
typedef enum { EN_NONE = 0, EN_TEST = 2, EN_TS = 3 } en_t;

typedef struct {
    proto_link_t link;
    en_t en;
    bool sotm_due;              /* step 2 may start: EC test message ACKed */
    uint16_t sel;               /* latest accepted selection (pending or in force) */
    uint32_t ts_budget;         /* time and status messages the INS may start */
    uint64_t reset_frame;       /* the last RESET GYRO executed while ENABLED */
    bool have_reset;
    uint64_t reset_prev;        /* the one before it */
    bool have_prev;
    int drops_in_row;

    bool in_open;
    uint16_t in_ef;
    uint16_t in_w[32];
    uint32_t in_n;
    uint64_t in_t0;             /* handler-started: always */

    ostate_t out;
    int attempt;                /* 1 first, 2 retransmission */
    bool out_test;
    uint64_t out_t0;
    bool out_t0_boundary;
    uint16_t sel_at_som;
    proto_link_t link_at_som;
    en_t en_at_som;
    uint64_t first_som_frame;
    uint16_t cur[32];
    unsigned cur_n;
    bool first_known;
    uint16_t first[32];
    unsigned first_n;
    bool ts_consumed;           /* this message already paid its T&S budget */
    bool reset_at_som;          /* a RESET GYRO had run before its SOM */
    uint64_t reset_frame_at_som;

    uint32_t tag[4];
    bool have_tag[4];

    proto_counters_t c;         /* the counters the model can predict */
    uint32_t perr_maybe, aborted_maybe;
    uint32_t calls, refused;    /* pio_tx_word calls by the protocol */
    uint32_t starts;            /* SOM/SOTM the INS sent */
    uint32_t rtrs_sent;         /* input transfers the INS accepted */
    uint32_t ec_acks, ec_naks;  /* ACK/NAK words from the EC */
    int alerts[ALERT_COUNT];
    char comms[64][12];         /* link changes to be recorded by DX COMMS */
    unsigned comms_n;
} model_t;

static model_t M;

/* context of the step being observed */
static bool s_in_frame;
static uint32_t s_call_words;   /* INS words in this step */
static uint16_t s_expect_ans;   /* RTR/ACK/NAK the current EC word must get */
static bool s_ans_done;
static bool s_rtr_answer;       /* the current EC word is an RTR to answer */
static uint32_t s_f_timeouts0, s_f_in_to, s_f_out_to;
static int s_wrap_depth;

/* transmit-queue mirror */
#define TXM (PIO_TX_QUEUE_BYTES + 8u)
static uint8_t s_txm[TXM];
static uint32_t s_txm_n;
static uint32_t s_written, s_discarded_bytes;
static uint32_t s_frames_whole;     /* frames whose last byte reached the peer */
static uint32_t s_frames_discarded; /* frames not wholly delivered: discarded */
static bool s_absent;
static bool s_unlimited;
static int s_reset_lines;       /* RESET GYRO lines waiting for the next frame */

/* actual alert and DX COMMS tallies */
static int s_alerts[ALERT_COUNT];
static unsigned s_comms_seen;

static const alert_id_t k_proto_alerts[] = {
    ALERT_INVALID_MSG_TYPE, ALERT_INVALID_WORD_COUNT, ALERT_INVALID_TEST_PATTERN,
    ALERT_EC_RESPONSE_TIMEOUT, ALERT_ATTN1_RECEIVED, ALERT_NAK_RECEIVED,
    ALERT_RETRANSMISSION_FAILED, ALERT_EC_COMMS_UP, ALERT_EC_COMMS_DOWN,
    ALERT_EC_COMMS_ENABLED, ALERT_SELECT_RECEIVED,
};

static const char *link_name(proto_link_t s)
{
    switch (s) {
    case PROTO_DOWN: return "DOWN";
    case PROTO_UP: return "UP";
    case PROTO_ENABLED: return "ENABLED";
    case PROTO_DISABLED: return "DISABLED";
    default: return "?";
    }
}

static void m_set_link(proto_link_t s)
{
    if (s == M.link) {
        return;
    }
    M.link = s;
    CHECK(M.comms_n < 64);
    snprintf(M.comms[M.comms_n++], sizeof M.comms[0], "%s", link_name(s));
}

static void drain_events(void)
{
    evt_t e;
    while (evt_pop(&e)) {
        if (e.kind == EVT_ALERT) {
            CHECK(e.code < ALERT_COUNT);
            s_alerts[e.code]++;
        } else if (e.kind == EVT_DX && e.code == DX_EV_COMMS) {
            CHECKM(s_comms_seen < M.comms_n, "DX COMMS record without a link change");
            CHECKM(strcmp(e.text, M.comms[s_comms_seen]) == 0, "DX COMMS record of another state");
            s_comms_seen++;
        }
    }
    CHECKM(evt_dropped() == 0, "events lost (the fuzzer drains after every step)");
}

/* Everything stops, the selection is forgotten (stop_link of docs/protocol.md). */
static void m_stop(proto_link_t to, bool out_counts)
{
    bool was_up = M.link == PROTO_UP || M.link == PROTO_ENABLED;
    if (M.out == O_WAIT_RTR || M.out == O_WAIT_ACK) {
        if (out_counts) {
            M.c.aborted++;
        }
    } else if (M.out == O_RETRANS_DUE) {
        M.aborted_maybe++;      /* a retransmission not yet started */
    }
    M.out = O_IDLE;
    M.en = EN_NONE;
    M.sotm_due = false;
    M.sel = 0;
    M.ts_budget = 0;
    M.drops_in_row = 0;
    bool was_disabled = M.link == PROTO_DISABLED;
    m_set_link(to);
    /* docs/protocol.md "Link states": raised when it was UP or ENABLED, and
     * on every change to DISABLED (ATTN4 or select 0 from DOWN too) */
    if (was_up || (to == PROTO_DISABLED && !was_disabled)) {
        M.alerts[ALERT_EC_COMMS_DOWN]++;
    }
}

static void m_failure(void)
{
    CHECK(M.out == O_WAIT_RTR || M.out == O_WAIT_ACK);
    if (M.en == EN_TEST) {
        /* 4.4 step 2: not retransmitted, DOWN */
        M.out = O_IDLE;
        m_stop(PROTO_DOWN, false);
        return;
    }
    if (M.attempt == 1) {
        M.c.retransmissions++;
        M.out = O_RETRANS_DUE;
        return;
    }
    M.out = O_IDLE;
    M.c.drops++;
    M.alerts[ALERT_RETRANSMISSION_FAILED]++;
    if (M.en == EN_TS || ++M.drops_in_row >= 2) {
        m_stop(PROTO_DOWN, false);
    }
}

static void m_success(void)
{
    CHECK(M.out == O_WAIT_ACK);
    unsigned type = M.cur[0] >> 8;
    M.c.acks_received++;
    M.c.msgs_sent[type & 7u]++;
    M.out = O_IDLE;
    M.drops_in_row = 0;
    if (M.en == EN_TEST) {
        M.en = EN_TS;           /* step 3: its SOM now or at a later frame */
        return;
    }
    if (M.en == EN_TS) {
        M.en = EN_NONE;
        m_set_link(PROTO_ENABLED);
        M.alerts[ALERT_EC_COMMS_ENABLED]++;
    }
}

/* 4.3, written from the ICD: 0 or the alert of the first failed check */
static int m_validate(void)
{
    unsigned want = M.in_ef == PIO_EF_SOTM ? 4u : 5u;
    unsigned N = type_words(want);
    const uint16_t *w = M.in_w;
    uint32_t n = M.in_n;
    if (n < 1 || (w[0] >> 8) != want || (want == 5u && n >= 3 && (w[2] & ~3u) != 0)) {
        return ALERT_INVALID_MSG_TYPE;
    }
    if ((w[0] & 0xFFu) != N || n != N) {
        return ALERT_INVALID_WORD_COUNT;
    }
    if (w[1] != 0xAAAA || w[N - 1] != 0x5555) {
        return ALERT_INVALID_TEST_PATTERN;
    }
    if (want == 4u) {
        for (unsigned i = 0; i < N; i++) {
            if (w[i] != k_test_msg[i]) {
                return ALERT_INVALID_TEST_PATTERN;
            }
        }
    }
    return 0;
}

static void m_open_input(uint16_t ef)
{
    if (M.in_open) {
        M.c.protocol_errors++;
    }
    M.in_open = true;
    M.in_ef = ef;
    M.in_n = 0;
    M.in_t0 = s_now;
    s_expect_ans = PIO_EF_RTR;
}

/* An EC word, before the protocol sees it: the model's transition and the
 * answer it must get. */
static void m_ec_word(pio_kind_t kind, uint16_t w)
{
    M.c.words_received++;
    s_expect_ans = 0;
    s_rtr_answer = false;
    if (M.link == PROTO_DISABLED &&
        (kind == PIO_DATA || (w != PIO_EF_ATTN2 && w != PIO_EF_SOTM))) {
        M.c.ignored++;
        return;
    }
    if (kind == PIO_DATA) {
        if (M.in_open) {
            if (M.in_n < 32) {
                M.in_w[M.in_n] = w;
            } else {
                M.c.excess_words++;
            }
            M.in_n++;
            M.in_t0 = s_now;
        } else {
            M.c.stray_data++;
        }
        return;
    }
    switch (w) {
    case PIO_EF_SOM:
        if (M.link == PROTO_ENABLED) {
            m_open_input(PIO_EF_SOM);
        } else {
            if (M.in_open) {
                M.c.protocol_errors++;
                M.in_open = false;
            }
            s_expect_ans = PIO_EF_NAK;
            M.c.naks_sent++;
        }
        break;
    case PIO_EF_SOTM:
        m_stop(PROTO_DOWN, true);
        m_open_input(PIO_EF_SOTM);
        break;
    case PIO_EF_EOM: {
        if (!M.in_open) {
            M.c.protocol_errors++;
            break;
        }
        M.in_open = false;
        int bad = m_validate();
        if (bad != 0) {
            s_expect_ans = PIO_EF_NAK;
            M.c.naks_sent++;
            M.alerts[bad]++;
        } else if (M.in_ef == PIO_EF_SOTM) {
            s_expect_ans = PIO_EF_ACK;
            M.c.acks_sent++;
            M.c.msgs_received[4]++;
            m_set_link(PROTO_UP);
            M.alerts[ALERT_EC_COMMS_UP]++;
            M.en = EN_TEST;
            M.sotm_due = true;
        } else if (M.link != PROTO_ENABLED) {
            s_expect_ans = PIO_EF_NAK;
            M.c.naks_sent++;
        } else {
            uint16_t id = M.in_w[2];
            s_expect_ans = PIO_EF_ACK;
            M.c.acks_sent++;
            M.c.msgs_received[5]++;
            if (id == 0) {
                /* interface.md 3.5: disables unconditionally, also with
                 * no selection in force */
                M.in_open = false;
                m_stop(PROTO_DISABLED, true);
            } else if (id == M.sel) {
                /* identical: no change */
            } else {
                M.sel = id;
                M.alerts[ALERT_SELECT_RECEIVED]++;
            }
        }
        break;
    }
    case PIO_EF_RTR:
        if (M.out == O_WAIT_RTR) {
            M.out = O_SENDING;
            M.cur_n = 0;
            s_rtr_answer = true;
        } else {
            M.c.protocol_errors++;
        }
        break;
    case PIO_EF_ACK:
        M.ec_acks++;
        if (M.out == O_WAIT_ACK) {
            m_success();
        } else {
            M.c.protocol_errors++;
        }
        break;
    case PIO_EF_NAK:
        M.ec_naks++;
        if (M.out == O_WAIT_RTR || M.out == O_WAIT_ACK) {
            M.c.naks_received++;
            M.alerts[ALERT_NAK_RECEIVED]++;
            m_failure();
        } else {
            M.c.protocol_errors++;
        }
        break;
    case PIO_EF_ATTN1: {
        M.c.attn1_received++;
        bool out_open = M.out == O_WAIT_RTR || M.out == O_WAIT_ACK;
        if (!M.in_open && !out_open) {
            /* nothing open: a protocol error; during enabling (between
             * two steps) an implementation may also restart: m_adopt */
            M.perr_maybe++;
            break;
        }
        M.in_open = false;
        if (out_open) {
            M.c.aborted++;
            M.out = O_IDLE;
        }
        M.alerts[ALERT_ATTN1_RECEIVED]++;
        if (M.en != EN_NONE) {
            m_stop(PROTO_DOWN, false);
        }
        break;
    }
    case PIO_EF_ATTN2:
        M.c.attn2_received++;
        M.in_open = false;
        m_stop(PROTO_DOWN, true);
        break;
    case PIO_EF_ATTN4:
        M.c.attn4_received++;
        M.in_open = false;
        m_stop(PROTO_DISABLED, true);
        break;
    default:
        M.c.unknown_ef++;
        M.c.protocol_errors++;
        break;
    }
}

/* Where the ICD leaves a choice, take the INS's, if it is one of those
 * allowed; else a violation. */
static void m_adopt(pio_kind_t kind, uint16_t w, proto_link_t before)
{
    proto_link_t now = proto_link_state();
    if (now == M.link) {
        return;
    }
    if (kind == PIO_EF && w == PIO_EF_ATTN1 && before == PROTO_UP && M.link == PROTO_UP &&
        now == PROTO_DOWN) {
        /* ATTN1 between two enabling steps: restart allowed (and an
         * implementation may count the pending step as aborted) */
        M.perr_maybe--;
        M.aborted_maybe++;
        M.in_open = false;
        m_stop(PROTO_DOWN, false);
        drain_events();
        if (s_alerts[ALERT_ATTN1_RECEIVED] == M.alerts[ALERT_ATTN1_RECEIVED] + 1) {
            M.alerts[ALERT_ATTN1_RECEIVED]++;
        }
        return;
    }
}

/* ---- counters and state against the model ---- */

#define EQ(f) CHECKM(c->f == M.c.f, "counter " #f " differs from the model")

static void check_decoder(void)
{
    const pio_counters_t *p = pio_counters();
    CHECKM(s_exp_h == s_exp_t, "the decoder withheld a word the reference produced");
    CHECKM(p->rx_bytes == r_bytes, "rx_bytes differs from the bytes injected");
    CHECKM(p->rx_words == r_words, "rx_words differs from the reference decoder");
    CHECKM(p->link_errors == r_errors, "link errors differ from the reference decoder");
    CHECKM(p->rx_bytes - 4u * p->rx_words - p->link_errors == r_n,
           "decoder byte accounting: bytes neither word, link error nor held");
    CHECK(r_n < 4);
    CHECK(proto_counters()->words_received == p->rx_words);
}

static void sync_tx(void);

static void check_tx(void)
{
    sync_tx();
    const pio_counters_t *p = pio_counters();
    CHECK(p->tx_words == M.calls - M.refused);
    CHECK(p->tx_overflow == M.refused);
    CHECK(p->tx_errors == 0);
    CHECK(pio_tx_pending() == s_txm_n);
    CHECK(4u * p->tx_words == s_written + s_discarded_bytes + s_txm_n);
    /* every accepted word is delivered whole, discarded (counted, a torn
     * one included) or still queued (the front one maybe in part) */
    CHECKM(p->tx_discarded == s_frames_discarded, "tx_discarded differs from the words discarded");
    CHECK(p->tx_words == s_frames_whole + s_frames_discarded + (s_txm_n + 3u) / 4u);
}

static void check_events(void)
{
    drain_events();
    CHECKM(s_comms_seen == M.comms_n, "a link change without its DX COMMS record");
    s_comms_seen = M.comms_n = 0;       /* all matched */
    for (size_t i = 0; i < sizeof k_proto_alerts / sizeof k_proto_alerts[0]; i++) {
        alert_id_t a = k_proto_alerts[i];
        CHECKM(s_alerts[a] == M.alerts[a], "protocol alerts differ from the model");
    }
}

/* in_handler: inside pio_rx_isr, where the decoder's tallies are not final */
static void check_state(bool in_handler)
{
    const proto_counters_t *c = proto_counters();
    proto_link_t l = proto_link_state();
    CHECKM(l == PROTO_DOWN || l == PROTO_UP || l == PROTO_ENABLED || l == PROTO_DISABLED,
           "link state outside the four");
    CHECKM(l == M.link, "link state differs from the model");
    CHECK(((ins_status_word() & MSG_ST_COMMS_ENABLED) != 0) == (l == PROTO_ENABLED));
    CHECKM(proto_data_id() == 0 || l == PROTO_ENABLED, "a selection in force while not ENABLED");
    CHECK((proto_data_id() & ~3u) == 0);
    EQ(naks_sent);
    EQ(naks_received);
    EQ(acks_sent);
    EQ(acks_received);
    EQ(timeouts);
    EQ(retransmissions);
    EQ(drops);
    EQ(attn1_sent);
    EQ(attn1_received);
    EQ(attn2_received);
    EQ(attn4_received);
    EQ(ignored);
    EQ(unknown_ef);
    EQ(stray_data);
    EQ(excess_words);
    EQ(words_received);
    for (int i = 0; i < 8; i++) {
        EQ(msgs_sent[i]);
        EQ(msgs_received[i]);
    }
    CHECKM(c->protocol_errors >= M.c.protocol_errors &&
               c->protocol_errors <= M.c.protocol_errors + M.perr_maybe,
           "protocol_errors outside the model's bounds");
    CHECKM(c->aborted >= M.c.aborted && c->aborted <= M.c.aborted + M.aborted_maybe,
           "aborted outside the model's bounds");
    CHECK(c->words_sent + c->tx_overflow == M.calls);
    CHECK(c->tx_overflow == M.refused);
    /* relations between the INS's own counters, whatever the model says */
    CHECKM(c->acks_received + c->naks_received <= M.starts,
           "more ACK/NAK received than transfers that awaited one");
    CHECK(c->acks_received <= M.ec_acks && c->naks_received <= M.ec_naks);
    CHECKM(2u * c->retransmissions <= M.starts, "more retransmissions than messages");
    CHECK(c->drops <= c->retransmissions);
    CHECK(c->attn1_sent <= M.rtrs_sent);
    uint32_t sent = 0, rcvd = 0;
    for (int i = 0; i < 8; i++) {
        sent += c->msgs_sent[i];
        rcvd += c->msgs_received[i];
    }
    CHECK(sent == c->acks_received);
    CHECK(rcvd == c->acks_sent);
    check_tx();
    check_events();
    if (!in_handler) {
        check_decoder();
        CHECK(test_crit_depth() == 0);
    }
}

/* ---- the INS's words ---- */

static uint32_t gmt_of(uint64_t frame)
{
    return simtime_gmt_ms(GMT0_MS, frame);
}

static void m_frame_sync(void);

static void m_start_transfer(bool sotm)
{
    CHECKM(M.link == PROTO_ENABLED || (M.link == PROTO_UP && M.en != EN_NONE),
           "SOM/SOTM while not enabled or enabling");
    if (M.out == O_RETRANS_DUE) {
        CHECKM(!sotm, "the test message retransmitted");
        M.attempt = 2;
    } else {
        CHECKM(M.out == O_IDLE, "SOM/SOTM while a transfer is open");
        if (sotm) {
            CHECKM(M.sotm_due, "SOTM that is not step 2 of enabling");
            M.sotm_due = false;
        } else {
            CHECKM(M.en != EN_TEST, "SOM before step 2 of enabling was acknowledged");
            CHECKM(M.link == PROTO_ENABLED || M.en == EN_TS, "SOM while UP outside step 3");
        }
        M.attempt = 1;
        M.out_test = sotm;
        M.first_known = false;
        M.ts_consumed = false;
        M.sel_at_som = M.sel;
        M.link_at_som = M.link;
        M.en_at_som = M.en;
        M.first_som_frame = s_now;
        M.reset_at_som = M.have_reset;
        M.reset_frame_at_som = M.reset_frame;
#ifndef FUZZ_PROTO_NEWEST_IN_FRAME
        /* A SOM the frame starts in frame f may precede (proto_frame: the
         * expiry's next message before make_due) the message a RESET GYRO
         * of frame f asked for: that one is sent after it. See
         * /work/notes/fuzzproto-findings.md, finding 2. */
        if (s_in_frame && M.have_reset && M.reset_frame == s_now) {
            M.reset_at_som = M.have_prev;
            M.reset_frame_at_som = M.reset_prev;
        }
#endif
    }
    CHECKM(proto_counters()->retransmissions == M.c.retransmissions,
           "retransmissions counted differently from the SOMs sent");
    M.out = O_WAIT_RTR;
    M.out_t0 = s_now;
    M.out_t0_boundary = s_in_frame;
}

static void check_tag(unsigned type, uint32_t tag, bool same_message)
{
    uint32_t period = type == 1 ? PROTO_ATT_PERIOD : PROTO_NAV_PERIOD;
    CHECKM(tag <= gmt_of(s_now), "time tag in the future");
    uint64_t oldest = M.first_som_frame > period ? M.first_som_frame - period : 0;
    CHECKM(tag >= gmt_of(oldest), "message older than one period at its SOM (stale data)");
    if (M.have_tag[type]) {
        if (same_message) {
            CHECK(tag == M.tag[type]);
        } else {
            CHECKM(tag > M.tag[type], "time tags not increasing (a message sent again?)");
        }
    }
    M.tag[type] = tag;
    M.have_tag[type] = true;
}

static void m_message_sent(void)
{
    const uint16_t *w = M.cur;
    unsigned n = M.cur_n;
    CHECKM(n >= 1, "EOM without words");
    unsigned type = w[0] >> 8;
    unsigned N = type_words(type);
    CHECKM(N != 0 && (w[0] & 0xFFu) == N && n == N, "message header/word count wrong");
    CHECKM(w[1] == 0xAAAA && w[N - 1] == 0x5555, "message test words wrong");
    bool same = M.attempt == 2 && M.first_known;
    if (same) {
        CHECKM(n == M.first_n && memcmp(w, M.first, n * sizeof w[0]) == 0,
               "retransmission with other contents");
    }
    if (M.out_test) {
        CHECKM(type == 4 && memcmp(w, k_test_msg, sizeof k_test_msg) == 0,
               "SOTM followed by something else than the test message");
    } else {
        CHECKM(type >= 1 && type <= 3, "SOM followed by a type the INS does not send");
        if (M.link_at_som == PROTO_UP) {
            CHECKM(type == 3, "enabling step 3 is not time and status");
        }
        if (type == 1 || type == 2) {
            CHECKM(M.link_at_som == PROTO_ENABLED && (M.sel_at_som & type) != 0,
                   "periodic message of a type not selected");
            check_tag(type, (uint32_t)w[2] << 16 | w[3], same);
            if (type == 2) {
                CHECK((w[13] & MSG_ST_RESERVED_MASK) == 0);
                CHECK(((w[13] & MSG_ST_SEA_MASK) >> MSG_ST_SEA_SHIFT) == SEA);
            }
        } else {
            uint32_t gmt = (uint32_t)w[2] << 16 | w[3];
            CHECKM(gmt <= gmt_of(s_now), "time and status GMT in the future");
            if (!same && !M.ts_consumed) {
                if (M.en_at_som == EN_TS) {
                    CHECKM(w[8] == 0, "enabling time and status with a selection in force");
                    CHECK((w[6] & MSG_ST_COMMS_ENABLED) == 0);
                } else {
                    CHECKM(M.ts_budget > 0, "time and status message nobody asked for");
                    M.ts_budget--;
                    CHECK((w[6] & MSG_ST_COMMS_ENABLED) != 0);
                    /* 4.2: the newest data wins (the last RESET GYRO's) */
                    CHECKM(!M.reset_at_som || gmt >= gmt_of(M.reset_frame_at_som),
                           "time and status older than the last RESET GYRO before its SOM");
                }
                M.ts_consumed = true;
                if (M.have_tag[3]) {
                    CHECKM(gmt >= M.tag[3], "time and status GMT going backwards");
                }
                M.tag[3] = gmt;
                M.have_tag[3] = true;
            }
            CHECK((w[6] & MSG_ST_RESERVED_MASK) == 0);
            CHECK(((w[6] & MSG_ST_SEA_MASK) >> MSG_ST_SEA_SHIFT) == SEA);
            CHECK((w[8] & ~3u) == 0);
        }
    }
    if (M.attempt == 1) {
        memcpy(M.first, w, n * sizeof w[0]);
        M.first_n = n;
        M.first_known = true;
    }
}

static void m_ins_word(pio_kind_t kind, uint16_t w)
{
    /* 4.6: not even an answer (the ACK of select 0 goes before it) */
    CHECKM(proto_link_state() != PROTO_DISABLED, "the INS sent a word while DISABLED");
    s_call_words++;
    bool answer = kind == PIO_EF && (w == PIO_EF_RTR || w == PIO_EF_ACK || w == PIO_EF_NAK);
    CHECKM(M.link != PROTO_DISABLED || (answer && s_expect_ans == w),
           "the INS sent a word while DISABLED (model)");
    if (s_in_frame) {
        if (kind == PIO_EF && w == PIO_EF_ATTN1) {
            /* input T_RESP expiry (4.1): counted before it is sent */
            CHECKM(M.in_open, "ATTN1 sent with no input transfer open");
            CHECKM(s_f_in_to == 0, "two input timeouts in one frame");
            CHECKM(s_now >= M.in_t0 + 5, "input T_RESP expired early");
            s_f_in_to++;
            M.in_open = false;
            M.c.timeouts++;
            M.c.attn1_sent++;
            M.alerts[ALERT_EC_RESPONSE_TIMEOUT]++;
            m_frame_sync();
            return;
        }
        m_frame_sync();
    }
    if (kind == PIO_DATA) {
        CHECKM(M.out == O_SENDING, "data word not in answer to an RTR");
        CHECKM(M.cur_n < 32, "message longer than 32 words");
        M.cur[M.cur_n++] = w;
        return;
    }
    if (answer) {
        CHECKM(!s_in_frame && s_expect_ans == w && !s_ans_done && s_call_words == 1,
               "RTR/ACK/NAK that is not the answer to the EC's word");
        s_ans_done = true;
        if (w == PIO_EF_RTR) {
            M.rtrs_sent++;
        }
        return;
    }
    switch (w) {
    case PIO_EF_SOM:
    case PIO_EF_SOTM:
        CHECKM(s_expect_ans == 0 || s_ans_done, "SOM/SOTM before the answer");
        m_start_transfer(w == PIO_EF_SOTM);
        M.starts++;
        break;
    case PIO_EF_EOM:
        CHECKM(M.out == O_SENDING, "EOM not in answer to an RTR");
        m_message_sent();
        M.out = O_WAIT_ACK;
        M.out_t0 = s_now;
        M.out_t0_boundary = s_in_frame;
        break;
    default:
        fail("the INS sent an EF it never sends (ATTN1 outside an input timeout, ATTN2, "
             "ATTN4 or unknown)", __LINE__);
    }
}

/* Output T_RESP expiries in the frame: the protocol counts each before it
 * acts (retransmission SOM, drop, DOWN); the input ones were seen as ATTN1. */
static void m_frame_sync(void)
{
    uint32_t d = proto_counters()->timeouts - s_f_timeouts0;
    CHECKM(d >= s_f_in_to + s_f_out_to, "timeouts counter went back");
    uint32_t pending = d - s_f_in_to - s_f_out_to;
    if (pending == 0) {
        return;
    }
    CHECKM(pending == 1 && s_f_out_to == 0, "two output timeouts in one frame");
    CHECKM(M.out == O_WAIT_RTR || M.out == O_WAIT_ACK, "output timeout with nothing awaited");
    CHECKM(s_now >= M.out_t0 + (M.out_t0_boundary ? 4u : 5u), "output T_RESP expired early");
    s_f_out_to = 1;
    M.c.timeouts++;
    M.alerts[ALERT_EC_RESPONSE_TIMEOUT]++;
    m_failure();
}

/* ---- the two observed hand-overs ---- */

void __wrap_proto_on_word(pio_kind_t kind, uint16_t word, uint64_t frame)
{
    CHECKM(s_wrap_depth == 0, "the protocol was re-entered");
    CHECKM(test_crit_depth() > 0, "protocol input without the link interrupt masked");
    CHECKM(!s_in_frame, "protocol input inside the frame (the test port never does it)");
    CHECKM(frame == s_now, "the handler's frame is not the frame now");
    CHECKM(s_exp_t != s_exp_h, "the decoder produced a word the reference did not");
    word_t e = s_exp[s_exp_t++ % EXPQ];
    CHECKM(e.kind == kind && e.word == word, "the decoder produced another word than the reference");
    s_wrap_depth++;
    trace_word("EC ->", kind, word);
    proto_link_t before = proto_link_state();
    s_call_words = 0;
    s_ans_done = false;
    m_ec_word(kind, word);
    __real_proto_on_word(kind, word, frame);
    if (s_expect_ans != 0) {
        CHECKM(s_ans_done, "no answer to the EC's word");
    }
    if (s_rtr_answer) {
        CHECKM(M.out == O_WAIT_ACK, "RTR not answered with the whole message and EOM");
    }
    m_adopt(kind, word, before);
    s_expect_ans = 0;
    s_rtr_answer = false;
    s_wrap_depth--;
    check_state(true);
}

static void take_written(void)
{
    uint8_t buf[PIO_TX_QUEUE_BYTES + 64];
    size_t n;
    while ((n = test_link_take(buf, sizeof buf)) > 0) {
        CHECKM(n <= s_txm_n, "the peer got bytes the queue never accepted");
        CHECKM(memcmp(buf, s_txm, n) == 0, "the peer got other bytes than the queued frames");
        uint32_t first_end = (s_txm_n + 3u) % 4u;   /* the front frame may be partly sent */
        if (n > first_end) {
            s_frames_whole += (uint32_t)(n - first_end - 1u) / 4u + 1u;
        }
        if (s_trace > 0) {
            fprintf(stderr, "%6llu   peer receives %zu bytes:", (unsigned long long)s_now, n);
            for (size_t i = 0; i < n && i < 24; i++) {
                fprintf(stderr, " %02X", buf[i]);
            }
            fprintf(stderr, "%s\n", n > 24 ? " ..." : "");
        }
        memmove(s_txm, s_txm + n, s_txm_n - n);
        s_txm_n -= (uint32_t)n;
        s_written += (uint32_t)n;
    }
}

/* The queue may also be pushed outside pio_tx_word (pio_tx_kick from a
 * port's port_link_service or TX interrupt): follow what reached the peer,
 * and a discard while nobody reads. */
static void sync_tx(void)
{
    take_written();
    uint32_t pend = pio_tx_pending();
    if (pend != s_txm_n) {
        CHECKM(s_absent && pend == 0, "the transmit queue lost words while a peer reads");
        s_discarded_bytes += s_txm_n;
        s_frames_discarded += (s_txm_n + 3u) / 4u;
        s_txm_n = 0;
    }
}

int __wrap_pio_tx_word(pio_kind_t kind, uint16_t word)
{
    CHECKM(test_crit_depth() > 0, "transmit without the link interrupt masked");
    sync_tx();
    trace_word(s_in_frame ? "<- INS(frame)" : "<- INS", kind, word);
    m_ins_word(kind, word);
    M.calls++;
    uint32_t pend0 = pio_tx_pending();
    int rc = __real_pio_tx_word(kind, word);
    CHECKM(rc == 0 || rc == -28, "pio_tx_word: an error other than -ENOSPC");
    if (rc == 0) {
        CHECK(s_txm_n + 4u <= TXM);
        encode(s_txm + s_txm_n, kind, word);
        s_txm_n += 4;
    } else {
        M.refused++;
        CHECKM(!s_absent && pend0 + 4u > PIO_TX_QUEUE_BYTES,
               "a word refused while the queue had room");
    }
    if (s_absent) {
        /* no reader: the queue is discarded, nothing kept for a later peer */
        CHECKM(pio_tx_pending() == 0, "words kept while no peer reads");
    }
    sync_tx();
    CHECK(pio_tx_pending() == s_txm_n);
    return rc;
}

/* ---- operations ---- */

static uint64_t s_frames_run;

static void inject(const uint8_t *b, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        ref_push(b[i]);
    }
    test_link_inject(b, n);
    CHECKM(s_exp_h == s_exp_t, "the decoder withheld a word the reference produced");
    check_state(false);
}

static void inject_word(pio_kind_t k, uint16_t w)
{
    uint8_t f[4];
    encode(f, k, w);
    inject(f, 4);
}

static void run_frame(void)
{
    uint64_t f = s_frames_run++;
    s_now = f;
    s_in_frame = true;
    s_call_words = 0;
    s_expect_ans = 0;
    s_f_timeouts0 = proto_counters()->timeouts;
    s_f_in_to = 0;
    s_f_out_to = 0;
    /* the command task runs first, four lines a frame */
    int lines = s_reset_lines < 4 ? s_reset_lines : 4;
    s_reset_lines -= lines;
    if (s_trace > 0 && lines > 0) {
        fprintf(stderr, "%6llu RESET GYRO x%d [%s]\n", (unsigned long long)f, lines,
                link_name(M.link));
    }
    if (M.link == PROTO_ENABLED && lines > 0) {
        M.ts_budget += (uint32_t)lines;
        M.reset_prev = M.reset_frame;
        M.have_prev = M.have_reset;
        M.reset_frame = f;
        M.have_reset = true;
    }
    ins_frame(NULL, f);
    sync_tx();
    m_frame_sync();
    s_in_frame = false;
    /* T_RESP never runs longer than 12.80 ms: expired by n + 5 */
    CHECKM(!M.in_open || s_now < M.in_t0 + 5, "input T_RESP did not expire");
    CHECKM(!(M.out == O_WAIT_RTR || M.out == O_WAIT_ACK) || s_now < M.out_t0 + 5,
           "output T_RESP did not expire");
    CHECKM(M.out != O_SENDING, "an RTR left unanswered over a frame");
#ifdef FUZZ_PROTO_TX_LIVENESS
    /* words queued while the peer was full go out once it takes them */
    take_written();
    CHECKM(!s_unlimited || s_absent || pio_tx_pending() == 0,
           "words stay queued although the peer takes them");
#endif
    check_state(false);
}

static void run_frames(unsigned n)
{
    for (unsigned i = 0; i < n && s_frames_run < MAX_FRAMES; i++) {
        run_frame();
    }
}

typedef struct {
    const uint8_t *p;
    size_t n;
} rd_t;

static uint8_t rd8(rd_t *r)
{
    if (r->n == 0) {
        return 0;
    }
    r->n--;
    return *r->p++;
}

static uint16_t rd16(rd_t *r)
{
    uint16_t hi = rd8(r);
    return (uint16_t)(hi << 8 | rd8(r));
}

static const uint16_t k_efs[9] = {PIO_EF_SOM, PIO_EF_SOTM, PIO_EF_RTR, PIO_EF_EOM, PIO_EF_ACK,
                                  PIO_EF_NAK, PIO_EF_ATTN1, PIO_EF_ATTN2, PIO_EF_ATTN4};

static void send_words(const uint16_t *w, unsigned n)
{
    for (unsigned i = 0; i < n; i++) {
        inject_word(PIO_DATA, w[i]);
    }
}

/* One answer of the EC: 0 at once, 1 three frames late (still within
 * T_RESP), 2 NAK, 3 none (a frame passes). */
static void ec_answer(unsigned a, uint16_t ef)
{
    if (a == 1) {
        ostate_t o = M.out;
        for (int i = 0; i < 3 && M.out == o && s_frames_run < MAX_FRAMES; i++) {
            run_frame();
        }
        if (M.out != o) {
            return;             /* it timed out or was restarted meanwhile */
        }
    }
    if (a <= 1) {
        inject_word(PIO_EF, ef);
    } else if (a == 2) {
        inject_word(PIO_EF, PIO_EF_NAK);
    } else {
        run_frame();
    }
}

/* A well-behaved (or not) EC for a few rounds: answer the INS's open
 * transfer as the policy says (bits 0-1 for RTR, 2-3 for ACK), else let a
 * frame pass. */
static void auto_ec(uint8_t p, unsigned rounds)
{
    for (unsigned r = 0; r < rounds && s_frames_run < MAX_FRAMES; r++) {
        if (M.out == O_WAIT_RTR) {
            ec_answer(p & 3u, PIO_EF_RTR);
        } else if (M.out == O_WAIT_ACK) {
            ec_answer((p >> 2) & 3u, PIO_EF_ACK);
        } else {
            run_frame();
        }
    }
}

static void op_select(uint8_t s)
{
    uint16_t w[6] = {0x0504, 0xAAAA, (uint16_t)(s & 7u), 0x5555, 0x5555, 0x5555};
    unsigned n = 4;
    if (s & 0x08) {
        n = 3;                  /* one word short */
    } else if (s & 0x10) {
        n = 5;                  /* one too many */
    }
    if (s & 0x20) {
        w[1] = 0xAAAB;          /* bad test word */
    }
    if (s & 0x40) {
        inject_word(PIO_EF, PIO_EF_SOM);
    }
    send_words(w, n);
    if (s & 0x80) {
        inject_word(PIO_EF, PIO_EF_EOM);
    }
}

static void op_ec_test(uint8_t c)
{
    uint16_t w[11];
    memcpy(w, k_test_msg, sizeof w);
    if (c >= 0xC0) {
        w[c % 11u] ^= (uint16_t)(1u << ((c >> 2) & 15u));
    }
    send_words(w, 11);
}

static void op_enable(uint8_t p)
{
    inject_word(PIO_EF, PIO_EF_SOTM);
    send_words(k_test_msg, 11);
    inject_word(PIO_EF, PIO_EF_EOM);
    auto_ec(0, p & 0x80 ? 8 : 6);      /* RTR and ACK: steps 2 and 3 */
    if (p & 1u) {
        /* and select: SOM, 4 words, EOM */
        op_select((uint8_t)(0xC0 | ((p >> 1) & 3u)));
    }
}

static void op_link(rd_t *r)
{
    uint8_t b = rd8(r);
    switch (b & 3u) {
    case 0:
        test_link_set_capacity((size_t)-1);
        s_unlimited = true;
        test_link_set_absent(false);
        s_absent = false;
        break;
    case 1:
        test_link_set_capacity(0);
        s_unlimited = false;
        break;
    case 2:
        test_link_set_capacity(rd8(r));
        s_unlimited = false;
        break;
    default:
        s_absent = !s_absent;
        test_link_set_absent(s_absent);
        break;
    }
}

static void op_split(rd_t *r)
{
    uint8_t b = rd8(r);
    uint8_t f[4];
    encode(f, (b & 1u) ? PIO_EF : PIO_DATA, rd16(r));
    unsigned at = 1u + ((b >> 1) % 3u);
    inject(f, at);
    if (b & 0x10) {
        run_frames(1u + ((b >> 5) & 7u));
    }
    inject(f + at, 4u - at);
}

static void op_burst(rd_t *r)
{
    uint8_t hdr = rd8(r);
    unsigned n = 1u + (hdr & 15u);
    uint8_t buf[16 * 4];
    for (unsigned i = 0; i < n; i++) {
        uint8_t k = rd8(r);
        uint16_t w = k & 0x80 ? k_efs[k % 9u] : rd16(r);
        encode(buf + 4 * i, k & 0x80 ? PIO_EF : PIO_DATA, w);
    }
    inject(buf, 4u * n);    /* several words in one handler call */
}

static void reset(void)
{
    memset(&M, 0, sizeof M);
    M.link = PROTO_DOWN;
    r_n = 0;
    r_errors = r_words = r_bytes = 0;
    s_exp_h = s_exp_t = 0;
    s_in_frame = false;
    s_wrap_depth = 0;
    s_txm_n = 0;
    s_written = s_discarded_bytes = 0;
    s_frames_whole = s_frames_discarded = 0;
    s_absent = false;
    s_unlimited = true;
    s_reset_lines = 0;
    memset(s_alerts, 0, sizeof s_alerts);
    s_comms_seen = 0;
    s_frames_run = 0;
    s_now = 0;
    s_op = 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (s_trace < 0) {
        const char *t = getenv("FUZZ_PROTO_TRACE");
        s_trace = t != NULL && t[0] == '1';
    }
    reset();
    if (port_link_open("loop") != 0) {
        abort();
    }
    uint8_t junk[4096];
    while (test_link_take(junk, sizeof junk) > 0) {
    }
    ins_config_t cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.sea_state = SEA;
    cfg.gmt0_ms = GMT0_MS;
    if (ins_init(&cfg, MSG_BW_IBIT_RUN, NULL) != 0) {
        abort();
    }
    /* initialization's records: the first DX COMMS is DOWN */
    evt_t e;
    while (evt_pop(&e)) {
    }
    run_frame();

    rd_t r = {data, size};
    while (r.n > 0 && s_op < MAX_OPS && s_frames_run < MAX_FRAMES) {
        uint8_t op = rd8(&r);
        s_op++;
        switch (op % 18u) {
        case 0: {               /* raw bytes, one handler call */
            uint8_t buf[64];
            unsigned n = 1u + (rd8(&r) & 63u);
            for (unsigned i = 0; i < n; i++) {
                buf[i] = rd8(&r);
            }
            inject(buf, n);
            break;
        }
        case 1:                 /* a known EF */
            inject_word(PIO_EF, k_efs[rd8(&r) % 9u]);
            break;
        case 2:                 /* any EF code */
            inject_word(PIO_EF, rd16(&r));
            break;
        case 3:                 /* a data word */
            inject_word(PIO_DATA, rd16(&r));
            break;
        case 4: {               /* a frame with one byte broken */
            uint8_t b = rd8(&r);
            uint8_t f[4];
            encode(f, (b & 1u) ? PIO_EF : PIO_DATA, rd16(&r));
            uint8_t x = rd8(&r);
            f[(b >> 1) & 3u] ^= x != 0 ? x : 0x01;
            inject(f, 4);
            break;
        }
        case 5:                 /* a few frames */
            run_frames(1u + (rd8(&r) & 7u));
            break;
        case 6:                 /* many frames */
            run_frames(8u * (1u + (rd8(&r) & 63u)));
            break;
        case 7:                 /* the EC's test message words */
            op_ec_test(rd8(&r));
            break;
        case 8:                 /* select data words (SOM/EOM optional) */
            op_select(rd8(&r));
            break;
        case 9: {               /* the EC answers for a few rounds */
            uint8_t p = rd8(&r);
            auto_ec(p, (p >> 4) + 1u);
            break;
        }
        case 10:                /* the whole enabling sequence */
            op_enable(rd8(&r));
            break;
        case 11:                /* one frame split across handler calls */
            op_split(&r);
            break;
        case 12:                /* the peer: full, limited, absent, normal */
            op_link(&r);
            break;
        case 13:                /* RESET GYRO at the next frame */
            if (ins_submit_line("RESET GYRO") == 0) {
                s_reset_lines++;
            }
            break;
        case 14:                /* a burst of words in one handler call */
            op_burst(&r);
            break;
        case 15: {              /* garbage then a known EF in one call */
            uint8_t g = rd8(&r);
            uint8_t buf[12];
            unsigned n = g & 7u;
            for (unsigned i = 0; i < n; i++) {
                buf[i] = rd8(&r);
            }
            encode(buf + n, PIO_EF, k_efs[(g >> 3) % 9u]);
            inject(buf, n + 4u);
            break;
        }
        case 16: {              /* frames until the INS opens a transfer */
            unsigned n = 8u * (1u + rd8(&r));
            for (unsigned i = 0; i < n && M.out != O_WAIT_RTR && s_frames_run < MAX_FRAMES; i++) {
                run_frame();
            }
            break;
        }
        default: {              /* the EC answers for many rounds */
            uint8_t p = rd8(&r);
            auto_ec(p, 16u * ((p >> 4) + 1u));
            break;
        }
        }
    }
    /* the end: let the timers run out, everything must settle */
    run_frames(8);
    check_state(false);
    if (s_trace > 0) {
        const proto_counters_t *c = proto_counters();
        const pio_counters_t *p = pio_counters();
        fprintf(stderr,
                "end: frames %llu link %s | sent att %u nav %u ts %u test %u | rcvd test %u "
                "sel %u | acks rx %u naks rx %u tx %u | timeouts %u retr %u drops %u "
                "aborted %u replaced %u | attn1 rx %u tx %u attn2 %u attn4 %u | ignored %u "
                "perr %u unknown %u stray %u excess %u | link errors %u rx words %u "
                "tx words %u overflow %u blocked %u discarded %u\n",
                (unsigned long long)s_frames_run, proto_link_name(proto_link_state()),
                c->msgs_sent[1], c->msgs_sent[2], c->msgs_sent[3], c->msgs_sent[4],
                c->msgs_received[4], c->msgs_received[5], c->acks_received, c->naks_received,
                c->naks_sent, c->timeouts, c->retransmissions, c->drops, c->aborted,
                c->replaced, c->attn1_received, c->attn1_sent, c->attn2_received,
                c->attn4_received, c->ignored, c->protocol_errors, c->unknown_ef,
                c->stray_data, c->excess_words, p->link_errors, p->rx_words, p->tx_words,
                p->tx_overflow, p->tx_blocked, p->tx_discarded);
    }
    return 0;
}
