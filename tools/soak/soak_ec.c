/* soak_ec.c - the EC end of the pty: byte accounting (every byte a write()
 * accepted goes to the reference model, and to the capture of a child EC),
 * the decoder of what the INS sends, the EC's input machine (answers the
 * INS's transfers: RTR, validation mirrored from 4.3, ACK/NAK), one output
 * transfer of ours at a time (SOM/SOTM, words after RTR, EOM, ACK/NAK), and
 * the well-behaved enabling of interface.md 4.4.
 *
 * The decoder of the INS's bytes is pio_frame.c (ins_iface, as in ecsim):
 * the INS's transmit side is not what the exact counters check. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include "soak.h"

#define IN_STALE_NS (200 * NS_PER_MS)    /* an INS transfer open this long is forgotten */
#define QUIET_NS (40 * NS_PER_MS)        /* before enabling: answers in flight arrive */

uint64_t soak_now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * NS_PER_S + (uint64_t)ts.tv_nsec;
}

void soak_sleep_ns(uint64_t ns)
{
    struct timespec ts = {(time_t)(ns / NS_PER_S), (long)(ns % NS_PER_S)};
    while (nanosleep(&ts, &ts) != 0 && errno == EINTR) {
    }
}

const char *soak_xf_name(soak_xf_t x)
{
    switch (x) {
    case XF_NONE: return "none";
    case XF_WAIT_RTR: return "waiting for RTR";
    case XF_WAIT_ACK: return "waiting for ACK";
    case XF_ACK: return "ACK";
    case XF_NAK: return "NAK";
    case XF_NAK_EARLY: return "NAK instead of RTR";
    case XF_TIMEOUT: return "no answer";
    case XF_ATTN1: return "ATTN1";
    default: return "?";
    }
}

void soak_ec_init(soak_ec_t *ec, const char *path, soak_model_t *model)
{
    memset(ec, 0, sizeof *ec);
    snprintf(ec->path, sizeof ec->path, "%s", path);
    ec->fd = -1;
    ec->model = model;
    ec->t_resp_ns = 60 * NS_PER_MS;
    pio_dec_init(&ec->rx);
}

int soak_ec_open(soak_ec_t *ec)
{
    if (ec->fd >= 0) {
        return 0;
    }
    int fd = open(ec->path, O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (fd < 0) {
        return -errno;
    }
    int rc = tl_tty_raw(fd, NULL);
    if (rc != 0) {
        close(fd);
        return rc;
    }
    /* TCIFLUSH only: what the INS sent so far. Never TCOFLUSH, which could
     * touch bytes of ours the INS has not read yet (the model has them). */
    tcflush(fd, TCIFLUSH);
    ec->fd = fd;
    pio_dec_init(&ec->rx);
    tl_ec_in_abort(&ec->in);
    return 0;
}

void soak_ec_close(soak_ec_t *ec)
{
    if (ec->fd >= 0) {
        close(ec->fd);
        ec->fd = -1;
    }
    /* frames waiting were never accepted by write(): not sent */
    ec->tx_refused += ec->outq.len;
    tl_bq_clear(&ec->outq);
    tl_ec_in_abort(&ec->in);
    if (ec->xf == XF_WAIT_RTR || ec->xf == XF_WAIT_ACK) {
        ec->xf = XF_TIMEOUT;
    }
}

void soak_ec_reset(soak_ec_t *ec)
{
    ec->tx_refused += ec->outq.len;
    tl_bq_clear(&ec->outq);
    tl_ec_in_abort(&ec->in);
    ec->xf = XF_NONE;
    pio_dec_init(&ec->rx);
}

static void accepted(soak_ec_t *ec, const uint8_t *b, size_t n)
{
    soak_model_feed(ec->model, b, n);
    if (ec->capture != NULL && tl_bq_put(ec->capture, b, n) != 0) {
        fprintf(stderr, "soak: out of memory\n");
        _exit(1);
    }
    ec->tx_bytes += n;
}

/* write() what the pty takes now: bytes accepted, 0 when full or closed */
static size_t try_write(soak_ec_t *ec, const uint8_t *b, size_t n)
{
    if (ec->fd < 0 || n == 0) {
        return 0;
    }
    for (;;) {
        ssize_t k = write(ec->fd, b, n);
        if (k > 0) {
            accepted(ec, b, (size_t)k);
            return (size_t)k;
        }
        if (k < 0 && errno == EINTR) {
            continue;
        }
        return 0;   /* EAGAIN: full; EIO: the INS is gone (soak notices) */
    }
}

size_t soak_ec_flush(soak_ec_t *ec)
{
    while (ec->outq.len > 0) {
        size_t k = try_write(ec, ec->outq.b + ec->outq.off, ec->outq.len);
        if (k == 0) {
            break;
        }
        ec->outq.off += k;
        ec->outq.len -= k;
    }
    if (ec->outq.len == 0) {
        ec->outq.off = 0;
    }
    return ec->outq.len;
}

static void queue(soak_ec_t *ec, const uint8_t *b, size_t n)
{
    if (tl_bq_put(&ec->outq, b, n) != 0) {
        fprintf(stderr, "soak: out of memory\n");
        _exit(1);
    }
}

/* t_ns: the read that returned the word (words read together share it), or
 * when a word of ours was queued */
static void trace(soak_ec_t *ec, bool tx, pio_kind_t kind, uint16_t w, uint64_t t_ns)
{
    if (!ec->trace_on) {
        return;
    }
    unsigned i = ec->ntrace++ % SOAK_TRACE;
    ec->trace[i].t_ns = t_ns;
    ec->trace[i].tx = tx;
    ec->trace[i].kind = (uint8_t)kind;
    ec->trace[i].w = w;
}

void soak_ec_dump_trace(const soak_ec_t *ec, FILE *f, uint64_t t0_ns)
{
    unsigned n = ec->ntrace < SOAK_TRACE ? ec->ntrace : SOAK_TRACE;
    for (unsigned k = 0; k < n; k++) {
        unsigned i = (ec->ntrace - n + k) % SOAK_TRACE;
        const char *name = ec->trace[i].kind == PIO_EF ? pio_ef_name(ec->trace[i].w) : NULL;
        fprintf(f, "    trace %10.3f ms %s %s 0x%04X %s\n",
                (double)(ec->trace[i].t_ns - t0_ns) / 1e6, ec->trace[i].tx ? "EC>INS" : "INS>EC",
                ec->trace[i].kind == PIO_EF ? "EF" : "D ", ec->trace[i].w, name ? name : "");
    }
}

void soak_ec_word(soak_ec_t *ec, pio_kind_t kind, uint16_t w)
{
    trace(ec, true, kind, w, ec->trace_on ? soak_now_ns() : 0);
    uint8_t f[PIO_FRAME_BYTES];
    pio_frame_encode(f, kind, w);
    queue(ec, f, sizeof f);
    soak_ec_flush(ec);
}

void soak_ec_msg_words(soak_ec_t *ec, const msg_buf_t *m)
{
    for (unsigned i = 0; i < m->n; i++) {
        uint8_t f[PIO_FRAME_BYTES];
        trace(ec, true, PIO_DATA, m->w[i], ec->trace_on ? soak_now_ns() : 0);
        pio_frame_encode(f, PIO_DATA, m->w[i]);
        queue(ec, f, sizeof f);
    }
    soak_ec_flush(ec);
}

size_t soak_ec_raw(soak_ec_t *ec, const uint8_t *b, size_t n, bool frame_atomic)
{
    if (soak_ec_flush(ec) > 0) {
        ec->tx_refused += n;
        return 0;
    }
    size_t k = try_write(ec, b, n);
    size_t done = k;
    if (frame_atomic && k % PIO_FRAME_BYTES != 0) {
        size_t rest = PIO_FRAME_BYTES - k % PIO_FRAME_BYTES;
        if (k + rest <= n) {
            queue(ec, b + k, rest);     /* the frame is finished later */
            done += rest;
        }
    }
    ec->tx_refused += n - done;
    return done;
}

bool soak_ec_drain_out(soak_ec_t *ec, uint64_t timeout_ns)
{
    uint64_t end = soak_now_ns() + timeout_ns;
    while (soak_ec_flush(ec) > 0) {
        if (ec->fd < 0 || soak_now_ns() >= end) {
            return false;
        }
        soak_ec_poll(ec, soak_now_ns() + NS_PER_MS, true);
    }
    return true;
}

void soak_ec_align(soak_ec_t *ec)
{
    while (ec->model->nwin > 0 && ec->fd >= 0) {
        uint8_t b = 0x00;
        while (b == 0xD5u || b == 0xE5u || soak_model_would_frame(ec->model, b)) {
            b++;
        }
        if (try_write(ec, &b, 1) == 0) {
            soak_ec_poll(ec, soak_now_ns() + NS_PER_MS, true);
        }
    }
}

/* ---- the INS's words ---- */

static void send_ef(soak_ec_t *ec, uint16_t ef)
{
    soak_ec_word(ec, PIO_EF, ef);
}

/* interface.md 6 ranges and the reserved bits of 3.6: the first field
 * outside them, or NULL */
static const char *bad_field(const msg_buf_t *m)
{
    uint8_t type = (uint8_t)(m->w[0] >> 8);
    for (int i = 0; i < MSG_F_COUNT; i++) {
        const msg_field_t *f = msg_field((msg_field_id_t)i);
        double v;
        if (f->type != type || msg_get_field(m, (msg_field_id_t)i, &v) != 0) {
            continue;
        }
        if (tl_ec_field_bad((msg_field_id_t)i, v)) {
            return f->name;
        }
    }
    return NULL;
}

static void add_sample(soak_ec_t *ec, uint8_t type, uint64_t t_ns, uint32_t tag)
{
    if (ec->nsamples == ec->capsamples) {
        size_t cap = ec->capsamples ? ec->capsamples * 2 : 256;
        soak_sample_t *s = realloc(ec->samples, cap * sizeof *s);
        if (s == NULL) {
            fprintf(stderr, "soak: out of memory\n");
            _exit(1);
        }
        ec->samples = s;
        ec->capsamples = cap;
    }
    ec->samples[ec->nsamples++] = (soak_sample_t){type, t_ns, tag};
}

static void on_message(soak_ec_t *ec, const msg_buf_t *m)
{
    uint8_t type = (uint8_t)(m->w[0] >> 8) & 7u;
    if (type == MSG_TYPE_TEST) {
        ec->msgs[type]++;
        if (ec->xf == XF_ACK && ec->xf_ef == PIO_EF_SOTM) {
            ec->got_test = true;    /* enabling step 2 */
        }
        return;
    }
    if (tl_ec_in_repeat(&ec->in, m)) {
        ec->retrans_seen++;         /* our ACK reached the INS too late, or was lost */
        uint64_t ack = ec->last_ack_ns[type];
        double gap = ack != 0 && ec->in.t_start_ns > ack ? (double)(ec->in.t_start_ns - ack) / 1e6 : 0;
        if (gap >= 9.0) {
            ec->ack_ignored_rt++;
            if (gap > ec->ignored_gap_ms_max) {
                ec->ignored_gap_ms_max = gap;
            }
        }
        return;
    }
    ec->msgs[type]++;
    const char *bad = bad_field(m);
    if (bad != NULL) {
        ec->range_errors++;
        snprintf(ec->last_invalid, sizeof ec->last_invalid, "%s field %s outside its valid range",
                 tl_msg_tag(type), bad);
    }
    if (type == MSG_TYPE_TIME_STATUS && ec->got_test) {
        ec->got_ts = true;          /* enabling step 3 */
        ec->event = true;
    }
    if (ec->record && (type == MSG_TYPE_ATTITUDE || type == MSG_TYPE_NAV)) {
        double tag;
        msg_field_id_t id = type == MSG_TYPE_ATTITUDE ? MSG_F_ATT_TIME_TAG : MSG_F_NAV_TIME_TAG;
        if (msg_get_field(m, id, &tag) == 0) {
            add_sample(ec, type, ec->in.t_start_ns, (uint32_t)tag);
        }
    }
}

/* the INS's SOM or SOTM: answered with RTR when soak answers */
static void on_start(soak_ec_t *ec, uint16_t w, uint64_t now)
{
    tl_ec_in_abort(&ec->in);
    if (ec->prev_rtr && ec->words_since_som == 0 && now - ec->prev_som_ns < 100 * NS_PER_MS) {
        /* the INS started again as if our RTR had not come: at once
         * (frames run back to back after the host held the INS up) or
         * after its T_RESP ran in real time with our RTR in its hands */
        double gap = now > ec->prev_rtr_ns ? (double)(now - ec->prev_rtr_ns) / 1e6 : 0.0;
        ec->rtr_ignored++;
        if (gap >= 9.0) {
            ec->rtr_ignored_rt++;
            if (gap > ec->ignored_gap_ms_max) {
                ec->ignored_gap_ms_max = gap;
            }
        }
    }
    ec->prev_som_ns = now;
    ec->prev_rtr = false;
    ec->words_since_som = 0;
    if (!ec->answer) {
        return;
    }
    send_ef(ec, PIO_EF_RTR);
    ec->prev_rtr = ec->outq.len == 0;   /* it left at once */
    ec->prev_rtr_ns = now;
    ec->starts++;
    tl_ec_in_start(&ec->in, w, now);
}

/* the INS's EOM: its message validated (4.3), ACK or NAK */
static void on_eom(soak_ec_t *ec, uint64_t now)
{
    if (!ec->in.open) {
        ec->unexpected++;
        return;
    }
    msg_buf_t m;
    tl_ec_verdict_t v = tl_ec_in_end(&ec->in, &m);
    if (v != TL_EC_VALID) {
        ec->invalid++;
        snprintf(ec->last_invalid, sizeof ec->last_invalid,
                 "a %s transfer of %u words (header 0x%04X) rejected: %s",
                 ec->in.ef == PIO_EF_SOTM ? "SOTM" : "SOM", (unsigned)ec->in.n,
                 ec->in.n ? ec->in.w[0] : 0, tl_ec_verdict_name(v));
        send_ef(ec, PIO_EF_NAK);
        return;
    }
    send_ef(ec, PIO_EF_ACK);
    ec->delivered++;
    on_message(ec, &m);
    if (ec->outq.len == 0) {
        ec->last_ack_ns[(m.w[0] >> 8) & 7u] = now;
    }
}

/* the INS's RTR to our transfer: our words, EOM */
static void on_rtr(soak_ec_t *ec, uint64_t now)
{
    if (ec->xf != XF_WAIT_RTR) {
        ec->unexpected++;
        return;
    }
    soak_ec_msg_words(ec, &ec->xf_msg);
    for (; ec->xf_extra > 0; ec->xf_extra--) {
        soak_ec_word(ec, PIO_DATA, 0x5555);     /* words beyond the message */
    }
    send_ef(ec, PIO_EF_EOM);
    ec->xf = XF_WAIT_ACK;
    ec->xf_deadline_ns = now + ec->t_resp_ns;
}

/* the INS's answers to our transfer that end it: ACK, NAK, ATTN1 */
static void on_answer(soak_ec_t *ec, uint16_t w)
{
    switch (w) {
    case PIO_EF_ACK:
        if (ec->xf != XF_WAIT_ACK) {
            ec->unexpected++;
            return;
        }
        ec->xf = XF_ACK;
        ec->event = true;
        return;
    case PIO_EF_NAK:
        ec->naks_rx++;
        if (ec->xf == XF_WAIT_ACK) {
            ec->xf = XF_NAK;
            ec->event = true;
        } else if (ec->xf == XF_WAIT_RTR) {
            ec->xf = XF_NAK_EARLY;
            ec->event = true;
        } else {
            ec->unexpected++;
        }
        return;
    default:    /* PIO_EF_ATTN1 */
        ec->attn1_rx++;
        tl_ec_in_abort(&ec->in);
        if (ec->xf == XF_WAIT_RTR || ec->xf == XF_WAIT_ACK) {
            ec->xf = XF_ATTN1;
            ec->event = true;
        }
        return;
    }
}

static void on_word(soak_ec_t *ec, pio_kind_t kind, uint16_t w, uint64_t now)
{
    trace(ec, false, kind, w, now);
    if (kind == PIO_DATA) {
        ec->words_since_som++;
        if (!tl_ec_in_word(&ec->in, w)) {
            ec->stray++;
        }
        return;
    }
    switch (w) {
    case PIO_EF_SOM:
    case PIO_EF_SOTM: on_start(ec, w, now); break;
    case PIO_EF_EOM: on_eom(ec, now); break;
    case PIO_EF_RTR: on_rtr(ec, now); break;
    case PIO_EF_ACK:
    case PIO_EF_NAK:
    case PIO_EF_ATTN1: on_answer(ec, w); break;
    default: ec->unexpected++; break;
    }
}

static void read_input(soak_ec_t *ec, uint64_t now)
{
    uint8_t buf[4096];
    for (;;) {
        ssize_t n = read(ec->fd, buf, sizeof buf);
        if (n < 0 && errno == EINTR) {
            continue;
        }
        if (n <= 0) {
            return;
        }
        ec->rx_bytes += (uint64_t)n;
        for (ssize_t i = 0; i < n; i++) {
            pio_kind_t k;
            uint16_t w;
            if (pio_dec_push(&ec->rx, buf[i], &k, &w)) {
                on_word(ec, k, w, now);
            }
        }
    }
}

static void timers(soak_ec_t *ec, uint64_t now)
{
    if ((ec->xf == XF_WAIT_RTR || ec->xf == XF_WAIT_ACK) && now >= ec->xf_deadline_ns) {
        ec->xf = XF_TIMEOUT;
        ec->event = true;
    }
    if (ec->in.open && now - ec->in.t_start_ns > IN_STALE_NS) {
        tl_ec_in_abort(&ec->in);
    }
}

void soak_ec_poll(soak_ec_t *ec, uint64_t until_ns, bool read_in)
{
    for (;;) {
        uint64_t now = soak_now_ns();
        timers(ec, now);
        soak_ec_flush(ec);
        if (now >= until_ns || (ec->stop_on_event && ec->event)) {
            return;
        }
        uint64_t wake = until_ns;
        if ((ec->xf == XF_WAIT_RTR || ec->xf == XF_WAIT_ACK) && ec->xf_deadline_ns < wake) {
            wake = ec->xf_deadline_ns > now ? ec->xf_deadline_ns : now;
        }
        uint64_t tmo = wake - now;
        if (ec->fd < 0) {
            soak_sleep_ns(tmo < NS_PER_MS ? tmo : NS_PER_MS);
            continue;
        }
        struct pollfd p = {ec->fd, (short)((read_in ? POLLIN : 0) | (ec->outq.len ? POLLOUT : 0)), 0};
        struct timespec ts = {(time_t)(tmo / NS_PER_S), (long)(tmo % NS_PER_S)};
        int rc = ppoll(&p, 1, &ts, NULL);
        uint64_t after = soak_now_ns();
        if (rc == 0 && after > wake && after - wake > ec->max_late_ns) {
            ec->max_late_ns = after - wake;     /* soak itself was held up */
        }
        if (rc < 0) {
            continue;       /* EINTR */
        }
        if (rc > 0 && (p.revents & POLLIN)) {
            read_input(ec, after);
        }
        if (rc > 0 && (p.revents & (POLLHUP | POLLERR | POLLNVAL)) && !(p.revents & POLLIN)) {
            soak_sleep_ns(NS_PER_MS);       /* the INS closed the master: soak notices */
        }
    }
}

void soak_ec_xfer_start(soak_ec_t *ec, uint16_t ef, const msg_buf_t *m)
{
    ec->xf_ef = ef;
    ec->xf_msg = *m;
    ec->xf = XF_WAIT_RTR;
    ec->xf_deadline_ns = soak_now_ns() + ec->t_resp_ns;
    send_ef(ec, ef);     /* xf_extra, if set by the caller, goes after the words */
}

/* Poll until an event (a result of our transfer, the INS's time and
 * status during enabling) or until. */
static void poll_event(soak_ec_t *ec, uint64_t until_ns)
{
    ec->event = false;
    ec->stop_on_event = true;
    soak_ec_poll(ec, until_ns, true);
    ec->stop_on_event = false;
}

soak_xf_t soak_ec_xfer(soak_ec_t *ec, uint16_t ef, const msg_buf_t *m)
{
    soak_ec_xfer_start(ec, ef, m);
    while (ec->xf == XF_WAIT_RTR || ec->xf == XF_WAIT_ACK) {
        poll_event(ec, ec->xf_deadline_ns);
    }
    return ec->xf;
}

void soak_ec_clear_records(soak_ec_t *ec)
{
    ec->nsamples = 0;
    memset(ec->msgs, 0, sizeof ec->msgs);
    tl_ec_in_forget(&ec->in);
    ec->invalid = ec->range_errors = ec->retrans_seen = 0;
    ec->attn1_rx = ec->naks_rx = ec->unexpected = ec->stray = 0;
    ec->max_late_ns = 0;
    ec->last_invalid[0] = '\0';
    ec->prev_rtr = false;
    memset(ec->last_ack_ns, 0, sizeof ec->last_ack_ns);
    ec->rtr_ignored = ec->rtr_ignored_rt = ec->ack_ignored_rt = 0;
    ec->starts = ec->delivered = 0;
    ec->ignored_gap_ms_max = 0;
}

int soak_ec_enable(soak_ec_t *ec, uint16_t sel, uint64_t timeout_ns, char *err, size_t errlen)
{
    uint64_t end = soak_now_ns() + timeout_ns;
    snprintf(err, errlen, "no attempt");
    int rc = soak_ec_open(ec);
    if (rc != 0) {
        snprintf(err, errlen, "open %s: %s", ec->path, strerror(-rc));
        return -1;
    }
    ec->answer = true;
    soak_ec_reset(ec);
    /* answers to what was sent before arrive and are forgotten */
    soak_ec_poll(ec, soak_now_ns() + QUIET_NS, true);
    tcflush(ec->fd, TCIFLUSH);
    soak_ec_reset(ec);
    soak_ec_align(ec);
    while (soak_now_ns() < end) {
        ec->got_test = ec->got_ts = false;
        send_ef(ec, PIO_EF_ATTN2);
        msg_buf_t m;
        msg_build_test(&m);
        soak_xf_t r = soak_ec_xfer(ec, PIO_EF_SOTM, &m);
        if (r != XF_ACK) {
            snprintf(err, errlen, "our test message: %s", soak_xf_name(r));
            soak_ec_poll(ec, soak_now_ns() + 50 * NS_PER_MS, true);
            continue;
        }
        uint64_t t_up = soak_now_ns();
        while (!ec->got_ts && soak_now_ns() - t_up < 300 * NS_PER_MS && soak_now_ns() < end) {
            poll_event(ec, t_up + 300 * NS_PER_MS < end ? t_up + 300 * NS_PER_MS : end);
        }
        if (!ec->got_ts) {
            snprintf(err, errlen, "UP, but %s within 300 ms",
                     ec->got_test ? "no time and status message" : "no test message from the INS");
            continue;
        }
        msg_build_select(&m, sel);
        r = soak_ec_xfer(ec, PIO_EF_SOM, &m);
        if (r == XF_ACK) {
            return 0;
        }
        snprintf(err, errlen, "enabled, but our select data 0x%04X: %s", sel, soak_xf_name(r));
    }
    return -1;
}
