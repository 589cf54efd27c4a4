/* test_dx_writer.c - the DX writer and its CSV (dx.h) driven directly,
 * the cases test_dx_errors leaves out:
 *  - names: no name, no room for the longest; kinds and states by name;
 *    the error texts;
 *  - fields quoted for outer blanks, commas, quotes, CR and LF; a record
 *    that does not fit the caller's buffer at each field refused whole;
 *  - the writer: a record too long to format is counted lost, never
 *    silent; a second DX ON closes the first file; a bad name and a sink
 *    that cannot open fail as opens; a sink that returns a bogus positive
 *    value is a failure (-EIO); the first write of a new file failing; the
 *    final write or the close of DX OFF failing; a sink without close;
 *    every new file starting with the header, the DATASET record (under
 *    the parameter file's name when one was given) and the last COMMS
 *    state; events of other kinds ignored; lost events noted only while
 *    on, and the note itself failing. */
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "dx.h"
#include "evt.h"
#include "tcheck.h"

/* ---- a sink in memory with failures on demand ---- */
static char s_file[1 << 16];
static size_t s_len;
static int s_open_rc, s_write_rc, s_close_rc;
static int s_opens, s_writes, s_closes;
static char s_name[64];

static int m_open(void *ctx, const char *name)
{
    (void)ctx;
    if (s_open_rc != 0) {
        return s_open_rc;
    }
    s_opens++;
    snprintf(s_name, sizeof s_name, "%s", name);
    s_len = 0;
    s_file[0] = '\0';
    return 0;
}

static int m_write(void *ctx, const char *buf, size_t len)
{
    (void)ctx;
    s_writes++;
    if (s_write_rc != 0) {
        return s_write_rc;
    }
    memcpy(s_file + s_len, buf, len);
    s_len += len;
    s_file[s_len] = '\0';
    return 0;
}

static int m_close(void *ctx)
{
    (void)ctx;
    s_closes++;
    return s_close_rc;
}

static const dx_sink_t k_sink = {.open = m_open, .write = m_write, .close = m_close};

static void reset_sink(void)
{
    s_len = 0;
    s_file[0] = '\0';
    s_open_rc = s_write_rc = s_close_rc = 0;
    s_opens = s_writes = s_closes = 0;
}

static int count(const char *piece)
{
    int n = 0;
    for (const char *p = strstr(s_file, piece); p != NULL; p = strstr(p + 1, piece)) {
        n++;
    }
    return n;
}

static void test_names_and_texts(void)
{
    char out[DX_NAME_MAX + 1];
    CHECK_EQ(dx_name_check(NULL, out, sizeof out), -EINVAL);
    CHECK_EQ(dx_name_check("a", out, DX_NAME_MAX), -EINVAL);
    CHECK_EQ(dx_name_check("Z9_-.", out, sizeof out), 0);
    CHECK_STR(out, "z9_-.");
    CHECK_EQ(dx_name_check("a~", out, sizeof out), -EINVAL);
    CHECK_EQ(dx_name_check("a@", out, sizeof out), -EINVAL);
    CHECK_EQ(dx_name_check("a[", out, sizeof out), -EINVAL);
    CHECK_STR(dx_kind_name(DX_EV_RTBIT_EXIT), "RTBIT_EXIT");
    CHECK_STR(dx_kind_name(DX_EV_COUNT), "?");
    CHECK_STR(dx_kind_name((dx_kind_t)-1), "?");
    CHECK_STR(dx_state_name(DX_STATE_OFF), "OFF");
    CHECK_STR(dx_state_name(DX_STATE_ON), "ON");
    CHECK_STR(dx_state_name(DX_STATE_ERROR), "ERROR");
    CHECK_STR(dx_state_name((dx_state_t)7), "?");
    CHECK_STR(dx_strerror(DX_E_NOT_REGULAR), "not a regular file");
    CHECK_STR(dx_strerror(-ENOSPC), strerror(ENOSPC));
}

static void test_fields(void)
{
    char l[DX_LINE_MAX];
    dx_format(l, sizeof l, DX_EV_PARAM, 0, 0, " lead", "trail ");
    CHECK_STR(l, "00:00:00.000,0.000,PARAM,\" lead\",\"trail \"\n");
    dx_format(l, sizeof l, DX_EV_PARAM, 0, 0, "a\rb", "c\nd");
    CHECK_STR(l, "00:00:00.000,0.000,PARAM,\"a\rb\",\"c\nd\"\n");
    dx_format(l, sizeof l, DX_EV_PARAM, 0, 0, NULL, NULL);
    CHECK_STR(l, "00:00:00.000,0.000,PARAM,,\n");
    CHECK_EQ(dx_format(l, sizeof l, DX_EV_PARAM, 0, 0, "a,b", ""), (int)strlen(l));
    CHECK_STR(l, "00:00:00.000,0.000,PARAM,\"a,b\",\n");

    /* every size from 1 to the record's length: refused; its length + 1
     * (the NUL): written. The record quotes and doubles a quote in both
     * fields, so every place a field can run out of room is met. */
    const char *name = "say \"x\"", *value = " v,\"w\" ";
    char full[DX_LINE_MAX];
    int n = dx_format(full, sizeof full, DX_EV_FAULT, 0, 0, name, value);
    CHECK_STR(full, "00:00:00.000,0.000,FAULT,\"say \"\"x\"\"\",\" v,\"\"w\"\" \"\n");
    int refused = 0, overrun = 0;
    for (int cap = 1; cap <= n; cap++) {
        char b[DX_LINE_MAX + 8];
        memset(b, 'x', sizeof b);
        refused += dx_format(b, (size_t)cap, DX_EV_FAULT, 0, 0, name, value) == -ENOSPC;
        overrun += b[cap] != 'x';
    }
    CHECK_EQ(refused, n);
    CHECK_EQ(overrun, 0);
    char b[DX_LINE_MAX];
    CHECK_EQ(dx_format(b, (size_t)n + 1, DX_EV_FAULT, 0, 0, name, value), n);
    CHECK_STR(b, full);
}

static evt_t dx_evt(dx_kind_t kind, const char *name, const char *text)
{
    evt_t e;
    memset(&e, 0, sizeof e);
    e.kind = EVT_DX;
    e.code = (uint16_t)kind;
    snprintf(e.name, sizeof e.name, "%s", name);
    snprintf(e.text, sizeof e.text, "%s", text);
    return e;
}

static dx_writer_t w;

static void test_writer(void)
{
    reset_sink();
    dx_init(&w, &k_sink, "sea-trial-4.params");
    CHECK_STR(w.dataset_name, "sea-trial-4.params");
    /* remembered while off: nothing written */
    evt_t ds = dx_evt(DX_EV_DATASET, "defaults", "");
    evt_t cm = dx_evt(DX_EV_COMMS, "DOWN", "");
    CHECK_EQ(dx_event(&w, &ds), 0);
    CHECK_EQ(dx_event(&w, &cm), 0);
    evt_t other = dx_evt(DX_EV_PARAM, "X", "1");
    other.kind = EVT_ALERT;
    CHECK_EQ(dx_event(&w, &other), 0);          /* not a DX record: ignored */
    CHECK_EQ(s_opens, 0);
    /* lost events while off: nothing to record, not reported later */
    CHECK_EQ(dx_note_lost(&w, 5, 0, 0), 0);

    CHECK_EQ(dx_start(&w, 1, "One.CSV"), 0);
    CHECK_STR(s_name, "one.csv");
    CHECK_STR(s_file, "gmt,sim_time_s,event,name,value\n"
                      "00:00:00.000,0.000,DATASET,sea-trial-4.params,\n"
                      "00:00:00.000,0.000,COMMS,DOWN,\n");
    /* DATASET while on: written under the file's name too */
    CHECK_EQ(dx_event(&w, &ds), 0);
    CHECK_EQ(dx_event(&w, &other), 0);
    CHECK_EQ(dx_note_lost(&w, 5, 0, 0), 0);     /* the 5 were before: none new */
    CHECK_EQ(dx_flush(&w), 0);
    CHECK_EQ(count("DATASET,sea-trial-4.params"), 2);
    CHECK_EQ(count("DX Records Lost"), 0);
    /* a record too long to format: counted lost, the writer goes on */
    char huge[DX_LINE_MAX + 10];
    memset(huge, 'h', sizeof huge - 1);
    huge[sizeof huge - 1] = '\0';
    CHECK_EQ(dx_record(&w, DX_EV_ALERT, 0, 0, huge, NULL), 0);
    CHECK_EQ(w.lost, 1u);
    CHECK_EQ(w.state, DX_STATE_ON);

    /* a second DX ON: the first file is written out and closed */
    evt_t p = dx_evt(DX_EV_PARAM, "P", "2");
    CHECK_EQ(dx_event(&w, &p), 0);
    CHECK_EQ(dx_start(&w, 2, "two.csv"), 0);
    CHECK_EQ(s_closes, 1);
    CHECK_EQ(w.session, 2u);
    CHECK_EQ(w.lost, 0u);
    CHECK_STR(s_name, "two.csv");
    CHECK_EQ(count("DATASET,sea-trial-4.params"), 1);   /* the new file's own */
    /* lost events while on: one ALERT record with the count */
    CHECK_EQ(dx_note_lost(&w, 8, 0, 0), 0);
    CHECK_EQ(dx_flush(&w), 0);
    CHECK_EQ(count(",ALERT,DX Records Lost,3 events lost (event queue full)\n"), 1);
    CHECK_EQ(dx_stop(&w), 0);
    CHECK_EQ(w.state, DX_STATE_OFF);
    CHECK_EQ(dx_stop(&w), 0);                   /* already off: nothing */
    CHECK_EQ(s_closes, 2);
}

static void test_writer_failures(void)
{
    /* a bad name: an open failure, nothing opened */
    reset_sink();
    dx_init(&w, &k_sink, NULL);
    CHECK_EQ(dx_start(&w, 3, "../x"), -EINVAL);
    CHECK(w.state == DX_STATE_ERROR && strcmp(w.err_op, "open") == 0);
    CHECK_EQ(dx_failed_session(), 3u);
    CHECK_EQ(s_opens, 0);
    CHECK_EQ(s_closes, 0);
    CHECK_EQ(dx_stop(&w), 0);                   /* ERROR -> OFF */
    CHECK_EQ(w.state, DX_STATE_OFF);

    /* no sink open at all (a platform without files) */
    static const dx_sink_t k_none = {0};
    dx_init(&w, &k_none, NULL);
    CHECK_EQ(dx_start(&w, 4, "a.csv"), -ENOSYS);
    CHECK(w.state == DX_STATE_ERROR && strcmp(w.err_op, "open") == 0);

    /* the first write (the header) fails: the open fails now, closed */
    reset_sink();
    dx_init(&w, &k_sink, NULL);
    s_write_rc = -EDQUOT;
    CHECK_EQ(dx_start(&w, 5, "a.csv"), -EDQUOT);
    CHECK(w.state == DX_STATE_ERROR && strcmp(w.err_op, "write") == 0);
    CHECK_EQ(s_closes, 1);

    /* a sink that answers a positive number: not success, -EIO */
    reset_sink();
    dx_init(&w, &k_sink, NULL);
    s_write_rc = 3;
    CHECK_EQ(dx_start(&w, 6, "a.csv"), -EIO);
    CHECK_EQ(w.err, -EIO);

    /* DX OFF: the final write fails; the records in the buffer are lost */
    reset_sink();
    dx_init(&w, &k_sink, NULL);
    CHECK_EQ(dx_start(&w, 7, "a.csv"), 0);
    evt_t p = dx_evt(DX_EV_PARAM, "P", "1");
    CHECK_EQ(dx_event(&w, &p), 0);
    CHECK_EQ(dx_event(&w, &p), 0);
    s_write_rc = -ENOSPC;
    CHECK_EQ(dx_stop(&w), -ENOSPC);
    CHECK(w.state == DX_STATE_ERROR && strcmp(w.err_op, "write") == 0);
    CHECK_EQ(w.lost, 2u);
    CHECK_EQ(s_closes, 1);

    /* DX OFF: the close fails; closed once, not again */
    reset_sink();
    dx_init(&w, &k_sink, NULL);
    CHECK_EQ(dx_start(&w, 8, "a.csv"), 0);
    s_close_rc = -EIO;
    CHECK_EQ(dx_stop(&w), -EIO);
    CHECK(w.state == DX_STATE_ERROR && strcmp(w.err_op, "close") == 0);
    CHECK_EQ(s_closes, 1);
    CHECK_EQ(dx_failed_session(), 8u);

    /* the lost-events note cannot be written (the buffer full, the disk too) */
    reset_sink();
    dx_init(&w, &k_sink, NULL);
    CHECK_EQ(dx_start(&w, 9, "a.csv"), 0);
    while (w.n + 40 < DX_BUF_LEN) {
        CHECK_EQ(dx_record(&w, DX_EV_PARAM, 0, 0, "", ""), 0);
    }
    s_write_rc = -ENOSPC;
    CHECK_EQ(dx_note_lost(&w, 2, 0, 0), -ENOSPC);
    CHECK_EQ(w.state, DX_STATE_ERROR);
    CHECK_EQ(w.evt_lost_seen, 0u);              /* not reported: not marked seen */

    /* a sink without close: a failure does not call it */
    static const dx_sink_t k_noclose = {.open = m_open, .write = m_write};
    reset_sink();
    dx_init(&w, &k_noclose, NULL);
    s_write_rc = -EIO;
    CHECK_EQ(dx_start(&w, 10, "a.csv"), -EIO);
    CHECK_EQ(s_closes, 0);
    CHECK_EQ(w.state, DX_STATE_ERROR);
}

int main(void)
{
    test_names_and_texts();
    test_fields();
    test_writer();
    test_writer_failures();
    return tcheck_done();
}
