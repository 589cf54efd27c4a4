/* test_con_screen - the screen model (operator.md 1) without a terminal:
 * the four areas on 80 x 24 and what each shows, formatted from a snapshot;
 * SHOW ALL / RESUME; the once-per-second refresh; a smaller terminal; and
 * the console driven by keys: a SET / ENTER round trip; whole alert
 * details in the alert area. */
#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>

#include "cmd.h"
#include "con_edit.h"
#include "con_screen.h"
#include "con_testkit.h"
#include "linkstat.h"
#include "msg.h"
#include "simtime.h"

#define DEG2RAD (3.14159265358979323846 / 180.0)

static bool has(const char *row, const char *piece)
{
    if (strstr(row, piece) != NULL) {
        tcheck_pass();
        return true;
    }
    tcheck_fail(__FILE__, __LINE__, "\"%s\" not in \"%s\"", piece, row);
    return false;
}

static void snap_fill(ins_snapshot_t *s)
{
    memset(s, 0, sizeof *s);
    s->t_s = 123.456;
    s->gmt_ms = 12u * 3600000u + 34u * 60000u + 56789u;
    s->tgr_ms = 12u * 3600000u;
    s->sea_state = 5;
    motion_state_t *m = &s->motion;
    m->lat_rad = 36.5 * DEG2RAD;
    m->lon_rad = -76.25 * DEG2RAD;
    m->heading_deg = 45.125;
    m->course_deg = 44.5;
    m->speed_kt = 12.25;
    m->turning = true;
    m->turn_dir = MOTION_STARBOARD;
    m->turn_rate_dps = 1.5;
    m->turn_to_deg = 90;
    m->speed_changing = true;
    m->spd_from_kt = 10;
    m->spd_to_kt = 20;
    m->spd_t0_s = 100;
    m->spd_dur_s = 60;
    m->roll_deg = -12.345;
    m->pitch_deg = 1.5;
    m->yaw_deg = 0.625;
    m->roll_rate_dps = 2.5;
    m->pitch_rate_dps = -0.125;
    m->heading_rate_dps = 1.625;
    m->vel_n_fps = 14.5;
    m->vel_e_fps = -3.25;
    m->vel_z_fps = 0.75;
    m->vi_n_ft = 1234.5;
    m->vi_e_ft = -567.25;
    m->surge_ft = 1.5;
    m->sway_ft = -2.5;
    m->heave_ft = 0.5;
    s->status = 0x0539;
    s->bit_word = 0x8000;
    s->fault_active = (1u << MSG_F_ROLL) | (1u << MSG_F_PITCH);
    s->staged_params = 2;
    s->staged_faults = 1;
    s->link = PROTO_ENABLED;
    s->data_id = 3;
    s->proto.msgs_sent[MSG_TYPE_ATTITUDE] = 1001;
    s->proto.msgs_sent[MSG_TYPE_NAV] = 62;
    s->proto.msgs_sent[MSG_TYPE_TIME_STATUS] = 3;
    s->proto.msgs_sent[MSG_TYPE_TEST] = 1;
    s->proto.msgs_received[MSG_TYPE_TEST] = 1;
    s->proto.msgs_received[MSG_TYPE_SELECT] = 2;
    s->proto.retransmissions = 7;
    s->proto.drops = 1;
    s->proto.protocol_errors = 4;
    s->proto.timeouts = 5;
    s->pio.link_errors = 9;
    param_defaults(&s->db, 5);
}

static void test_status_area(void)
{
    ins_snapshot_t s;
    snap_fill(&s);
    char r[CON_STATUS_ROWS][CON_COLS + 1];
    con_fmt_status(r, &s);
    for (int i = 0; i < CON_STATUS_ROWS; i++) {
        CHECK_EQ(strlen(r[i]), CON_COLS);
    }
    has(r[0], "GMT 12:34:56.789");
    has(r[0], "TGR 12:00:00.000");
    has(r[0], "123.456 s");
    has(r[0], "SEA STATE 5");
    has(r[1], "N 36 30.0000'");
    has(r[1], "W 076 15.0000'");
    has(r[2], "HEADING   45.125 deg");
    has(r[2], "COURSE   44.500 deg");
    has(r[2], "SPEED  12.250 kt");
    has(r[3], "TO STARBOARD AT 1.500 deg/s UNTIL COURSE 90.000");
    has(r[4], "INCREASE TO 20.000 kt, 36.5 s to go");
    has(r[5], "ROLL    -12.345 deg");
    has(r[5], "ROLL RATE      +2.5000 deg/s");
    has(r[5], "V_N   +14.500 ft/s");
    has(r[6], "PITCH    +1.500 deg");
    has(r[6], "PITCH RATE     -0.1250 deg/s");
    has(r[6], "V_E    -3.250 ft/s");
    has(r[7], "YAW      +0.625 deg");
    has(r[7], "HEADING RATE   +1.6250 deg/s");
    has(r[7], "V_Z    +0.750 ft/s");
    has(r[8], "N     +1234.500 ft");
    has(r[8], "E      -567.250 ft");
    has(r[9], "SURGE   +1.500 ft");
    has(r[9], "SWAY   -2.500 ft");
    has(r[9], "HEAVE   +0.500 ft");
    has(r[10], "STATUS 0x0539");
    has(r[10], "BIT_WORD 0x8000");
    has(r[10], "FAULTS 2 fields held");
    has(r[10], "STAGED 2 SET 1 FAULT");
    has(r[11], "wait for ENTER");
    /* no turn, no speed change */
    s.motion.turning = false;
    s.motion.speed_changing = false;
    s.staged_params = s.staged_faults = 0;
    s.fault_active = 0;
    con_fmt_status(r, &s);
    has(r[3], "TURN    none");
    has(r[4], "SPEED CHANGE  none");
    has(r[10], "FAULTS none  STAGED none");
}

static void test_latlon(void)
{
    char b[32];
    con_fmt_latlon(b, sizeof b, 0.0, true);
    CHECK_STR(b, "N 00 00.0000'");
    con_fmt_latlon(b, sizeof b, -89.99, true);
    CHECK_STR(b, "S 89 59.4000'");
    con_fmt_latlon(b, sizeof b, 10.9999999999, true);     /* rounds up: carries */
    CHECK_STR(b, "N 11 00.0000'");
    con_fmt_latlon(b, sizeof b, -180.0, false);
    CHECK_STR(b, "W 180 00.0000'");
    con_fmt_latlon(b, sizeof b, 123.5125, false);
    CHECK_STR(b, "E 123 30.7500'");
}

static void test_show_all(void)
{
    ins_snapshot_t s;
    snap_fill(&s);
    char r[CON_STATUS_ROWS][CON_COLS + 1];
    con_fmt_show_all(r, &s);
    s.db.v[PARAM_NAV_MODE] = PARAM_NAV_UNAIDED;
    s.db.v[PARAM_NAV_POS_SIGMA] = 1852.0;
    s.db.v[PARAM_NAV_VEL_SIGMA] = 0.5;
    s.db.v[PARAM_NAV_HDG_SIGMA] = 0.25;
    s.db.v[PARAM_NAV_ROLL_SIGMA] = 0.1;
    s.db.v[PARAM_NAV_PITCH_SIGMA] = 0.125;
    s.db.v[PARAM_NAV_HEAVE_SIGMA] = 0.3;
    con_fmt_show_all(r, &s);
    has(r[0], "ALL PARAMETERS");
    for (int i = 0; i < PARAM_NAV_MODE; i++) {
        const char *name = param_info((param_id_t)i)->name;
        bool found = false;
        for (int k = 1; k < CON_STATUS_ROWS; k++) {
            found = found || strstr(r[k], name) != NULL;
        }
        if (!found) {
            tcheck_fail(__FILE__, __LINE__, "%s not on the SHOW ALL page", name);
        } else {
            tcheck_pass();
        }
    }
    /* live values: course, position, speed, sea state */
    CHECK_NEAR(con_param_value(&s, PARAM_SHIP_COURSE), 44.5, 0.0);
    CHECK_NEAR(con_param_value(&s, PARAM_LATITUDE), 36.5, 1e-12);
    CHECK_NEAR(con_param_value(&s, PARAM_SPEED), 12.25, 0.0);
    CHECK_NEAR(con_param_value(&s, PARAM_SEA_STATE), 5.0, 0.0);
    CHECK_NEAR(con_param_value(&s, PARAM_ROLL_AMP), 13.4, 0.0);
    has(r[1 + PARAM_ROLL_AMP % 10], "ROLL_AMP");
    has(r[1 + PARAM_ROLL_AMP % 10], "13.4 DEG");
    /* three columns of 26: a unit of five characters ("RAD/S") ends before
     * the next column starts (issue 9 item 8) */
    for (int i = 0; i < PARAM_NAV_MODE; i++) {
        const param_info_t *pi = param_info((param_id_t)i);
        const char *row = r[1 + i % 10];
        int col = (i / 10) * 26;
        CHECK(strncmp(row + col, pi->name, strlen(pi->name)) == 0);
        const char *u = strstr(row + col, pi->unit);
        if (pi->unit[0] != '\0') {
            CHECK(u != NULL && u + strlen(pi->unit) <= row + col + 26);
        }
        if (col > 0) {
            CHECK_EQ(row[col - 1], ' ');
        }
    }
    /* the navigation state (NAV_*) on row 11, its own row: the mode's word
     * and every accuracy with its unit */
    has(r[11], "NAV UNAIDED  SIGMA POS 1852 m VEL 0.5 m/s HDG 0.25 R 0.1 P 0.125 deg HV 0.3 m");
    /* the widest values of the ranges still fit in 80 columns */
    s.db.v[PARAM_NAV_MODE] = PARAM_NAV_ALIGNING;
    s.db.v[PARAM_NAV_POS_SIGMA] = 10000.0;
    s.db.v[PARAM_NAV_VEL_SIGMA] = 100.0;
    s.db.v[PARAM_NAV_HDG_SIGMA] = 9.999;
    s.db.v[PARAM_NAV_ROLL_SIGMA] = 9.999;
    s.db.v[PARAM_NAV_PITCH_SIGMA] = 9.999;
    s.db.v[PARAM_NAV_HEAVE_SIGMA] = 10.0;
    char line[CON_COLS + 1];
    con_fmt_nav(line, sizeof line, &s.db);
    CHECK_STR(line, "NAV ALIGNING SIGMA POS 1e+04 m VEL 100 m/s HDG 9.999 R 9.999 P 9.999 deg HV 10 m");
    /* a mode that is none: "?", and nothing claimed */
    s.db.v[PARAM_NAV_MODE] = 7.0;
    con_fmt_nav(line, sizeof line, &s.db);
    CHECK(strncmp(line, "NAV ALIGNING ", 13) == 0);
}

static void test_show_link(void)
{
    ins_snapshot_t s;
    snap_fill(&s);
    s.proto.stray_data = 21;
    s.proto.excess_words = 22;
    s.proto.ignored = 23;
    s.proto.aborted = 24;
    s.proto.replaced = 25;
    s.proto.attn4_received = 26;
    char r[CON_STATUS_ROWS][CON_COLS + 1];
    con_fmt_show_link(r, &s);
    has(r[0], "LINK ENABLED, OUTPUT 0x0003");
    const char *want[] = {"STRAY DATA", "WORDS BEYOND 32", "IGNORED DISABLED", "ABORTED",
                          "REPLACED", "ATTN4 RX"};
    const unsigned val[] = {21, 22, 23, 24, 25, 26};
    for (size_t k = 0; k < sizeof want / sizeof want[0]; k++) {
        bool found = false;
        for (int i = 1; i < CON_STATUS_ROWS && !found; i++) {
            const char *p = strstr(r[i], want[k]);
            found = p != NULL && strtoul(p + LINKSTAT_NAME_MAX, NULL, 10) == val[k];
        }
        if (!found) {
            tcheck_fail(__FILE__, __LINE__, "%s %u not on the SHOW LINK page", want[k], val[k]);
        } else {
            tcheck_pass();
        }
    }
}

static void test_dx_link_area(void)
{
    ins_snapshot_t s;
    snap_fill(&s);
    dx_writer_t w;
    dx_init(&w, NULL, NULL);
    char r[4][CON_COLS + 1];
    con_fmt_dx_link(r, &s, true, &w, "pty /dev/pts/3");
    has(r[0], "DX OFF");
    has(r[1], "LINK ENABLED");
    has(r[1], "OUTPUT ATT+NAV (0x0003)");
    has(r[1], "ATTN RX 1:0 2:0 4:0  TX 1:0");
    has(r[2], "SENT att 1001 nav 62 t&s 3 test 1");
    has(r[2], "RECEIVED test 1 select 2");
    has(r[3], "RETX 7 DROP 1 TMO 5 ABRT 0 REPL 0");
    has(r[3], "ERR link 9 proto 4 stray 0 >32 0 ign 0");
    /* every anomaly of interface.md 1.1 is on this line (issue 9 item 4) */
    s.proto.aborted = 11;
    s.proto.replaced = 12;
    s.proto.stray_data = 13;
    s.proto.excess_words = 14;
    s.proto.ignored = 15;
    s.proto.attn1_received = 16;
    s.proto.attn2_received = 17;
    s.proto.attn4_received = 18;
    con_fmt_dx_link(r, &s, true, &w, "pty /dev/pts/3");
    has(r[1], "ATTN RX 1:16 2:17 4:18");
    has(r[3], "ABRT 11 REPL 12");
    has(r[3], "stray 13 >32 14 ign 15");
    /* the channel is named on the area's label row */
    char label[CON_COLS + 1];
    con_fmt_dx_label(label, sizeof label, "pty /dev/pts/3 <- /tmp/ins.pty");
    has(label, "-- DX / INTERFACE: pty /dev/pts/3 <- /tmp/ins.pty --");
    CHECK_EQ(strlen(label), (size_t)CON_COLS);
    w.state = DX_STATE_ON;
    strcpy(w.name, "run1.csv");
    w.records = 40;
    w.buf_records = 2;
    con_fmt_dx_link(r, &s, true, &w, "");
    has(r[0], "DX ON     file run1.csv   42 records");
    w.state = DX_STATE_ERROR;
    w.err = -ENOSPC;
    w.err_op = "write";
    con_fmt_dx_link(r, &s, true, &w, "");
    has(r[0], "DX ERROR  file run1.csv: write failed: No space left on device");
}

static void test_input_row(void)
{
    char row[CON_COLS + 8];
    int col;
    con_fmt_input(row, sizeof row, "SET X", 5, &col);
    CHECK_STR(row, "> SET X");
    CHECK_EQ(col, 7);
    char longl[130];
    for (int i = 0; i < 120; i++) {
        longl[i] = (char)('A' + i % 26);
    }
    longl[120] = '\0';
    con_fmt_input(row, sizeof row, longl, 120, &col);
    CHECK(col < CON_COLS);
    CHECK_EQ(row[col - 1], longl[119]);         /* the end of the line shows */
    con_fmt_input(row, sizeof row, longl, 3, &col);
    CHECK_EQ(col, 5);
    CHECK(strncmp(row + 2, longl, 10) == 0);
}

/* The console on a (fake) screen, driven by keys. */
static void test_console_screen(void)
{
    kit_boot(&kit_screen_port, 12u * 3600000u);
    kit_run(6);                         /* the snapshot row serves in frame 4 */
    /* the four areas */
    has(kit_drawn.row[0], "GMT 12:00:00");
    has(kit_drawn.row[CON_INPUT_LABEL_ROW], "-- INPUT");
    has(kit_drawn.row[CON_ALERT_LABEL_ROW], "-- ALERT");
    has(kit_drawn.row[CON_ALERT_ROW], "Parameter Initialization Complete");
    has(kit_drawn.row[CON_DX_LABEL_ROW], "-- DX / INTERFACE: ");
    has(kit_drawn.row[CON_DX_ROW], "DX OFF");
    has(kit_drawn.row[CON_LINK_ROW], "LINK DOWN");
    CHECK_EQ(kit_drawn.cur_row, CON_INPUT_ROW);
    /* the status area is refreshed once per second, not every frame */
    char row0[CON_COLS + 1];
    memcpy(row0, kit_drawn.row[0], sizeof row0);
    kit_run(150);                       /* 0.38 s */
    CHECK(memcmp(row0, kit_drawn.row[0], CON_COLS) == 0);
    kit_run(300);                       /* past 1 s */
    CHECK(memcmp(row0, kit_drawn.row[0], CON_COLS) != 0);
    /* typing, with an error corrected */
    kit_type("SET ROLL_AMX");
    kit_key(CON_KEY_BACKSPACE);
    kit_type("P = 10");
    kit_run(1);
    has(kit_drawn.row[CON_INPUT_ROW], "> SET ROLL_AMP = 10");
    CHECK_EQ(kit_drawn.cur_col, (int)strlen("> SET ROLL_AMP = 10"));
    kit_key(CON_KEY_ENTER);
    kit_run(2);
    has(kit_drawn.row[CON_REPLY_ROW], "ROLL_AMP = 10 staged (ENTER applies)");
    CHECK(strncmp(kit_drawn.row[CON_INPUT_ROW], ">          ", 10) == 0);
    kit_type("enter");
    kit_key(CON_KEY_ENTER);
    kit_run(2);
    CHECK_NEAR(ins_state()->db.v[PARAM_ROLL_AMP], 10.0, 0.0);
    has(kit_drawn.row[CON_ALERT_ROW], "1 PENDING");
    kit_key(CON_KEY_ESC);
    kit_run(1);
    has(kit_drawn.row[CON_ALERT_ROW], "Parameter Changes Completed");
    has(kit_drawn.row[CON_ALERT_DETAIL_ROW], "1 parameter");
    /* SHOW: the answer in the input display area */
    kit_type("show roll_amp");
    kit_key(CON_KEY_ENTER);
    kit_run(2);
    has(kit_drawn.row[CON_REPLY_ROW], "ROLL_AMP = 10 DEG");
    /* SHOW ALL replaces the status area until RESUME */
    kit_type("SHOW ALL");
    kit_key(CON_KEY_ENTER);
    kit_run(3);
    has(kit_drawn.row[0], "ALL PARAMETERS");
    has(kit_drawn.row[1 + PARAM_ROLL_AMP % 10], "ROLL_AMP");
    kit_run(800);                       /* stays while time passes */
    has(kit_drawn.row[0], "ALL PARAMETERS");
    kit_type("RESUME");
    kit_key(CON_KEY_ENTER);
    kit_run(3);
    has(kit_drawn.row[0], "GMT ");
    /* SHOW LINK likewise */
    kit_type("SHOW LINK");
    kit_key(CON_KEY_ENTER);
    kit_run(3);
    has(kit_drawn.row[0], "LINK DOWN, OUTPUT 0x0000");
    has(kit_drawn.row[1 + 18 % 11], "ATTN1 RX");
    kit_type("RESUME");
    kit_key(CON_KEY_ENTER);
    kit_run(3);
    has(kit_drawn.row[0], "GMT ");
    /* a smaller terminal gets a message, the INS keeps running */
    kit_rows = 20;
    kit_cols = 70;
    kit_key(CON_KEY_RESIZE);
    uint64_t f = ins_exec()->frames;
    kit_run(5);
    CHECK(kit_drawn.small);
    has(kit_drawn.row[0], "Terminal too small");
    has(kit_drawn.row[0], "70 x 20");
    CHECK_EQ(ins_exec()->frames, f + 5);
    kit_rows = 30;
    kit_cols = 100;                      /* larger: the same layout */
    kit_key(CON_KEY_RESIZE);
    kit_run(450);
    CHECK(!kit_drawn.small);
    has(kit_drawn.row[CON_ALERT_LABEL_ROW], "-- ALERT");
    has(kit_drawn.row[0], "GMT ");
    /* QUIT asks the program to end */
    CHECK(!con_quit_requested(&kit_con));
    kit_type("quit");
    kit_key(CON_KEY_ENTER);
    kit_run(2);
    CHECK(con_quit_requested(&kit_con));
    CHECK(cmd_quit_requested());   /* the host stops the timer after this frame */
    con_close(&kit_con);
}

/* Headless: replies and alerts as lines, SHOW ALL as one line each. */
static void test_console_lines(void)
{
    kit_boot(&kit_lines_port, 0);
    kit_run(2);
    CHECK(kit_find_line("00:00:00.000 ALERT Parameter Initialization Complete", NULL) >= 0);
    kit_type("SHOW ALL\nSHOW NAV\nSHOW ERRORS\nSET FOO = 1\n\x1b");
    kit_run(3);
    /* SHOW ALL the specification's parameters, SHOW NAV the navigation
     * state's, SHOW ERRORS the error model's: every parameter printed */
    for (int i = 0; i < PARAM_COUNT; i++) {
        if (kit_find_line(param_info((param_id_t)i)->name, " = ") < 0) {
            tcheck_fail(__FILE__, __LINE__, "SHOW ALL printed no %s line",
                        param_info((param_id_t)i)->name);
        } else {
            tcheck_pass();
        }
    }
    CHECK(kit_find_line("ALERT Invalid Set Parameter Change Request: FOO", "unknown") >= 0);
    CHECK(kit_find_line("ESC: Parameter Initialization Complete removed", NULL) >= 0);
    CHECK(kit_find_line("> SHOW ALL", NULL) >= 0);
    con_close(&kit_con);
}

/* An alert's detail is never cut: the list keeps what an event carries and
 * the alert area's detail row shows it whole, also for the longest one the
 * names can give (longest parameter or field name, a 17-character value,
 * a reason of EVT_TEXT_LEN - 1). */
static void test_alert_detail_whole(void)
{
    evt_t e;
    memset(&e, 0, sizeof e);
    strcpy(e.name, "VEL_INT_NORTH");
    e.has_value = 1;
    e.value = 300000000.0;
    strcpy(e.text, "DIST32 holds [-268435456, 268435456)");
    const char *want = "VEL_INT_NORTH = 300000000 (DIST32 holds [-268435456, 268435456))";
    alert_list_t l;
    alert_list_init(&l, 50);
    alert_t a;
    memset(&a, 0, sizeof a);
    a.id = ALERT_INVALID_FAULT;
    con_fmt_alert_detail(a.detail, sizeof a.detail, &e);
    CHECK_STR(a.detail, want);                       /* 66 characters, once cut at 47 */
    CHECK_EQ(alert_list_add(&l, &a, NULL), ALERT_ADDED);
    char rows[2][CON_COLS + 1];
    con_fmt_alert(rows, &l);
    char row[CON_COLS + 1];
    snprintf(row, sizeof row, "  %-78s", want);
    CHECK_STR(rows[1], row);
    /* the longest: every name of the tables */
    size_t longest = 0;
    for (int i = 0; i < (int)PARAM_COUNT; i++) {
        size_t n = strlen(param_info((param_id_t)i)->name);
        longest = n > longest ? n : longest;
    }
    for (int i = 0; i < (int)MSG_F_COUNT; i++) {
        size_t n = strlen(msg_field((msg_field_id_t)i)->name);
        longest = n > longest ? n : longest;
    }
    memset(&e, 0, sizeof e);
    memset(e.name, 'N', longest);
    e.has_value = 1;
    e.value = -1.234567891e-100;                    /* 17 characters as %.10g */
    memset(e.text, 'T', EVT_TEXT_LEN - 1);
    memset(&a, 0, sizeof a);
    con_fmt_alert_detail(a.detail, sizeof a.detail, &e);
    size_t full = longest + 3 + 17 + 2 + (EVT_TEXT_LEN - 1) + 1;
    CHECK_EQ(strlen(a.detail), full);
    CHECK(full + 2 <= CON_COLS);                     /* the indented row holds it */
    alert_list_init(&l, 50);
    CHECK_EQ(alert_list_add(&l, &a, NULL), ALERT_ADDED);
    con_fmt_alert(rows, &l);
    CHECK(strncmp(rows[1] + 2, a.detail, full) == 0);
    /* a detail of a full name and reason, without the indent it would lose */
    memset(&a, 0, sizeof a);
    memset(a.detail, 'D', CON_COLS - 1);
    alert_list_init(&l, 50);
    CHECK_EQ(alert_list_add(&l, &a, NULL), ALERT_ADDED);
    con_fmt_alert(rows, &l);
    CHECK(strncmp(rows[1], a.detail, CON_COLS - 1) == 0);
    CHECK_EQ(ALERT_DETAIL_LEN, ALERT_DETAIL_FULL);   /* the host keeps all */
}

int main(void)
{
    test_alert_detail_whole();
    test_status_area();
    test_latlon();
    test_show_all();
    test_show_link();
    test_dx_link_area();
    test_input_row();
    test_console_screen();
    test_console_lines();
    return tcheck_done();
}
