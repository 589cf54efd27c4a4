/* con.c - the operator console, background side (see con.h). */
#include "con.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "cmd.h"
#include "simtime.h"
#include "txt.h"

/* a detail formatted from an event (con_fmt_alert_detail) is never cut */
_Static_assert((int)ALERT_DETAIL_FULL >= (EVT_NAME_LEN - 1) + 3 + 17 + 2 + (EVT_TEXT_LEN - 1) + 2,
               "ALERT_DETAIL_FULL: the longest detail of an event");

#define DRAIN_MAX 4096u     /* events per con_drain call: the loop stays responsive */

static bool screen_mode(const con_t *c)
{
    return c->scr != NULL;
}

static void emit(con_t *c, const char *line)
{
    if (c->port != NULL && c->port->write_line != NULL) {
        (void)c->port->write_line(line);
    }
}

/* "hh:mm:ss.mmm <prefix><text>": one buffer (the board's stack is 4 KiB) */
static void emit_at(con_t *c, uint32_t gmt, const char *prefix, const char *text)
{
    char g[16], line[256];   /* the time, a blank, up to 239 characters */
    (void)simtime_fmt_gmt(gmt, g, sizeof g);
    (void)snprintf(line, sizeof line, "%s %s%s", g, prefix, text);
    emit(c, line);
}

/* A line stamped with the GMT of the frame now (background messages). */
static void emit_now(con_t *c, const char *prefix, const char *text)
{
    uint64_t frame;
    uint32_t gmt;
    simtime_now(&frame, &gmt);
    emit_at(c, gmt, prefix, text);
}

/* A notice about an event: stamped with the event's time, so that a
 * virtual-time run prints the same lines every time. */
static void notice_at(con_t *c, uint32_t gmt, const char *text)
{
    if (screen_mode(c)) {
        (void)txt_copy(c->reply, sizeof c->reply, text);
        c->input_dirty = true;
    } else {
        emit_at(c, gmt, "", text);
    }
}

void con_notice(con_t *c, const char *text)
{
    uint64_t frame;
    uint32_t gmt;
    simtime_now(&frame, &gmt);
    notice_at(c, gmt, text);
}

/* ---- alerts ---- */

static void dx_failed(con_t *c, int rc, uint64_t now_ns);
static void raise_dx_failures(con_t *c);

/* e: the event the alert came from (NULL for the console's own): DX
 * records its whole detail, which the list may keep only in part
 * (ALERT_DETAIL_LEN). */
static void add_alert(con_t *c, const alert_t *a, const evt_t *e, uint64_t now_ns)
{
    alert_t removed;
    int r = alert_list_add(&c->alerts, a, &removed);
    int rc;
    {
        /* in a block of its own: its bytes and line's below share the
         * stack (the console's deepest chain on the board, stack_usage.py) */
        char value[ALERT_DETAIL_LEN + 40u];
        if (e != NULL) {
            con_fmt_alert_detail(value, sizeof value, e);
        } else {
            (void)txt_copy(value, sizeof value, a->detail);
        }
        if (r == ALERT_DROPPED) {
            size_t k = strlen(value);
            (void)snprintf(value + k, sizeof value - k, "%s[not listed: list full]",
                           k > 0u ? " " : "");
        }
        rc = dx_record(&c->dx, DX_EV_ALERT, a->gmt_ms, a->frame, alert_text(a->id), value);
    }
    if (rc == 0 && r == ALERT_REPLACED) {
        /* removed by the replacement: at the time of the alert that replaced it */
        rc = dx_record(&c->dx, DX_EV_ALERT_REMOVED, a->gmt_ms, a->frame,
                       alert_text(removed.id), NULL);
    }
    if (!screen_mode(c)) {
        char line[160];
        con_fmt_alert_line(line, sizeof line, a);
        emit(c, line);
    }
    c->bell_until_ns = now_ns + CON_BELL_NS;
    c->next_bell_ns = now_ns;
    c->alerts_dirty = true;
    if (rc != 0) {
        dx_failed(c, rc, now_ns);
    }
}

void con_raise(con_t *c, alert_id_t id, const char *detail, uint64_t now_ns)
{
    /* The events the frames queued before this alert go first, and its
     * time is taken after them: the DX file stays in time order (a
     * capture's write error once preceded records 2 ms older). */
    (void)con_drain(c, now_ns);
    alert_t a;
    (void)memset(&a, 0, sizeof a);
    a.id = id;
    simtime_now(&a.frame, &a.gmt_ms);
    (void)txt_copy(a.detail, sizeof a.detail, detail);
    add_alert(c, &a, NULL, now_ns);
    raise_dx_failures(c);
}

static void next_alert(con_t *c)
{
    alert_t removed;
    if (alert_list_next(&c->alerts, &removed) != 1) {
        return;
    }
    uint64_t frame;
    uint32_t gmt;
    simtime_now(&frame, &gmt);
    int rc = dx_record(&c->dx, DX_EV_ALERT_REMOVED, gmt, frame, alert_text(removed.id), NULL);
    c->alerts_dirty = true;
    if (!screen_mode(c)) {
        char text[128];
        (void)snprintf(text, sizeof text, "ESC: %s removed, %u pending", alert_text(removed.id),
                       (unsigned)alert_list_pending(&c->alerts));
        emit_now(c, "", text);
    }
    if (rc != 0) {
        dx_failed(c, rc, 0);
        raise_dx_failures(c);
    }
}

/* ---- DX ---- */

/* A DX failure: its alert is noted here and raised by raise_dx_failures,
 * not from inside the alert code that noticed it (adding an alert writes
 * a DX record, which could fail again: no recursion, MISRA 17.2). */
static void dx_failed(con_t *c, int rc, uint64_t now_ns)
{
    const dx_writer_t *w = &c->dx;
    alert_t *a = &c->dx_alert;
    (void)memset(a, 0, sizeof *a);
    bool open = w->err_op != NULL && strcmp(w->err_op, "open") == 0;
    a->id = open ? ALERT_UNABLE_TO_OPEN_DX : ALERT_DX_WRITE_ERROR;
    simtime_now(&a->frame, &a->gmt_ms);
    (void)snprintf(a->detail, sizeof a->detail, "%s: %s", w->name, dx_strerror(rc));
    c->dx_alert_ns = now_ns;
    c->dx_alert_pending = true;
}

/* The DX failures noted, as alerts: a loop, since raising one may note
 * another (its DX record failing; the writer is stopped then, so at most
 * once more). */
static void raise_dx_failures(con_t *c)
{
    while (c->dx_alert_pending) {
        alert_t a = c->dx_alert;
        c->dx_alert_pending = false;
        add_alert(c, &a, NULL, c->dx_alert_ns);
    }
}

/* The events dropped so far into the DX record, then the buffer written
 * out (dx_flush) or the recording ended (stop: dx_stop); a failure raises
 * its alert. */
static void dx_write_out(con_t *c, bool stop, uint64_t now_ns)
{
    uint64_t frame;
    uint32_t gmt;
    simtime_now(&frame, &gmt);
    int rc = dx_note_lost(&c->dx, evt_dropped(), gmt, frame);
    if (rc == 0) {
        rc = stop ? dx_stop(&c->dx) : dx_flush(&c->dx);
    }
    if (rc != 0) {
        dx_failed(c, rc, now_ns);
    }
}

static void dx_control(con_t *c, const evt_t *e, uint64_t now_ns)
{
    char text[96];
    if (e->code == (unsigned)EVT_DX_ON) {
        uint32_t session = e->has_value ? (uint32_t)e->value : 0u;
        /* without a sink (a platform with no file system) the open fails */
        int rc = dx_start(&c->dx, session, e->text);
        if (rc != 0) {
            dx_failed(c, rc, now_ns);
            return;
        }
        (void)snprintf(text, sizeof text, "DX ON %s", c->dx.name);
        notice_at(c, e->gmt_ms, text);
    } else if (e->code == (unsigned)EVT_DX_OFF) {
        bool was_on = c->dx.state == DX_STATE_ON;
        int rc = dx_stop(&c->dx);
        if (rc != 0) {
            dx_failed(c, rc, now_ns);
            return;
        }
        if (was_on) {
            /* %.0f: exact below 2^53; newlib-nano has no %llu */
            (void)snprintf(text, sizeof text, "DX OFF %s (%.0f records)", c->dx.name,
                           (double)c->dx.records);
        } else {
            (void)snprintf(text, sizeof text, "DX OFF");
        }
        notice_at(c, e->gmt_ms, text);
    } else { /* otherwise nothing to do */ }
}

/* ---- events ---- */

static void reply(con_t *c, const evt_t *e)
{
    if (e->code == CMD_REPLY_ECHO) {
        char line[CMD_LINE_MAX + 8u];
        (void)snprintf(line, sizeof line, "%s%s%s", e->name, e->text, e->has_value ? "..." : "");
        if (screen_mode(c)) {
            char text[CON_COLS * 2];
            (void)snprintf(text, sizeof text, "script> %s", line);
            notice_at(c, e->gmt_ms, text);
        } else {
            emit_at(c, e->gmt_ms, "> ", line);
        }
        return;
    }
    if (e->code == CMD_REPLY_ALL && screen_mode(c)) {
        return;      /* the SHOW ALL page is drawn from the snapshot */
    }
    char r[CON_COLS + 40];
    con_fmt_reply(r, sizeof r, e);
    notice_at(c, e->gmt_ms, r);
}

void con_event(con_t *c, const evt_t *e, uint64_t now_ns)
{
    const ins_observer_t *obs = ins_observer();   /* the host's control port */
    if (obs != NULL && obs->event != NULL) {
        obs->event(e);
    }
    switch (e->kind) {
    case EVT_ALERT: {
        alert_t a;
        (void)memset(&a, 0, sizeof a);
        a.id = e->code < (unsigned)ALERT_COUNT ? (alert_id_t)e->code : ALERT_INVALID_ENTRY;
        a.gmt_ms = e->gmt_ms;
        a.frame = e->frame;
        con_fmt_alert_detail(a.detail, sizeof a.detail, e);
        add_alert(c, &a, e, now_ns);
        break;
    }
    case EVT_DX: {
        int rc = dx_event(&c->dx, e);
        if (rc != 0) {
            dx_failed(c, rc, now_ns);
        }
        break;
    }
    case EVT_REPLY:
        reply(c, e);
        break;
    case EVT_CONSOLE:
        if (e->code == (unsigned)EVT_CON_SHOW_ALL || e->code == (unsigned)EVT_CON_SHOW_LINK) {
            c->show_all = e->code == (unsigned)EVT_CON_SHOW_ALL;
            c->show_link = e->code == (unsigned)EVT_CON_SHOW_LINK;
            c->next_snap_ns = 0;     /* the page at once, not in up to a second */
            c->status_dirty = true;
        } else if (e->code == (unsigned)EVT_CON_RESUME) {
            c->show_all = false;
            c->show_link = false;
            c->next_snap_ns = 0;
            c->status_dirty = true;
        } else if (e->code == (unsigned)EVT_CON_QUIT) {
            c->quit = true;
        } else { /* otherwise nothing to do */ }
        break;
    case EVT_DX_CTRL:
        dx_control(c, e, now_ns);
        break;
    default:
        break;
    }
    raise_dx_failures(c);
}

uint32_t con_drain(con_t *c, uint64_t now_ns)
{
    evt_t e;
    uint32_t n = 0;
    while (n < DRAIN_MAX && evt_pop(&e)) {
        con_event(c, &e, now_ns);
        n++;
    }
    return n;
}

/* ---- input ---- */

/* Stopped: no frame executes commands, so the console answers itself:
 * QUIT (in the language's lexical form: case and blanks do not matter)
 * ends the program, anything else is refused, saying why. */
static bool is_quit(const char *line)
{
    const char *want = "QUIT";
    for (const char *p = line; *p != '\0'; p++) {
        if (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n') {
            continue;    /* txt_normalize's blanks, without a copy */
        }
        char u = (char)((*p >= 'a' && *p <= 'z') ? (*p + ('A' - 'a')) : *p);
        if (*want == '\0' || u != *want) {
            return false;
        }
        want++;
    }
    return *want == '\0';
}

static int submit_stopped(con_t *c, const char *line)
{
    if (is_quit(line)) {
        c->quit = true;
        c->lines_submitted++;
        return 0;
    }
    c->lines_refused++;
    con_notice(c, "refused: the simulation is stopped, only QUIT is accepted");
    return -EPERM;
}

int con_submit(con_t *c, const char *line)
{
    if (line[0] == '\0') {
        return 0;
    }
    if (!screen_mode(c)) {
        emit_now(c, "> ", line);
    }
    if (c->stopped) {
        return submit_stopped(c, line);
    }
    int rc = ins_submit_line(line);
    if (rc == -ENOSPC && c->cfg.input_waits) {
        (void)txt_copy(c->held, sizeof c->held, line);   /* retried by con_poll_input */
        c->have_held = true;
        return 0;
    }
    if (rc != 0) {
        c->lines_refused++;
        con_notice(c, "command queue full: line refused, type it again");
        return rc;
    }
    c->lines_submitted++;
    return 0;
}

void con_key(con_t *c, int key, uint64_t now_ns)
{
    (void)now_ns;
    if (key == CON_KEY_ESC) {
        next_alert(c);
        return;
    }
    if (key == CON_KEY_EOF) {
        c->eof = true;
        return;
    }
    if (c->scr == NULL && (key == CON_KEY_REDRAW || key == CON_KEY_RESIZE)) {
        return;      /* a line console has no screen to redraw */
    }
    if (key == CON_KEY_REDRAW) {
        c->scr->dirty = ((uint32_t)1u << CON_ROWS) - 1u;
        return;
    }
    if (key == CON_KEY_RESIZE) {
        int rows = CON_ROWS, cols = CON_COLS;
        if (c->port != NULL && c->port->size != NULL && c->port->size(&rows, &cols) == 0) {
            con_screen_size(c->scr, rows, cols);
        }
        c->scr->dirty = ((uint32_t)1u << CON_ROWS) - 1u;
        return;
    }
    char line[CON_EDIT_MAX + 1u];
    bool overflow = false;
    int r = con_edit_key(&c->edit, key, line, sizeof line, &overflow);
    if (r == CON_EDIT_SUBMIT) {
        if (overflow) {
            con_notice(c, "line longer than 127 characters: not executed");
        } else {
            if (screen_mode(c)) {
                c->reply[0] = '\0';
            }
            (void)con_submit(c, line);
        }
    } else if (r == CON_EDIT_REFUSED && c->port->bell != NULL) {
        c->port->bell();
    } else { /* otherwise nothing to do */ }
    c->input_dirty = true;
}

void con_poll_input(con_t *c, uint64_t now_ns)
{
    if (c->have_held) {
        if (ins_submit_line(c->held) != 0) {
            return;              /* still no room: read nothing more yet */
        }
        c->have_held = false;
        c->lines_submitted++;
    }
    if (c->port == NULL || c->port->getkey == NULL || c->eof) {
        return;
    }
    /* bounded: a pasted burst is taken over a few steps; a held line
     * stops the reading until the frame has made room */
    for (int i = 0; i < 512 && !c->have_held; i++) {
        int k = c->port->getkey();
        if (k == CON_KEY_NONE) {
            break;
        }
        con_key(c, k, now_ns);
        if (k == CON_KEY_EOF) {
            break;
        }
    }
}

/* ---- the screen ---- */

/* The status area while stopped: what happened, what still works. */
static void stopped_page(const con_t *c, char rows[CON_STATUS_ROWS][CON_COLS + 1])
{
    uint64_t frame;
    uint32_t gmt;
    simtime_now(&frame, &gmt);
    char g[16];
    (void)simtime_fmt_gmt(gmt, g, sizeof g);
    char r[CON_STATUS_ROWS][CON_COLS * 2];
    (void)memset(r, 0, sizeof r);
    (void)snprintf(r[0], sizeof r[0], "GMT %s   SIMULATION STOPPED", g);
    (void)snprintf(r[2], sizeof r[2], "%s", c->stop_why);
    (void)snprintf(r[4], sizeof r[4], "The frames do not run: no motion, nothing is sent on the link.");
    (void)snprintf(r[5], sizeof r[5], "The failed tests are in the alert display: ESC shows the next.");
    (void)snprintf(r[6], sizeof r[6], "Commands are refused; QUIT ends the program.");
    (void)snprintf(r[7], sizeof r[7], "%s", c->stop_hint);
    if (c->have_snap) {
        (void)snprintf(r[9], sizeof r[9], "STATUS 0x%04X  BIT_WORD 0x%04X", (unsigned)c->snap.status,
                       (unsigned)c->snap.bit_word);
    }
    for (int i = 0; i < CON_STATUS_ROWS; i++) {
        (void)txt_copy(rows[i], CON_COLS + 1, r[i]);
    }
}

static void render(con_t *c)
{
    con_screen_t *s = c->scr;
    if (s->small) {
        con_screen_put(s, 0, s->small_msg);
        for (int r = 1; r < CON_ROWS; r++) {
            con_screen_put(s, r, "");
        }
        s->cur_row = 0;
        s->cur_col = 0;
        return;
    }
    char rows[CON_STATUS_ROWS][CON_COLS + 1];
    if (c->stopped) {
        stopped_page(c, rows);
        for (int r = 0; r < CON_STATUS_ROWS; r++) {
            con_screen_put(s, CON_STATUS_ROW + r, rows[r]);
        }
    } else if (c->have_snap) {
        if (c->show_all) {
            con_fmt_show_all(rows, &c->snap);
        } else if (c->show_link) {
            con_fmt_show_link(rows, &c->snap);
        } else {
            con_fmt_status(rows, &c->snap);
        }
        for (int r = 0; r < CON_STATUS_ROWS; r++) {
            con_screen_put(s, CON_STATUS_ROW + r, rows[r]);
        }
    } else {
        con_screen_put(s, CON_STATUS_ROW, "waiting for the first state snapshot...");
    }
    con_screen_put(s, CON_INPUT_LABEL_ROW,
                   "-- INPUT -----------------------------------------------------------------------");
    char in[CON_COLS + 8];
    int col = 0;
    con_fmt_input(in, sizeof in, con_edit_line(&c->edit), con_edit_cursor(&c->edit), &col);
    con_screen_put(s, CON_INPUT_ROW, in);
    con_screen_put(s, CON_REPLY_ROW, c->reply);
    con_screen_put(s, CON_ALERT_LABEL_ROW,
                   "-- ALERT -----------------------------------------------------------------------");
    char ar[2][CON_COLS + 1];
    con_fmt_alert(ar, &c->alerts);
    con_screen_put(s, CON_ALERT_ROW, ar[0]);
    con_screen_put(s, CON_ALERT_DETAIL_ROW, ar[1]);
    char label[CON_COLS + 1];
    con_fmt_dx_label(label, sizeof label, c->cfg.link_desc);
    con_screen_put(s, CON_DX_LABEL_ROW, label);
    char dr[4][CON_COLS + 1];
    con_fmt_dx_link(dr, &c->snap, c->have_snap, &c->dx, c->cfg.link_desc);
    for (int r = 0; r < 4; r++) {
        con_screen_put(s, CON_DX_ROW + r, dr[r]);
    }
    char help[CON_COLS + 40];
    if (c->stopped) {
        (void)snprintf(help, sizeof help, "ESC next alert | QUIT ends the program   (simulation stopped)");
    } else {
        (void)snprintf(help, sizeof help,
                   "ESC next alert | SHOW ALL, SHOW LINK, RESUME | QUIT   lost: ev %u ln %u tr %u",
                   c->have_snap ? (unsigned)c->snap.events_dropped : 0u,
                   c->have_snap ? (unsigned)c->snap.cmd_dropped : 0u,
                   c->have_snap ? (unsigned)c->snap.trace_dropped : 0u);
    }
    con_screen_put(s, CON_HELP_ROW, help);
    s->cur_row = CON_INPUT_ROW;
    s->cur_col = col;
}

/* c->snap holds a new snapshot. */
static void snapshot_arrived(con_t *c)
{
    c->have_snap = true;
    c->status_dirty = true;
    if (!screen_mode(c) && c->cfg.status_lines) {
        char line[256];
        con_fmt_status_line(line, sizeof line, &c->snap, &c->dx);
        emit(c, line);
    }
}

void con_snapshot(con_t *c, const ins_snapshot_t *s)
{
    c->snap = *s;
    snapshot_arrived(c);
}

void con_step(con_t *c, uint64_t now_ns)
{
    /* straight into c->snap: a second copy would cost its size in stack
     * (the board's stack is 4 KiB) */
    if (c->snap_wanted && ins_snapshot_ready(&c->snap)) {
        c->snap_wanted = false;
        snapshot_arrived(c);
    }
    /* a snapshot costs the frame that serves it (the board: ~0.1 ms of
     * 2.56): ask only when something shows it */
    bool shown = screen_mode(c) || c->cfg.status_lines;
    if (shown && now_ns >= c->next_snap_ns && !c->snap_wanted && !c->stopped) {
        ins_snapshot_request();
        c->snap_wanted = true;
        c->next_snap_ns = now_ns + CON_STATUS_PERIOD_NS;
    }
    dx_write_out(c, false, now_ns);
    raise_dx_failures(c);
    /* every console rings: the screen's beep, a line console's BEL */
    if (now_ns < c->bell_until_ns && now_ns >= c->next_bell_ns) {
        if (c->port != NULL && c->port->bell != NULL) {
            c->port->bell();
        }
        c->bells++;
        c->next_bell_ns = now_ns + CON_BELL_PERIOD_NS;
    }
    if (!screen_mode(c)) {
        return;
    }
    render(c);
    if (c->scr->dirty != 0u || c->input_dirty) {
        if (c->port->draw != NULL) {
            (void)c->port->draw(c->scr);
        }
        c->scr->dirty = 0u;
    }
    c->alerts_dirty = c->input_dirty = c->status_dirty = false;
}

/* ---- life cycle ---- */

int con_init(con_t *c, const con_cfg_t *cfg)
{
    (void)memset(c, 0, sizeof *c);
    c->cfg = *cfg;
    c->port = cfg->port;
    alert_list_init(&c->alerts, ALERT_LIST_MIN);
    con_edit_init(&c->edit);
    dx_init(&c->dx, cfg->dx_sink, cfg->dataset_name);
    c->scr = c->port != NULL ? c->port->screen : NULL;
    if (c->scr != NULL) {
        con_screen_init(c->scr);
    }
    if (c->port != NULL && c->port->open != NULL) {
        int rc = c->port->open();
        if (rc != 0) {
            return rc;
        }
    }
    if (screen_mode(c) && c->port->size != NULL) {
        int rows = CON_ROWS, cols = CON_COLS;
        if (c->port->size(&rows, &cols) == 0) {
            con_screen_size(c->scr, rows, cols);
        }
    }
    return 0;
}

void con_close(con_t *c)
{
    dx_write_out(c, true, 0);
    raise_dx_failures(c);
    if (screen_mode(c)) {
        render(c);
        if (c->port->draw != NULL) {
            (void)c->port->draw(c->scr);
        }
    }
    if (c->port != NULL && c->port->close != NULL) {
        c->port->close();
    }
}

void con_set_stopped(con_t *c, const char *why, const char *hint)
{
    c->stopped = true;
    (void)txt_copy(c->stop_why, sizeof c->stop_why, why != NULL ? why : "stopped");
    (void)txt_copy(c->stop_hint, sizeof c->stop_hint, hint != NULL ? hint : "");
    /* no frame runs to publish one: the state as initialization left it */
    ins_snapshot_take(&c->snap);
    c->have_snap = true;
    c->snap_wanted = false;
    c->status_dirty = true;
    if (!screen_mode(c)) {
        char text[CON_COLS * 3];
        (void)snprintf(text, sizeof text,
                       "SIMULATION STOPPED: %s. Commands are refused; QUIT ends the program.%s%s",
                       c->stop_why, c->stop_hint[0] != '\0' ? " " : "", c->stop_hint);
        emit_now(c, "", text);
    }
}

bool con_stopped(const con_t *c)
{
    return c->stopped;
}

bool con_quit_requested(const con_t *c)
{
    return c->quit;
}

bool con_input_ended(const con_t *c)
{
    return c->eof;
}

const alert_list_t *con_alerts(const con_t *c)
{
    return &c->alerts;
}

const dx_writer_t *con_dx(const con_t *c)
{
    return &c->dx;
}

const con_screen_t *con_screen(const con_t *c)
{
    return c->scr;
}
