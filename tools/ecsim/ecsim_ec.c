/* ecsim_ec.c - the EC's two machines (the mirror image of the INS's,
 * interface.md 4), enabling, the selection, validation and decoding of
 * every INS message, the period statistics and the scripted faults.
 *
 * Input machine (INS -> EC): SOM/SOTM -> RTR, words, EOM -> validate (4.3
 * mirrored) -> ACK or NAK. Output machine (EC -> INS): SOTM + test message
 * (enabling) and SOM + select data, each with one retransmission after a
 * NAK or a T_RESP expiry, like 4.2.
 *
 * Every byte ecsim sends also goes through a shadow of the INS's frame
 * decoder, so injected garbage never forms a frame and never eats a real
 * one: the INS must count exactly garbage_bytes link errors. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ecsim.h"

#define NS_PER_S 1000000000ull
#define NS_PER_MS 1000000ull
#define ENABLE_RETRY_NS (1000 * NS_PER_MS)    /* a failed enabling is retried */
#define ENABLE_WATCHDOG_NS (1000 * NS_PER_MS) /* UP without ENABLED this long */
#define DISABLED_GRACE_NS (50 * NS_PER_MS)    /* words already in flight */
#define SETTLE_NS (100 * NS_PER_MS)           /* see ecsim_ec_connected */
#define MAX_WARNINGS 200u
#define MAX_FIRES_PER_TICK 1000

static const char *state_name(ecsim_state_t s)
{
    switch (s) {
    case EC_DOWN: return "DOWN";
    case EC_UP: return "UP";
    case EC_ENABLED: return "ENABLED";
    case EC_DISABLED: return "DISABLED";
    default: return "?";
    }
}

static double rel_s(const ecsim_t *ec, uint64_t now)
{
    return (double)(now - ec->t_start_ns) / 1e9;
}

/* Routine lines: stdout, unless --quiet. */
static void note(const ecsim_t *ec, uint64_t now, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void note(const ecsim_t *ec, uint64_t now, const char *fmt, ...)
{
    if (ec->quiet) {
        return;
    }
    va_list ap;
    va_start(ap, fmt);
    printf("%11.6f ", rel_s(ec, now));
    vprintf(fmt, ap);
    printf("\n");
    va_end(ap);
}

/* Anomalies: stderr, always (up to MAX_WARNINGS). */
static void warn(ecsim_t *ec, uint64_t now, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void warn(ecsim_t *ec, uint64_t now, const char *fmt, ...)
{
    ec->warnings++;
    ec->last_anomaly_ns = now;
    if (ec->warnings > MAX_WARNINGS) {
        if (ec->warnings == MAX_WARNINGS + 1) {
            fprintf(stderr, "ecsim: further warnings suppressed (see the summary)\n");
        }
        return;
    }
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "ecsim: %.6f ", rel_s(ec, now));
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, "\n");
    va_end(ap);
}

static uint32_t rnd(ecsim_t *ec)
{
    /* xorshift32: deterministic garbage, run after run */
    uint32_t x = ec->rng;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    ec->rng = x;
    return x;
}

static void set_state(ecsim_t *ec, ecsim_state_t s, uint64_t now)
{
    if (ec->state != s) {
        note(ec, now, "link %s", state_name(s));
    }
    ec->state = s;
    ec->t_state_ns = now;
}

/* ---- sending: every byte through the shadow decoder ---- */

static void queue_raw(ecsim_t *ec, const uint8_t *b, size_t n)
{
    if (ecsim_link_queue(ec->link, b, n) != 0) {
        fprintf(stderr, "ecsim: out of memory\n");
        exit(1);
    }
}

static bool shadow_would_frame(const pio_dec_t *d, uint8_t b)
{
    pio_dec_t c = *d;
    pio_kind_t k;
    uint16_t w;
    return pio_dec_push(&c, b, &k, &w);
}

/* Garbage byte: pushed to the shadow, never completing a frame. */
static void queue_garbage_byte(ecsim_t *ec, uint8_t b)
{
    pio_kind_t k;
    uint16_t w;
    while (shadow_would_frame(&ec->shadow, b)) {
        b = (uint8_t)rnd(ec);
    }
    (void)pio_dec_push(&ec->shadow, b, &k, &w);
    queue_raw(ec, &b, 1);
    ec->garbage_bytes++;
}

/* Empty the shadow (and so the INS's decoder) with bytes that cannot start
 * a frame; each is a link error at the INS. */
static void shadow_flush(ecsim_t *ec)
{
    while (ec->shadow.n > 0) {
        uint8_t b = 0x00;
        while (b == PIO_LINE_DATA || b == PIO_LINE_EF || shadow_would_frame(&ec->shadow, b)) {
            b++;
        }
        queue_garbage_byte(ec, b);
    }
}

static void send_word(ecsim_t *ec, pio_kind_t kind, uint16_t word)
{
    uint8_t f[PIO_FRAME_BYTES];
    pio_frame_encode(f, kind, word);
    /* the frame must decode as itself at its last byte, and not before */
    pio_dec_t c = ec->shadow;
    bool ok = true;
    for (unsigned i = 0; i < PIO_FRAME_BYTES && ok; i++) {
        pio_kind_t k;
        uint16_t w;
        bool got = pio_dec_push(&c, f[i], &k, &w);
        ok = i + 1 < PIO_FRAME_BYTES ? !got : (got && k == kind && w == word);
    }
    if (!ok) {
        shadow_flush(ec);
    }
    for (unsigned i = 0; i < PIO_FRAME_BYTES; i++) {
        pio_kind_t k;
        uint16_t w;
        (void)pio_dec_push(&ec->shadow, f[i], &k, &w);
    }
    queue_raw(ec, f, sizeof f);
    ec->words_tx++;
}

static void send_ef(ecsim_t *ec, uint16_t ef)
{
    send_word(ec, PIO_EF, ef);
    if (ef == PIO_EF_NAK) {
        ec->naks_sent++;
    } else if (ef == PIO_EF_ACK) {
        ec->acks_sent++;
    }
}

/* ---- period statistics ---- */

static void period_init(ecsim_period_t *p, double nominal_ms)
{
    memset(p, 0, sizeof *p);
    p->nominal_ms = nominal_ms;
}

static void period_break(ecsim_period_t *p)
{
    p->have_last = false;
}

static void period_add(ecsim_period_t *p, uint64_t t_ns)
{
    if (p->have_last) {
        double dt = (double)(t_ns - p->last_ns) / 1e6;
        long k = lround(dt / p->nominal_ms);
        if (k >= 2) {
            p->gaps += (uint32_t)(k - 1);
        } else {
            double dev = fabs(dt - p->nominal_ms);
            p->n++;
            p->sum_ms += dt;
            if (dev > p->max_dev_ms) {
                p->max_dev_ms = dev;
            }
            if (p->ndev == p->capdev) {
                size_t cap = p->capdev ? p->capdev * 2 : 1024;
                double *d = realloc(p->dev_ms, cap * sizeof *d);
                if (d == NULL) {
                    fprintf(stderr, "ecsim: out of memory\n");
                    exit(1);
                }
                p->dev_ms = d;
                p->capdev = cap;
            }
            p->dev_ms[p->ndev++] = dev;
        }
    }
    p->last_ns = t_ns;
    p->have_last = true;
}

static double period_p99(const ecsim_period_t *p)
{
    if (p->ndev == 0) {
        return 0.0;
    }
    double *d = malloc(p->ndev * sizeof *d);
    if (d == NULL) {
        return NAN;
    }
    memcpy(d, p->dev_ms, p->ndev * sizeof *d);
    double v = tl_pct(d, p->ndev, 99.0);
    free(d);
    return v;
}

static void periods_break(ecsim_t *ec)
{
    period_break(&ec->att);
    period_break(&ec->nav);
}

/* ---- faults ---- */

/* The index fault of this kind covering transfer no, if any. */
static ecsim_fault_t *index_fault(ecsim_t *ec, ecsim_fault_kind_t kind, uint32_t no)
{
    for (int i = 0; i < ec->nfaults; i++) {
        ecsim_fault_t *f = &ec->fault[i];
        if (f->kind == kind && f->by_index && no >= f->index &&
            (no - f->index) % f->stride == 0 && (no - f->index) / f->stride < f->count) {
            f->fired++;
            ec->faults_injected++;
            return f;
        }
    }
    return NULL;
}

/* ---- output machine (EC -> INS) ---- */

static void out_start(ecsim_t *ec, uint64_t now)
{
    send_ef(ec, ec->cur.ef);
    ec->out = O_WAIT_RTR;
    ec->out_t_ef_ns = now;
    ec->out_deadline_ns = now + ec->t_resp_ns;
}

static void out_next(ecsim_t *ec, uint64_t now)
{
    if (ec->out != O_IDLE || ec->nqueue == 0) {
        return;
    }
    ec->cur = ec->queue[0];
    memmove(ec->queue, ec->queue + 1, (size_t)(ec->nqueue - 1) * sizeof ec->queue[0]);
    ec->nqueue--;
    ec->attempt = 0;
    out_start(ec, now);
}

static void out_submit(ecsim_t *ec, const ecsim_xfer_t *x, uint64_t now)
{
    if (ec->nqueue == ECSIM_OUT_QUEUE) {
        ec->out_queue_full++;
        warn(ec, now, "output queue full: %s not sent", x->what);
        return;
    }
    ec->queue[ec->nqueue++] = *x;
    out_next(ec, now);
}

static void out_abort(ecsim_t *ec)
{
    ec->out = O_IDLE;
    ec->nqueue = 0;
}

static void in_abort(ecsim_t *ec)
{
    ec->in.open = false;
}

static void submit_select(ecsim_t *ec, uint16_t sel, ecsim_purpose_t purpose, uint64_t now)
{
    ecsim_xfer_t x;
    memset(&x, 0, sizeof x);
    x.purpose = purpose;
    x.ef = PIO_EF_SOM;
    x.sel = sel;
    x.what = "select data";
    msg_build_select(&x.m, sel);
    out_submit(ec, &x, now);
}

static void enable_start(ecsim_t *ec, uint64_t now, bool attn2, bool bad_test)
{
    out_abort(ec);
    in_abort(ec);
    periods_break(ec);
    ec->got_ins_test = false;
    ec->sel_in_force = 0;       /* the INS resets it when enabling starts */
    ec->retry_at_ns = 0;
    ec->reenable_at_ns = 0;
    set_state(ec, EC_DOWN, now);
    if (attn2) {
        send_ef(ec, PIO_EF_ATTN2);
    }
    ec->enable_attempts++;
    if (ec->t_first_sotm_ns == 0) {
        ec->t_first_sotm_ns = now;
    }
    if (ec->badtest_attempts_left > 0) {
        ec->badtest_attempts_left--;
        bad_test = true;
    }
    ecsim_xfer_t x;
    memset(&x, 0, sizeof x);
    x.purpose = OT_TEST;
    x.ef = PIO_EF_SOTM;
    x.what = "test message";
    msg_build_test(&x.m);
    if (bad_test) {
        x.m.w[5] ^= 0x0001;     /* 0xFF00 -> 0xFF01: Invalid Test Pattern */
        x.expect_nak = true;
    }
    note(ec, now, "-> %sSOTM + %stest message (enabling, attempt %u)", attn2 ? "ATTN2, " : "",
         bad_test ? "bad " : "", ec->enable_attempts);
    out_submit(ec, &x, now);
}

static void enable_retry_later(ecsim_t *ec, uint64_t now)
{
    set_state(ec, EC_DOWN, now);
    out_abort(ec);
    in_abort(ec);
    ec->retry_at_ns = now + ENABLE_RETRY_NS;
}

static void go_disabled(ecsim_t *ec, uint64_t now)
{
    in_abort(ec);
    out_abort(ec);
    ec->sel_in_force = 0;
    periods_break(ec);
    set_state(ec, EC_DISABLED, now);
}

static void out_done(ecsim_t *ec, uint64_t now, bool nak)
{
    ecsim_xfer_t x = ec->cur;
    ec->out = O_IDLE;
    if (!nak) {
        ec->acks_received++;
    }
    if (x.expect_nak) {
        if (nak) {
            ec->naks_expected++;
            note(ec, now, "<- NAK of the scripted bad %s, as expected", x.what);
        } else {
            ec->unexpected_acks++;
            warn(ec, now, "the INS ACKed a bad %s", x.what);
        }
        if (x.purpose == OT_TEST) {
            enable_retry_later(ec, now);   /* the INS stays DOWN: try again */
            return;
        }
    } else if (x.purpose == OT_TEST) {
        set_state(ec, EC_UP, now);
        ec->got_ins_test = false;
    } else if (x.purpose == OT_SELECT) {
        bool changed = x.sel != ec->sel_in_force;
        ec->sel_in_force = x.sel;
        ec->sel_time_ns = now;
        ec->last_msg_ns = now;
        note(ec, now, "<- ACK of select data 0x%04X%s", x.sel, changed ? "" : " (same selection)");
        if (x.sel == 0) {
            go_disabled(ec, now);
            return;
        }
        if (changed) {
            periods_break(ec);  /* the INS counts periods from the new selection */
        }
    }
    out_next(ec, now);
}

/* A NAK or a T_RESP expiry of the transfer open. */
static void out_failed(ecsim_t *ec, uint64_t now, const char *why)
{
    if (ec->cur.purpose == OT_TEST) {
        warn(ec, now, "enabling failed (%s): trying again in 1 s", why);
        ec->enable_failures++;
        enable_retry_later(ec, now);
        return;
    }
    if (ec->attempt == 0) {
        ec->attempt = 1;
        ec->ec_retransmissions++;
        warn(ec, now, "%s: %s retransmitted", why, ec->cur.what);
        out_start(ec, now);
        return;
    }
    ec->drops++;
    warn(ec, now, "%s again: %s dropped", why, ec->cur.what);
    ec->out = O_IDLE;
    out_next(ec, now);
}

static void resp_time(ecsim_t *ec, uint64_t now)
{
    double ms = (double)(now - ec->out_t_ef_ns) / 1e6;
    if (ms > ec->resp_max_ms) {
        ec->resp_max_ms = ms;
    }
}

/* An answer (RTR, ACK, NAK, ATTN1) the output machine is not waiting for.
 * While DOWN it is a stale word of an earlier session (a peer that went
 * away and came back), ignored; otherwise a protocol error. */
static bool unexpected_answer(ecsim_t *ec)
{
    if (ec->state == EC_DOWN || ec->state == EC_DISABLED) {
        ec->ignored_words++;
        return false;
    }
    ec->protocol_errors++;
    return true;
}

static void on_rtr(ecsim_t *ec, uint64_t now)
{
    if (ec->out != O_WAIT_RTR) {
        if (!unexpected_answer(ec)) {
            return;
        }
        warn(ec, now, "RTR with nothing awaiting it");
        return;
    }
    resp_time(ec, now);
    for (unsigned i = 0; i < ec->cur.m.n; i++) {
        send_word(ec, PIO_DATA, ec->cur.m.w[i]);
    }
    send_ef(ec, PIO_EF_EOM);
    ec->out = O_WAIT_ACK;
    ec->out_t_ef_ns = now;
    ec->out_deadline_ns = now + ec->t_resp_ns;
}

static void on_ack(ecsim_t *ec, uint64_t now)
{
    if (ec->out != O_WAIT_ACK) {
        if (!unexpected_answer(ec)) {
            return;
        }
        warn(ec, now, "ACK with nothing awaiting it");
        return;
    }
    resp_time(ec, now);
    out_done(ec, now, false);
}

static void on_nak(ecsim_t *ec, uint64_t now)
{
    if (ec->out == O_IDLE) {
        if (!unexpected_answer(ec)) {
            return;
        }
        warn(ec, now, "NAK with nothing awaiting it");
        return;
    }
    resp_time(ec, now);
    ec->naks_received++;
    if (ec->cur.expect_nak) {
        out_done(ec, now, true);
        return;
    }
    if (ec->out == O_WAIT_RTR && ec->cur.ef == PIO_EF_SOM) {
        /* 4.1: a SOM is refused at once unless communications are enabled */
        warn(ec, now, "the INS refused SOM (not ENABLED): enabling again");
        enable_start(ec, now, false, false);
        return;
    }
    out_failed(ec, now, "NAK received");
}

/* ---- input machine (INS -> EC) ---- */

/* A word for the input machine while ecsim takes none: before the INS
 * ACKed our test message (stale words of an earlier session), or disabled. */
static bool in_ignoring(ecsim_t *ec, uint64_t now)
{
    if (ec->state == EC_DOWN) {
        ec->ignored_words++;
        return true;
    }
    if (ec->state == EC_DISABLED) {
        if (now - ec->t_state_ns < DISABLED_GRACE_NS) {
            ec->ignored_words++;
        } else {
            ec->words_while_disabled++;
            warn(ec, now, "a word from the INS while communications are disabled");
        }
        return true;
    }
    return false;
}

static void on_start(ecsim_t *ec, uint16_t ef, uint64_t now)
{
    if (in_ignoring(ec, now)) {
        return;
    }
    if (ec->in.open) {
        ec->protocol_errors++;
        warn(ec, now, "%s while transfer #%u was open: abandoned", pio_ef_name(ef), ec->in.no);
    }
    ec->in.open = false;
    ec->in.ef = ef;
    ec->in.no = ++ec->xfer_no;
    ec->in.n = 0;
    ec->in.t_som_ns = now;
    if (index_fault(ec, ECF_NORTR, ec->in.no) != NULL) {
        note(ec, now, "#%u fault nortr: %s not answered", ec->in.no, pio_ef_name(ef));
        periods_break(ec);
        return;
    }
    send_ef(ec, PIO_EF_RTR);
    ec->in.open = true;
    ec->in.deadline_ns = now + ec->t_resp_ns;
}

static void on_data(ecsim_t *ec, uint16_t w, uint64_t now)
{
    if (ec->in.open) {
        if (ec->in.n < MSG_MAX_WORDS) {
            ec->in.w[ec->in.n] = w;
        }
        ec->in.n++;
        ec->in.deadline_ns = now + ec->t_resp_ns;
        return;
    }
    if (in_ignoring(ec, now)) {
        return;
    }
    ec->protocol_errors++;
    warn(ec, now, "data word 0x%04X with no transfer open", w);
}

/* 4.3 mirrored: NULL, or why the message is rejected. */
static const char *validate(const ecsim_t *ec, msg_buf_t *m)
{
    const uint16_t *w = ec->in.w;
    uint32_t n = ec->in.n;
    uint8_t type = n >= 1 ? (uint8_t)(w[0] >> 8) : 0;
    bool fits = ec->in.ef == PIO_EF_SOTM ? type == MSG_TYPE_TEST
                : (type == MSG_TYPE_ATTITUDE || type == MSG_TYPE_NAV ||
                   type == MSG_TYPE_TIME_STATUS);
    if (n < 1 || !fits) {
        return "Invalid Message Type";
    }
    unsigned N = msg_type_words(type);
    if ((w[0] & 0xFFu) != N || n != N) {
        return "Invalid Number of Words";
    }
    if (w[1] != MSG_TEST_WORD_FIRST || w[N - 1] != MSG_TEST_WORD_LAST) {
        return "Invalid Test Pattern";
    }
    if (type == MSG_TYPE_TEST) {
        for (unsigned i = 0; i < N; i++) {
            if (w[i] != msg_test_word(i)) {
                return "Invalid Test Pattern";
            }
        }
    }
    memset(m, 0, sizeof *m);
    memcpy(m->w, w, N * sizeof w[0]);
    m->n = (uint8_t)N;
    return NULL;
}

/* Field range checks of interface.md 6 and the reserved bits of 3.6. */
static void check_fields(ecsim_t *ec, const msg_buf_t *m, uint64_t now, char *line, size_t len)
{
    uint8_t type = (uint8_t)(m->w[0] >> 8);
    size_t off = strlen(line);
    for (int i = 0; i < MSG_F_COUNT; i++) {
        const msg_field_t *f = msg_field((msg_field_id_t)i);
        if (f->type != type) {
            continue;
        }
        double v;
        if (msg_get_field(m, (msg_field_id_t)i, &v) != 0) {
            continue;
        }
        if (off < len) {
            off += (size_t)snprintf(line + off, len - off, " %s=", f->name);
        }
        if (off < len) {
            off += (size_t)tl_fmt_field(line + off, len - off, f->enc, v);
        }
        bool bad = false;
        if (f->bit_checked) {
            bad = v < f->lo || (f->hi_open ? v >= f->hi : v > f->hi);
        }
        if ((i == MSG_F_NAV_STATUS || i == MSG_F_TS_STATUS) &&
            ((unsigned)v & MSG_ST_RESERVED_MASK) != 0) {
            bad = true;
        }
        if (i == MSG_F_BIT_WORD && ((unsigned)v & 0x7FE0u) != 0) {
            bad = true;
        }
        if (bad) {
            ec->range_errors++;
            char vb[32];
            tl_fmt_field(vb, sizeof vb, f->enc, v);
            warn(ec, now, "#%u %s field %s = %s outside its valid range", ec->in.no,
                 tl_msg_tag(type), f->name, vb);
        }
    }
}

static void became_enabled(ecsim_t *ec, uint64_t now)
{
    set_state(ec, EC_ENABLED, now);
    ec->enabled_count++;
    if (ec->t_enabled_first_ns == 0) {
        ec->t_enabled_first_ns = now;
    }
    ec->last_msg_ns = now;
    ec->sel_time_ns = now;
    if (ec->select >= 0) {
        submit_select(ec, (uint16_t)ec->select, OT_SELECT, now);
    }
}

static void on_message(ecsim_t *ec, const msg_buf_t *m, bool retrans, uint64_t now)
{
    uint8_t type = (uint8_t)(m->w[0] >> 8);
    ec->last_msg_rx_ns = now;
    char line[512];
    snprintf(line, sizeof line, "#%u %s%s", ec->in.no, tl_msg_tag(type), retrans ? " (again)" : "");
    check_fields(ec, m, now, line, sizeof line);
    note(ec, ec->in.t_som_ns, "%s", line);
    switch (type) {
    case MSG_TYPE_ATTITUDE:
        if (!retrans) {
            ec->att_msgs++;
            period_add(&ec->att, ec->in.t_som_ns);
        }
        ec->last_msg_ns = now;
        break;
    case MSG_TYPE_NAV:
        if (!retrans) {
            ec->nav_msgs++;
            period_add(&ec->nav, ec->in.t_som_ns);
        }
        ec->last_msg_ns = now;
        break;
    case MSG_TYPE_TIME_STATUS:
        if (!retrans) {
            ec->ts_msgs++;
        }
        if (ec->state == EC_UP && ec->got_ins_test) {
            became_enabled(ec, now);
        }
        break;
    case MSG_TYPE_TEST:
        ec->test_msgs++;
        if (ec->state == EC_UP) {
            ec->got_ins_test = true;
        }
        break;
    default:
        break;
    }
}

static void on_eom(ecsim_t *ec, uint64_t now)
{
    if (!ec->in.open) {
        if (in_ignoring(ec, now)) {
            return;
        }
        ec->protocol_errors++;
        warn(ec, now, "EOM with no transfer open");
        return;
    }
    ec->in.open = false;
    msg_buf_t m;
    const char *why = validate(ec, &m);
    if (why != NULL) {
        ec->invalid_msgs++;
        send_ef(ec, PIO_EF_NAK);
        warn(ec, now, "#%u rejected with NAK: %s (header 0x%04X, %u words)", ec->in.no, why,
             ec->in.n ? ec->in.w[0] : 0, ec->in.n);
        return;
    }
    uint8_t type = (uint8_t)(m.w[0] >> 8);
    /* the test message is the same every time: never a "retransmission" */
    bool retrans = type != MSG_TYPE_TEST && ec->have_last[type] &&
                   memcmp(&ec->last[type], &m, sizeof m) == 0;
    ec->last[type] = m;
    ec->have_last[type] = true;
    if (retrans) {
        ec->retransmissions_seen++;
        periods_break(ec);
        if (ec->acked_last[type]) {
            /* we answered the first one ACK in time as we saw it: our ACK
             * reached the INS after its T_RESP (a deadline missed in transit) */
            warn(ec, now, "#%u %s retransmitted although we ACKed it: our ACK reached the INS late",
                 ec->in.no, tl_msg_tag(type));
        }
    }
    ec->acked_last[type] = false;
    const char *fault = NULL;
    if (index_fault(ec, ECF_NOACK, ec->in.no) != NULL) {
        fault = "noack: EOM not answered";
    } else if (index_fault(ec, ECF_NAK, ec->in.no) != NULL) {
        send_ef(ec, PIO_EF_NAK);
        fault = "nak: answered NAK";
    } else if (index_fault(ec, ECF_ATTN1, ec->in.no) != NULL) {
        send_ef(ec, PIO_EF_ATTN1);
        fault = "attn1: answered ATTN1";
    }
    if (fault != NULL) {
        note(ec, now, "#%u %s fault %s", ec->in.no, tl_msg_tag(type), fault);
        periods_break(ec);
        return;
    }
    send_ef(ec, PIO_EF_ACK);
    ec->acked_last[type] = true;
    on_message(ec, &m, retrans, now);
}

static void on_attn1(ecsim_t *ec, uint64_t now)
{
    /* the INS times out only on its input, which opens with its RTR: before
     * the words of ours it waits for, an ATTN1 is not about us */
    if (ec->out != O_WAIT_ACK) {
        if (unexpected_answer(ec)) {
            warn(ec, now, "ATTN1 with no transfer of ours awaiting it");
        }
        return;
    }
    ec->attn1_received++;
    warn(ec, now, "ATTN1 from the INS: it timed out on our transfer");
    /* it abandoned its input, our output; a transfer of its own toward us
     * goes on (the INS keeps it open) */
    {
        if (ec->cur.purpose == OT_TEST) {
            enable_retry_later(ec, now);
        } else {
            ec->out = O_IDLE;
            ec->drops++;
            out_next(ec, now);
        }
    }
}

static void on_word(ecsim_t *ec, pio_kind_t kind, uint16_t w, uint64_t now)
{
    ec->words_rx++;
    if (kind == PIO_DATA) {
        on_data(ec, w, now);
        return;
    }
    switch (w) {
    case PIO_EF_SOM:
    case PIO_EF_SOTM: on_start(ec, w, now); break;
    case PIO_EF_EOM: on_eom(ec, now); break;
    case PIO_EF_RTR: on_rtr(ec, now); break;
    case PIO_EF_ACK: on_ack(ec, now); break;
    case PIO_EF_NAK: on_nak(ec, now); break;
    case PIO_EF_ATTN1: on_attn1(ec, now); break;
    default:
        ec->protocol_errors++;
        warn(ec, now, "EF 0x%04X (%s) from the INS: %s", w, pio_ef_name(w) ? pio_ef_name(w) : "unknown",
             pio_ef_name(w) ? "only the EC sends it" : "not an EF code");
        break;
    }
}

void ecsim_ec_rx(ecsim_t *ec, const uint8_t *b, size_t n, uint64_t now)
{
    uint32_t before = ec->dec.discarded;
    for (size_t i = 0; i < n; i++) {
        pio_kind_t kind;
        uint16_t w;
        if (pio_dec_push(&ec->dec, b[i], &kind, &w)) {
            on_word(ec, kind, w, now);
        }
    }
    if (ec->dec.discarded != before) {
        warn(ec, now, "%u bytes from the INS discarded (bad line code or check)",
             ec->dec.discarded - before);
    }
}

/* ---- scripted faults by time ---- */

static void fire(ecsim_t *ec, ecsim_fault_t *f, uint64_t now)
{
    f->fired++;
    ec->faults_injected++;
    if (f->fired <= 3 || f->t1_s < 0) {
        note(ec, now, "fault %s%s", f->text, f->fired == 3 && f->t1_s >= 0 ? " (and so on)" : "");
    }
    switch (f->kind) {
    case ECF_ATTN1:
        send_ef(ec, PIO_EF_ATTN1);
        in_abort(ec);
        if (ec->out != O_IDLE) {
            ec->out = O_IDLE;
            out_next(ec, now);
        }
        break;
    case ECF_BADTYPE:
    case ECF_BADCOUNT:
    case ECF_BADPATTERN: {
        ecsim_xfer_t x;
        memset(&x, 0, sizeof x);
        x.purpose = OT_BAD;
        x.ef = PIO_EF_SOM;
        x.expect_nak = true;
        msg_build_select(&x.m, ec->sel_in_force);
        if (f->kind == ECF_BADTYPE) {
            x.m.w[0] = 0x0704;          /* no such type */
            x.what = "select data (header type 0x07)";
        } else if (f->kind == ECF_BADCOUNT) {
            x.m.w[0] = 0x0505;          /* says 5 words, 4 sent */
            x.what = "select data (header count 5)";
        } else {
            x.m.w[1] = 0xAAAB;
            x.what = "select data (test word 0xAAAB)";
        }
        out_submit(ec, &x, now);
        break;
    }
    case ECF_BADTEST:
        enable_start(ec, now, false, true);
        break;
    case ECF_GARBAGE:
        if (ecsim_link_pending(ec->link) > ECSIM_QUEUE_SOFT_CAP) {
            ec->link->tx_dropped += f->count;
            break;
        }
        for (uint32_t i = 0; i < f->count; i++) {
            queue_garbage_byte(ec, (uint8_t)rnd(ec));
        }
        shadow_flush(ec);
        break;
    case ECF_RAWGARBAGE:
        /* anything, line codes included: it may form frames and break
         * transfers; the shadow follows, so our own frames stay whole */
        if (ecsim_link_pending(ec->link) > ECSIM_QUEUE_SOFT_CAP) {
            ec->link->tx_dropped += f->count;
            break;
        }
        for (uint32_t i = 0; i < f->count; i++) {
            uint8_t b = (uint8_t)rnd(ec);
            pio_kind_t k;
            uint16_t w;
            (void)pio_dec_push(&ec->shadow, b, &k, &w);
            queue_raw(ec, &b, 1);
        }
        ec->rawgarbage_bytes += f->count;
        break;
    case ECF_HALFFRAME: {
        static const uint8_t half[2] = {PIO_LINE_DATA, 0xAA};
        shadow_flush(ec);
        queue_garbage_byte(ec, half[0]);
        queue_garbage_byte(ec, half[1]);
        break;
    }
    case ECF_FLOOD:
        ec->pending_flood += f->count;
        break;
    case ECF_EFFLOOD:
        for (uint32_t i = 0; i < f->count; i++) {
            send_word(ec, PIO_EF, (uint16_t)(0x0200u | (i & 0xFFu)));
        }
        ec->flood_words += f->count;
        break;
    case ECF_ATTN2:
        enable_start(ec, now, true, false);
        break;
    case ECF_ATTN4:
        send_ef(ec, PIO_EF_ATTN4);
        go_disabled(ec, now);
        if (f->reenable_s >= 0) {
            ec->reenable_at_ns = now + (uint64_t)(f->reenable_s * 1e9);
        }
        break;
    case ECF_SELECT0:
        submit_select(ec, 0, OT_SELECT, now);
        if (f->reenable_s >= 0) {
            ec->reenable_at_ns = now + (uint64_t)(f->reenable_s * 1e9);
        }
        break;
    case ECF_SELECT:
        submit_select(ec, f->sel, OT_SELECT, now);
        break;
    case ECF_SOTM:
        enable_start(ec, now, false, false);
        break;
    default:
        break;
    }
}

static void flood(ecsim_t *ec)
{
    /* stray data words: only between our own transfers, never inside one */
    if (ec->pending_flood == 0 || ec->out != O_IDLE) {
        return;
    }
    uint32_t n = ec->pending_flood < 4096u ? ec->pending_flood : 4096u;
    for (uint32_t i = 0; i < n; i++) {
        send_word(ec, PIO_DATA, (uint16_t)rnd(ec));
    }
    ec->pending_flood -= n;
    ec->flood_words += n;
}

/* ---- public ---- */

void ecsim_ec_init(ecsim_t *ec)
{
    pio_dec_init(&ec->dec);
    pio_dec_init(&ec->shadow);
    ec->rng = 0x1234567u;
    ec->state = EC_DOWN;
    period_init(&ec->att, 61.44);
    period_init(&ec->nav, 983.04);
    for (int i = 0; i < ec->nfaults; i++) {
        if (ec->fault[i].kind == ECF_BADTEST && !ec->fault[i].by_time) {
            ec->badtest_attempts_left += ec->fault[i].count;
            ec->fault[i].fired = ec->fault[i].count;
            ec->faults_injected += ec->fault[i].count;
        }
    }
}

void ecsim_ec_connected(ecsim_t *ec, uint64_t now)
{
    pio_dec_init(&ec->shadow);
    note(ec, now, "connected: %s", ec->link->desc);
    /* Enabling starts a little later: what the INS sent before we came is
     * drained meanwhile, and with a FIFO pair the INS opens ins2ec for
     * writing from its background, a few ms after we opened it for reading
     * (until then its answers would wait). */
    ec->retry_at_ns = now + SETTLE_NS;
}

void ecsim_ec_disconnected(ecsim_t *ec, uint64_t now)
{
    ec->disconnects++;
    warn(ec, now, "the INS side went away; waiting for it to come back");
    out_abort(ec);
    in_abort(ec);
    periods_break(ec);
    ec->retry_at_ns = 0;
    ec->reenable_at_ns = 0;
    set_state(ec, EC_DOWN, now);
    /* a half-received frame of the old session is not part of the new one */
    pio_dec_init(&ec->dec);
}

void ecsim_ec_tick(ecsim_t *ec, uint64_t now)
{
    if (ec->in.open && now >= ec->in.deadline_ns) {
        ec->in.open = false;
        ec->ec_timeouts++;
        warn(ec, now, "#%u: T_RESP expired after %u words: ATTN1", ec->in.no, ec->in.n);
        send_ef(ec, PIO_EF_ATTN1);
    }
    if (ec->out != O_IDLE && now >= ec->out_deadline_ns) {
        ec->ec_timeouts++;
        out_failed(ec, now, ec->out == O_WAIT_RTR ? "T_RESP expired awaiting RTR"
                                                  : "T_RESP expired awaiting ACK");
    }
    if (ec->retry_at_ns != 0 && now >= ec->retry_at_ns) {
        ec->retry_at_ns = 0;
        enable_start(ec, now, false, false);
    }
    if (ec->reenable_at_ns != 0 && now >= ec->reenable_at_ns) {
        ec->reenable_at_ns = 0;
        enable_start(ec, now, false, false);
    }
    if (ec->state == EC_UP && now - ec->t_state_ns > ENABLE_WATCHDOG_NS) {
        ec->enable_failures++;
        warn(ec, now, "UP for 1 s but not enabled: enabling again");
        enable_start(ec, now, false, false);
    }
    if (ec->state == EC_ENABLED && (ec->sel_in_force & MSG_SEL_VALID_MASK) != 0) {
        uint64_t limit = (ec->sel_in_force & MSG_SEL_ATTITUDE) ? 500 * NS_PER_MS
                                                                : 5 * NS_PER_S;
        if (now - ec->last_msg_ns > limit) {
            ec->silences++;
            warn(ec, now, "no message from the INS for %.1f s: enabling again",
                 (double)(now - ec->last_msg_ns) / 1e9);
            enable_start(ec, now, false, false);
        }
    }
    if (ec->t_enabled_first_ns != 0) {
        double rel = (double)(now - ec->t_enabled_first_ns) / 1e9;
        for (int i = 0; i < ec->nfaults; i++) {
            ecsim_fault_t *f = &ec->fault[i];
            int fires = 0;
            while (f->by_time && !f->done && rel >= f->next_s && fires < MAX_FIRES_PER_TICK) {
                fire(ec, f, now);
                fires++;
                if (f->t1_s < 0) {
                    f->done = true;
                } else {
                    f->next_s += f->every_s;
                    if (f->next_s > f->t1_s + 1e-9) {
                        f->done = true;
                    }
                }
            }
        }
    }
    flood(ec);
}

uint64_t ecsim_ec_next_event(const ecsim_t *ec, uint64_t now)
{
    uint64_t t = now + 10 * NS_PER_MS;
#define EARLIER(x) do { if ((x) != 0 && (x) < t) { t = (x); } } while (0)
    if (ec->in.open) {
        EARLIER(ec->in.deadline_ns);
    }
    if (ec->out != O_IDLE) {
        EARLIER(ec->out_deadline_ns);
    }
    EARLIER(ec->retry_at_ns);
    EARLIER(ec->reenable_at_ns);
    if (ec->t_enabled_first_ns != 0) {
        for (int i = 0; i < ec->nfaults; i++) {
            const ecsim_fault_t *f = &ec->fault[i];
            if (f->by_time && !f->done) {
                EARLIER(ec->t_enabled_first_ns + (uint64_t)(f->next_s * 1e9));
            }
        }
    }
#undef EARLIER
    return t < now ? now : t;
}

void ecsim_ec_shutdown(ecsim_t *ec, uint64_t now)
{
    ec->ended = true;
    ec->end_state = ec->state;
    ec->end_sel = ec->state == EC_ENABLED ? ec->sel_in_force : 0;
    ec->end_sel_s = ec->end_sel != 0 ? (double)(now - ec->sel_time_ns) / 1e9 : 0.0;
    if (ec->state == EC_UP || ec->state == EC_ENABLED) {
        note(ec, now, "-> ATTN4 (end of the run)");
        send_ef(ec, PIO_EF_ATTN4);
        go_disabled(ec, now);
    }
}

static double mean_ms(const ecsim_period_t *p)
{
    return p->n ? p->sum_ms / (double)p->n : 0.0;
}

int ecsim_ec_exit_status(const ecsim_t *ec)
{
    bool bad = ec->enabled_count == 0 || ec->invalid_msgs || ec->range_errors ||
               ec->dec.discarded || ec->protocol_errors || ec->words_while_disabled ||
               ec->unexpected_acks;
    bool scripted = false;
    for (int i = 0; i < ec->nfaults; i++) {
        scripted = scripted || ec->fault[i].kind != ECF_SELECT;
    }
    if (!scripted) {
        bad = bad || ec->naks_sent || ec->naks_received || ec->ec_timeouts ||
              ec->attn1_received || ec->retransmissions_seen || ec->att.gaps || ec->nav.gaps ||
              ec->drops || ec->silences || ec->disconnects || ec->enable_attempts > 1 ||
              ec->out_queue_full;
    }
    return bad ? 1 : 0;
}

void ecsim_ec_summary(const ecsim_t *ec, FILE *f, uint64_t now)
{
    ecsim_state_t st = ec->ended ? ec->end_state : ec->state;
    uint16_t sel = ec->ended ? ec->end_sel : (ec->state == EC_ENABLED ? ec->sel_in_force : 0);
    double sel_s = ec->ended ? ec->end_sel_s
                   : sel != 0 ? (double)(now - ec->sel_time_ns) / 1e9 : 0.0;
    fprintf(f, "enabled=%d\n", ec->enabled_count > 0);
    fprintf(f, "enable_time_s=%.6f\n", ec->t_enabled_first_ns
            ? (double)(ec->t_enabled_first_ns - ec->t_first_sotm_ns) / 1e9 : -1.0);
    fprintf(f, "att_msgs=%u\n", ec->att_msgs);
    fprintf(f, "nav_msgs=%u\n", ec->nav_msgs);
    fprintf(f, "ts_msgs=%u\n", ec->ts_msgs);
    fprintf(f, "test_msgs=%u\n", ec->test_msgs);
    fprintf(f, "att_period_mean_ms=%.4f\n", mean_ms(&ec->att));
    fprintf(f, "att_period_max_dev_ms=%.4f\n", ec->att.max_dev_ms);
    fprintf(f, "att_period_p99_dev_ms=%.4f\n", period_p99(&ec->att));
    fprintf(f, "att_period_samples=%llu\n", (unsigned long long)ec->att.n);
    fprintf(f, "nav_period_mean_ms=%.4f\n", mean_ms(&ec->nav));
    fprintf(f, "nav_period_max_dev_ms=%.4f\n", ec->nav.max_dev_ms);
    fprintf(f, "nav_period_p99_dev_ms=%.4f\n", period_p99(&ec->nav));
    fprintf(f, "nav_period_samples=%llu\n", (unsigned long long)ec->nav.n);
    fprintf(f, "naks_sent=%u\n", ec->naks_sent);
    fprintf(f, "naks_received=%u\n", ec->naks_received);
    fprintf(f, "timeouts=%u\n", ec->ec_timeouts + ec->attn1_received);
    fprintf(f, "link_errors=%u\n", ec->dec.discarded);
    fprintf(f, "protocol_errors=%u\n", ec->protocol_errors);
    fprintf(f, "invalid_msgs=%u\n", ec->invalid_msgs);
    /* beyond the agreed keys */
    fprintf(f, "state=%s\n", state_name(st));
    fprintf(f, "data_id=0x%04X\n", sel);
    fprintf(f, "select_time_s=%.6f\n", sel_s);
    fprintf(f, "enable_attempts=%u\n", ec->enable_attempts);
    fprintf(f, "enabled_count=%u\n", ec->enabled_count);
    fprintf(f, "enable_failures=%u\n", ec->enable_failures);
    fprintf(f, "gaps=%u\n", ec->att.gaps + ec->nav.gaps);
    fprintf(f, "retransmissions_seen=%u\n", ec->retransmissions_seen);
    fprintf(f, "ec_timeouts=%u\n", ec->ec_timeouts);
    fprintf(f, "attn1_received=%u\n", ec->attn1_received);
    fprintf(f, "ec_retransmissions=%u\n", ec->ec_retransmissions);
    fprintf(f, "drops=%u\n", ec->drops);
    fprintf(f, "naks_expected=%u\n", ec->naks_expected);
    fprintf(f, "unexpected_acks=%u\n", ec->unexpected_acks);
    fprintf(f, "range_errors=%u\n", ec->range_errors);
    fprintf(f, "silences=%u\n", ec->silences);
    fprintf(f, "disconnects=%u\n", ec->disconnects);
    fprintf(f, "words_while_disabled=%u\n", ec->words_while_disabled);
    fprintf(f, "ignored_words=%u\n", ec->ignored_words);
    fprintf(f, "words_rx=%llu\n", (unsigned long long)ec->words_rx);
    fprintf(f, "words_tx=%llu\n", (unsigned long long)ec->words_tx);
    fprintf(f, "garbage_bytes=%llu\n", (unsigned long long)ec->garbage_bytes);
    fprintf(f, "flood_words=%llu\n", (unsigned long long)ec->flood_words);
    fprintf(f, "rawgarbage_bytes=%llu\n", (unsigned long long)ec->rawgarbage_bytes);
    fprintf(f, "garbage_not_sent_bytes=%llu\n", (unsigned long long)ec->link->tx_dropped);
    fprintf(f, "last_anomaly_s=%.6f\n", ec->last_anomaly_ns
            ? (double)(ec->last_anomaly_ns - ec->t_start_ns) / 1e9 : -1.0);
    fprintf(f, "last_msg_s=%.6f\n", ec->last_msg_rx_ns
            ? (double)(ec->last_msg_rx_ns - ec->t_start_ns) / 1e9 : -1.0);
    fprintf(f, "faults_injected=%u\n", ec->faults_injected);
    fprintf(f, "resp_max_ms=%.4f\n", ec->resp_max_ms);
    fprintf(f, "exit=%d\n", ecsim_ec_exit_status(ec));
}

void ecsim_ec_free(ecsim_t *ec)
{
    free(ec->att.dev_ms);
    free(ec->nav.dev_ms);
    ec->att.dev_ms = ec->nav.dev_ms = NULL;
}
