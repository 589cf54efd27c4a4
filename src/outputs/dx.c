/* dx.c - data extraction: file names, CSV records, the writer (see dx.h).
 * dx_name_check and the session reports are usable in any context; the
 * writer and the formatting run in the background only (they format text). */
#include "dx.h"

#include <errno.h>
#include <stdatomic.h>
#include <stdio.h>
#include <string.h>

#include "simtime.h"
#include "txt.h"

/* ---- names ---- */

int dx_name_check(const char *name, char *out, size_t cap)
{
    size_t n = 0;
    if (name == NULL || cap <= DX_NAME_MAX) {
        return -EINVAL;
    }
    for (; name[n] != '\0'; n++) {
        char c = name[n];
        if (n >= DX_NAME_MAX) {
            out[0] = '\0';
            return -EINVAL;
        }
        bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                  (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.';
        if (!ok || (n == 0u && c == '.')) {
            out[0] = '\0';
            return -EINVAL;
        }
        out[n] = (char)((c >= 'A' && c <= 'Z') ? (c + ('a' - 'A')) : c);
    }
    out[n] = '\0';
    return n == 0u ? -EINVAL : 0;
}

/* ---- session reports ---- */

static _Atomic uint32_t s_failed_session;

void dx_report_failure(uint32_t session)
{
    atomic_store_explicit(&s_failed_session, session, memory_order_release);
}

uint32_t dx_failed_session(void)
{
    return atomic_load_explicit(&s_failed_session, memory_order_acquire);
}

/* ---- formatting ---- */

static const char *const k_kind[DX_EV_COUNT] = {
    [DX_EV_DATASET] = "DATASET",
    [DX_EV_PARAM] = "PARAM",
    [DX_EV_FAULT] = "FAULT",
    [DX_EV_COMMS] = "COMMS",
    [DX_EV_ALERT] = "ALERT",
    [DX_EV_ALERT_REMOVED] = "ALERT_REMOVED",
    [DX_EV_RTBIT_ENTRY] = "RTBIT_ENTRY",
    [DX_EV_RTBIT_EXIT] = "RTBIT_EXIT",
};

const char *dx_header(void)
{
    return "gmt,sim_time_s,event,name,value\n";
}

const char *dx_kind_name(dx_kind_t kind)
{
    return (unsigned)kind < (unsigned)DX_EV_COUNT ? k_kind[kind] : "?";
}

const char *dx_state_name(dx_state_t s)
{
    switch (s) {
    case DX_STATE_OFF: return "OFF";
    case DX_STATE_ON: return "ON";
    case DX_STATE_ERROR: return "ERROR";
    default: return "?";
    }
}

const char *dx_strerror(int rc)
{
    return rc == DX_E_NOT_REGULAR ? "not a regular file" : strerror(-rc);
}

/* Append one CSV field, quoted (RFC 4180) when it holds a comma, a quote,
 * a line break or outer blanks. Returns false if it does not fit. */
static bool put_field(char *out, size_t cap, size_t *k, const char *s)
{
    if (s == NULL) {
        s = "";
    }
    size_t n = strlen(s);
    bool quote = n > 0u && (s[0] == ' ' || s[n - 1u] == ' ');
    for (size_t i = 0; i < n && !quote; i++) {
        quote = s[i] == ',' || s[i] == '"' || s[i] == '\n' || s[i] == '\r';
    }
    if (quote && *k + 1u < cap) {
        out[(*k)++] = '"';
    }
    for (size_t i = 0; i < n; i++) {
        if (quote && s[i] == '"') {
            if (*k + 1u >= cap) {
                return false;
            }
            out[(*k)++] = '"';
        }
        if (*k + 1u >= cap) {
            return false;
        }
        out[(*k)++] = s[i];
    }
    if (quote) {
        if (*k + 1u >= cap) {
            return false;
        }
        out[(*k)++] = '"';
    }
    out[*k] = '\0';
    return true;
}

int dx_format(char *out, size_t cap, dx_kind_t kind, uint32_t gmt_ms,
              uint64_t frame, const char *name, const char *value)
{
    char gmt[16];
    (void)simtime_fmt_gmt(gmt_ms, gmt, sizeof gmt);
    /* simulation time of the frame, to the millisecond */
    uint64_t t_ms = (simtime_us(frame) + 500u) / 1000u;
    /* whole seconds as %.0f: exact below 2^53, and newlib-nano (the
     * board's printf) has no %llu */
    const uint64_t t_s = t_ms / 1000u;   /* whole seconds */
    int n = snprintf(out, cap, "%s,%.0f.%03u,%s,", gmt,
                     (double)t_s,
                     (unsigned)(t_ms % 1000u),
                     dx_kind_name(kind));
    if (n < 0 || (size_t)n >= cap) {
        return -ENOSPC;
    }
    size_t k = (size_t)n;
    if (!put_field(out, cap, &k, name) || k + 1u >= cap) {
        return -ENOSPC;
    }
    out[k++] = ',';
    if (!put_field(out, cap, &k, value) || k + 1u >= cap) {
        return -ENOSPC;
    }
    out[k++] = '\n';
    out[k] = '\0';
    return (int)k;
}

void dx_event_value(const evt_t *e, char *out, size_t cap)
{
    if (e->has_value != 0u) {
        (void)snprintf(out, cap, "%.10g", e->value);
    } else {
        (void)txt_copy(out, cap, e->text);
    }
}

/* ---- the writer ---- */

void dx_init(dx_writer_t *w, const dx_sink_t *sink, const char *dataset_name)
{
    (void)memset(w, 0, sizeof *w);
    if (sink != NULL) {
        w->sink = *sink;
    }
    if (dataset_name != NULL) {
        (void)txt_copy(w->dataset_name, sizeof w->dataset_name, dataset_name);
    }
}

/* A failure: the file is closed (what can be), the frame is told. */
static int fail(dx_writer_t *w, const char *op, int err)
{
    w->lost += w->buf_records;
    w->n = 0;
    w->buf_records = 0;
    if (w->state == DX_STATE_ON && w->sink.close != NULL) {
        (void)w->sink.close(w->sink.ctx);
    }
    w->state = DX_STATE_ERROR;
    w->err = err < 0 ? err : -EIO;
    w->err_op = op;
    dx_report_failure(w->session);
    return w->err;
}

int dx_flush(dx_writer_t *w)
{
    if (w->state != DX_STATE_ON || w->n == 0u) {
        return 0;
    }
    int rc = w->sink.write(w->sink.ctx, w->buf, w->n);
    if (rc != 0) {
        return fail(w, "write", rc);
    }
    w->records += w->buf_records;
    w->n = 0;
    w->buf_records = 0;
    return 0;
}

static int append(dx_writer_t *w, const char *line, size_t len, bool is_record)
{
    if (w->n + len > sizeof w->buf) {
        int rc = dx_flush(w);
        if (rc != 0) {
            if (is_record) {
                w->lost++;
            }
            return rc;
        }
    }
    (void)memcpy(w->buf + w->n, line, len);
    w->n += len;
    if (is_record) {
        w->buf_records++;
    }
    return 0;
}

int dx_record(dx_writer_t *w, dx_kind_t kind, uint32_t gmt_ms, uint64_t frame,
              const char *name, const char *value)
{
    if (w->state != DX_STATE_ON) {
        return 0;
    }
    char line[DX_LINE_MAX];
    int n = dx_format(line, sizeof line, kind, gmt_ms, frame, name, value);
    if (n < 0) {
        /* cannot happen with evt-sized fields; counted, never silent */
        w->lost++;
        return 0;
    }
    return append(w, line, (size_t)n, true);
}

static int record_event(dx_writer_t *w, const evt_t *e, const char *name_override)
{
    char value[64];
    dx_event_value(e, value, sizeof value);
    return dx_record(w, (dx_kind_t)e->code, e->gmt_ms, e->frame,
                     name_override != NULL ? name_override : e->name, value);
}

int dx_start(dx_writer_t *w, uint32_t session, const char *name)
{
    if (w->state == DX_STATE_ON) {
        (void)dx_stop(w);      /* the frame never asks this; be safe */
    }
    w->session = session;
    w->records = 0;
    w->lost = 0;
    w->n = 0;
    w->buf_records = 0;
    w->err = 0;
    w->err_op = NULL;
    (void)txt_copy(w->name, sizeof w->name, name);
    char checked[DX_NAME_MAX + 1u];
    if (dx_name_check(name, checked, sizeof checked) != 0) {
        w->state = DX_STATE_OFF;
        return fail(w, "open", -EINVAL);
    }
    int rc = w->sink.open != NULL ? w->sink.open(w->sink.ctx, checked) : -ENOSYS;
    if (rc != 0) {
        w->state = DX_STATE_OFF;   /* nothing to close */
        return fail(w, "open", rc);
    }
    w->state = DX_STATE_ON;
    const char *h = dx_header();
    rc = append(w, h, strlen(h), false);
    if (rc == 0 && w->have_dataset) {
        rc = record_event(w, &w->dataset, w->dataset_name[0] != '\0' ? w->dataset_name : NULL);
    }
    if (rc == 0 && w->have_comms) {
        rc = record_event(w, &w->comms, NULL);
    }
    if (rc == 0) {
        rc = dx_flush(w);     /* an open that cannot be written fails now */
    }
    return rc;
}

int dx_stop(dx_writer_t *w)
{
    if (w->state != DX_STATE_ON) {
        w->state = DX_STATE_OFF;
        return 0;
    }
    int rc = dx_flush(w);
    if (rc != 0) {
        return rc;
    }
    rc = w->sink.close(w->sink.ctx);
    if (rc != 0) {
        w->state = DX_STATE_OFF;   /* closed already: fail() must not close again */
        int e = fail(w, "close", rc);
        return e;
    }
    w->state = DX_STATE_OFF;
    return 0;
}

int dx_event(dx_writer_t *w, const evt_t *e)
{
    if (e->kind != (unsigned)EVT_DX) {
        return 0;
    }
    if (e->code == (unsigned)DX_EV_DATASET) {
        w->dataset = *e;
        w->have_dataset = true;
        return record_event(w, e, w->dataset_name[0] != '\0' ? w->dataset_name : NULL);
    }
    if (e->code == (unsigned)DX_EV_COMMS) {
        w->comms = *e;
        w->have_comms = true;
    }
    return record_event(w, e, NULL);
}

int dx_note_lost(dx_writer_t *w, uint32_t total, uint32_t gmt_ms, uint64_t frame)
{
    uint32_t fresh = total - w->evt_lost_seen;
    if (fresh == 0u) {
        return 0;
    }
    if (w->state != DX_STATE_ON) {
        w->evt_lost_seen = total;    /* lost while off: nothing to record */
        return 0;
    }
    char value[64];
    (void)snprintf(value, sizeof value, "%u events lost (event queue full)", (unsigned)fresh);
    int rc = dx_record(w, DX_EV_ALERT, gmt_ms, frame, "DX Records Lost", value);
    if (rc == 0) {
        w->evt_lost_seen = total;
    }
    return rc;
}
