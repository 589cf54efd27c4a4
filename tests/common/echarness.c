/* echarness.c - see echarness.h */
#include "echarness.h"

#include <stdio.h>
#include <string.h>

#include "evt.h"
#include "ins.h"
#include "pio.h"
#include "port_link.h"
#include "tcheck.h"
#include "test_port.h"

#define QCAP 8192

static h_word_t s_q[QCAP];
static size_t s_qh, s_qt;
static pio_dec_t s_dec;
static uint64_t s_next_frame;
static int s_alerts[ALERT_COUNT];
static char s_alert_name[ALERT_COUNT][EVT_NAME_LEN];
static char s_comms[512];

void h_init(void)
{
    ins_config_t cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.sea_state = 3;
    cfg.gmt0_ms = 12u * 3600u * 1000u;
    port_link_open("loop");
    test_link_set_capacity((size_t)-1);
    uint8_t junk[4096];
    while (test_link_take(junk, sizeof junk) > 0) {
    }
    int rc = ins_init(&cfg, MSG_BW_IBIT_RUN, NULL);
    CHECK_EQ(rc, 0);
    pio_dec_init(&s_dec);
    s_qh = s_qt = 0;
    s_next_frame = 0;
    s_comms[0] = '\0';
    h_alerts_clear();           /* keeps the COMMS records of initialization */
    h_frames(1);
    h_events();
}

void h_frames(uint64_t n)
{
    for (uint64_t i = 0; i < n; i++) {
        ins_frame(NULL, s_next_frame++);
    }
}

void h_skip(uint64_t n)
{
    s_next_frame += n;
}

uint64_t h_now(void)
{
    return s_next_frame - 1;
}

void h_send_bytes(const uint8_t *b, size_t n)
{
    test_link_inject(b, n);
}

static void send_word(pio_kind_t k, uint16_t w)
{
    uint8_t f[4];
    pio_frame_encode(f, k, w);
    h_send_bytes(f, 4);
}

void h_send_ef(uint16_t ef)
{
    send_word(PIO_EF, ef);
}

void h_send_data(uint16_t w)
{
    send_word(PIO_DATA, w);
}

void h_send_words(const uint16_t *w, unsigned n)
{
    for (unsigned i = 0; i < n; i++) {
        h_send_data(w[i]);
    }
}

static void pull(void)
{
    uint8_t buf[4096];
    size_t n;
    while ((n = test_link_take(buf, sizeof buf)) > 0) {
        for (size_t i = 0; i < n; i++) {
            pio_kind_t k;
            uint16_t w;
            if (pio_dec_push(&s_dec, buf[i], &k, &w) && s_qh - s_qt < QCAP) {
                s_q[s_qh % QCAP] = (h_word_t){k, w, h_now()};
                s_qh++;
            }
        }
    }
}

bool h_next(h_word_t *w)
{
    pull();
    if (s_qh == s_qt) {
        return false;
    }
    *w = s_q[s_qt % QCAP];
    s_qt++;
    return true;
}

size_t h_queued(void)
{
    pull();
    return s_qh - s_qt;
}

void h_flush(void)
{
    pull();
    s_qt = s_qh;
}

static const char *describe(const h_word_t *w, char *buf, size_t n)
{
    const char *name = w->kind == PIO_EF ? pio_ef_name(w->word) : NULL;
    snprintf(buf, n, "%s 0x%04X%s%s", w->kind == PIO_EF ? "EF" : "data", w->word,
             name ? " " : "", name ? name : "");
    return buf;
}

bool h_expect_ef(uint16_t ef, const char *file, int line)
{
    h_word_t w;
    char d[64];
    if (!h_next(&w)) {
        tcheck_fail(file, line, "expected EF %s, nothing received", pio_ef_name(ef));
        return false;
    }
    if (w.kind != PIO_EF || w.word != ef) {
        tcheck_fail(file, line, "expected EF %s, got %s", pio_ef_name(ef),
                    describe(&w, d, sizeof d));
        return false;
    }
    tcheck_pass();
    return true;
}

bool h_expect_data(uint16_t word, const char *file, int line)
{
    h_word_t w;
    char d[64];
    if (!h_next(&w)) {
        tcheck_fail(file, line, "expected data 0x%04X, nothing received", word);
        return false;
    }
    if (w.kind != PIO_DATA || w.word != word) {
        tcheck_fail(file, line, "expected data 0x%04X, got %s", word,
                    describe(&w, d, sizeof d));
        return false;
    }
    tcheck_pass();
    return true;
}

bool h_expect_nothing(const char *file, int line)
{
    h_word_t w;
    char d[64];
    if (h_next(&w)) {
        tcheck_fail(file, line, "expected silence, got %s", describe(&w, d, sizeof d));
        return false;
    }
    tcheck_pass();
    return true;
}

int h_read_message(msg_buf_t *out, const char *file, int line)
{
    memset(out, 0, sizeof *out);
    h_word_t w;
    char d[64];
    while (h_next(&w)) {
        if (w.kind == PIO_EF) {
            if (w.word == PIO_EF_EOM) {
                tcheck_pass();
                return out->n;
            }
            tcheck_fail(file, line, "message interrupted by %s", describe(&w, d, sizeof d));
            return -1;
        }
        if (out->n < MSG_MAX_WORDS) {
            out->w[out->n++] = w.word;
        }
    }
    tcheck_fail(file, line, "message without EOM (%u words)", out->n);
    return -1;
}

void h_events(void)
{
    evt_t e;
    while (evt_pop(&e)) {
        if (e.kind == EVT_ALERT && e.code < ALERT_COUNT) {
            s_alerts[e.code]++;
            memcpy(s_alert_name[e.code], e.name, sizeof e.name);
        } else if (e.kind == EVT_DX && e.code == DX_EV_COMMS) {
            size_t k = strlen(s_comms);
            snprintf(s_comms + k, sizeof s_comms - k, "%s%s", k ? " " : "", e.text);
        }
    }
}

int h_alert_count(alert_id_t id)
{
    h_events();
    return s_alerts[id];
}

const char *h_alert_name(alert_id_t id)
{
    h_events();
    return s_alert_name[id];
}

int h_alert_total(void)
{
    h_events();
    int n = 0;
    for (int i = 0; i < ALERT_COUNT; i++) {
        n += s_alerts[i];
    }
    return n;
}

void h_alerts_clear(void)
{
    h_events();
    memset(s_alerts, 0, sizeof s_alerts);
    memset(s_alert_name, 0, sizeof s_alert_name);
}

void h_comms_clear(void)
{
    h_events();
    s_comms[0] = '\0';
}

const char *h_comms_history(void)
{
    h_events();
    return s_comms;
}

static void send_test_message(void)
{
    msg_buf_t t;
    msg_build_test(&t);
    h_send_words(t.w, t.n);
}

void h_enable(uint16_t sel, const char *file, int line)
{
    int fails = 0;
    h_flush();
    /* step 1: EC test message */
    h_send_ef(PIO_EF_SOTM);
    fails += !h_expect_ef(PIO_EF_RTR, file, line);
    send_test_message();
    h_send_ef(PIO_EF_EOM);
    fails += !h_expect_ef(PIO_EF_ACK, file, line);
    /* step 2: the INS's test message */
    fails += !h_expect_ef(PIO_EF_SOTM, file, line);
    h_send_ef(PIO_EF_RTR);
    msg_buf_t m;
    fails += h_read_message(&m, file, line) != (int)MSG_N_TEST;
    h_send_ef(PIO_EF_ACK);
    /* step 3: time and status, sent by the next frame (the frame builds it) */
    fails += !h_expect_nothing(file, line);
    h_frames(1);
    fails += !h_expect_ef(PIO_EF_SOM, file, line);
    h_send_ef(PIO_EF_RTR);
    fails += h_read_message(&m, file, line) != (int)MSG_N_TIME_STATUS;
    h_send_ef(PIO_EF_ACK);
    if (proto_link_state() != PROTO_ENABLED) {
        tcheck_fail(file, line, "link %s after enabling", proto_link_name(proto_link_state()));
        fails++;
    }
    if (sel != 0) {
        uint16_t a = h_select(sel);
        if (a != PIO_EF_ACK) {
            tcheck_fail(file, line, "select 0x%04X answered 0x%04X", sel, a);
            fails++;
        }
    }
    if (fails == 0) {
        tcheck_pass();
    }
    h_flush();
}

uint16_t h_select(uint16_t data_id)
{
    msg_buf_t s;
    msg_build_select(&s, data_id);
    h_send_ef(PIO_EF_SOM);
    h_word_t w;
    if (!h_next(&w) || w.kind != PIO_EF) {
        return 0;
    }
    if (w.word != PIO_EF_RTR) {
        return w.word;
    }
    h_send_words(s.w, s.n);
    h_send_ef(PIO_EF_EOM);
    if (!h_next(&w) || w.kind != PIO_EF) {
        return 0;
    }
    return w.word;
}
