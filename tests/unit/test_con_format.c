/* test_con_format.c - the screen model's grid and formatters
 * (con_screen.h), the cases test_con_screen leaves out: rows out of range
 * and NULL text, non-printing characters, text cut at 80 columns, a
 * terminal too small in either direction and back, a turn to port or
 * starboard, a speed change up or down and overdue, one or more fields
 * held, staged SETs or FAULTs alone, the selection names, the DX area
 * without a writer or with an unnamed failed operation, the alert detail
 * and reply forms, the status line's DX state without a writer, the link
 * counters line (and cut short). */
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "con_screen.h"
#include "dx.h"
#include "evt.h"
#include "ins.h"
#include "linkstat.h"
#include "tcheck.h"

static void test_grid(void)
{
    con_screen_t s;
    con_screen_init(&s);
    CHECK_EQ(s.dirty, (1u << CON_ROWS) - 1u);
    s.dirty = 0;
    con_screen_put(&s, -1, "x");
    con_screen_put(&s, CON_ROWS, "x");
    CHECK_EQ(s.dirty, 0u);
    con_screen_put(&s, 3, "a\tb\001c\177d\x80");   /* control and non-ASCII: blanks */
    CHECK(strncmp(s.row[3], "a b c d  ", 9) == 0);
    CHECK_EQ(s.dirty, 1u << 3);
    char longer[200];
    memset(longer, 'L', sizeof longer - 1);
    longer[sizeof longer - 1] = '\0';
    con_screen_put(&s, 4, longer);
    CHECK_EQ(strlen(s.row[4]), (size_t)CON_COLS);
    CHECK_EQ(s.row[4][CON_COLS - 1], 'L');
    s.dirty = 0;
    con_screen_put(&s, 4, NULL);                     /* NULL: an empty row */
    CHECK_EQ(s.row[4][0], ' ');
    CHECK_EQ(s.dirty, 1u << 4);
    s.dirty = 0;
    con_screen_put(&s, 4, "");                       /* the same: not dirty again */
    CHECK_EQ(s.dirty, 0u);

    con_screen_size(&s, 24, 79);                     /* too narrow */
    CHECK(s.small);
    CHECK_STR(s.small_msg, "Terminal too small: the console needs 80 x 24, this one is 79 x 24. "
                           "Enlarge it.");
    CHECK_EQ(s.dirty, (1u << CON_ROWS) - 1u);
    con_screen_size(&s, 23, 200);                    /* too low */
    CHECK(s.small);
    CHECK(strstr(s.small_msg, "200 x 23") != NULL);
    s.dirty = 0;
    con_screen_size(&s, 50, 132);                    /* big enough again */
    CHECK(!s.small);
    CHECK_EQ(s.dirty, (1u << CON_ROWS) - 1u);
    s.dirty = 0;
    con_screen_size(&s, 24, 80);                     /* still big: nothing to redraw */
    CHECK_EQ(s.dirty, 0u);
}

static bool row_has(const char *row, const char *piece)
{
    if (strstr(row, piece) != NULL) {
        return true;
    }
    fprintf(stderr, "not in \"%s\": \"%s\"\n", row, piece);
    return false;
}

static void test_status(void)
{
    ins_snapshot_t s;
    memset(&s, 0, sizeof s);
    char rows[CON_STATUS_ROWS][CON_COLS + 1];
    s.t_s = 100.0;
    s.motion.turning = true;
    s.motion.turn_dir = -1;
    s.motion.turn_rate_dps = 1.5;
    s.motion.turn_to_deg = 270;
    s.motion.speed_changing = true;
    s.motion.spd_from_kt = 20;
    s.motion.spd_to_kt = 10;
    s.motion.spd_t0_s = 90;
    s.motion.spd_dur_s = 5;                  /* ended 5 s ago: 0.0 s to go */
    s.fault_active = 1u << 3;
    s.staged_params = 2;
    con_fmt_status(rows, &s);
    CHECK(row_has(rows[3], "TURN    TO PORT AT 1.500 deg/s UNTIL COURSE 270.000"));
    CHECK(row_has(rows[4], "SPEED CHANGE  DECREASE TO 10.000 kt, 0.0 s to go"));
    CHECK(row_has(rows[10], "FAULTS 1 field held  STAGED 2 SET 0 FAULT"));
    CHECK(row_has(rows[11], "staged changes wait for ENTER"));

    s.motion.turn_dir = 1;
    s.motion.spd_to_kt = 30;
    s.motion.spd_dur_s = 20;                 /* 10 s to go */
    s.fault_active = 0x7u;
    s.staged_params = 0;
    s.staged_faults = 1;
    con_fmt_status(rows, &s);
    CHECK(row_has(rows[3], "TO STARBOARD AT"));
    CHECK(row_has(rows[4], "SPEED CHANGE  INCREASE TO 30.000 kt, 10.0 s to go"));
    CHECK(row_has(rows[10], "FAULTS 3 fields held  STAGED 0 SET 1 FAULT"));
    CHECK(row_has(rows[11], "staged changes wait for ENTER"));

    s.staged_faults = 0;
    s.fault_active = 0;
    con_fmt_status(rows, &s);
    CHECK(row_has(rows[10], "FAULTS none  STAGED none"));
    /* nothing staged: row 11 is the navigation state's (nav.h) */
    CHECK(row_has(rows[11], "NAV "));

    /* parameters: the database's value, the live ones from the motion, and
     * nothing for an id beyond the table */
    s.db.v[PARAM_ROLL_AMP] = 12.5;
    s.sea_state = 6;
    CHECK(con_param_value(&s, PARAM_ROLL_AMP) == 12.5);
    CHECK(con_param_value(&s, PARAM_SEA_STATE) == 6.0);
    CHECK(con_param_value(&s, (param_id_t)PARAM_COUNT) == 0.0);
    CHECK(con_param_value(&s, (param_id_t)1000) == 0.0);
}

static void test_dx_link(void)
{
    char label[CON_COLS + 1];
    con_fmt_dx_label(label, sizeof label, NULL);
    CHECK(strncmp(label, "-- DX / INTERFACE: ? ---", 24) == 0);
    CHECK_EQ(strlen(label), (size_t)CON_COLS);
    char desc[120];
    memset(desc, 'd', sizeof desc - 1);
    desc[sizeof desc - 1] = '\0';
    con_fmt_dx_label(label, sizeof label, desc);     /* longer than the row: cut */
    CHECK_EQ(strlen(label), (size_t)CON_COLS);
    CHECK_EQ(label[CON_COLS - 1], 'd');

    ins_snapshot_t s;
    memset(&s, 0, sizeof s);
    char r[4][CON_COLS + 1];
    /* no writer (a platform without DX): the frame's DX state */
    s.dx = CMD_DX_ON;
    con_fmt_dx_link(r, &s, true, NULL, "loop");
    CHECK(strncmp(r[0], "DX ON ", 6) == 0);
    con_fmt_dx_link(r, &s, false, NULL, "loop");
    CHECK(strncmp(r[0], "DX OFF ", 7) == 0);
    CHECK(strncmp(r[1], "LINK ? ", 7) == 0);
    s.dx = CMD_DX_OFF;
    con_fmt_dx_link(r, &s, true, NULL, "loop");
    CHECK(strncmp(r[0], "DX OFF ", 7) == 0);

    /* the selections by name */
    static const struct {
        uint16_t id;
        const char *name;
    } k_sel[] = {{0, "OUTPUT none (0x0000)"}, {MSG_SEL_ATTITUDE, "OUTPUT ATT (0x"},
                 {MSG_SEL_NAV, "OUTPUT NAV (0x"},
                 {MSG_SEL_ATTITUDE | MSG_SEL_NAV, "OUTPUT ATT+NAV (0x"}};
    for (size_t i = 0; i < sizeof k_sel / sizeof k_sel[0]; i++) {
        s.data_id = k_sel[i].id;
        con_fmt_dx_link(r, &s, true, NULL, "loop");
        CHECK(row_has(r[1], k_sel[i].name));
    }

    /* a failure whose operation is not named */
    static dx_writer_t w;
    dx_init(&w, NULL, NULL);
    w.state = DX_STATE_ERROR;
    w.err = -EIO;
    snprintf(w.name, sizeof w.name, "f.csv");
    con_fmt_dx_link(r, &s, true, &w, "loop");
    CHECK(row_has(r[0], "DX ERROR  file f.csv: ? failed: "));
}

static evt_t ev(const char *name, const char *text, bool has_value, double v)
{
    evt_t e;
    memset(&e, 0, sizeof e);
    snprintf(e.name, sizeof e.name, "%s", name);
    snprintf(e.text, sizeof e.text, "%s", text);
    e.has_value = has_value;
    e.value = v;
    return e;
}

static void test_lines(void)
{
    char out[200];
    evt_t e = ev("", "", true, 2.5);
    con_fmt_alert_detail(out, sizeof out, &e);
    CHECK_STR(out, "2.5");
    e = ev("", "why", false, 0);
    con_fmt_alert_detail(out, sizeof out, &e);
    CHECK_STR(out, "why");
    e = ev("ROLL", "why", true, -1);
    con_fmt_alert_detail(out, sizeof out, &e);
    CHECK_STR(out, "ROLL = -1 (why)");
    e = ev("", "", false, 0);
    con_fmt_alert_detail(out, sizeof out, &e);
    CHECK_STR(out, "");
    /* a detail cut at the buffer: nothing written beyond it */
    char tiny[8];
    memset(tiny, 'x', sizeof tiny);
    e = ev("ABCDEFGHIJ", "why", true, 1);
    con_fmt_alert_detail(tiny, 5, &e);
    CHECK_STR(tiny, "ABCD");
    CHECK_EQ(tiny[5], 'x');

    e = ev("SPEED", "", false, 0);
    con_fmt_reply(out, sizeof out, &e);
    CHECK_STR(out, "SPEED");
    e = ev("SPEED", "kt", false, 0);
    con_fmt_reply(out, sizeof out, &e);
    CHECK_STR(out, "SPEED kt");
    e = ev("SPEED", "kt", true, 12);
    con_fmt_reply(out, sizeof out, &e);
    CHECK_STR(out, "SPEED = 12 kt");

    int col = -1;
    con_fmt_input(out, sizeof out, "ABC", 1, NULL);     /* no cursor wanted */
    CHECK_STR(out, "> ABC");
    con_fmt_input(out, sizeof out, "ABC", 1, &col);
    CHECK_EQ(col, 3);

    ins_snapshot_t s;
    memset(&s, 0, sizeof s);
    s.dx = CMD_DX_ON;
    con_fmt_status_line(out, sizeof out, &s, NULL);
    CHECK(strstr(out, " dx ON status 0x0000") != NULL);
    s.dx = CMD_DX_ERROR;
    con_fmt_status_line(out, sizeof out, &s, NULL);
    CHECK(strstr(out, " dx OFF status 0x0000") != NULL);
    /* the navigation mode last: ALIGNING for the zeroed database, then the
     * word of each mode, "?" for a value that is none */
    CHECK(strstr(out, " status 0x0000 nav ALIGNING") != NULL);
    s.db.v[PARAM_NAV_MODE] = PARAM_NAV_UNAIDED;
    con_fmt_status_line(out, sizeof out, &s, NULL);
    CHECK(strstr(out, " status 0x0000 nav UNAIDED") != NULL);
    s.db.v[PARAM_NAV_MODE] = 9.0;
    con_fmt_status_line(out, sizeof out, &s, NULL);
    CHECK(strstr(out, " nav ?") != NULL);

    /* the link counters on one line, in linkstat's order */
    proto_counters_t p;
    pio_counters_t io;
    memset(&p, 0, sizeof p);
    memset(&io, 0, sizeof io);
    p.naks_received = 7;
    io.rx_words = 1234;
    char big[2048];
    con_fmt_link_counters(big, sizeof big, &p, &io);
    linkstat_t st[LINKSTAT_COUNT];
    linkstat_list(&p, &io, st);
    char want[2048];
    size_t k = (size_t)snprintf(want, sizeof want, "link counters:");
    for (int i = 0; i < LINKSTAT_COUNT; i++) {
        k += (size_t)snprintf(want + k, sizeof want - k, "%s %s %lu", i > 0 ? "," : "",
                              st[i].name, (unsigned long)st[i].value);
    }
    CHECK_STR(big, want);
    CHECK(strstr(big, " 1234") != NULL && strstr(big, " 7") != NULL);
    memset(big, 'x', sizeof big);
    con_fmt_link_counters(big, 40, &p, &io);            /* cut: stops at the end */
    CHECK_EQ(strlen(big), 39u);
    CHECK_EQ(big[40], 'x');
    CHECK(strncmp(big, want, 39) == 0);
}

int main(void)
{
    test_grid();
    test_status();
    test_dx_link();
    test_lines();
    return tcheck_done();
}
