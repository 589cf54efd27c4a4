/* test_con_logic.c - the console's logic (con.h) in virtual time, the parts
 * the screen and alert tests leave out:
 *  - back ends with pieces missing (no port, no write_line, no size, a
 *    size or an open that fails, no draw, no bell, no close);
 *  - keys: end of input, redraw, resize, a line too long, a refused key,
 *    an empty line, the bounded read of a burst;
 *  - a full command queue: refused with a notice (a person), or held with
 *    the input until the frame makes room (a pipe, input_waits);
 *  - the stopped console (initial BIT failed): QUIT in any case and
 *    spacing ends it, everything else refused; its status page;
 *  - status lines (lines mode) from snapshots;
 *  - events of unknown kinds or codes ignored; script echoes;
 *  - every DX failure the console meets (a record, an alert record, the
 *    ESC removal record, the lost-events record, DX OFF's final write)
 *    raises "DX Disk File Write Error" and leaves the writer in ERROR;
 *  - an alert the background raises itself (con_raise) comes after the
 *    events the frames queued before it: the DX file stays in time order. */
#include "con_testkit.h"

#include "alert.h"
#include "cmd.h"
#include "simtime.h"
#include "test_port.h"

static bool has_alert(const con_t *c, alert_id_t id)
{
    const alert_list_t *l = con_alerts(c);
    const alert_t *d = alert_list_displayed(l);
    if (d != NULL && d->id == id) {
        return true;
    }
    for (uint32_t k = 0; alert_list_peek(l, k) != NULL; k++) {
        if (alert_list_peek(l, k)->id == id) {
            return true;
        }
    }
    return false;
}

static int count_lines(const char *piece)
{
    int n = 0;
    for (int i = 0; i < kit_nlines; i++) {
        n += strstr(kit_lines[i], piece) != NULL;
    }
    return n;
}

/* ---- back ends with pieces missing ---- */

static int fail_open(void)
{
    return -ENOTTY;
}

static int fail_size(int *rows, int *cols)
{
    (void)rows;
    (void)cols;
    return -EIO;
}

static int s_closes;

static void count_close(void)
{
    s_closes++;
}

static void test_back_ends(void)
{
    con_t c;
    ins_config_t cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.sea_state = 3;
    CHECK_EQ(ins_init(&cfg, 0, NULL), 0);
    uint64_t now = 1000000000ull;

    /* an open that fails: con_init says so */
    static const port_con_t k_noopen = {.name = "noopen", .open = fail_open,
                                        .write_line = kit_write_line};
    con_cfg_t cc = {.port = &k_noopen, .link_desc = "loop"};
    CHECK_EQ(con_init(&c, &cc), -ENOTTY);

    /* no back end at all: the logic works, nothing is shown */
    cc.port = NULL;
    CHECK_EQ(con_init(&c, &cc), 0);
    kit_reset_term();
    con_raise(&c, ALERT_INVALID_ENTRY, "x", now);
    con_poll_input(&c, now);
    con_step(&c, now);
    CHECK(has_alert(&c, ALERT_INVALID_ENTRY));
    CHECK_EQ(c.bells, 1u);              /* counted though nothing rings */
    con_key(&c, CON_KEY_RESIZE, now);     /* no screen model: nothing to mark */
    CHECK(con_screen(&c) == NULL);
    con_notice(&c, "nobody reads this");
    CHECK_EQ(con_submit(&c, "SHOW ALL"), 0);
    con_close(&c);
    CHECK_EQ(kit_nlines, 0);

    /* lines back end without write_line, getkey or close */
    static const port_con_t k_mute = {.name = "mute"};
    cc.port = &k_mute;
    CHECK_EQ(con_init(&c, &cc), 0);
    con_notice(&c, "x");
    con_raise(&c, ALERT_INVALID_ENTRY, "y", now);
    con_poll_input(&c, now);
    con_close(&c);
    CHECK_EQ(kit_nlines, 0);

    /* a screen whose size cannot be read: 80 x 24 assumed, then a resize
     * that fails keeps it; no draw, no bell: nothing breaks */
    static const port_con_t k_blind = {.name = "blind", .screen = &kit_screen_buf, .open = kit_open,
                                       .close = count_close, .getkey = kit_getkey,
                                       .size = fail_size};
    cc.port = &k_blind;
    s_closes = 0;
    CHECK_EQ(con_init(&c, &cc), 0);
    CHECK(!con_screen(&c)->small);
    kit_reset_term();
    kit_key(CON_KEY_RESIZE);
    con_poll_input(&c, now);
    CHECK(!con_screen(&c)->small);
    con_raise(&c, ALERT_INVALID_ENTRY, "z", now);
    con_step(&c, now);
    CHECK_EQ(c.bells, 1u);
    CHECK_EQ(con_screen(&c)->dirty, 0u);   /* "drawn" (nothing to draw with) */
    con_close(&c);
    CHECK_EQ(kit_draws, 0);
    CHECK_EQ(s_closes, 1);

    /* a screen without size: 80 x 24 */
    static const port_con_t k_nosize = {.name = "nosize", .screen = &kit_screen_buf,
                                        .draw = kit_draw};
    cc.port = &k_nosize;
    CHECK_EQ(con_init(&c, &cc), 0);
    CHECK(!con_screen(&c)->small);
    kit_key(CON_KEY_RESIZE);
    con_key(&c, CON_KEY_RESIZE, now);
    CHECK_EQ(con_screen(&c)->dirty, (1u << CON_ROWS) - 1u);
    con_close(&c);
    CHECK(kit_draws >= 1);
}

/* ---- keys ---- */

static void test_keys(void)
{
    kit_boot(&kit_lines_port, 0);
    kit_run(1);                         /* the start-up alerts */
    kit_reset_term();
    /* an empty line: nothing submitted, nothing echoed */
    CHECK_EQ(con_submit(&kit_con, ""), 0);
    kit_type("\n");
    kit_run(1);
    CHECK_EQ(kit_con.lines_submitted, 0u);
    CHECK_EQ(kit_nlines, 0);

    /* lines mode has no screen model at all (no memory for one: the
     * board); redraw and resize are then no-ops that print nothing */
    CHECK(con_screen(&kit_con) == NULL);
    int before = kit_nlines;
    con_key(&kit_con, CON_KEY_REDRAW, kit_now_ns);
    con_key(&kit_con, CON_KEY_RESIZE, kit_now_ns);
    CHECK(con_screen(&kit_con) == NULL);
    CHECK_EQ(kit_nlines, before);

    /* a line of 128 characters: refused at ENTER with a notice, and the
     * keys beyond 127 were refused (no bell back end: silent) */
    kit_reset_term();
    for (int i = 0; i < 130; i++) {
        con_key(&kit_con, 'A', kit_now_ns);
    }
    con_key(&kit_con, CON_KEY_ENTER, kit_now_ns);
    CHECK_EQ(count_lines("line longer than 127 characters: not executed"), 1);
    CHECK_EQ(kit_con.lines_submitted, 0u);
    CHECK_EQ(kit_bells, 0);

    /* end of input: the keys after it are not read */
    kit_reset_term();
    kit_type("SHOW ALL\n");
    kit_key(CON_KEY_EOF);
    kit_type("RESUME\n");
    CHECK(!con_input_ended(&kit_con));
    kit_run(1);
    CHECK(con_input_ended(&kit_con));
    CHECK_EQ(kit_con.lines_submitted, 1u);
    CHECK_EQ(kit_keypos, 10);           /* "SHOW ALL", ENTER, EOF */
    kit_run(3);
    CHECK_EQ(kit_keypos, 10);
    CHECK_EQ(kit_con.lines_submitted, 1u);
    con_close(&kit_con);

    /* a screen rings the bell for a refused key */
    kit_boot(&kit_screen_port, 0);
    con_key(&kit_con, CON_KEY_BACKSPACE, kit_now_ns);   /* nothing to delete */
    CHECK_EQ(kit_bells, 1);
    con_close(&kit_con);
}

/* a back end with endless input: one poll reads at most 512 keys */
static int s_getkeys;

static int endless_getkey(void)
{
    s_getkeys++;
    return 'x';
}

static void test_bounded_read(void)
{
    static const port_con_t k_endless = {.name = "endless", .getkey = endless_getkey,
                                         .write_line = kit_write_line};
    con_t c;
    con_cfg_t cc = {.port = &k_endless, .link_desc = "loop"};
    CHECK_EQ(con_init(&c, &cc), 0);
    con_poll_input(&c, 0);
    CHECK_EQ(s_getkeys, 512);
    con_poll_input(&c, 0);
    CHECK_EQ(s_getkeys, 1024);
    CHECK_STR(con_edit_line(&c.edit),
              "xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx"
              "xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx");
    con_close(&c);
}

/* ---- a full command queue ---- */

static void test_queue_full(void)
{
    kit_boot(&kit_lines_port, 0);
    /* 16 lines fit the queue; the 17th is refused with a notice */
    for (int i = 0; i < 16; i++) {
        CHECK_EQ(con_submit(&kit_con, "SHOW ALL"), 0);
    }
    CHECK_EQ(con_submit(&kit_con, "RESUME"), -ENOSPC);
    CHECK_EQ(kit_con.lines_refused, 1u);
    CHECK_EQ(kit_con.lines_submitted, 16u);
    CHECK_EQ(count_lines("command queue full: line refused, type it again"), 1);
    kit_run(8);                         /* the frames take 4 lines each */
    CHECK_EQ(con_submit(&kit_con, "RESUME"), 0);
    con_close(&kit_con);

    /* a pipe: the 17th line waits, and the input with it */
    kit_boot(&kit_lines_port, 0);
    kit_con.cfg.input_waits = true;
    for (int i = 0; i < 16; i++) {
        CHECK_EQ(con_submit(&kit_con, "SHOW ALL"), 0);
    }
    kit_type("RESUME\nSHOW LINK\n");
    con_poll_input(&kit_con, kit_now_ns);
    CHECK(kit_con.have_held);
    CHECK_STR(kit_con.held, "RESUME");
    CHECK_EQ(kit_keypos, 7);            /* reading stopped after the held line */
    con_poll_input(&kit_con, kit_now_ns);   /* still no room: nothing read */
    CHECK_EQ(kit_keypos, 7);
    CHECK_EQ(kit_con.lines_refused, 0u);
    CHECK_EQ(kit_con.lines_submitted, 16u);
    kit_run(1);                         /* a frame takes 4: room */
    CHECK(!kit_con.have_held);
    CHECK_EQ(kit_con.lines_submitted, 18u);
    CHECK_EQ(kit_keypos, 17);
    CHECK_EQ(count_lines("line refused"), 0);
    con_close(&kit_con);
}

/* ---- stopped ---- */

static void test_stopped_lines(void)
{
    kit_boot(&kit_lines_port, 0);
    kit_con.cfg.status_lines = true;
    con_set_stopped(&kit_con, "Initial BIT failed (BIT_WORD 0x8001)", "Try --ignore-bit.");
    CHECK(con_stopped(&kit_con));
    CHECK(kit_find_line("SIMULATION STOPPED: Initial BIT failed (BIT_WORD 0x8001). "
                        "Commands are refused; QUIT ends the program. Try --ignore-bit.",
                        NULL) >= 0);
    CHECK(kit_con.have_snap);
    /* no snapshot is asked for: no frame would serve it */
    con_step(&kit_con, kit_now_ns + 5000000000ull);
    CHECK(!kit_con.snap_wanted);

    static const char *const k_refused[] = {"SHOW ALL", "QUITS", "QUI", "Q", "XQUIT", "QUIT X",
                                            "{QUIT", "QUIT1"};
    for (size_t i = 0; i < sizeof k_refused / sizeof k_refused[0]; i++) {
        CHECK_EQ(con_submit(&kit_con, k_refused[i]), -EPERM);
    }
    CHECK_EQ(kit_con.lines_refused, 8u);
    CHECK_EQ(count_lines("refused: the simulation is stopped, only QUIT is accepted"), 8);
    CHECK(!con_quit_requested(&kit_con));
    CHECK_EQ(con_submit(&kit_con, " q U\ti t \r\n"), 0);
    CHECK(con_quit_requested(&kit_con));
    CHECK_EQ(kit_con.lines_submitted, 1u);
    con_close(&kit_con);

    /* neither why nor hint */
    kit_boot(&kit_lines_port, 0);
    con_set_stopped(&kit_con, NULL, NULL);
    CHECK(kit_find_line("SIMULATION STOPPED: stopped. Commands are refused; QUIT ends the "
                        "program.", NULL) >= 0);
    CHECK(kit_find_line("program. ", NULL) < 0);      /* no blank for a missing hint */
    con_close(&kit_con);
}

static bool row_has(int r, const char *piece)
{
    return strstr(kit_drawn.row[r], piece) != NULL;
}

static void test_stopped_screen(void)
{
    kit_boot(&kit_screen_port, 0);
    con_set_stopped(&kit_con, "Initial BIT failed (BIT_WORD 0x8001)", "Try --ignore-bit.");
    CHECK_EQ(kit_nlines, 0);            /* the screen shows it instead */
    con_step(&kit_con, kit_now_ns);
    bool stopped = false, why = false, hint = false, status = false, help = false;
    for (int r = 0; r < CON_ROWS; r++) {
        stopped |= row_has(r, "SIMULATION STOPPED");
        why |= row_has(r, "Initial BIT failed (BIT_WORD 0x8001)");
        hint |= row_has(r, "Try --ignore-bit.");
        status |= row_has(r, "STATUS 0x") && row_has(r, "BIT_WORD 0x");
        help |= row_has(r, "ESC next alert | QUIT ends the program   (simulation stopped)");
    }
    CHECK(stopped && why && hint && status && help);
    /* a refused line answers in the input area */
    kit_type("SET SPEED 5\n");
    con_poll_input(&kit_con, kit_now_ns);
    CHECK_STR(kit_con.reply, "refused: the simulation is stopped, only QUIT is accepted");
    kit_type("quit\n");
    con_poll_input(&kit_con, kit_now_ns);
    CHECK(con_quit_requested(&kit_con));
    con_close(&kit_con);
}

/* ---- status lines ---- */

static void test_status_lines(void)
{
    kit_boot(&kit_lines_port, 12u * 3600000u);
    kit_con.cfg.status_lines = true;
    kit_run(400);                       /* about 1 s: one snapshot, one status line */
    int n = count_lines(" t=");
    CHECK(n >= 1 && n <= 2);
    int i = kit_find_line("12:00:0", " dx OFF status 0x");
    CHECK(i >= 0);
    CHECK(i >= 0 && strstr(kit_lines[i], "link DOWN") != NULL);
    /* con_snapshot: the same line from a snapshot given; none when the
     * status lines are off */
    kit_con.cfg.status_lines = false;
    kit_reset_term();
    ins_snapshot_t s0;
    ins_snapshot_take(&s0);
    con_snapshot(&kit_con, &s0);
    CHECK_EQ(kit_nlines, 0);
    CHECK(kit_con.have_snap);
    kit_con.cfg.status_lines = true;
    ins_snapshot_t s;
    ins_snapshot_take(&s);
    s.gmt_ms = 13u * 3600000u;
    kit_reset_term();
    con_snapshot(&kit_con, &s);
    CHECK_EQ(kit_nlines, 1);
    CHECK(strncmp(kit_lines[0], "13:00:00.000 t=", 15) == 0);
    con_close(&kit_con);
}

/* ---- events ---- */

static evt_t ev(evt_kind_t kind, uint16_t code)
{
    evt_t e;
    memset(&e, 0, sizeof e);
    e.kind = (uint8_t)kind;
    e.code = code;
    e.gmt_ms = 12u * 3600000u;
    return e;
}

static void test_events(void)
{
    kit_boot(&kit_lines_port, 0);
    kit_reset_term();
    uint64_t raised = con_alerts(&kit_con)->raised;
    evt_t e = ev((evt_kind_t)99, 0);
    con_event(&kit_con, &e, kit_now_ns);
    e = ev(EVT_CONSOLE, 77);            /* a console request of no known kind */
    con_event(&kit_con, &e, kit_now_ns);
    e = ev(EVT_DX_CTRL, 9);             /* a DX request of no known kind */
    con_event(&kit_con, &e, kit_now_ns);
    CHECK_EQ(con_dx(&kit_con)->state, DX_STATE_OFF);
    CHECK_EQ(kit_nlines, 0);
    CHECK_EQ(con_alerts(&kit_con)->raised, raised);
    CHECK(!kit_con.quit && !kit_con.show_all && !kit_con.show_link);

    /* an alert id beyond the table: listed as an invalid entry */
    e = ev(EVT_ALERT, 500);
    con_event(&kit_con, &e, kit_now_ns);
    CHECK(has_alert(&kit_con, ALERT_INVALID_ENTRY));

    /* a script echo: lines mode "> line", "..." when cut short */
    e = ev(EVT_REPLY, CMD_REPLY_ECHO);
    snprintf(e.name, sizeof e.name, "SET SPEED");
    snprintf(e.text, sizeof e.text, " 10");
    kit_reset_term();
    con_event(&kit_con, &e, kit_now_ns);
    CHECK(kit_find_line("12:00:00.000 > SET SPEED 10", NULL) == 0);
    e.has_value = 1;
    con_event(&kit_con, &e, kit_now_ns);
    CHECK(kit_find_line("> SET SPEED 10...", NULL) == 1);
    con_notice(&kit_con, "a notice");
    CHECK(kit_find_line(" a notice", NULL) == 2);

    /* DX ON without a session number (has_value 0): session 0 */
    e = ev(EVT_DX_CTRL, EVT_DX_ON);
    snprintf(e.text, sizeof e.text, "s0.csv");
    con_event(&kit_con, &e, kit_now_ns);
    CHECK_EQ(con_dx(&kit_con)->state, DX_STATE_ON);
    CHECK_EQ(con_dx(&kit_con)->session, 0u);
    CHECK(kit_find_line("DX ON s0.csv", NULL) >= 0);
    con_close(&kit_con);

    /* the screen: an echo and a notice go to the input area's answer line */
    kit_boot(&kit_screen_port, 0);
    e = ev(EVT_REPLY, CMD_REPLY_ECHO);
    snprintf(e.name, sizeof e.name, "DX ON");
    con_event(&kit_con, &e, kit_now_ns);
    CHECK_STR(kit_con.reply, "script> DX ON");
    con_notice(&kit_con, "a notice");
    CHECK_STR(kit_con.reply, "a notice");
    CHECK_EQ(kit_nlines, 0);
    con_close(&kit_con);
}

/* An alert the full list cannot take: its ALERT record says so, with or
 * without a detail of its own. */
static void test_alert_not_listed(void)
{
    kit_boot(&kit_lines_port, 0);
    kit_run(1);
    evt_t on = ev(EVT_DX_CTRL, EVT_DX_ON);
    snprintf(on.text, sizeof on.text, "full.csv");
    con_event(&kit_con, &on, kit_now_ns);
    for (int i = 0; i < (int)ALERT_LIST_CAP; i++) {
        con_raise(&kit_con, ALERT_RUNTIME_BIT_FAILURE, "top", kit_now_ns);
    }
    uint64_t dropped = con_alerts(&kit_con)->dropped;
    con_raise(&kit_con, ALERT_INVALID_ENTRY, "", kit_now_ns);
    con_raise(&kit_con, ALERT_INVALID_ENTRY, "abc", kit_now_ns);
    CHECK_EQ(con_alerts(&kit_con)->dropped, dropped + 2u);
    con_step(&kit_con, kit_now_ns);
    CHECK(strstr(kit_file, ",Invalid Entry,[not listed: list full]\n") != NULL);
    CHECK(strstr(kit_file, ",Invalid Entry,abc [not listed: list full]\n") != NULL);
    con_close(&kit_con);
}

/* ---- DX failures ---- */

static void dx_on(const char *name)
{
    evt_t e = ev(EVT_DX_CTRL, EVT_DX_ON);
    e.has_value = 1;
    e.value = 1;
    snprintf(e.text, sizeof e.text, "%s", name);
    con_event(&kit_con, &e, kit_now_ns);
    CHECK_EQ(con_dx(&kit_con)->state, DX_STATE_ON);
}

/* Fill the DX buffer with short records until the next would not fit:
 * then any longer record needs a write first. */
static void fill_dx_buffer(void)
{
    evt_t e = ev(EVT_DX, DX_EV_PARAM);
    char line[DX_LINE_MAX];
    int len = dx_format(line, sizeof line, DX_EV_PARAM, e.gmt_ms, 0, "", "");
    CHECK(len > 0 && len < 40);
    while (con_dx(&kit_con)->n + (size_t)len <= DX_BUF_LEN) {
        con_event(&kit_con, &e, kit_now_ns);
    }
    CHECK(DX_BUF_LEN - con_dx(&kit_con)->n < (size_t)len);
}

static void expect_write_error(uint64_t lost_at_least)
{
    const dx_writer_t *w = con_dx(&kit_con);
    CHECK_EQ(w->state, DX_STATE_ERROR);
    CHECK_STR(w->err_op, "write");
    CHECK_EQ(w->err, -ENOSPC);
    CHECK(w->lost >= lost_at_least);
    CHECK(has_alert(&kit_con, ALERT_DX_WRITE_ERROR));
    CHECK(!has_alert(&kit_con, ALERT_UNABLE_TO_OPEN_DX));
}

static void test_dx_failures(void)
{
    /* a record event that needs a write the disk refuses */
    kit_boot(&kit_lines_port, 0);
    dx_on("a.csv");
    fill_dx_buffer();
    uint64_t buffered = con_dx(&kit_con)->buf_records;
    kit_write_room = 0;
    evt_t e = ev(EVT_DX, DX_EV_FAULT);
    snprintf(e.name, sizeof e.name, "ROLL");
    snprintf(e.text, sizeof e.text, "held at 5");
    con_event(&kit_con, &e, kit_now_ns);
    expect_write_error(buffered + 1);
    con_close(&kit_con);

    /* the ALERT record of an alert */
    kit_boot(&kit_lines_port, 0);
    dx_on("b.csv");
    fill_dx_buffer();
    kit_write_room = 0;
    e = ev(EVT_ALERT, ALERT_NAK_RECEIVED);
    con_event(&kit_con, &e, kit_now_ns);
    expect_write_error(1);
    CHECK(has_alert(&kit_con, ALERT_NAK_RECEIVED));     /* the alert itself stays */
    con_close(&kit_con);

    /* the ALERT_REMOVED record of ESC */
    kit_boot(&kit_lines_port, 0);
    e = ev(EVT_ALERT, ALERT_NAK_RECEIVED);
    con_event(&kit_con, &e, kit_now_ns);
    dx_on("c.csv");
    fill_dx_buffer();
    kit_write_room = 0;
    con_key(&kit_con, CON_KEY_ESC, kit_now_ns);
    expect_write_error(1);
    con_close(&kit_con);

    /* the record of events the queue lost (real time, queue full) */
    kit_boot(&kit_lines_port, 0);
    kit_run(1);
    dx_on("d.csv");
    uint32_t lost0 = evt_dropped();
    for (int i = 0; i < 300; i++) {
        (void)evt_simple(EVT_CONSOLE, 77, NULL);          /* ignored by the console */
    }
    CHECK(evt_dropped() > lost0);
    while (con_drain(&kit_con, kit_now_ns) > 0) {
    }
    fill_dx_buffer();
    kit_write_room = 0;
    con_step(&kit_con, kit_now_ns);
    expect_write_error(1);
    con_close(&kit_con);

    /* DX OFF: the final write fails */
    kit_boot(&kit_lines_port, 0);
    dx_on("e.csv");
    e = ev(EVT_DX, DX_EV_PARAM);
    con_event(&kit_con, &e, kit_now_ns);
    kit_write_room = 0;
    kit_reset_term();
    e = ev(EVT_DX_CTRL, EVT_DX_OFF);
    con_event(&kit_con, &e, kit_now_ns);
    expect_write_error(1);
    CHECK_EQ(count_lines("DX OFF"), 0);
    CHECK_EQ(kit_closes, 1);            /* closed by the failure, once */
    con_close(&kit_con);
}

/* con_raise: the frames' queued events first, then the alert, stamped
 * after them (the DX file's time tags never go backwards) */
static void test_raise_order(void)
{
    kit_boot(&kit_lines_port, 0);
    kit_run(1);
    dx_on("order.csv");
    simtime_set_now(40, 102);                 /* a frame posts a record at 102 ms */
    CHECK(evt_dx(DX_EV_FAULT, "ROLL", "held at 5"));
    simtime_set_now(43, 110);                 /* the background raises at 110 ms */
    con_raise(&kit_con, ALERT_DX_WRITE_ERROR, "pcap: Input/output error", kit_now_ns);
    CHECK_EQ(dx_flush(&kit_con.dx), 0);
    const char *fault = strstr(kit_file, ",FAULT,ROLL,");
    const char *alert = strstr(kit_file, ",ALERT,DX Disk File Write Error,pcap");
    CHECK(fault != NULL && alert != NULL && fault < alert);
    CHECK(strstr(kit_file, "00:00:00.110,0.110,ALERT,DX Disk File Write Error") != NULL);
    con_close(&kit_con);
}

int main(void)
{
    test_back_ends();
    test_keys();
    test_bounded_read();
    test_queue_full();
    test_stopped_lines();
    test_stopped_screen();
    test_status_lines();
    test_events();
    test_alert_not_listed();
    test_dx_failures();
    test_raise_order();
    return tcheck_done();
}
