/* test_cmd_edges.c - corners of the command language (cmd.h) that the
 * parse table of test_cmd_parse leaves out, each with its alert and the
 * reason the operator reads:
 *  - a FAULT value no double holds: out of the field's range, said as such;
 *  - a FAULT field name too long to be one;
 *  - TURN without AT, a speed change whose speed is not a number (letters,
 *    or digits and points that are no number);
 *  - DX ON while on;
 *  - a SET reason longer than the alert's text: cut, never overrun;
 *  - a range bound with a fraction trimmed of its zeros. */
#include <stdio.h>
#include <string.h>

#include "alert.h"
#include "cmd.h"
#include "evt.h"
#include "ins.h"
#include "tcheck.h"

static uint64_t s_frame = 1;

/* run a command; the first alert it raised (or -1) and its texts */
static int run(const char *line, evt_t *alert)
{
    evt_t e;
    while (evt_pop(&e)) {
    }
    alert_id_t rejected = ALERT_COUNT;
    int rc = cmd_execute(line, s_frame++, &rejected);
    int id = -1;
    while (evt_pop(&e)) {
        if (e.kind == EVT_ALERT && id < 0) {
            id = e.code;
            if (alert != NULL) {
                *alert = e;
            }
        }
    }
    /* the rejection is returned as well as raised */
    if (id >= 0) {
        CHECK(rc == CMD_E_REJECTED && (int)rejected == id);
    } else {
        CHECK_EQ(rc, 0);
    }
    return id;
}

static void expect(const char *line, int alert, const char *name, const char *text)
{
    evt_t a;
    memset(&a, 0, sizeof a);
    int id = run(line, &a);
    if (id != alert || (name != NULL && strcmp(a.name, name) != 0) ||
        (text != NULL && strcmp(a.text, text) != 0)) {
        tcheck_fail(__FILE__, __LINE__, "\"%s\": alert %d name \"%s\" text \"%s\"; want %d \"%s\" \"%s\"",
                    line, id, a.name, a.text, alert, name ? name : "*", text ? text : "*");
    } else {
        tcheck_pass();
    }
}

int main(void)
{
    ins_config_t cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.sea_state = 3;
    CHECK_EQ(ins_init(&cfg, 0, NULL), 0);

    expect("FAULT ROLL = 1e999", ALERT_INVALID_FAULT, "ROLL", "1E999 out of range [-180, 180)");   /* the line is upper-cased */
    expect("FAULT ROLL = 1e999", ALERT_INVALID_FAULT, NULL, NULL);
    CHECK_EQ(cmd_faults()->active, 0u);
    expect("FAULT ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789 = 1", ALERT_INVALID_FAULT, NULL,
           "unknown message field");
    expect("TURN TO PORT 1 UNTIL COURSE 90", ALERT_INVALID_TURN_COMMAND, NULL,
           "expected AT <rate>");
    expect("INCREASE SPEED TO X IN 1", ALERT_INVALID_SPEED_CHANGE, NULL, "speed not a number");
    expect("INCREASE SPEED TO 1.2.3 IN 1", ALERT_INVALID_SPEED_CHANGE, NULL, "speed not a number");
    expect("TURN TO PORT AT 1.2.3 UNTIL COURSE 90", ALERT_INVALID_TURN_COMMAND, NULL,
           "rate not a number");

    expect("DX ON a.csv", -1, NULL, NULL);
    CHECK_EQ(cmd_dx_state(), CMD_DX_ON);
    uint32_t session = cmd_dx_session();
    expect("DX ON b.csv", ALERT_INVALID_DX_REQUEST, NULL, "already on");
    CHECK_EQ(cmd_dx_session(), session);           /* no new session */
    expect("DX OFF", -1, NULL, NULL);

    /* a literal of 40 digits: the reason is cut at the alert's text */
    evt_t a;
    CHECK_EQ(run("SET ROLL_AMP = 1111111111111111111111111111111111111111e999", &a),
             ALERT_INVALID_SET);
    CHECK_EQ(strlen(a.text), EVT_TEXT_LEN - 1u);
    CHECK(strncmp(a.text, "111111111111111111111111111111111111111", EVT_TEXT_LEN - 1) == 0);

    /* 0.4: one fraction digit after trimming */
    CHECK_EQ(run("SET ROLL_FREQ = 1", &a), ALERT_INVALID_SET);
    CHECK(strstr(a.text, "out of range [0, 0.4]") != NULL);

    /* a staged value with two fraction digits: SHOW says it, zeros trimmed */
    expect("SET ROLL_AMP = 12.250", -1, NULL, NULL);
    CHECK_EQ(cmd_execute("SHOW ROLL_AMP", s_frame++, NULL), 0);
    evt_t r;
    int shown = 0;
    while (evt_pop(&r)) {
        if (r.kind == EVT_REPLY && strcmp(r.name, "ROLL_AMP") == 0) {
            shown++;
            CHECK_STR(r.text, "DEG (staged 12.25)");
        }
    }
    CHECK_EQ(shown, 1);
    return tcheck_done();
}
