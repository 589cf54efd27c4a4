/* Conformance: the acceptance run itself (src/ectest.c,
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

typedef struct {
    bool ack_everything;    /* validates nothing: ACKs bad messages */
    bool hasty_retry;       /* retransmits its select data 1 frame after no ACK */
    bool deaf_to_silence;   /* never notices a dropped link */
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
    E.in_open = false;
    E.got_test = false;
    E.sel_in_force = 0;
    E.retry_at = 0;
    set_state(E_DOWN);
    msg_build_test(&E.cur);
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
    E.retry_at = now() + FRAMES_PER_S;
}

static void out_failed(void)
{
    if (E.cur_test) {
        retry_later();
        return;
    }
    if (E.attempt == 0) {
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
    return true;
}

static void on_eom(void)
{
    if (!E.in_open) {
        return;
    }
    E.in_open = false;
    if (!E.bad.ack_everything && !valid()) {
        h_send_ef(PIO_EF_NAK);
        return;
    }
    h_send_ef(PIO_EF_ACK);
    uint8_t type = (uint8_t)(E.w[0] >> 8);
    if (type == MSG_TYPE_TEST && E.st == E_UP) {
        E.got_test = true;
    } else if (type == MSG_TYPE_TIME_STATUS && E.st == E_UP && E.got_test) {
        set_state(E_ENABLED);
        E.last_msg = now();
        if (E.first_enabled == 0) {
            E.first_enabled = now();
        }
        E.sel_pending = true;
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
        if (E.out == O_RTR) {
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
            } else {
                E.sel_in_force = E.cur_sel;
                E.last_msg = now();
                if (E.cur_sel == 0) {
                    set_state(E_DISABLED);
                    E.retry_at = now() + FRAMES_PER_S / 2u;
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
            } else {
                E.out = O_IDLE;
            }
        }
        break;
    default:
        break;
    }
}

/* what the INS wrote, until it has nothing more to say */
static void ec_react(void)
{
    h_word_t w;
    while (h_next(&w)) {
        on_word(w.kind, w.word);
    }
}

static void ec_tick(void)
{
    uint64_t t = now();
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
    if (E.st == E_UP && t - E.t_state > FRAMES_PER_S) {
        enable_start();
    }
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
    if (E.first_enabled != 0 && E.script < 4 &&
        t - E.first_enabled >= k_script[E.script].at_s * FRAMES_PER_S && E.st == E_ENABLED &&
        E.out == O_IDLE) {
        E.sel_pending = true;
        E.sel_next = k_script[E.script].sel;
        E.script++;
    }
    if (E.sel_pending && E.st == E_ENABLED && E.out == O_IDLE) {
        E.sel_pending = false;
        send_select(E.sel_next);
    }
}

static int print_sink(void *ctx, const char *s, size_t n)
{
    (void)ctx;
    return fwrite(s, 1, n, stdout) == n ? 0 : -1;
}

/* One acceptance run of these cases against the EC, in virtual time, to
 * its end (or max_s). */
static void run(const char *spec, ec_bad_t bad, unsigned max_s)
{
    h_init();
    memset(&E, 0, sizeof E);
    E.bad = bad;
    E.retry_at = 10;
    uint32_t mask = 0;
    CHECK_EQ(ectest_parse(spec, &mask, NULL, 0), 0);
    ectest_cfg_t cfg = {.cases = mask, .ec_wait_s = 5, .period_s = 5, .now_us = NULL};
    CHECK_EQ(ectest_start(&cfg), 0);
    for (uint64_t f = 0; f < (uint64_t)max_s * FRAMES_PER_S && !ectest_done(); f++) {
        h_frames(1);
        ec_react();
        ec_tick();
        ec_react();
        h_events();     /* keep the event queue empty */
    }
    CHECK(ectest_done());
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
static int count_sink(void *ctx, const char *s, size_t n)
{
    (void)ctx;
    (void)s;
    junit_len += (int)n;
    return 0;
}

static void good_ec_passes_everything(void)
{
    ec_bad_t none = {false, false, false};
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
    CHECK_EQ(ectest_write_junit(count_sink, NULL, "loop"), 0);
    CHECK(junit_len > 1000);
}

static void ec_that_acks_everything(void)
{
    ec_bad_t b = {true, false, false};
    run("all", b, 200);
    expect("nak_header,nak_count,nak_first,nak_last,nak_check,resend,nak_test", ECTEST_FAIL);
    int i = ectest_find("nak_header", 10);
    CHECK(strstr(ectest_result((unsigned)i)->message, "ACK to EOM, want NAK") != NULL);
    CHECK(strstr(ectest_result((unsigned)i)->evidence, "carrying header type 0x07") != NULL);
}

static void ec_that_retries_too_soon(void)
{
    ec_bad_t b = {false, true, false};
    run("ins_silent", b, 60);
    CHECK_EQ(verdict("ins_silent"), ECTEST_FAIL);
    int i = ectest_find("ins_silent", 10);
    CHECK(strstr(ectest_result((unsigned)i)->message, "tried again after only 2560 us") != NULL);
}

static void ec_that_never_notices(void)
{
    ec_bad_t b = {false, false, true};
    run("link_drop,periods", b, 60);
    CHECK_EQ(verdict("link_drop"), ECTEST_FAIL);
    int i = ectest_find("link_drop", 9);
    CHECK(strstr(ectest_result((unsigned)i)->message, "did not start enabling over") != NULL);
    /* and what follows cannot start: its precondition fails, said so */
    CHECK_EQ(verdict("periods"), ECTEST_FAIL);
    i = ectest_find("periods", 7);
    CHECK(strstr(ectest_result((unsigned)i)->message, "precondition") != NULL);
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
    parse_and_list();
    good_ec_passes_everything();
    ec_that_acks_everything();
    ec_that_retries_too_soon();
    ec_that_never_notices();
    return tcheck_done();
}
