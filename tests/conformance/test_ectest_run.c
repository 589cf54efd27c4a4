/* Conformance: the acceptance run itself (src/ectest/ectest.c,
 * docs/ec-acceptance.md) in virtual time, against an EC scripted here that
 * does its duties as docs/ec-acceptance.md reads interface.md: every case
 * passes. Then against ECs that each break one duty: exactly the cases of
 * that duty fail. Deterministic (frame time), so it judges the run's logic
 * apart from any host's real-time noise; tests/e2e/ectest_*.sh run it in
 * real time against tools/ecsim.
 *
 * The EC acts between frames, as a fast peer would: it reads what the INS
 * wrote and answers at once (its answers reach the INS's handler at once,
 * which may answer again). Its timers count frames: T_RESP 5 frames (the
 * INS's at least), a failed enabling retried after 1 s, silence (no message
 * for 0.5 s with attitude selected) and UP without ENABLED for 1 s start
 * enabling over. */
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "echarness.h"
#include "ectest.h"
#include "ins.h"
#include "proto.h"
#include "tcheck.h"
#include "test_port.h"

#define FRAMES_PER_S 390u               /* 390.625 */
#define EC_T_RESP 5u                    /* frames */

/* One duty of the EC broken each (several may be combined). */
typedef struct {
    bool ack_everything;    /* validates nothing: ACKs bad messages */
    bool hasty_retry;       /* retransmits its select data 1 frame after no ACK */
    bool deaf_to_silence;   /* never notices a dropped link */
    bool never_starts;      /* never enables the link */
    unsigned bad_test_at;   /* the test message of this enabling (1: the first) has a wrong word */
    bool no_rtr_ins_test;   /* does not answer the INS's first SOTM */
    bool attn1_ins_test;    /* answers the EOM of the INS's first test message with ATTN1 */
    bool nak_ts;            /* NAKs the first time and status message */
    bool nak_range;         /* NAKs a message with ROLL out of its valid range */
    bool no_ack_after_nak;  /* after a NAK of its own, leaves the next EOM unanswered */
    bool no_ack_again;      /* leaves a message identical to the last it ACKed unanswered */
    bool no_script;         /* never changes its selection */
    bool reserved_select;   /* its first scripted selection is 0x0007 */
    bool chatter_disabled;  /* sends a SOM while disabled */
    bool stays_disabled;    /* does not enable again after select 0 */
    bool som_first;         /* after its enabling failed, select data first */
    bool no_retry;          /* never tries again after an unanswered transfer */
    bool quiet_after_first; /* selects nothing from its second enabling on */
    unsigned die_at_ms;     /* stops doing anything this long after the start (0: never) */
    unsigned die_up_at;     /* stops doing anything when UP in this enabling (0: never) */
    bool stuck_after_nak;   /* after NAKing the INS's test message, never starts over */
    bool stray_words;       /* three data words outside any transfer, once */
    bool babble_only;       /* (with never_starts) one stray data word, and nothing else */
    bool flood_rtr;         /* 600 RTRs at once, 3 s after the first ENABLED */
    bool attn4_off;         /* disables with ATTN4 rather than select data 0x0000 */
    bool nak_after_select;  /* NAKs the first attitude message after its first new selection */
    bool no_test_words;     /* from its second enabling on, no words after RTR to its SOTM */
    bool nak_all_att;       /* NAKs every attitude message */
    bool attn2_first;       /* enables again from DISABLED with ATTN2 before its SOTM */
    /* from quirk_from_ms after the first ENABLED: every quirk_every-th INS
     * periodic transfer (1: each), quirk_n of them, gets the quirk */
    enum { Q_NONE = 0, Q_NORTR, Q_NOACK, Q_NAK } quirk;
    unsigned quirk_from_ms, quirk_every, quirk_n;
    unsigned stall_sel_at_ms;   /* select data then: after RTR, 3 words and no EOM */
    bool validate_half;     /* ACKs every other invalid message (validates half the time) */
    bool nav_unchecked;     /* validates every message but those headed as navigation */
    bool retry_forever;     /* sends its select data again after every NAK, without end */
    bool stray_eom;         /* one EOM with no transfer of its own open, once */
    bool drop_after_attn1;  /* takes an ATTN1 to its select data as the end of it */
} ec_bad_t;

typedef struct {
    enum { E_DOWN, E_UP, E_ENABLED, E_DISABLED } st;
    ec_bad_t bad;
    /* input (INS -> EC) */
    bool in_open;
    uint16_t in_ef, w[40];
    unsigned n;
    uint64_t in_deadline;
    /* output (EC -> INS): the test message or select data */
    enum { O_IDLE, O_RTR, O_ACK } out;
    msg_buf_t cur;
    bool cur_test;
    uint16_t cur_sel;
    int attempt;
    uint64_t out_deadline;
    bool sel_pending;       /* select data to send once ENABLED */
    uint16_t sel_next;
    uint16_t sel_in_force;
    bool got_test;
    uint64_t t_state, last_msg, retry_at, first_enabled;
    unsigned script;        /* selection script steps done */
    unsigned enablings, ins_tests, ts_seen;
    bool nak_just_sent, chattered, strayed, flooded, reselected, stuck, nak_next_att, dead;
    bool eom_strayed;
    msg_buf_t last_acked[8];
    unsigned quirk_seen, quirk_done, invalid_seen;
    bool stalled;
} ec_t;

static ec_t E;

static uint64_t now(void)
{
    return h_now();
}

static void set_state(int s)
{
    E.st = s;
    E.t_state = now();
}

static void out_start(void)
{
    h_send_ef(E.cur_test ? PIO_EF_SOTM : PIO_EF_SOM);
    E.out = O_RTR;
    E.out_deadline = now() + EC_T_RESP;
}

static void enable_start(void)
{
    if (E.bad.attn2_first && E.st == E_DISABLED) {
        h_send_ef(PIO_EF_ATTN2);        /* allowed while disabled (4.6) */
    }
    E.in_open = false;
    E.got_test = false;
    E.sel_in_force = 0;
    E.retry_at = 0;
    set_state(E_DOWN);
    msg_build_test(&E.cur);
    if (E.bad.bad_test_at != 0 && E.enablings + 1u == E.bad.bad_test_at) {
        E.cur.w[5] ^= 1u;
    }
    E.enablings++;
    E.cur_test = true;
    E.attempt = 0;
    out_start();
}

static void send_select(uint16_t sel)
{
    msg_build_select(&E.cur, sel);
    E.cur_test = false;
    E.cur_sel = sel;
    E.attempt = 0;
    out_start();
}

static void retry_later(void)
{
    E.out = O_IDLE;
    set_state(E_DOWN);
    E.retry_at = E.bad.no_retry ? 0 : now() + FRAMES_PER_S;
    if (E.bad.som_first) {
        E.retry_at = 0;
        send_select(MSG_SEL_ATTITUDE);  /* to a link that is not enabled */
        E.retry_at = now() + FRAMES_PER_S;
    }
}

static void out_failed(void)
{
    if (E.cur_test) {
        retry_later();
        return;
    }
    if (E.bad.no_retry) {
        E.out = O_IDLE;
        return;
    }
    if (E.attempt == 0 || E.bad.retry_forever) {
        E.attempt = 1;
        out_start();
        return;
    }
    E.out = O_IDLE;         /* dropped */
}

static bool valid(void)
{
    uint8_t type = E.n >= 1 ? (uint8_t)(E.w[0] >> 8) : 0;
    bool fits = E.in_ef == PIO_EF_SOTM ? type == MSG_TYPE_TEST
                : (type == MSG_TYPE_ATTITUDE || type == MSG_TYPE_NAV ||
                   type == MSG_TYPE_TIME_STATUS);
    if (!fits) {
        return false;
    }
    unsigned N = msg_type_words(type);
    if ((E.w[0] & 0xFFu) != N || E.n != N || E.w[1] != MSG_TEST_WORD_FIRST ||
        E.w[N - 1] != MSG_TEST_WORD_LAST) {
        return false;
    }
    if (type == MSG_TYPE_TEST) {
        for (unsigned i = 0; i < N; i++) {
            if (E.w[i] != msg_test_word(i)) {
                return false;
            }
        }
    }
    if (E.bad.nak_range && type == MSG_TYPE_ATTITUDE) {
        msg_buf_t m;
        memcpy(m.w, E.w, sizeof m.w[0] * N);
        m.n = (uint8_t)N;
        double roll;
        if (msg_get_field(&m, MSG_F_ROLL, &roll) == 0 && (roll > 31.0 || roll < -31.0)) {
            return false;
        }
    }
    return true;
}

/* this INS periodic transfer (at its SOM for Q_NORTR, else at its EOM)
 * gets the EC's quirk q */
static bool quirk_hits(int q)
{
    uint64_t t = now();
    if ((int)E.bad.quirk != q || E.first_enabled == 0 || E.quirk_done >= E.bad.quirk_n ||
        (t - E.first_enabled) * 256u < E.bad.quirk_from_ms * 100u) {
        return false;
    }
    unsigned every = E.bad.quirk_every != 0u ? E.bad.quirk_every : 1u;
    if (E.quirk_seen++ % every != 0u) {
        return false;
    }
    E.quirk_done++;
    return true;
}

/* the EC's answer to an EOM, or 0 for none (its misbehaviours) */
static uint16_t answer_eom(uint8_t type)
{
    bool was_nak = E.nak_just_sent;
    E.nak_just_sent = false;
    if (E.bad.no_ack_after_nak && was_nak) {
        return 0;
    }
    if (type == MSG_TYPE_TEST && E.st == E_UP && E.ins_tests++ == 0 &&
        (E.bad.no_rtr_ins_test || E.bad.attn1_ins_test)) {
        return E.bad.attn1_ins_test ? PIO_EF_ATTN1 : 0;
    }
    if (type == MSG_TYPE_TIME_STATUS && E.bad.nak_ts && E.ts_seen++ == 0) {
        return PIO_EF_NAK;
    }
    if ((type == MSG_TYPE_ATTITUDE || type == MSG_TYPE_NAV) && E.st == E_ENABLED) {
        if (quirk_hits(Q_NOACK)) {
            return 0;
        }
        if (quirk_hits(Q_NAK)) {
            return PIO_EF_NAK;
        }
    }
    if (type == MSG_TYPE_ATTITUDE && E.bad.nak_all_att) {
        return PIO_EF_NAK;
    }
    if (type == MSG_TYPE_ATTITUDE && E.nak_next_att) {
        E.nak_next_att = false;
        return PIO_EF_NAK;
    }
    if (E.bad.no_ack_again && type < 8 && E.n <= MSG_MAX_WORDS &&
        memcmp(E.last_acked[type].w, E.w, E.n * sizeof E.w[0]) == 0) {
        return 0;
    }
    return PIO_EF_ACK;
}

static void on_eom(void)
{
    if (!E.in_open) {
        return;
    }
    E.in_open = false;
    bool skip = E.bad.validate_half && !valid() && E.invalid_seen++ % 2u == 1u;
    skip = skip || (E.bad.nav_unchecked && E.n >= 1 && (E.w[0] >> 8) == MSG_TYPE_NAV);
    if (!E.bad.ack_everything && !skip && !valid()) {
        h_send_ef(PIO_EF_NAK);
        E.nak_just_sent = true;
        if (E.bad.stuck_after_nak && E.in_ef == PIO_EF_SOTM) {
            E.stuck = true;
        }
        return;
    }
    uint8_t type = (uint8_t)(E.w[0] >> 8);
    uint16_t a = answer_eom(type);
    if (a != PIO_EF_ACK) {
        if (a != 0) {
            h_send_ef(a);
        }
        return;
    }
    h_send_ef(PIO_EF_ACK);
    if (type < 8) {
        memcpy(E.last_acked[type].w, E.w, sizeof E.w[0] * (E.n <= MSG_MAX_WORDS ? E.n : 0));
    }
    if (type == MSG_TYPE_TEST && E.st == E_UP) {
        E.got_test = true;
    } else if (type == MSG_TYPE_TIME_STATUS && E.st == E_UP && E.got_test) {
        set_state(E_ENABLED);
        E.last_msg = now();
        if (E.first_enabled == 0) {
            E.first_enabled = now();
        }
        E.sel_pending = !E.bad.quiet_after_first || E.enablings <= 1;
        E.sel_next = MSG_SEL_ATTITUDE | MSG_SEL_NAV;
    } else if (type == MSG_TYPE_ATTITUDE || type == MSG_TYPE_NAV) {
        E.last_msg = now();
    }
}

static void on_word(pio_kind_t k, uint16_t w)
{
    if (k == PIO_DATA) {
        if (E.in_open && E.n < 40) {
            E.w[E.n++] = w;
            E.in_deadline = now() + EC_T_RESP;
        }
        return;
    }
    switch (w) {
    case PIO_EF_SOM:
    case PIO_EF_SOTM:
        if (E.st == E_DOWN || E.st == E_DISABLED) {
            return;
        }
        if (w == PIO_EF_SOTM && E.st == E_UP && E.bad.no_rtr_ins_test && E.ins_tests++ == 0) {
            return;     /* the INS's first test message: no RTR */
        }
        if (w == PIO_EF_SOM && E.st == E_ENABLED && quirk_hits(Q_NORTR)) {
            return;
        }
        E.in_open = true;
        E.in_ef = w;
        E.n = 0;
        E.in_deadline = now() + EC_T_RESP;
        h_send_ef(PIO_EF_RTR);
        break;
    case PIO_EF_EOM:
        on_eom();
        break;
    case PIO_EF_RTR:
        if (E.out == O_RTR && E.cur_test && E.bad.no_test_words && E.enablings >= 2) {
            E.out = O_ACK;          /* says nothing more: the INS's T_RESP runs out */
            E.out_deadline = now() + 4u * EC_T_RESP;
        } else if (E.out == O_RTR && !E.cur_test && E.bad.stall_sel_at_ms != 0u &&
                   !E.stalled && (now() - E.first_enabled) * 256u >= E.bad.stall_sel_at_ms * 100u) {
            E.stalled = true;       /* 3 words, then nothing: the INS's T_RESP runs out */
            h_send_words(E.cur.w, 3);
            E.out = O_ACK;
            E.out_deadline = now() + 4u * EC_T_RESP;
        } else if (E.out == O_RTR) {
            h_send_words(E.cur.w, E.cur.n);
            h_send_ef(PIO_EF_EOM);
            E.out = O_ACK;
            E.out_deadline = now() + (E.bad.hasty_retry && !E.cur_test ? 1u : EC_T_RESP);
        }
        break;
    case PIO_EF_ACK:
        if (E.out == O_ACK) {
            E.out = O_IDLE;
            if (E.cur_test) {
                set_state(E_UP);
                E.dead = E.dead || (E.bad.die_up_at != 0 && E.enablings == E.bad.die_up_at);
            } else {
                E.nak_next_att = E.bad.nak_after_select && E.script == 1 && E.cur_sel != 0 &&
                                 E.cur_sel != E.sel_in_force;
                E.sel_in_force = E.cur_sel;
                E.last_msg = now();
                if (E.cur_sel == 0) {
                    set_state(E_DISABLED);
                    E.retry_at = E.bad.stays_disabled ? 0 : now() + FRAMES_PER_S / 2u;
                }
            }
        }
        break;
    case PIO_EF_NAK:
        if (E.out == O_RTR && !E.cur_test) {
            enable_start();         /* a SOM refused: the INS is not ENABLED */
        } else if (E.out != O_IDLE) {
            out_failed();
        }
        break;
    case PIO_EF_ATTN1:
        if (E.out == O_ACK) {
            if (E.cur_test) {
                retry_later();
            } else if (E.bad.drop_after_attn1) {
                E.out = O_IDLE;
            } else {
                out_failed();       /* not delivered: sent again once */
            }
        }
        break;
    default:
        break;
    }
}

/* the misbehaviours that act by time */
static void ec_misbehave(uint64_t t)
{
    uint64_t since = E.first_enabled != 0 ? t - E.first_enabled : 0;
    if (E.bad.babble_only && !E.strayed) {
        E.strayed = true;
        h_send_data(0x0BAD);
    }
    if (E.bad.chatter_disabled && E.st == E_DISABLED && !E.chattered) {
        E.chattered = true;
        h_send_ef(PIO_EF_SOM);
    }
    if (E.bad.stray_words && E.first_enabled != 0 && since > 2u * FRAMES_PER_S && !E.strayed &&
        E.out == O_IDLE) {
        E.strayed = true;
        h_send_data(0x1234);
        h_send_data(0x5678);
        h_send_data(0x9ABC);
    }
    if (E.bad.stray_eom && E.first_enabled != 0 && since > 2u * FRAMES_PER_S && !E.eom_strayed &&
        E.out == O_IDLE) {
        E.eom_strayed = true;
        h_send_ef(PIO_EF_EOM);
    }
    if (E.bad.stall_sel_at_ms != 0u && E.first_enabled != 0 && !E.stalled && E.out == O_IDLE &&
        E.st == E_ENABLED && since * 256u >= E.bad.stall_sel_at_ms * 100u) {
        send_select(E.sel_in_force);    /* the same selection again: it stalls */
    }
    if (E.bad.flood_rtr && E.first_enabled != 0 && since > 3u * FRAMES_PER_S && !E.flooded) {
        E.flooded = true;
        for (int i = 0; i < 600; i++) {
            h_send_ef(PIO_EF_RTR);
        }
    }
}

/* what the INS wrote, until it has nothing more to say */
static void ec_react(void)
{
    h_word_t w;
    while (h_next(&w)) {
        if (!E.dead) {
            on_word(w.kind, w.word);
        }
    }
}

static void ec_tick(void)
{
    uint64_t t = now();
    E.dead = E.dead || (E.bad.die_at_ms != 0 && t * 256u >= E.bad.die_at_ms * 100u);
    if (E.dead) {
        return;
    }
    if (E.in_open && t >= E.in_deadline) {
        E.in_open = false;
        h_send_ef(PIO_EF_ATTN1);
    }
    if (E.out != O_IDLE && t >= E.out_deadline) {
        out_failed();
    }
    if (E.retry_at != 0 && t >= E.retry_at) {
        enable_start();
    }
    if (E.st == E_UP && t - E.t_state > FRAMES_PER_S && !E.stuck) {
        enable_start();
    }
    ec_misbehave(t);
    if (E.st == E_ENABLED && !E.bad.deaf_to_silence && (E.sel_in_force & MSG_SEL_ATTITUDE) &&
        t - E.last_msg > FRAMES_PER_S / 2u) {
        enable_start();
    }
    /* the selection script of docs/ec-acceptance.md, seconds after the first ENABLED */
    static const struct {
        unsigned at_s;
        uint16_t sel;
    } k_script[] = {{1, MSG_SEL_ATTITUDE}, {2, MSG_SEL_NAV}, {3, MSG_SEL_ATTITUDE | MSG_SEL_NAV},
                    {4, 0}};
    if (E.first_enabled != 0 && E.script < 4 && !E.bad.no_script &&
        !(E.bad.quiet_after_first && E.enablings >= 2) &&
        t - E.first_enabled >= k_script[E.script].at_s * FRAMES_PER_S && E.st == E_ENABLED &&
        E.out == O_IDLE) {
        E.sel_pending = true;
        E.sel_next = E.bad.reserved_select && E.script == 0 ? 0x0007u : k_script[E.script].sel;
        E.script++;
    }
    if (E.sel_pending && E.st == E_ENABLED && E.out == O_IDLE) {
        E.sel_pending = false;
        if (E.sel_next == 0 && E.bad.attn4_off) {
            h_send_ef(PIO_EF_ATTN4);
            set_state(E_DISABLED);
            E.sel_in_force = 0;
            E.retry_at = now() + FRAMES_PER_S / 2u;
        } else {
            send_select(E.sel_next);
        }
    }
}

static int print_sink(void *ctx, const char *s, size_t n)
{
    (void)ctx;
    return fwrite(s, 1, n, stdout) == n ? 0 : -1;
}

/* A hold-up of the host: at the first frame from this one (0: none) after
 * which the INS has written words, 40 frame numbers pass unrun before the
 * EC reads them (the timer skips them, as after a 100 ms hold-up). */
static uint64_t s_stall_at;
static uint64_t s_stall_len = 40;    /* frame numbers the hold-up skips */
static bool s_stall_any;             /* at that frame, words pending or not */

/* ectest's clock given as a hook (real-time runs give the host's): the
 * frame time, as the protocol's events have it without one */
static uint64_t frame_clock(void *ctx)
{
    (void)ctx;
    return h_now() * PROTO_FRAME_US;
}

static uint32_t s_period_s = 5;     /* the periods case's length */

/* One acceptance run of these cases against the EC, in virtual time, to
 * its end (or max_s). */
static void run(const char *spec, ec_bad_t bad, unsigned max_s)
{
    h_init();
    memset(&E, 0, sizeof E);
    E.bad = bad;
    E.retry_at = bad.never_starts ? 0 : 10;
    uint32_t mask = 0;
    char bad_name[16];
    CHECK_EQ(ectest_parse(spec, &mask, bad_name, sizeof bad_name), 0);
    ectest_cfg_t cfg = {.cases = mask, .ec_wait_s = 5, .period_s = s_period_s,
                        .now_us = s_stall_at != 0 ? frame_clock : NULL};
    CHECK_EQ(ectest_start(&cfg), 0);
    for (uint64_t f = 0; f < (uint64_t)max_s * FRAMES_PER_S && !ectest_done(); f++) {
        h_frames(1);
        if (s_stall_at != 0 && h_now() >= s_stall_at && (s_stall_any || h_queued() > 0)) {
            s_stall_at = 0;
            h_skip(s_stall_len);
            h_frames(1);    /* the INS runs first after the hold-up */
        }
        ec_react();
        ec_tick();
        ec_react();
        h_events();     /* keep the event queue empty */
    }
    CHECK(ectest_done() || max_s < 10);    /* a run cut short on purpose */
    printf("--- %s, the EC%s%s%s:\n", spec, bad.ack_everything ? " ACKs everything" : "",
           bad.hasty_retry ? " retries too soon" : "", bad.deaf_to_silence ? " never notices" : "");
    (void)ectest_write_summary(print_sink, NULL);
}

static unsigned verdict(const char *name)
{
    int i = ectest_find(name, strlen(name));
    return i >= 0 ? ectest_result((unsigned)i)->verdict : 99u;
}

/* every case run has the verdict `want` but those listed, which have `other` */
static void expect(const char *list, unsigned other)
{
    for (unsigned i = 0; i < ectest_count(); i++) {
        const ectest_case_t *c = ectest_case(i);
        const ectest_result_t *r = ectest_result(i);
        size_t len = strlen(c->name);
        const char *p = strstr(list, c->name);
        bool listed = p != NULL && (p == list || p[-1] == ',') && (p[len] == ',' || p[len] == '\0');
        unsigned want = listed ? other : ECTEST_PASS;
        if (r->verdict != want) {
            tcheck_fail(__FILE__, __LINE__, "case %s: verdict %u, want %u: %s\n%s", c->name,
                        r->verdict, want, r->message, r->evidence);
        } else {
            tcheck_pass();
        }
    }
}


static int junit_len;
static const ectest_junit_meta_t s_meta_loop = {"loop", NULL, NULL};
static const ectest_junit_meta_t s_meta_odd = {"a\"b<&>'\x01\tc", "2026-12-31T23:59:59", "h<o>st"};
static int count_sink(void *ctx, const char *s, size_t n)
{
    (void)ctx;
    (void)s;
    junit_len += (int)n;
    return 0;
}

static void good_ec_passes_everything(void)
{
    ec_bad_t none = {0};
    run("all", none, 200);
    expect("", 0);
    unsigned n, failed, errors;
    ectest_totals(&n, &failed, &errors);
    CHECK_EQ(n, ectest_count());
    CHECK_EQ(failed, 0);
    CHECK_EQ(errors, 0);
    /* the figures of the 100 transfers: answers within the frame (0 us) */
    int i = ectest_find("rtr_ack", 7);
    CHECK(strstr(ectest_result((unsigned)i)->figures, "RTR after SOM: n 100") != NULL);
    junit_len = 0;
    CHECK_EQ(ectest_write_junit(count_sink, NULL, &s_meta_loop), 0);
    CHECK(junit_len > 1000);
}


static void ec_that_acks_everything(void)
{
    ec_bad_t b = {.ack_everything = true};
    run("all", b, 200);
    expect("nak_header,nak_count,nak_first,nak_last,nak_check,resend,nak_test,nak_nav", ECTEST_FAIL);
    int i = ectest_find("nak_header", 10);
    CHECK(strstr(ectest_result((unsigned)i)->message, "ACK to EOM, want NAK") != NULL);
    junit_len = 0;          /* the report of failures */
    CHECK_EQ(ectest_write_junit(count_sink, NULL, &s_meta_loop), 0);
    CHECK(junit_len > 5000);
    CHECK(strstr(ectest_result((unsigned)i)->evidence, "carrying header type 0x07") != NULL);
}

static void ec_that_retries_too_soon(void)
{
    ec_bad_t b = {.hasty_retry = true};
    run("ins_silent", b, 60);
    CHECK_EQ(verdict("ins_silent"), ECTEST_FAIL);
    int i = ectest_find("ins_silent", 10);
    CHECK(strstr(ectest_result((unsigned)i)->message, "tried again after only 2560 us") != NULL);
    junit_len = 0;          /* a subset: the cases not run are not in the report */
    CHECK_EQ(ectest_write_junit(count_sink, NULL, NULL), 0);
    CHECK(junit_len > 500);
}

static void ec_that_never_notices(void)
{
    ec_bad_t b = {.deaf_to_silence = true};
    run("link_drop,periods", b, 60);
    CHECK_EQ(verdict("link_drop"), ECTEST_FAIL);
    int i = ectest_find("link_drop", 9);
    CHECK(strstr(ectest_result((unsigned)i)->message, "did not start enabling over") != NULL);
    /* and what follows cannot start: its precondition fails, said so, and
     * the case is an error (nothing of its clause was judged) */
    CHECK_EQ(verdict("periods"), ECTEST_ERROR);
    i = ectest_find("periods", 7);
    CHECK(strstr(ectest_result((unsigned)i)->message, "precondition") != NULL);
}

/* the case's verdict is want and its message says what */
static void expect_case(const char *name, unsigned want, const char *what)
{
    int i = ectest_find(name, strlen(name));
    CHECK(i >= 0);
    if (i < 0) {
        return;
    }
    const ectest_result_t *r = ectest_result((unsigned)i);
    if (r->verdict == want && strstr(r->message, what) != NULL) {
        tcheck_pass();
    } else {
        tcheck_fail(__FILE__, __LINE__, "case %s: verdict %u, want %u with '%s': %s\n%s", name,
                    (unsigned)r->verdict, want, what, r->message, r->evidence);
    }
}

/* retry_bound: the good EC retransmits its refused select data once and
 * stops; one that retries without end fails, and so does one that never
 * retries */
static void ec_retries_bounded(void)
{
    run("retry_bound,conduct", (ec_bad_t){.no_script = true}, 60);
    expect_case("retry_bound", ECTEST_PASS, "retransmitted once and stopped");
    expect_case("conduct", ECTEST_PASS, "every counter");
    run("retry_bound", (ec_bad_t){.retry_forever = true, .no_script = true}, 60);
    expect_case("retry_bound", ECTEST_FAIL, "the EC sent its select data a third time");
    run("retry_bound", (ec_bad_t){.no_retry = true, .no_script = true}, 60);
    expect_case("retry_bound", ECTEST_FAIL, "did not send its select data again within 5 s");
}

/* an EC that validates every message but those headed as navigation: the
 * probes whose header still says navigation fail, the others pass. nak_nav
 * fails on 8 kinds of 14 (counts, test words, two of the check bytes; each
 * --ec-repeat-nav times); the header type, the other message's type and a
 * lost header frame show it another header, which it checks. Of the
 * attitude probes only the navigation type with the attitude's count gets
 * through (nak_header); the counts are checked (nak_count passes). */
static void ec_that_skips_navigation(void)
{
    run("nak_header,nak_count,nak_nav,conduct", (ec_bad_t){.nav_unchecked = true}, 200);
    expect_case("nak_header", ECTEST_FAIL, "90/100 probes passed; the first failure: the attitude "
                                           "message carrying the header type of another message");
    expect_case("nak_count", ECTEST_PASS, "40/40 probes passed");
    expect_case("nak_nav", ECTEST_FAIL, "18/42 probes passed; the first failure: the navigation "
                                        "message carrying header count N + 1");
    int i = ectest_find("nak_nav", 7);
    const ectest_result_t *r = ectest_result((unsigned)i);
    CHECK(strstr(r->figures, "navigation, header type 0x00: 3/3") != NULL);
    CHECK(strstr(r->figures, "navigation, word N = 0x5554: 0/3") != NULL);
    CHECK(strstr(r->figures, "(--ec-repeat-nav)") != NULL);
}

/* an EC that validates one message in two: each 4.3 case fails with k/K
 * (--ec-repeat), whichever probe it missed first; with one probe (K = 1)
 * it would pass half the time */
static void ec_that_validates_half(void)
{
    run("nak_header,nak_last,conduct", (ec_bad_t){.validate_half = true, .no_script = true}, 90);
    /* 5 kinds of header on 2 messages, 10 times each */
    expect_case("nak_header", ECTEST_FAIL, "50/100 probes passed; the first failure: the attitude "
                                           "message carrying header type 0x05: ACK to EOM, "
                                           "want NAK");
    expect_case("nak_last", ECTEST_FAIL, "20/40 probes passed");
    int i = ectest_find("nak_header", 10);
    const ectest_result_t *r = ectest_result((unsigned)i);
    CHECK(strstr(r->figures, "probes: 50/100 probes passed (failed 50") != NULL);
    CHECK(strstr(r->figures, "  time and status, header type 0x06: ") != NULL);
    CHECK(strstr(r->evidence, "- probe 2: the attitude message") != NULL);
    CHECK(strstr(r->figures, "  attitude, header type 0x05: 0/10\n") != NULL);
    CHECK(strstr(r->figures, "  time and status, header type 0x00: 0/10\n") != NULL);
    CHECK(strstr(r->figures, "  time and status, header type 0x05: 10/10\n") != NULL);
    /* the repeat count from the configuration */
    h_init();
    ectest_cfg_t cfg = {.cases = 1u, .period_s = 5, .repeat = ECTEST_REPEAT_MAX + 1u};
    CHECK_EQ(ectest_start(&cfg), -EINVAL);
}

/* each duty broken alone fails the case that judges it, saying why */
static void broken_duties(void)
{
    /* no EC at all (not one byte on the link): nothing to judge, an ERROR
     * of every case, never a FAIL (the run is inconclusive) */
    run("enable,rtr_ack,conduct", (ec_bad_t){.never_starts = true}, 60);
    expect_case("enable", ECTEST_ERROR, "precondition: not one byte came on the link within --ec-wait");
    expect_case("rtr_ack", ECTEST_ERROR, "precondition: the EC never enabled the link");
    expect_case("conduct", ECTEST_ERROR, "precondition: not one byte came on the link during the run");
    /* an EC that is there (a word came) but never enables: its failure */
    run("enable,conduct", (ec_bad_t){.never_starts = true, .babble_only = true}, 60);
    expect_case("enable", ECTEST_FAIL, "no SOTM + test message from the EC");
    expect_case("conduct", ECTEST_FAIL, "the INS counted words of the EC");
    run("enable", (ec_bad_t){.bad_test_at = 1}, 20);
    expect_case("enable", ECTEST_FAIL, "the INS did not accept the EC's test message");
    run("enable", (ec_bad_t){.no_rtr_ins_test = true}, 20);
    expect_case("enable", ECTEST_FAIL, "the INS's test message (step 2): no RTR to the SOM");
    run("enable", (ec_bad_t){.attn1_ins_test = true}, 20);
    expect_case("enable", ECTEST_FAIL, "ATTN1 to EOM, want ACK");
    run("enable", (ec_bad_t){.nak_ts = true}, 20);
    expect_case("enable", ECTEST_FAIL, "the time and status message (step 3): NAK to EOM");
    run("range_field", (ec_bad_t){.nak_range = true}, 20);
    expect_case("range_field", ECTEST_FAIL, "ROLL = 90 deg: NAK to EOM, want ACK");
    run("nak_header,resend", (ec_bad_t){.no_ack_after_nak = true}, 30);
    expect_case("nak_header", ECTEST_FAIL, "the INS's retransmission after the NAK");
    expect_case("resend", ECTEST_FAIL, "the INS's retransmission after the NAK");
    run("resend", (ec_bad_t){.no_ack_again = true}, 30);
    expect_case("resend", ECTEST_FAIL, "retransmission after its T_RESP expired");
    run("select", (ec_bad_t){.no_script = true}, 60);
    expect_case("select", ECTEST_FAIL, "not seen within 30 s: attitude only (0x0001); "
                                       "navigation only (0x0002); select 0x0000 or ATTN4;");
    run("select,conduct", (ec_bad_t){.reserved_select = true}, 60);
    expect_case("select", ECTEST_FAIL, "the INS did not accept the EC's select data");
    expect_case("conduct", ECTEST_FAIL, "the INS counted words of the EC");
    run("select", (ec_bad_t){.chatter_disabled = true}, 60);
    expect_case("select", ECTEST_FAIL, "the EC sent SOM while communications were disabled");
    run("select", (ec_bad_t){.stays_disabled = true}, 60);
    expect_case("select", ECTEST_FAIL, "did not enable again within 10 s after disabling");
    run("attn1", (ec_bad_t){.som_first = true}, 60);
    expect_case("attn1", ECTEST_FAIL, "after ATTN1 the EC's next transfer was not a SOTM");
    run("ins_refuses", (ec_bad_t){.no_retry = true, .no_script = true}, 60);
    expect_case("ins_refuses", ECTEST_FAIL, "after the INS's NAK of its select data: the EC did "
                                            "not try again within 5 s");
    run("ins_refuses,conduct", (ec_bad_t){.drop_after_attn1 = true, .no_script = true}, 60);
    expect_case("ins_refuses", ECTEST_FAIL, "after the INS's ATTN1 or its own T_RESP (the INS "
                                            "ignored the EOM of its select data): the EC did not "
                                            "try again");
    expect_case("conduct", ECTEST_PASS, "every answer the EC owed came");
    CHECK(strstr(ectest_result((unsigned)ectest_find("conduct", 7))->figures,
                 "NAKs the INS sent (4.1, 4.3): 0\n") != NULL);
    run("ins_silent", (ec_bad_t){.no_retry = true}, 60);
    expect_case("ins_silent", ECTEST_FAIL, "no RTR to its SOTM: the EC did not try again");
    run("link_drop", (ec_bad_t){.quiet_after_first = true}, 60);
    expect_case("link_drop", ECTEST_FAIL, "no selection within 3 s of enabling again");
    run("nak_test", (ec_bad_t){.stuck_after_nak = true}, 60);
    expect_case("nak_test", ECTEST_FAIL, "did not start enabling over within 10 s of its NAK");
    run("conduct", (ec_bad_t){.stray_words = true}, 30);
    expect_case("conduct", ECTEST_FAIL, "the INS counted words of the EC");
    int i = ectest_find("conduct", 7);
    CHECK(strstr(ectest_result((unsigned)i)->evidence, "stray data words (2): 3") != NULL);
    /* an EOM of no transfer: a protocol error of the EC's (2) */
    run("conduct", (ec_bad_t){.stray_eom = true}, 30);
    expect_case("conduct", ECTEST_FAIL, "the INS counted words of the EC");
    i = ectest_find("conduct", 7);
    CHECK(strstr(ectest_result((unsigned)i)->evidence, "protocol errors (2, 4.7): 1") != NULL);
    run("rtr_ack,conduct", (ec_bad_t){.flood_rtr = true}, 60);
    expect_case("rtr_ack", ECTEST_ERROR, "protocol events lost");
    expect_case("conduct", ECTEST_FAIL, "the INS counted words of the EC");
    run("select", (ec_bad_t){.attn4_off = true, .attn2_first = true}, 60);
    expect_case("select", ECTEST_PASS, "disabled and enabled again");
    i = ectest_find("select", 6);
    CHECK(strstr(ectest_result((unsigned)i)->figures, "ATTN4") != NULL);
    run("select", (ec_bad_t){.nak_after_select = true}, 60);
    expect_case("select", ECTEST_FAIL, "the first message the selection asked for was not "
                                       "accepted: NAK to EOM, want ACK");
    run("attn1", (ec_bad_t){.no_test_words = true}, 60);
    expect_case("attn1", ECTEST_FAIL, "the EC's test message transfer did not reach its EOM");
    run("link_drop", (ec_bad_t){.no_test_words = true}, 60);
    expect_case("link_drop", ECTEST_FAIL, "the INS did not accept the EC's test message");
    /* the EC stops doing anything in the middle of a case: that step times out */
    static const struct {
        const char *spec;
        ec_bad_t bad;
        const char *name, *what;
    } k_stop[] = {
        {"nak_test", {.die_at_ms = 300}, "nak_test", "did not start enabling over within 10 s"},
        {"link_drop", {.die_at_ms = 300}, "link_drop", "did not start enabling over within 10 s"},
        {"ins_silent", {.die_at_ms = 300}, "ins_silent", "did not start enabling over"},
        {"attn1", {.die_at_ms = 300}, "attn1", "did not start enabling over within 10 s"},
        {"resend", {.die_at_ms = 190}, "resend", "no transfer took the INS's deafness"},
        {"link_drop", {.die_up_at = 2}, "link_drop", "enabling did not complete within 3 s"},
        {"attn1", {.die_up_at = 3}, "attn1", "enabling after the ATTN1 did not complete"},
        {"nak_test", {.die_up_at = 3}, "nak_test", "enabling after the NAK did not complete"},
        {"ins_silent", {.die_up_at = 3}, "ins_silent", "enabling did not complete within 3 s"},
        {"select", {.die_up_at = 2}, "select", "enabling after disabling did not complete"},
        {"ins_silent", {.quiet_after_first = true}, "ins_silent", "sent no select data within 3 s"},
        {"select", {.quiet_after_first = true}, "select", "no selection took effect within 3 s"},
        {"attn1", {.no_retry = true}, "attn1", "did not start over within 5 s of the ATTN1"},
        {"nak_test", {.bad_test_at = 2}, "nak_test", "the INS did not accept the EC's test message"},
    };
    for (unsigned k = 0; k < sizeof k_stop / sizeof k_stop[0]; k++) {
        run(k_stop[k].spec, k_stop[k].bad, 60);
        unsigned want = strstr(k_stop[k].what, "deafness") != NULL ? ECTEST_ERROR : ECTEST_FAIL;
        expect_case(k_stop[k].name, want, k_stop[k].what);
    }
    /* many transfers refused: counted, the first few shown */
    run("rtr_ack", (ec_bad_t){.nak_all_att = true, .no_script = true}, 60);
    expect_case("rtr_ack", ECTEST_FAIL, "transfers not answered with RTR and ACK");
    i = ectest_find("rtr_ack", 7);
    CHECK(strstr(ectest_result((unsigned)i)->evidence, "- NAK to EOM, want ACK:") != NULL);
    /* the EC gone in the middle: the link is lost, the transfers stop */
    run("rtr_ack", (ec_bad_t){.die_at_ms = 2000, .no_script = true}, 60);
    expect_case("rtr_ack", ECTEST_FAIL, "INS transfers in 30 s");
    run("rtr_ack", (ec_bad_t){.die_at_ms = 140, .no_script = true}, 60);
    expect_case("rtr_ack", ECTEST_FAIL, "INS transfers in 30 s");
    i = ectest_find("rtr_ack", 7);
    CHECK(strstr(ectest_result((unsigned)i)->figures, "RTR after SOM: n 0\n") != NULL);
    run("periods", (ec_bad_t){.die_at_ms = 1500, .no_script = true}, 60);
    expect_case("periods", ECTEST_FAIL, "the link left ENABLED during the case");
    /* the selection script changes the selection inside the periods case */
    run("periods", (ec_bad_t){0}, 30);
    expect_case("periods", ECTEST_FAIL, "the EC changed its selection during the case");
}

/* the EC's duties over the whole run: a failure no case is looking at
 * (between the select case's first messages, after the timed cases) fails
 * conduct, with the transfer, its time tags and the clause */
static void duties_whole_run(void)
{
    const char *what[] = {"", "EC Response Timeout: no RTR to the INS's SOM or SOTM (4.2)",
                          "EC Response Timeout: no ACK or NAK to the INS's EOM (4.2)",
                          "NAK to a valid message: the INS retransmitted it (4.2, 4.3)"};
    for (int q = Q_NORTR; q <= Q_NAK; q++) {
        /* intermittent: every other message from 1.3 s, three of them (the
         * select case judges the first message of each selection only) */
        ec_bad_t b = {.quirk = q, .quirk_from_ms = 1300, .quirk_every = 2, .quirk_n = 3};
        run("enable,select,conduct", b, 60);
        expect_case("enable", ECTEST_PASS, "enabled");
        expect_case("select", ECTEST_PASS, "each took effect");
        expect_case("conduct", ECTEST_FAIL, what[q]);
        int i = ectest_find("conduct", 7);
        const ectest_result_t *r = ectest_result((unsigned)i);
        CHECK(strstr(r->message, "3 answers the EC owed failed") != NULL);
        CHECK(strstr(r->evidence, "INS>EC SOM   (attitude, INS transfer #") != NULL);
        CHECK(strstr(r->figures, "the INS's counters over the run: T_RESP expiries ") != NULL);
    }
    /* late: one transfer after the timed cases, between two others */
    run("enable,rtr_ack,nak_header,conduct",
        (ec_bad_t){.quirk = Q_NOACK, .quirk_from_ms = 9000, .quirk_n = 1, .no_script = true}, 60);
    expect_case("rtr_ack", ECTEST_PASS, "0 of 100");
    expect_case("conduct", ECTEST_FAIL, what[Q_NOACK]);
    /* an ATTN1 to the INS's test message: enable fails, and conduct with it */
    run("enable,conduct", (ec_bad_t){.attn1_ins_test = true}, 60);
    expect_case("enable", ECTEST_FAIL, "ATTN1 to EOM, want ACK");
    expect_case("conduct", ECTEST_FAIL, "ATTN1 to the INS's transfer: the message not accepted");
    /* the EC's own transfer stops after the INS's RTR: the INS's ATTN1 */
    run("enable,conduct", (ec_bad_t){.no_script = true, .stall_sel_at_ms = 2000}, 60);
    expect_case("conduct", ECTEST_FAIL, "the INS's ATTN1: the EC's transfer stopped");
    int i = ectest_find("conduct", 7);
    CHECK(strstr(ectest_result((unsigned)i)->evidence, "INS>EC ATTN1: the INS's T_RESP expired") !=
          NULL);
}

/* the host held the INS up while the EC's answer was due: not judged */
static void host_stall_not_judged(void)
{
    s_stall_at = 3u * FRAMES_PER_S;
    run("rtr_ack,conduct", (ec_bad_t){.no_script = true}, 60);
    expect_case("rtr_ack", ECTEST_ERROR, "[not judged: the host held the INS up");
    expect_case("conduct", ECTEST_ERROR, "[not judged: the host held the INS up");
    int i = ectest_find("rtr_ack", 7);
    CHECK(strstr(ectest_result((unsigned)i)->figures, "the longest time between two 104.96 ms") !=
          NULL);
}

/* a periods case longer than the response times kept (MAX_SAMPLES, 1200):
 * the percentiles are of the first 1200, every transfer is still judged */
static void long_periods(void)
{
    s_period_s = 80;
    run("periods", (ec_bad_t){.no_script = true}, 120);
    s_period_s = 5;
    expect_case("periods", ECTEST_PASS, "0 of ");
    int i = ectest_find("periods", 7);
    const char *fig = ectest_result((unsigned)i)->figures;
    CHECK(strstr(fig, "RTR after SOM: n 1200") != NULL);
    CHECK(strstr(fig, "ACK after EOM: n 1200") != NULL);
}

/* a hold-up and, later, refusals of the EC's own: the latter are judged */
static void host_stall_and_refusals(void)
{
    s_stall_at = 3u * FRAMES_PER_S;
    run("rtr_ack", (ec_bad_t){.no_script = true, .nak_after_select = true, .nak_all_att = true},
        60);
    expect_case("rtr_ack", ECTEST_FAIL, "transfers not answered");
}

/* the INS held up 1.5 s between two messages: it sent a tenth fewer than
 * the periods give, which is its own shortfall (ERROR), not the EC's */
static void host_stall_shortfall(void)
{
    s_stall_at = 2u * FRAMES_PER_S + 10u;
    s_stall_len = 600;
    s_stall_any = true;
    run("periods", (ec_bad_t){.no_script = true, .deaf_to_silence = true}, 60);
    s_stall_len = 40;
    s_stall_any = false;
    expect_case("periods", ECTEST_ERROR, "the INS sent fewer messages than the periods give");
}

static int s_sink_calls, s_sink_fail_at;
static int failing_sink(void *ctx, const char *s, size_t n)
{
    (void)ctx;
    (void)s;
    (void)n;
    return s_sink_calls++ == s_sink_fail_at ? -5 : 0;
}

/* a run stopped early: the case running and those after are errors; the
 * report says so, escapes what it writes, and passes a sink's error on */
static void stopped_run_and_report(void)
{
    run("all", (ec_bad_t){0}, 2);
    CHECK(!ectest_done());
    ectest_abandon();
    CHECK(ectest_done());
    CHECK_EQ(ectest_finished(), ectest_count());
    expect_case("enable", ECTEST_PASS, "enabled");
    expect_case("select", ECTEST_ERROR, "the run stopped before the case ended");
    expect_case("periods", ECTEST_ERROR, "not run: the run stopped before its turn");
    ectest_abandon();           /* twice: nothing more */
    unsigned n, failed, errors;
    ectest_totals(&n, &failed, &errors);
    CHECK_EQ(n, ectest_count());
    CHECK_EQ(errors, ectest_count() - 1u);
    junit_len = 0;
    CHECK_EQ(ectest_write_junit(count_sink, NULL, &s_meta_odd), 0);
    CHECK_EQ(ectest_write_summary(count_sink, NULL), 0);
    CHECK_EQ(ectest_write_list(count_sink, NULL), 0);
    CHECK(junit_len > 2000);
    int (*const writers[])(ectest_sink_t, void *) = {ectest_write_summary, ectest_write_list};
    for (s_sink_fail_at = 0; s_sink_fail_at < 2000; s_sink_fail_at++) {
        s_sink_calls = 0;
        int rc = ectest_write_junit(failing_sink, NULL, &s_meta_loop);
        if (s_sink_calls <= s_sink_fail_at) {
            CHECK_EQ(rc, 0);    /* the sink never failed: every call was made */
            break;
        }
        CHECK_EQ(rc, -5);
    }
    CHECK(s_sink_fail_at > 50);
    for (unsigned w = 0; w < 2; w++) {
        for (s_sink_fail_at = 0; s_sink_fail_at < 200; s_sink_fail_at++) {
            s_sink_calls = 0;
            int rc = writers[w](failing_sink, NULL);
            if (s_sink_calls <= s_sink_fail_at) {
                CHECK_EQ(rc, 0);
                break;
            }
            CHECK_EQ(rc, -5);
        }
    }
}

/* frames with the EC at work (run()'s loop, no hold-up), n of them or
 * until the run is done when until_done */
static void ec_frames(uint64_t n, bool until_done)
{
    for (uint64_t f = 0; f < n && !(until_done && ectest_done()); f++) {
        h_frames(1);
        ec_react();
        ec_tick();
        ec_react();
        h_events();
    }
}

/* A run asked for while the INS runs (the control port's EC TEST,
 * ectest_request): the EC has enabled the link and selected; the frame
 * starts the run at its next row and drops the link first, the EC enables
 * again, and that enabling is what the enable case judges. A second
 * request meanwhile is refused; a stop ends a run with the rest not
 * judged; a faulty EC fails as from frame 0; runs follow one another. */
static void runtime_start(void)
{
    h_init();
    memset(&E, 0, sizeof E);
    E.retry_at = 10;
    E.bad.no_script = true;
    ec_frames(3u * FRAMES_PER_S, false);
    CHECK_EQ(proto_link_state(), PROTO_ENABLED);
    uint32_t mask = 0, id = 0;
    char bad_name[16];
    CHECK_EQ(ectest_parse("enable,rtr_ack,nak_header,link_drop,conduct", &mask, bad_name,
                          sizeof bad_name), 0);
    ectest_cfg_t cfg = {.cases = mask, .ec_wait_s = 5, .period_s = 5, .drop_first = true};
    const uint32_t id0 = ectest_run_id();
    CHECK_EQ(ectest_request(NULL, &id), -EINVAL);
    CHECK_EQ(ectest_request(&cfg, &id), 0);
    CHECK_EQ(id, id0 + 1u);
    CHECK_EQ(ectest_request(&cfg, &id), -EBUSY);    /* one at a time */
    CHECK_EQ(ectest_run_id(), id0);                 /* the frame starts it */
    uint64_t asked = h_now();
    ec_frames(1, false);
    CHECK_EQ(ectest_run_id(), id0 + 1u);
    CHECK(ectest_start_frame() >= asked && ectest_start_frame() <= asked + 1u);
    CHECK(!ectest_done());
    CHECK_EQ(proto_link_state(), PROTO_DOWN);       /* dropped at the start */
    ec_frames(200u * FRAMES_PER_S, true);
    CHECK(ectest_done());
    expect_case("enable", ECTEST_PASS, "enabled");
    expect_case("rtr_ack", ECTEST_PASS, "0 of 100");
    expect_case("nak_header", ECTEST_PASS, "probes passed");
    expect_case("link_drop", ECTEST_PASS, "");
    expect_case("conduct", ECTEST_PASS, "");
    unsigned n, failed, errors;
    ectest_totals(&n, &failed, &errors);
    CHECK_EQ(n, 5u);
    CHECK_EQ(failed + errors, 0u);
    CHECK_EQ(ectest_request_stop(id), -ESRCH);      /* nothing going */
    CHECK_EQ(ectest_request_stop(0), -ESRCH);

    /* stopped: the case running and the rest are not judged */
    cfg.cases = ((uint32_t)1u << ectest_count()) - 1u;
    CHECK_EQ(ectest_request(&cfg, &id), 0);
    ec_frames(2u * FRAMES_PER_S, false);
    CHECK(!ectest_done());
    CHECK_EQ(ectest_request_stop(id + 1u), -ESRCH);  /* not this run's number */
    CHECK_EQ(ectest_request_stop(id), 0);
    ec_frames(1, false);
    CHECK(ectest_done());
    CHECK_EQ(ectest_run_id(), id0 + 2u);
    expect_case("enable", ECTEST_PASS, "enabled");
    expect_case("select", ECTEST_ERROR, "stopped before the case ended (EC TEST STOP)");
    expect_case("conduct", ECTEST_ERROR, "not run: the run was stopped");
    ectest_totals(&n, &failed, &errors);
    CHECK_EQ(failed, 0u);
    CHECK_EQ(errors, ectest_count() - 1u);

    /* asked for and stopped before its first frame: armed and stopped in
     * that frame, nothing judged; the stop is spent with it, so the next
     * run goes to its end */
    CHECK_EQ(ectest_parse("enable,nak_count,conduct", &cfg.cases, bad_name, sizeof bad_name), 0);
    CHECK_EQ(ectest_request(&cfg, &id), 0);
    CHECK_EQ(ectest_request_stop(id), 0);
    ec_frames(1, false);
    CHECK(ectest_run_id() == id && ectest_done());
    expect_case("enable", ECTEST_ERROR, "(EC TEST STOP)");
    expect_case("conduct", ECTEST_ERROR, "not run: the run was stopped");
    ectest_totals(&n, &failed, &errors);
    CHECK(n == 3u && errors == 3u);
    CHECK_EQ(ectest_parse("enable,conduct", &cfg.cases, bad_name, sizeof bad_name), 0);
    CHECK_EQ(ectest_request(&cfg, &id), 0);
    ec_frames(1, false);
    ec_frames(200u * FRAMES_PER_S, true);
    CHECK(ectest_run_id() == id && ectest_done());
    expect_case("enable", ECTEST_PASS, "enabled");
    expect_case("conduct", ECTEST_PASS, "");
    /* without the drop (the link stays as it is: a run that does not
     * judge enabling), on the ENABLED link */
    CHECK_EQ(proto_link_state(), PROTO_ENABLED);
    cfg.drop_first = false;
    CHECK_EQ(ectest_parse("rtr_ack", &cfg.cases, bad_name, sizeof bad_name), 0);
    CHECK_EQ(ectest_request(&cfg, &id), 0);
    ec_frames(1, false);
    CHECK_EQ(proto_link_state(), PROTO_ENABLED);    /* not dropped */
    ec_frames(200u * FRAMES_PER_S, true);
    expect_case("rtr_ack", ECTEST_PASS, "0 of 100");
    cfg.drop_first = true;

    /* an EC that ACKs everything, tested while it runs: fails 4.3 */
    E.bad.ack_everything = true;
    CHECK_EQ(ectest_parse("nak_header,range_field,conduct", &cfg.cases, bad_name,
                          sizeof bad_name), 0);
    CHECK_EQ(ectest_request(&cfg, &id), 0);
    CHECK_EQ(id, id0 + 6u);
    CHECK(ectest_done());           /* still the last run's: the frame starts this one */
    ec_frames(1, false);
    CHECK(!ectest_done() && ectest_run_id() == id);
    ec_frames(200u * FRAMES_PER_S, true);
    CHECK(ectest_done());
    expect_case("nak_header", ECTEST_FAIL, "");
    expect_case("range_field", ECTEST_PASS, "");
    ectest_totals(&n, &failed, &errors);
    CHECK_EQ(n, 3u);
    CHECK(failed >= 1u);
}

static void bad_arguments(void)
{
    ectest_cfg_t cfg = {.cases = 0, .ec_wait_s = 5, .period_s = 5};
    /* before any run: nothing going, nothing to stop or abandon */
    CHECK_EQ(ectest_run_id(), 0u);
    CHECK(ectest_done());
    CHECK_EQ(ectest_request_stop(1), -ESRCH);
    ectest_abandon();
    CHECK_EQ(ectest_finished(), 0u);
    CHECK_EQ(ectest_start(NULL), -EINVAL);
    CHECK_EQ(ectest_start(&cfg), -EINVAL);
    cfg.cases = 1u << 31;           /* no case of the table */
    CHECK_EQ(ectest_start(&cfg), -EINVAL);
    cfg.cases = 1;
    cfg.period_s = 0;
    CHECK_EQ(ectest_start(&cfg), -EINVAL);
    cfg.period_s = 5;
    cfg.repeat_nav = ECTEST_REPEAT_MAX + 1u;
    CHECK_EQ(ectest_start(&cfg), -EINVAL);
    CHECK_EQ(ectest_request(&cfg, NULL), -EINVAL);
    cfg.repeat_nav = 0;
    cfg.repeat = ECTEST_REPEAT_MAX + 1u;
    CHECK_EQ(ectest_request(&cfg, NULL), -EINVAL);
    CHECK_EQ(ectest_run_id(), 0u);
    CHECK(ectest_case(ectest_count()) == NULL);
    CHECK(ectest_result(ectest_count()) == NULL);
    CHECK(ectest_find("enabl", 5) < 0);
    uint32_t seq;
    (void)ectest_prompt(&seq);
    (void)ectest_prompt(NULL);
    tcheck_pass();
}

static void parse_and_list(void)
{
    uint32_t m;
    char bad[16];
    CHECK_EQ(ectest_parse("all", &m, bad, sizeof bad), 0);
    CHECK_EQ(m, (1u << ectest_count()) - 1u);
    CHECK_EQ(ectest_parse("enable,periods", &m, bad, sizeof bad), 0);
    CHECK_EQ(m, (1u << 0) | (1u << (unsigned)ectest_find("periods", 7)));
    CHECK_EQ(ectest_parse("enable,nosuch", &m, bad, sizeof bad), ECTEST_E_NAME);
    CHECK_STR(bad, "nosuch");
    CHECK_EQ(ectest_parse("", &m, bad, sizeof bad), ECTEST_E_NAME);
    for (unsigned i = 0; i < ectest_count(); i++) {
        CHECK(strncmp(ectest_case(i)->clause, "interface.md ", 13) == 0);
    }
}

int main(void)
{
    bad_arguments();
    parse_and_list();
    good_ec_passes_everything();
    ec_that_acks_everything();
    ec_that_retries_too_soon();
    ec_that_never_notices();
    broken_duties();
    duties_whole_run();
    ec_that_validates_half();
    ec_that_skips_navigation();
    ec_retries_bounded();
    host_stall_not_judged();
    long_periods();
    host_stall_and_refusals();
    host_stall_shortfall();
    stopped_run_and_report();
    runtime_start();
    return tcheck_done();
}
