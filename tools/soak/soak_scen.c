/* soak_scen.c - the scenarios of the soak (docs/reliability.md). Each one
 * attacks the link for up to --scenario-seconds with parameters drawn from
 * the seeded PRNG (logged); the well-behaved check after it is soak.c's.
 * Every byte goes through soak_ec_* (the reference model sees exactly what
 * write() accepted); a child EC reports its accepted bytes before it is
 * killed. A scenario returns -1 only for a check of the INS that failed
 * in it (bad_messages: a bad message ACKed, an alert missing). */
#include <errno.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include "soak.h"

#define BUF_MAX 65536

static uint8_t s_buf[BUF_MAX];

static const uint16_t k_efs[] = {PIO_EF_SOM, PIO_EF_SOTM, PIO_EF_RTR, PIO_EF_EOM, PIO_EF_ACK,
                                 PIO_EF_NAK, PIO_EF_ATTN1, PIO_EF_ATTN2, PIO_EF_ATTN4};
#define NEFS (sizeof k_efs / sizeof k_efs[0])

static uint32_t rnd_in(soak_ctx_t *c, uint32_t lo, uint32_t hi)
{
    return soak_rnd_range(&c->rng, lo, hi);
}

static bool chance(soak_ctx_t *c, double p)
{
    return soak_rnd_chance(&c->rng, p);
}

static void pump(soak_ctx_t *c, uint64_t ns)
{
    soak_ec_poll(&c->ec, soak_now_ns() + ns, true);
}

static int open_ec(soak_ctx_t *c)
{
    int rc = soak_ec_open(&c->ec);
    if (rc != 0) {
        soak_log(c, "open %s: %s", c->ec.path, strerror(-rc));
    }
    return rc;
}

/* The attack starts from an enabled link sometimes: more of the INS runs. */
static void maybe_enabled(soak_ctx_t *c, double p)
{
    if (chance(c, p)) {
        char err[200];
        if (soak_ec_enable(&c->ec, (uint16_t)rnd_in(c, 1, 3), 1000 * NS_PER_MS, err, sizeof err) != 0) {
            soak_log(c, "  (enabling before the attack failed: %s)", err);
        } else {
            soak_log(c, "  from an enabled link");
        }
    }
}

/* ---- generators ---- */

static size_t put_frame(uint8_t *b, pio_kind_t k, uint16_t w)
{
    pio_frame_encode(b, k, w);
    return PIO_FRAME_BYTES;
}

static uint16_t any_ef(soak_ctx_t *c)
{
    return chance(c, 0.7) ? k_efs[rnd_in(c, 0, NEFS - 1)] : (uint16_t)soak_rnd(&c->rng);
}

static size_t gen_random(soak_ctx_t *c, uint8_t *b, size_t n, double bias)
{
    for (size_t i = 0; i < n; i++) {
        uint64_t x = soak_rnd(&c->rng);
        if ((double)(x >> 40) * 0x1.0p-24 < bias) {
            b[i] = (x & 1) ? PIO_LINE_DATA : PIO_LINE_EF;
        } else {
            b[i] = (uint8_t)x;
        }
    }
    return n;
}

static size_t gen_frames(soak_ctx_t *c, uint8_t *b, size_t nframes)
{
    size_t o = 0;
    for (size_t i = 0; i < nframes; i++) {
        if (chance(c, 0.5)) {
            o += put_frame(b + o, PIO_EF, any_ef(c));
        } else {
            o += put_frame(b + o, PIO_DATA, (uint16_t)soak_rnd(&c->rng));
        }
    }
    return o;
}

/* valid, truncated, bad check, bad line code, stray byte; max >= 4 * units */
static size_t gen_broken(soak_ctx_t *c, uint8_t *b, size_t units)
{
    size_t o = 0;
    for (size_t i = 0; i < units; i++) {
        uint8_t f[4];
        pio_frame_encode(f, chance(c, 0.5) ? PIO_EF : PIO_DATA,
                         chance(c, 0.5) ? any_ef(c) : (uint16_t)soak_rnd(&c->rng));
        uint32_t kind = rnd_in(c, 0, 99);
        if (kind < 40) {                    /* valid */
            memcpy(b + o, f, 4);
            o += 4;
        } else if (kind < 55) {             /* truncated */
            size_t k = rnd_in(c, 1, 3);
            memcpy(b + o, f, k);
            o += k;
        } else if (kind < 70) {             /* bad check */
            f[3] ^= (uint8_t)rnd_in(c, 1, 255);
            memcpy(b + o, f, 4);
            o += 4;
        } else if (kind < 85) {             /* bad line code */
            uint8_t lc;
            do {
                lc = (uint8_t)soak_rnd(&c->rng);
            } while (lc == PIO_LINE_DATA || lc == PIO_LINE_EF);
            f[0] = lc;
            memcpy(b + o, f, 4);
            o += 4;
        } else {                            /* a stray byte, then the frame */
            b[o++] = (uint8_t)soak_rnd(&c->rng);
            memcpy(b + o, f, 4);
            o += 4;
        }
    }
    return o;
}

/* Write buf whole (frames kept whole) until end_ns; what is left is
 * dropped, never sent. Reads and answers in between. */
static size_t send_all(soak_ctx_t *c, const uint8_t *b, size_t n, uint64_t end_ns, bool paced)
{
    size_t off = 0;
    while (off < n) {
        size_t chunk = n - off;
        if (paced) {
            chunk = rnd_in(c, 4, 256) & ~3u;
            chunk = chunk > n - off ? n - off : chunk;
        }
        size_t k = soak_ec_raw(&c->ec, b + off, chunk, true);
        off += k;
        if (soak_now_ns() >= end_ns) {
            break;
        }
        if (paced) {
            pump(c, rnd_in(c, 0, 3000) * 1000ull);
        } else if (k < chunk) {
            pump(c, 500000);        /* the pty is full: let the INS read */
        } else {
            pump(c, 20000);
        }
    }
    c->ec.tx_refused += n - off;
    return off;
}

typedef enum { G_RANDOM = 0, G_FRAMES, G_BROKEN, G_MIX } gen_t;

/* Generate and write for dur: flat out (as fast as the pty takes) or paced. */
static void stream(soak_ctx_t *c, uint64_t dur, gen_t g, bool paced, double bias)
{
    uint64_t end = soak_now_ns() + dur;
    while (soak_now_ns() < end && !tl_stopped()) {
        size_t n;
        gen_t gg = g == G_MIX ? (gen_t)rnd_in(c, 0, 2) : g;
        switch (gg) {
        case G_RANDOM: n = gen_random(c, s_buf, paced ? rnd_in(c, 1, 512) : 4096, bias); break;
        case G_FRAMES: n = gen_frames(c, s_buf, paced ? rnd_in(c, 1, 64) : 1024); break;
        default: n = gen_broken(c, s_buf, paced ? rnd_in(c, 1, 64) : 800); break;
        }
        size_t k = soak_ec_raw(&c->ec, s_buf, n, gg == G_FRAMES);
        if (paced) {
            pump(c, rnd_in(c, 0, 5000) * 1000ull);
        } else {
            pump(c, k < n ? 500000 : 20000);
        }
    }
}

/* ---- scenarios ---- */

static int sc_random_bytes(soak_ctx_t *c)
{
    if (open_ec(c) != 0) {
        return 0;
    }
    uint64_t dur = soak_scen_ns(c, 0.3, 3.0);
    bool paced = chance(c, 0.5);
    static const double bias[] = {0.0, 0.1, 0.5};
    double b = bias[rnd_in(c, 0, 2)];
    c->ec.answer = chance(c, 0.5);
    soak_log(c, "  %.2f s, %s, line-code bias %.1f, answering %d", (double)dur / 1e9,
             paced ? "paced" : "flat out", b, c->ec.answer);
    stream(c, dur, G_RANDOM, paced, b);
    return 0;
}

static int sc_valid_frames(soak_ctx_t *c)
{
    if (open_ec(c) != 0) {
        return 0;
    }
    maybe_enabled(c, 0.5);
    uint64_t dur = soak_scen_ns(c, 0.3, 3.0);
    bool paced = chance(c, 0.5);
    c->ec.answer = chance(c, 0.5);
    soak_log(c, "  %.2f s, %s, answering %d", (double)dur / 1e9, paced ? "paced" : "flat out",
             c->ec.answer);
    stream(c, dur, G_FRAMES, paced, 0);
    return 0;
}

static int sc_broken_frames(soak_ctx_t *c)
{
    if (open_ec(c) != 0) {
        return 0;
    }
    maybe_enabled(c, 0.5);
    uint64_t dur = soak_scen_ns(c, 0.3, 3.0);
    bool paced = chance(c, 0.6);
    c->ec.answer = chance(c, 0.5);
    soak_log(c, "  %.2f s, %s, answering %d", (double)dur / 1e9, paced ? "paced" : "flat out",
             c->ec.answer);
    stream(c, dur, G_BROKEN, paced, 0);
    return 0;
}

/* -- bad messages: every validation failure of interface.md 4.3 -- */

enum { A_TYPE = 0, A_COUNT, A_PATTERN };
static const char *const k_alert[] = {"ALERT Invalid Message Type in Message",
                                      "ALERT Invalid Number of Words in Message",
                                      "ALERT Invalid Test Pattern Received"};

typedef struct {
    const char *name;
    bool sotm;
    int alert;
} badcase_t;

static const badcase_t k_bad[] = {
    {"select: no word", false, A_TYPE},
    {"select: header type not 0x05", false, A_TYPE},
    {"select: NAVSAT (0x06, not supported)", false, A_TYPE},
    {"select: reserved identification bit", false, A_TYPE},
    {"select: header count not 4", false, A_COUNT},
    {"select: fewer than 4 words", false, A_COUNT},
    {"select: more than 4 words", false, A_COUNT},
    {"select: more than 32 words", false, A_COUNT},
    {"select: word 2 not 0xAAAA", false, A_PATTERN},
    {"select: word 4 not 0x5555", false, A_PATTERN},
    {"test: no word", true, A_TYPE},
    {"test: header type not 0x04", true, A_TYPE},
    {"test: header count not 11", true, A_COUNT},
    {"test: fewer than 11 words", true, A_COUNT},
    {"test: more than 11 words", true, A_COUNT},
    {"test: more than 32 words", true, A_COUNT},
    {"test: word 2 not 0xAAAA", true, A_PATTERN},
    {"test: word 11 not 0x5555", true, A_PATTERN},
    {"test: a pattern word wrong", true, A_PATTERN},
};
#define NBAD (sizeof k_bad / sizeof k_bad[0])

static uint16_t other_than(soak_ctx_t *c, uint16_t avoid)
{
    uint16_t v;
    do {
        v = (uint16_t)soak_rnd(&c->rng);
    } while (v == avoid);
    return v;
}

static void make_bad(soak_ctx_t *c, unsigned i, msg_buf_t *m, unsigned *extra)
{
    *extra = 0;
    uint16_t sel = (uint16_t)rnd_in(c, 1, 3);
    if (k_bad[i].sotm) {
        msg_build_test(m);
    } else {
        msg_build_select(m, sel);
    }
    unsigned N = m->n;
    switch (i) {
    case 0:
    case 10: m->n = 0; break;
    case 1: {
        uint8_t t;
        do {
            t = (uint8_t)soak_rnd(&c->rng);
        } while (t == MSG_TYPE_SELECT);
        m->w[0] = (uint16_t)(t << 8 | 4);
        break;
    }
    case 2: m->w[0] = (uint16_t)(MSG_TYPE_NAVSAT << 8 | 4); break;
    case 3: m->w[2] = (uint16_t)(sel | (rnd_in(c, 1, 0x3FFF) << 2)); break;
    case 4:
    case 12: {
        uint8_t k;
        do {
            k = (uint8_t)soak_rnd(&c->rng);
        } while (k == N);
        m->w[0] = (uint16_t)((m->w[0] & 0xFF00u) | k);
        break;
    }
    case 5:
    case 13: m->n = (uint8_t)rnd_in(c, 1, N - 1); break;
    case 6:
    case 14: {
        unsigned n = rnd_in(c, N + 1, MSG_MAX_WORDS);
        for (unsigned j = N; j < n; j++) {
            m->w[j] = (uint16_t)soak_rnd(&c->rng);
        }
        m->n = (uint8_t)n;
        break;
    }
    case 7:
    case 15: *extra = rnd_in(c, MSG_MAX_WORDS - N + 1, 3 * MSG_MAX_WORDS); break;
    case 8:
    case 16: m->w[1] = other_than(c, MSG_TEST_WORD_FIRST); break;
    case 9:
    case 17: m->w[N - 1] = other_than(c, MSG_TEST_WORD_LAST); break;
    case 11: {
        /* SOTM followed by select data, or another type with count 11 */
        if (chance(c, 0.5)) {
            msg_build_select(m, sel);
        } else {
            uint8_t t;
            do {
                t = (uint8_t)soak_rnd(&c->rng);
            } while (t == MSG_TYPE_TEST);
            m->w[0] = (uint16_t)(t << 8 | N);
        }
        break;
    }
    case 18: {
        unsigned j = rnd_in(c, 2, N - 2);
        m->w[j] = other_than(c, m->w[j]);
        break;
    }
    default: break;
    }
}

/* The order of the bad-message cases: the select cases need ENABLED, all
 * of them first (shuffled), then the test message cases (a SOTM restarts
 * enabling; the INS stays DOWN). Returns how many select cases. */
static unsigned bad_order(soak_ctx_t *c, unsigned order[NBAD])
{
    unsigned nsel = 0, ntest = 0;
    for (unsigned i = 0; i < NBAD; i++) {
        if (!k_bad[i].sotm) {
            order[nsel++] = i;
        }
    }
    for (unsigned i = 0; i < NBAD; i++) {
        if (k_bad[i].sotm) {
            order[nsel + ntest++] = i;
        }
    }
    for (unsigned i = nsel; i > 1; i--) {
        unsigned j = rnd_in(c, 0, i - 1), t = order[i - 1];
        order[i - 1] = order[j];
        order[j] = t;
    }
    return nsel;
}

/* The alerts of the bad messages: the first failed check of 4.3 decides
 * (the background prints them within a few ms). Checked only when every
 * case was answered. */
static int check_bad_alerts(soak_ctx_t *c, long out0, const unsigned want[3], bool complete)
{
    unsigned got[3] = {0, 0, 0};
    uint64_t t0 = soak_now_ns();
    do {
        pump(c, 20 * NS_PER_MS);
        for (int a = 0; a < 3; a++) {
            got[a] = soak_ins_count_out(&c->ins, out0, k_alert[a]);
        }
    } while ((got[0] < want[0] || got[1] < want[1] || got[2] < want[2]) &&
             soak_now_ns() - t0 < NS_PER_S);
    soak_log(c, "  alerts: type %u/%u, count %u/%u, pattern %u/%u%s", got[0], want[0], got[1],
             want[1], got[2], want[2], complete ? "" : " (not every case answered: not checked)");
    if (complete && (got[0] != want[0] || got[1] != want[1] || got[2] != want[2])) {
        return soak_fail(c, "validation alerts: Invalid Message Type %u (want %u), Invalid Number "
                         "of Words %u (want %u), Invalid Test Pattern %u (want %u)",
                         got[0], want[0], got[1], want[1], got[2], want[2]);
    }
    return 0;
}

static int sc_bad_messages(soak_ctx_t *c)
{
    soak_ec_t *ec = &c->ec;
    if (open_ec(c) != 0) {
        return 0;
    }
    if (soak_enable(c, MSG_SEL_ATTITUDE | MSG_SEL_NAV) != 0) {
        return -1;
    }
    long out0 = soak_ins_out_size(&c->ins);
    unsigned want[3] = {0, 0, 0};
    unsigned order[NBAD];
    unsigned nsel = bad_order(c, order);
    bool complete = true;
    for (unsigned n = 0; n < NBAD; n++) {
        unsigned i = order[n];
        msg_buf_t m;
        unsigned extra;
        make_bad(c, i, &m, &extra);
        soak_xf_t r = XF_NONE;
        for (int attempt = 0; attempt < 2; attempt++) {
            ec->xf_extra = extra;
            r = soak_ec_xfer(ec, k_bad[i].sotm ? PIO_EF_SOTM : PIO_EF_SOM, &m);
            ec->xf_extra = 0;
            if (r != XF_NAK_EARLY && r != XF_TIMEOUT && r != XF_ATTN1) {
                break;
            }
            /* not ENABLED any more (the host held an end up): again */
            soak_log(c, "  %s: %s; enabling again", k_bad[i].name, soak_xf_name(r));
            if (soak_enable(c, MSG_SEL_ATTITUDE | MSG_SEL_NAV) != 0) {
                return -1;
            }
        }
        c->cur_stats->naks_expected++;
        soak_log(c, "  %s (%u words%s): %s", k_bad[i].name, m.n, extra ? " + extra" : "",
                 soak_xf_name(r));
        if (r == XF_ACK) {
            return soak_fail(c, "the INS ACKed a bad message (%s, header 0x%04X, %u words)",
                             k_bad[i].name, m.n ? m.w[0] : 0, m.n + extra);
        }
        if (r == XF_NAK) {
            c->cur_stats->naks_seen++;
            want[k_bad[i].alert]++;
        } else {
            complete = false;
            c->cur_stats->host_skips++;
        }
        if (n + 1 == nsel) {
            /* a valid select data between: the link took no harm */
            msg_build_select(&m, MSG_SEL_ATTITUDE);
            r = soak_ec_xfer(ec, PIO_EF_SOM, &m);
            soak_log(c, "  valid select data 0x0001 after the bad ones: %s", soak_xf_name(r));
            if (r == XF_NAK || r == XF_NAK_EARLY) {
                return soak_fail(c, "after %u rejected select data the INS refused a valid one "
                                 "(%s)", nsel, soak_xf_name(r));
            }
        }
    }
    return check_bad_alerts(c, out0, want, complete);
}

static int sc_sotm_storm(soak_ctx_t *c)
{
    if (open_ec(c) != 0) {
        return 0;
    }
    maybe_enabled(c, 0.5);
    unsigned n = rnd_in(c, 10, 3000);
    bool paced = chance(c, 0.3);
    c->ec.answer = chance(c, 0.5);
    size_t o = 0;
    msg_buf_t t;
    msg_build_test(&t);
    for (unsigned i = 0; i < n && o + 4 * 16 < BUF_MAX; i++) {
        o += put_frame(s_buf + o, PIO_EF, PIO_EF_SOTM);
        unsigned words = chance(c, 0.7) ? 0 : rnd_in(c, 0, MSG_N_TEST);
        for (unsigned j = 0; j < words; j++) {
            o += put_frame(s_buf + o, PIO_DATA, t.w[j]);
        }
        if (words == MSG_N_TEST && chance(c, 0.5)) {
            o += put_frame(s_buf + o, PIO_EF, PIO_EF_EOM);
        }
    }
    uint64_t dur = soak_scen_ns(c, 0.5, 3.0);
    soak_log(c, "  %u SOTMs (%zu bytes), %s, answering %d", n, o, paced ? "paced" : "flat out",
             c->ec.answer);
    size_t sent = send_all(c, s_buf, o, soak_now_ns() + dur, paced);
    soak_log(c, "  %zu of %zu bytes taken", sent, o);
    pump(c, 50 * NS_PER_MS);
    return 0;
}

static int sc_attn_flood(soak_ctx_t *c)
{
    if (open_ec(c) != 0) {
        return 0;
    }
    maybe_enabled(c, 0.6);
    static const uint16_t attn[] = {PIO_EF_ATTN1, PIO_EF_ATTN2, PIO_EF_ATTN4};
    static const char *const name[] = {"ATTN1", "ATTN2", "ATTN4", "mixed ATTNs"};
    unsigned v = rnd_in(c, 0, 3);
    unsigned n = rnd_in(c, 100, 15000);
    bool paced = chance(c, 0.4);
    c->ec.answer = chance(c, 0.5);
    size_t o = 0;
    for (unsigned i = 0; i < n; i++) {
        o += put_frame(s_buf + o, PIO_EF, attn[v == 3 ? rnd_in(c, 0, 2) : v]);
    }
    uint64_t dur = soak_scen_ns(c, 0.5, 3.0);
    soak_log(c, "  %u %s, %s, answering %d", n, name[v], paced ? "paced" : "flat out",
             c->ec.answer);
    size_t sent = send_all(c, s_buf, o, soak_now_ns() + dur, paced);
    soak_log(c, "  %zu of %zu bytes taken", sent, o);
    pump(c, 50 * NS_PER_MS);
    return 0;
}

static int sc_ef_flood(soak_ctx_t *c)
{
    if (open_ec(c) != 0) {
        return 0;
    }
    maybe_enabled(c, 0.9);
    c->ec.answer = true;
    static const uint16_t efs[] = {PIO_EF_RTR, PIO_EF_ACK, PIO_EF_NAK, PIO_EF_EOM, PIO_EF_SOM,
                                   0x0000, 0x0007, 0xFFFF};
    uint64_t dur = soak_scen_ns(c, 0.5, 3.0);
    unsigned burst = rnd_in(c, 1, 50);
    soak_log(c, "  %.2f s of RTR/ACK/NAK/EOM/SOM/unknown EFs, bursts up to %u, the EC answering",
             (double)dur / 1e9, burst);
    uint64_t end = soak_now_ns() + dur;
    while (soak_now_ns() < end) {
        size_t o = 0;
        unsigned k = rnd_in(c, 1, burst);
        for (unsigned i = 0; i < k; i++) {
            o += put_frame(s_buf + o, PIO_EF, efs[rnd_in(c, 0, 7)]);
        }
        soak_ec_raw(&c->ec, s_buf, o, true);
        pump(c, rnd_in(c, 0, 5000) * 1000ull);
    }
    return 0;
}

static int sc_select_toggle(soak_ctx_t *c)
{
    soak_ec_t *ec = &c->ec;
    if (open_ec(c) != 0) {
        return 0;
    }
    if (soak_enable(c, MSG_SEL_ATTITUDE | MSG_SEL_NAV) != 0) {
        return -1;
    }
    uint64_t dur = soak_scen_ns(c, 0.5, 3.0);
    double rude = (double)rnd_in(c, 0, 100) / 100.0;
    unsigned gap_ms = rnd_in(c, 0, 100);
    soak_log(c, "  %.2f s, %.0f%% without waiting for answers, gaps up to %u ms", (double)dur / 1e9,
             rude * 100, gap_ms);
    uint64_t end = soak_now_ns() + dur;
    unsigned n = 0, zeros = 0;
    while (soak_now_ns() < end) {
        static const uint16_t sels[] = {0x0000, 0x0001, 0x0002, 0x0003};
        uint16_t sel = sels[rnd_in(c, 0, 3)];
        msg_buf_t m;
        msg_build_select(&m, sel);
        n++;
        zeros += sel == 0;
        if (chance(c, rude)) {
            soak_ec_word(ec, PIO_EF, PIO_EF_SOM);
            if (chance(c, 0.2)) {
                soak_ec_word(ec, PIO_EF, PIO_EF_SOM);   /* abandons the first */
            }
            soak_ec_msg_words(ec, &m);
            soak_ec_word(ec, PIO_EF, PIO_EF_EOM);
        } else {
            soak_xf_t r = soak_ec_xfer(ec, PIO_EF_SOM, &m);
            if (sel == 0 || r == XF_NAK_EARLY || r == XF_TIMEOUT) {
                char err[200];
                if (soak_ec_enable(ec, (uint16_t)rnd_in(c, 1, 3), 800 * NS_PER_MS, err, sizeof err) != 0) {
                    soak_log(c, "  (enabling again failed: %s)", err);
                }
            }
        }
        pump(c, rnd_in(c, 0, gap_ms) * NS_PER_MS);
    }
    soak_log(c, "  %u select data sent, %u of them 0x0000", n, zeros);
    return 0;
}

static int sc_long_burst(soak_ctx_t *c)
{
    if (open_ec(c) != 0) {
        return 0;
    }
    maybe_enabled(c, 0.5);
    double hi = c->scen_max_s * 2 > 3.0 ? c->scen_max_s * 2 : 3.0;
    uint64_t dur = (uint64_t)rnd_in(c, 1500, (uint32_t)(hi * 1000)) * NS_PER_MS;
    c->ec.answer = chance(c, 0.5);
    soak_log(c, "  %.2f s flat out: random bytes, frames, broken frames, whole messages; "
             "answering %d", (double)dur / 1e9, c->ec.answer);
    uint64_t end = soak_now_ns() + dur;
    msg_buf_t t, s;
    msg_build_test(&t);
    while (soak_now_ns() < end && !tl_stopped()) {
        uint32_t k = rnd_in(c, 0, 9);
        if (k < 7) {
            stream(c, 5 * NS_PER_MS, k < 3 ? G_RANDOM : k < 5 ? G_FRAMES : G_BROKEN, false, 0.05);
        } else {
            /* whole transfers back to back, not waiting for answers */
            size_t o = 0;
            for (unsigned i = 0; i < 100; i++) {
                bool test = chance(c, 0.5);
                msg_build_select(&s, (uint16_t)rnd_in(c, 0, 3));
                const msg_buf_t *m = test ? &t : &s;
                o += put_frame(s_buf + o, PIO_EF, test ? PIO_EF_SOTM : PIO_EF_SOM);
                for (unsigned j = 0; j < m->n; j++) {
                    o += put_frame(s_buf + o, PIO_DATA, m->w[j]);
                }
                o += put_frame(s_buf + o, PIO_EF, PIO_EF_EOM);
            }
            send_all(c, s_buf, o, soak_now_ns() + 20 * NS_PER_MS, false);
        }
    }
    return 0;
}

static int sc_no_read(soak_ctx_t *c)
{
    soak_ec_t *ec = &c->ec;
    if (open_ec(c) != 0) {
        return 0;
    }
    if (soak_enable(c, (uint16_t)rnd_in(c, 1, 3)) != 0) {
        return -1;
    }
    double hi = c->scen_max_s * 1.7 > 1.5 ? c->scen_max_s * 1.7 : 1.5;
    uint64_t dur = (uint64_t)rnd_in(c, 1000, (uint32_t)(hi * 1000)) * NS_PER_MS;
    bool blind = chance(c, 0.3);
    bool flush = chance(c, 0.5);
    soak_log(c, "  not reading for %.2f s%s; then %s", (double)dur / 1e9,
             blind ? " (writing blind RTR/ACKs meanwhile)" : "",
             flush ? "the backlog flushed" : "the backlog read and answered");
    uint64_t end = soak_now_ns() + dur;
    while (soak_now_ns() < end) {
        if (blind) {
            soak_ec_word(ec, PIO_EF, chance(c, 0.5) ? PIO_EF_RTR : PIO_EF_ACK);
        }
        soak_ec_poll(ec, soak_now_ns() + rnd_in(c, 5, 60) * NS_PER_MS, false);
    }
    if (flush) {
        tcflush(ec->fd, TCIFLUSH);
        soak_ec_reset(ec);
    } else {
        ec->answer = true;
        pump(c, 200 * NS_PER_MS);
    }
    return 0;
}

/* a second EC on the same pty, sharing the model */
static int sc_reopen(soak_ctx_t *c)
{
    soak_ec_t *ec = &c->ec;
    unsigned cycles = rnd_in(c, 1, 8);
    bool two = chance(c, 0.3);
    soak_log(c, "  %u close/reopen cycles%s", cycles, two ? ", a second EC fd beside" : "");
    static soak_ec_t ec2;
    if (two) {
        soak_ec_init(&ec2, ec->path, &c->model);
        if (soak_ec_open(&ec2) != 0) {
            two = false;
        }
    }
    for (unsigned i = 0; i < cycles; i++) {
        if (open_ec(c) != 0) {
            return 0;
        }
        uint8_t f[4];
        unsigned what = rnd_in(c, 0, 4);
        switch (what) {
        case 0: break;
        case 1:         /* close in the middle of a frame */
            pio_frame_encode(f, PIO_EF, any_ef(c));
            soak_ec_raw(ec, f, rnd_in(c, 1, 3), false);
            break;
        case 2: {
            size_t n = gen_frames(c, s_buf, rnd_in(c, 1, 50));
            soak_ec_raw(ec, s_buf, n, true);
            break;
        }
        case 3: {       /* close in the middle of a transfer */
            msg_buf_t m;
            msg_build_select(&m, (uint16_t)rnd_in(c, 1, 3));
            soak_ec_word(ec, PIO_EF, PIO_EF_SOM);
            m.n = (uint8_t)rnd_in(c, 0, 3);
            soak_ec_msg_words(ec, &m);
            break;
        }
        default: {      /* close half-way through enabling */
            msg_buf_t m;
            msg_build_test(&m);
            soak_ec_word(ec, PIO_EF, PIO_EF_ATTN2);
            soak_ec_word(ec, PIO_EF, PIO_EF_SOTM);
            m.n = (uint8_t)rnd_in(c, 0, MSG_N_TEST);
            soak_ec_msg_words(ec, &m);
            break;
        }
        }
        if (two) {
            size_t n = gen_frames(c, s_buf, rnd_in(c, 1, 20));
            soak_ec_raw(&ec2, s_buf, n, true);
            soak_ec_drain_out(&ec2, 100 * NS_PER_MS);
        }
        soak_ec_drain_out(ec, 100 * NS_PER_MS);   /* what is left is dropped by close */
        soak_ec_close(ec);
        soak_sleep_ns(rnd_in(c, 0, 300) * NS_PER_MS);
    }
    if (two) {
        soak_ec_close(&ec2);
        tl_bq_free(&ec2.outq);
        free(ec2.samples);
    }
    (void)open_ec(c);
    return 0;
}

static int sc_stop_cont(soak_ctx_t *c)
{
    soak_ec_t *ec = &c->ec;
    if (open_ec(c) != 0) {
        return 0;
    }
    maybe_enabled(c, 0.6);
    unsigned cycles = rnd_in(c, 1, 4);
    soak_log(c, "  %u SIGSTOP/SIGCONT cycles", cycles);
    for (unsigned i = 0; i < cycles; i++) {
        uint64_t stop = (uint64_t)rnd_in(c, 30, (uint32_t)(c->scen_max_s * 800)) * NS_PER_MS;
        unsigned what = rnd_in(c, 0, 3);
        static const char *const wn[] = {"nothing", "garbage flat out (the pty fills)",
                                         "enabling attempts", "frames, paced"};
        soak_log(c, "  stopped %.0f ms, writing %s", (double)stop / 1e6, wn[what]);
        if (soak_ins_signal(&c->ins, SIGSTOP) != 0) {
            return 0;
        }
        uint64_t end = soak_now_ns() + stop;
        switch (what) {
        case 0: pump(c, stop); break;
        case 1: stream(c, stop, G_MIX, false, 0.1); break;
        case 2:
            while (soak_now_ns() < end) {
                msg_buf_t m;
                msg_build_test(&m);
                soak_ec_word(ec, PIO_EF, PIO_EF_ATTN2);
                soak_ec_word(ec, PIO_EF, PIO_EF_SOTM);
                soak_ec_msg_words(ec, &m);
                soak_ec_word(ec, PIO_EF, PIO_EF_EOM);
                pump(c, rnd_in(c, 5, 100) * NS_PER_MS);
            }
            break;
        default: stream(c, stop, G_FRAMES, true, 0); break;
        }
        soak_ins_signal(&c->ins, SIGCONT);
        pump(c, rnd_in(c, 0, 300) * NS_PER_MS);
    }
    return 0;
}

/* -- kill -9 of a child EC: it reports every byte write() accepted, then
 * idles; only then is it killed, so soak knows what reached the pty -- */

static void child_ec(soak_ctx_t *c, int report_fd, unsigned what)
{
    static soak_ec_t ce;
    static tl_bq_t cap;
    soak_ec_init(&ce, c->ec.path, &c->model);   /* the model: soak's copy */
    ce.capture = &cap;
    if (soak_ec_open(&ce) == 0) {
        switch (what) {
        case 0: {       /* a whole enabling, messages received, then it dies */
            char err[200];
            if (soak_ec_enable(&ce, (uint16_t)rnd_in(c, 1, 3), NS_PER_S, err, sizeof err) == 0) {
                soak_ec_poll(&ce, soak_now_ns() + rnd_in(c, 50, 1000) * NS_PER_MS, true);
            }
            break;
        }
        case 1: {
            size_t n = gen_random(c, s_buf, rnd_in(c, 1, 20000), 0.1);
            soak_ec_raw(&ce, s_buf, n, false);
            break;
        }
        case 2: {       /* a transfer started, never finished */
            msg_buf_t m;
            bool test = chance(c, 0.5);
            if (test) {
                msg_build_test(&m);
            } else {
                msg_build_select(&m, (uint16_t)rnd_in(c, 1, 3));
            }
            soak_ec_word(&ce, PIO_EF, test ? PIO_EF_SOTM : PIO_EF_SOM);
            soak_ec_poll(&ce, soak_now_ns() + 5 * NS_PER_MS, true);
            m.n = (uint8_t)rnd_in(c, 0, m.n - 1u);
            soak_ec_msg_words(&ce, &m);
            break;
        }
        default: {      /* half a frame */
            uint8_t f[4];
            pio_frame_encode(f, PIO_EF, any_ef(c));
            soak_ec_raw(&ce, f, rnd_in(c, 1, 3), false);
            break;
        }
        }
        soak_ec_drain_out(&ce, NS_PER_S);
        soak_ec_reset(&ce);     /* frames never taken are not sent */
    }
    uint64_t len = cap.len;
    ssize_t w = write(report_fd, &len, sizeof len);
    size_t off = 0;
    while (w > 0 && off < len) {
        w = write(report_fd, cap.b + cap.off + off, len - off);
        off += w > 0 ? (size_t)w : 0;
    }
    for (;;) {
        pause();            /* idle: soak kills us now */
    }
}

static int read_full(int fd, void *buf, size_t n, uint64_t end_ns)
{
    size_t off = 0;
    while (off < n) {
        uint64_t now = soak_now_ns();
        if (now >= end_ns) {
            return -ETIMEDOUT;
        }
        struct pollfd p = {fd, POLLIN, 0};
        int rc = poll(&p, 1, (int)((end_ns - now) / NS_PER_MS) + 1);
        if (rc < 0 && errno == EINTR) {
            continue;
        }
        if (rc <= 0) {
            continue;
        }
        ssize_t k = read(fd, (uint8_t *)buf + off, n - off);
        if (k == 0) {
            return -EPIPE;
        }
        if (k < 0) {
            if (errno == EINTR || errno == EAGAIN) {
                continue;
            }
            return -errno;
        }
        off += (size_t)k;
    }
    return 0;
}

static int sc_kill_child(soak_ctx_t *c)
{
    soak_ec_t *ec = &c->ec;
    unsigned rounds = rnd_in(c, 1, 3);
    static const char *const wn[] = {"enables and receives", "writes random bytes",
                                     "starts a transfer", "writes half a frame"};
    for (unsigned i = 0; i < rounds; i++) {
        unsigned what = rnd_in(c, 0, 3);
        bool keep = chance(c, 0.5);
        soak_log(c, "  child EC %s, then kill -9 (soak's fd %s)", wn[what], keep ? "kept" : "closed");
        soak_ec_drain_out(ec, 200 * NS_PER_MS);
        soak_ec_reset(ec);
        if (!keep) {
            soak_ec_close(ec);
        }
        int p[2];
        if (pipe(p) != 0) {
            return soak_fail(c, "pipe: %s", strerror(errno));
        }
        soak_rng_t child_rng = {soak_rnd(&c->rng)};
        fflush(NULL);
        pid_t pid = fork();
        if (pid < 0) {
            close(p[0]);
            close(p[1]);
            return soak_fail(c, "fork: %s", strerror(errno));
        }
        if (pid == 0) {
            close(p[0]);
            if (ec->fd >= 0) {
                close(ec->fd);      /* the child has its own */
            }
            c->rng = child_rng;
            child_ec(c, p[1], what);
            _exit(0);
        }
        close(p[1]);
        uint64_t len = 0;
        uint64_t end = soak_now_ns() + 5 * NS_PER_S;
        int rc = read_full(p[0], &len, sizeof len, end);
        uint8_t *b = NULL;
        if (rc == 0 && len > 0) {
            b = malloc(len);
            rc = b != NULL ? read_full(p[0], b, len, end) : -ENOMEM;
        }
        kill(pid, SIGKILL);
        int st;
        while (waitpid(pid, &st, 0) < 0 && errno == EINTR) {
        }
        close(p[0]);
        if (rc != 0) {
            free(b);
            return soak_fail(c, "the child EC did not report its bytes: %s", strerror(-rc));
        }
        /* the child's bytes came after everything of ours, and before anything more */
        soak_model_feed(&c->model, b, len);
        ec->tx_bytes += len;
        free(b);
        soak_log(c, "  child %d killed after %llu bytes", (int)pid, (unsigned long long)len);
        pump(c, rnd_in(c, 0, 200) * NS_PER_MS);
    }
    (void)open_ec(c);
    return 0;
}

static int sc_console(soak_ctx_t *c)
{
    if (open_ec(c) != 0) {
        return 0;
    }
    if (soak_enable(c, MSG_SEL_ATTITUDE | MSG_SEL_NAV) != 0) {
        return -1;
    }
    static const char *const faults[] = {
        "FAULT ROLL = 2.5", "FAULT PITCH = 1", "FAULT HEADING = 45", "FAULT SPEED = 12",
        "FAULT ROLL_RATE = 0.5", "FAULT VEL_NORTH = 10", "FAULT LATITUDE = 10",
        "FAULT VEL_INT_EAST = 1000",
    };
    static const char *const junk[] = {"RESET", "FAULT", "SHOW SPEED", "FAULT NOPE = 1",
                                       "SET NOPE = 3", "DX OFF", "xyzzy"};
    uint64_t dur = soak_scen_ns(c, 0.5, 3.0);
    unsigned gap = rnd_in(c, 20, 300);
    soak_log(c, "  %.2f s of RESET GYRO, FAULT, ENTER, CANCEL, DX ON/OFF on the console, every "
             "%u ms at most; the EC enabled and answering", (double)dur / 1e9, gap);
    soak_ec_clear_records(&c->ec);
    unsigned resets = 0, cmds = 0;
    uint64_t end = soak_now_ns() + dur;
    while (soak_now_ns() < end) {
        uint32_t k = rnd_in(c, 0, 99);
        const char *cmd;
        if (k < 40) {
            cmd = "RESET GYRO";
            resets++;
        } else if (k < 60) {
            cmd = faults[rnd_in(c, 0, 7)];
        } else if (k < 75) {
            cmd = "ENTER";
        } else if (k < 85) {
            cmd = "FAULT ALL = OFF";
        } else if (k < 88) {
            cmd = "CANCEL";
        } else if (k < 91) {
            cmd = "DX ON soak.dx";
        } else if (k < 94) {
            cmd = "DX OFF";
        } else {
            cmd = junk[rnd_in(c, 0, 6)];
        }
        if (soak_ins_console(&c->ins, cmd) == 0) {
            cmds++;
        }
        pump(c, rnd_in(c, 1, gap) * NS_PER_MS);
    }
    soak_ins_console(&c->ins, "FAULT ALL = OFF");
    soak_ins_console(&c->ins, "ENTER");
    if (!c->dx_always) {
        soak_ins_console(&c->ins, "DX OFF");
    }
    pump(c, 100 * NS_PER_MS);
    unsigned ts = c->ec.msgs[MSG_TYPE_TIME_STATUS], att = c->ec.msgs[MSG_TYPE_ATTITUDE];
    soak_log(c, "  %u commands (%u RESET GYRO); %u time and status, %u attitude messages, "
             "%u invalid, %u out of range", cmds, resets, ts, att, c->ec.invalid,
             c->ec.range_errors);
    if (c->ec.invalid > 0 || c->ec.range_errors > 0) {
        return soak_fail(c, "with console commands: %s", c->ec.last_invalid);
    }
    if (resets > 0 && ts == 0 && att > 0 && c->ec.attn1_rx == 0 && c->ec.retrans_seen == 0) {
        return soak_fail(c, "%u RESET GYRO, the link enabled (%u attitude messages), and no time "
                         "and status message", resets, att);
    }
    return 0;
}

/* a bit of everything, in short random steps (the mix of issue 8) */
/* One step of sc_mixed (s: 0..13, the PRNG's choice; 13 a pause only). */
static void mixed_step(soak_ctx_t *c, unsigned s)
{
    soak_ec_t *ec = &c->ec;
    msg_buf_t m;
    size_t n;
    switch (s) {
    case 0: n = gen_random(c, s_buf, rnd_in(c, 1, 2000), 0.1); soak_ec_raw(ec, s_buf, n, false); break;
    case 1: n = gen_frames(c, s_buf, rnd_in(c, 1, 200)); soak_ec_raw(ec, s_buf, n, true); break;
    case 2: n = gen_broken(c, s_buf, rnd_in(c, 1, 100)); soak_ec_raw(ec, s_buf, n, false); break;
    case 3: {       /* a bad message, not waiting */
        unsigned extra, i = rnd_in(c, 0, NBAD - 1);
        make_bad(c, i, &m, &extra);
        soak_ec_word(ec, PIO_EF, k_bad[i].sotm ? PIO_EF_SOTM : PIO_EF_SOM);
        soak_ec_msg_words(ec, &m);
        soak_ec_word(ec, PIO_EF, PIO_EF_EOM);
        break;
    }
    case 4:         /* select data, not waiting */
        msg_build_select(&m, (uint16_t)rnd_in(c, 0, 3));
        soak_ec_word(ec, PIO_EF, PIO_EF_SOM);
        soak_ec_msg_words(ec, &m);
        soak_ec_word(ec, PIO_EF, PIO_EF_EOM);
        break;
    case 5:
        for (unsigned i = rnd_in(c, 1, 20); i > 0; i--) {
            soak_ec_word(ec, PIO_EF, PIO_EF_SOTM);
        }
        break;
    case 6:
        for (unsigned i = rnd_in(c, 1, 50); i > 0; i--) {
            static const uint16_t a[] = {PIO_EF_ATTN1, PIO_EF_ATTN2, PIO_EF_ATTN4};
            soak_ec_word(ec, PIO_EF, a[rnd_in(c, 0, 2)]);
        }
        break;
    case 7:
        for (unsigned i = rnd_in(c, 1, 50); i > 0; i--) {
            static const uint16_t a[] = {PIO_EF_RTR, PIO_EF_ACK, PIO_EF_NAK, PIO_EF_EOM};
            soak_ec_word(ec, PIO_EF, a[rnd_in(c, 0, 3)]);
        }
        break;
    case 8: soak_ec_poll(ec, soak_now_ns() + rnd_in(c, 0, 500) * NS_PER_MS, false); break;
    case 9:
        soak_ec_drain_out(ec, 50 * NS_PER_MS);
        soak_ec_close(ec);
        soak_sleep_ns(rnd_in(c, 0, 50) * NS_PER_MS);
        open_ec(c);
        break;
    case 10:
        if (soak_ins_signal(&c->ins, SIGSTOP) == 0) {
            stream(c, rnd_in(c, 0, 300) * NS_PER_MS, G_MIX, chance(c, 0.5), 0.1);
            soak_ins_signal(&c->ins, SIGCONT);
        }
        break;
    case 11: soak_ins_console(&c->ins, "RESET GYRO"); break;
    case 12: {
        char err[200];
        (void)soak_ec_enable(ec, (uint16_t)rnd_in(c, 1, 3), 300 * NS_PER_MS, err, sizeof err);
        break;
    }
    default: break;
    }
}

static int sc_mixed(soak_ctx_t *c)
{
    soak_ec_t *ec = &c->ec;
    if (open_ec(c) != 0) {
        return 0;
    }
    uint64_t dur = soak_scen_ns(c, 1.0, 3.0);
    soak_log(c, "  %.2f s of short random steps", (double)dur / 1e9);
    uint64_t end = soak_now_ns() + dur;
    unsigned steps[14] = {0};
    while (soak_now_ns() < end && !soak_ins_dead(&c->ins)) {
        if (ec->fd < 0 && open_ec(c) != 0) {
            break;
        }
        unsigned s = rnd_in(c, 0, 13);
        steps[s]++;
        ec->answer = chance(c, 0.7);
        mixed_step(c, s);
        pump(c, rnd_in(c, 0, 50) * NS_PER_MS);
    }
    soak_log(c, "  steps: garbage %u frames %u broken %u badmsg %u select %u sotm %u attn %u "
             "efs %u noread %u reopen %u stop %u reset %u enable %u pause %u", steps[0], steps[1],
             steps[2], steps[3], steps[4], steps[5], steps[6], steps[7], steps[8], steps[9],
             steps[10], steps[11], steps[12], steps[13]);
    return 0;
}

/* the control: nothing but the well-behaved EC (not in the default set) */
static int sc_idle(soak_ctx_t *c)
{
    if (open_ec(c) != 0) {
        return 0;
    }
    c->ec.answer = true;
    pump(c, soak_scen_ns(c, 0.5, 3.0));
    return 0;
}

const soak_scen_t soak_scenarios[] = {
    {"random_bytes", "random bytes, paced or flat out, some biased to line codes", sc_random_bytes},
    {"valid_frames", "random valid frames: known and unknown EFs, data words", sc_valid_frames},
    {"broken_frames", "truncated frames, bad checks, bad line codes, stray bytes", sc_broken_frames},
    {"bad_messages", "every validation failure of interface.md 4.3: NAK and its alert",
     sc_bad_messages},
    {"sotm_storm", "SOTMs back to back, some with part of a test message", sc_sotm_storm},
    {"attn_flood", "ATTN1, ATTN2, ATTN4 or a mix, by the thousand", sc_attn_flood},
    {"ef_flood", "RTR/ACK/NAK/EOM/SOM/unknown EF bursts beside a working EC", sc_ef_flood},
    {"select_toggle", "select data 0/1/2/3 in quick succession, waiting or not", sc_select_toggle},
    {"long_burst", "seconds of everything as fast as the pty takes it", sc_long_burst},
    {"no_read", "the EC stops reading for seconds: the INS's output backs up", sc_no_read},
    {"reopen", "the EC closes and reopens the pty, mid-frame and mid-transfer", sc_reopen},
    {"stop_cont", "SIGSTOP/SIGCONT of the INS while the EC writes", sc_stop_cont},
    {"kill_child", "kill -9 of a child EC process (its bytes reported first)", sc_kill_child},
    {"console", "RESET GYRO, FAULT, ENTER, DX on the console while the link works", sc_console},
    {"mixed", "short random steps of all of the above", sc_mixed},
    {"idle", "(control, only by name) the well-behaved EC alone: what the host costs",
     sc_idle},
};
const unsigned soak_nscenarios = sizeof soak_scenarios / sizeof soak_scenarios[0];
