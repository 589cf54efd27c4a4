/* test_cmd_parse - the command language over a table of valid and invalid
 * inputs (operator.md 2). Every input is tried four ways: as written, with
 * every blank removed, in lower case, and with blanks and tabs between every
 * character: the result must be the same. A rejected command must raise
 * exactly its alert (with a reason) and change nothing. Finally every alert
 * of Table 2 that a typed command can cause must have been seen. */
#include <ctype.h>
#include <stdio.h>
#include <string.h>

#include "alert.h"
#include "cmd.h"
#include "evt.h"
#include "ins.h"
#include "rtbit.h"
#include "tcheck.h"

typedef struct {
    const char *line;
    int alert;          /* OK = accepted, else the alert_id_t */
} case_t;

#define OK (-1)     /* accepted: no alert */

/* cmd_execute's outcome as the tables write it: OK, or the alert */
static int outcome(const char *line, uint64_t frame)
{
    alert_id_t a = ALERT_COUNT;
    int rc = cmd_execute(line, frame, &a);
    if (rc == 0) {
        return OK;
    }
    return rc == CMD_E_REJECTED && a < ALERT_COUNT ? (int)a : -1000 + rc;
}
static const case_t k_cases[] = {
    /* SET */
    {"SET ROLL_AMP = 10", OK},
    {"SET ROLL_AMP = +10.5", OK},
    {"SET ROLL_AMP = 28.6", OK},
    {"SET ROLL_AMP = 0", OK},
    {"SET LIST = -2", OK},
    {"SET LIST = -.5", OK},
    {"SET TRIM = 2.", OK},
    {"SET HEAVE_FREQ = 0.4", OK},
    {"SET SHIP_COURSE = 360", OK},
    {"SET LAC_A = -250", OK},
    {"SET YAW_PHASE = 359.999", OK},
    {"SET ROLL_AMP = 28.61", ALERT_INVALID_SET},
    {"SET ROLL_AMP = -0.1", ALERT_INVALID_SET},
    {"SET LAC_A = 250.5", ALERT_INVALID_SET},
    {"SET FOO = 1", ALERT_INVALID_SET},
    {"SET ROLL_AMP 10", ALERT_INVALID_SET},
    {"SET = 10", ALERT_INVALID_SET},
    {"SET", ALERT_INVALID_SET},
    {"SET ROLL_AMP = abc", ALERT_INVALID_SET},
    {"SET ROLL_AMP = 1e1", OK},                   /* 10: an exponent is a number */
    {"SET ROLL_AMP = 1e308", ALERT_INVALID_SET},  /* a number, out of range */
    {"SET ROLL_AMP = 1e-400", ALERT_INVALID_SET}, /* a number no double holds */
    {"SET ROLL_AMP = 1e", ALERT_INVALID_SET},
    {"SET ROLL_AMP = 1.2.3", ALERT_INVALID_SET},
    {"SET ROLL_AMP = ", ALERT_INVALID_SET},
    {"SET ROLL_AMP = 5 DEG", ALERT_INVALID_SET},
    {"SET ROLL_AMP = --5", ALERT_INVALID_SET},
    {"SET LATITUDE = 10", ALERT_INVALID_SET},
    {"SET SEA_STATE = 3", ALERT_INVALID_SET},
    {"SET SPEED = 10", ALERT_INVALID_SET},
    {"SET AVERYLONGPARAMETERNAMETHATISNOTTHERE = 1", ALERT_INVALID_SET},
    /* FAULT */
    {"FAULT ROLL = -179.5", OK},
    {"FAULT ROLL = -180", OK},
    {"FAULT HEADING = 0", OK},
    {"FAULT HEADING = 359.99", OK},
    {"FAULT ROLL_RATE = -32", OK},
    {"FAULT VEL_VERTICAL = 255.99", OK},
    {"FAULT LATITUDE = 89.5", OK},
    {"FAULT VEL_INT_NORTH = -268435456", OK},
    {"FAULT SPEED = 63.999", OK},
    {"FAULT TIME_TAG = 86399999", OK},
    {"FAULT GMT = 0", OK},
    {"FAULT STATUS = 65535", OK},
    {"FAULT DATA_ID = 3", OK},
    {"FAULT BIT_WORD = 1", OK},
    {"FAULT TGR = 1000", OK},
    {"FAULT ROLL = OFF", OK},
    {"FAULT ALL = OFF", OK},
    {"FAULT ROLL = 180", ALERT_INVALID_FAULT},
    {"FAULT HEADING = 360", ALERT_INVALID_FAULT},
    {"FAULT HEADING = -0.1", ALERT_INVALID_FAULT},
    {"FAULT ROLL_RATE = 32", ALERT_INVALID_FAULT},
    {"FAULT VEL_NORTH = 256", ALERT_INVALID_FAULT},
    {"FAULT SPEED = 64", ALERT_INVALID_FAULT},
    {"FAULT SPEED = -1", ALERT_INVALID_FAULT},
    {"FAULT TIME_TAG = 86400000", ALERT_INVALID_FAULT},
    {"FAULT TIME_TAG = 1.5", ALERT_INVALID_FAULT},
    {"FAULT STATUS = 65536", ALERT_INVALID_FAULT},
    {"FAULT STATUS = -1", ALERT_INVALID_FAULT},
    {"FAULT VEL_INT_EAST = 268435456", ALERT_INVALID_FAULT},
    {"FAULT NOPE = 1", ALERT_INVALID_FAULT},
    {"FAULT ALL = 5", ALERT_INVALID_FAULT},
    {"FAULT ROLL", ALERT_INVALID_FAULT},
    {"FAULT = 5", ALERT_INVALID_FAULT},
    {"FAULT ROLL = x", ALERT_INVALID_FAULT},
    {"FAULT ROLL = ON", ALERT_INVALID_FAULT},
    /* ENTER, CANCEL, SHOW, RESUME */
    {"ENTER", ALERT_INVALID_ENTER},
    {"CANCEL", OK},
    {"SHOW ROLL_AMP", OK},
    {"SHOW SHIP_COURSE", OK},
    {"SHOW LATITUDE", OK},
    {"SHOW LONGITUDE", OK},
    {"SHOW SPEED", OK},
    {"SHOW SEA_STATE", OK},
    {"SHOW ALL", OK},
    {"SHOW FOO", ALERT_INVALID_SHOW},
    {"SHOW", ALERT_INVALID_SHOW},
    {"SHOW ROLL", ALERT_INVALID_SHOW},
    {"RESUME", OK},
    /* TURN */
    {"TURN TO PORT AT 1 UNTIL COURSE 270", OK},
    {"TURN TO STARBOARD AT 2 UNTIL COURSE 360", OK},
    {"TURN TO STARBOARD AT 0.5 UNTIL COURSE 0", OK},
    {"TURN TO PORT AT +1.5 UNTIL COURSE 90.25", OK},
    {"TURN TO PORT AT 3 UNTIL COURSE 10", ALERT_INVALID_TURN_COMMAND},
    {"TURN TO PORT AT 0 UNTIL COURSE 10", ALERT_INVALID_TURN_COMMAND},
    {"TURN TO PORT AT -1 UNTIL COURSE 10", ALERT_INVALID_TURN_COMMAND},
    {"TURN TO LEFT AT 1 UNTIL COURSE 10", ALERT_INVALID_TURN_COMMAND},
    {"TURN PORT AT 1 UNTIL COURSE 10", ALERT_INVALID_TURN_COMMAND},
    {"TURN TO PORT AT x UNTIL COURSE 10", ALERT_INVALID_TURN_COMMAND},
    {"TURN TO PORT AT 1 COURSE 10", ALERT_INVALID_TURN_COMMAND},
    {"TURN TO PORT AT 1 UNTIL COURSE", ALERT_INVALID_TURN_COMMAND},
    {"TURN", ALERT_INVALID_TURN_COMMAND},
    {"TURN TO PORT AT 1 UNTIL COURSE 361", ALERT_INVALID_COURSE_CHANGE},
    {"TURN TO PORT AT 1 UNTIL COURSE -1", ALERT_INVALID_COURSE_CHANGE},
    {"TURN TO PORT AT 1 UNTIL COURSE abc", ALERT_INVALID_COURSE_CHANGE},
    {"TURN TO PORT AT 1 UNTIL COURSE 10 NOW", ALERT_INVALID_COURSE_CHANGE},
    /* INCREASE / DECREASE SPEED (the ship starts at 0 kt) */
    {"INCREASE SPEED TO 20 IN 5", OK},
    {"INCREASE SPEED TO 40 IN 120", OK},
    {"INCREASE SPEED TO 0 IN 0", OK},
    {"DECREASE SPEED TO 0 IN 0", OK},
    {"INCREASE SPEED TO 41 IN 1", ALERT_INVALID_SPEED_CHANGE},
    {"INCREASE SPEED TO -1 IN 1", ALERT_INVALID_SPEED_CHANGE},
    {"INCREASE SPEED TO 10 IN 121", ALERT_INVALID_SPEED_CHANGE},
    {"INCREASE SPEED TO 10 IN -1", ALERT_INVALID_SPEED_CHANGE},
    {"DECREASE SPEED TO 5 IN 1", ALERT_INVALID_SPEED_CHANGE},
    {"INCREASE SPEED 10 IN 1", ALERT_INVALID_SPEED_CHANGE},
    {"INCREASE SPEED TO 10", ALERT_INVALID_SPEED_CHANGE},
    {"INCREASE SPEED TO 10 IN", ALERT_INVALID_SPEED_CHANGE},
    {"DECREASE", ALERT_INVALID_SPEED_CHANGE},
    /* RESET GYRO, QUIT */
    {"RESET GYRO", OK},
    {"QUIT", OK},
    {"RESET", ALERT_INVALID_ENTRY},
    {"RESET GYRO NOW", ALERT_INVALID_ENTRY},
    {"QUIT NOW", ALERT_INVALID_ENTRY},
    {"ENTER NOW", ALERT_INVALID_ENTRY},
    /* DX (starts OFF) */
    {"DX ON run1.csv", OK},
    {"DX ON A-b_c.9", OK},
    {"DX ON abcdefghijklmnopqrstuvwxyz012345", OK},          /* 32 characters */
    {"DX ON abcdefghijklmnopqrstuvwxyz0123456", ALERT_INVALID_DX_FILE},
    {"DX ON", ALERT_INVALID_DX_FILE},
    {"DX ON ../etc/passwd", ALERT_INVALID_DX_FILE},
    {"DX ON a/b", ALERT_INVALID_DX_FILE},
    {"DX ON .hidden", ALERT_INVALID_DX_FILE},
    {"DX ON a*b", ALERT_INVALID_DX_FILE},
    {"DX ON a,b", ALERT_INVALID_DX_FILE},
    {"DX OFF", ALERT_INVALID_DX_REQUEST},
    {"DX", ALERT_INVALID_DX_REQUEST},
    {"DX START a.csv", ALERT_INVALID_DX_REQUEST},
    {"DX OFF NOW", ALERT_INVALID_DX_REQUEST},
    /* anything else */
    {"", OK},
    {"FOO", ALERT_INVALID_ENTRY},
    {"42", ALERT_INVALID_ENTRY},
    {"=", ALERT_INVALID_ENTRY},
    {"HELP", OK},                   /* the commands (replies), nothing changed */
    {"HELP TURN", OK},
    {"HELP NOPE", ALERT_INVALID_ENTRY},
};

static ins_t s_before;
static bool s_latched_before;
static msg_faults_t s_faults_before;
static cmd_dx_state_t s_dx_before;
static param_stage_t s_pstage_before;
static cmd_fault_stage_t s_fstage_before;
static bool s_seen[ALERT_COUNT];

static void boot(void)
{
    ins_config_t cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.sea_state = 3;
    cfg.gmt0_ms = 12u * 3600u * 1000u;
    CHECK_EQ(ins_init(&cfg, 0, NULL), 0);
    evt_t e;
    while (evt_pop(&e)) {
    }
    /* a few frames: the motion has a state to be changed */
    for (uint64_t f = 0; f < 20; f++) {
        ins_frame(NULL, f);
    }
    while (evt_pop(&e)) {
    }
}

static void save(void)
{
    s_before = *ins_state();
    s_latched_before = rtbit_latched();
    s_faults_before = *cmd_faults();
    s_dx_before = cmd_dx_state();
    s_pstage_before = *cmd_param_stage();
    s_fstage_before = *cmd_fault_stage();
}

static bool unchanged(void)
{
    const ins_t *g = ins_state();
    return memcmp(&g->db, &s_before.db, sizeof g->db) == 0 &&
           memcmp(&g->motion.s, &s_before.motion.s, sizeof g->motion.s) == 0 &&
           memcmp(cmd_faults(), &s_faults_before, sizeof s_faults_before) == 0 &&
           cmd_dx_state() == s_dx_before && g->tgr_ms == s_before.tgr_ms &&
           rtbit_latched() == s_latched_before &&
           memcmp(cmd_param_stage(), &s_pstage_before, sizeof s_pstage_before) == 0 &&
           memcmp(cmd_fault_stage(), &s_fstage_before, sizeof s_fstage_before) == 0;
}

/* variant k of line: 0 as is, 1 no blanks, 2 lower case, 3 blanks and tabs
 * between every character */
static void variant(const char *line, int k, char *out, size_t cap)
{
    size_t n = 0;
    for (size_t i = 0; line[i] != '\0' && n + 4 < cap; i++) {
        char c = line[i];
        if (k == 1 && c == ' ') {
            continue;
        }
        if (k == 2) {
            c = (char)tolower((unsigned char)c);
        }
        if (k == 3) {
            out[n++] = (i % 2) ? '\t' : ' ';
            if (c == ' ') {
                continue;
            }
        }
        out[n++] = c;
    }
    if (k == 3 && n + 2 < cap) {
        out[n++] = ' ';
        out[n++] = '\t';
    }
    out[n] = '\0';
}

static void run_case(const case_t *c, int k)
{
    char line[512];
    variant(c->line, k, line, sizeof line);
    boot();
    save();
    int rc = outcome(line, 20);
    if (rc != c->alert) {
        tcheck_fail(__FILE__, __LINE__, "\"%s\" (variant %d): got %d (%s), want %d (%s)", line, k,
                    rc, rc >= 0 ? alert_text((alert_id_t)rc) : "accepted", c->alert,
                    c->alert >= 0 ? alert_text((alert_id_t)c->alert) : "accepted");
        return;
    }
    tcheck_pass();
    evt_t e;
    int alerts = 0;
    bool reason = false;
    while (evt_pop(&e)) {
        if (e.kind == EVT_ALERT) {
            alerts++;
            CHECK_EQ(e.code, c->alert);
            reason = e.text[0] != '\0' || e.name[0] != '\0';
        }
    }
    if (c->alert != OK) {
        CHECK_EQ(alerts, 1);
        if (!reason) {
            tcheck_fail(__FILE__, __LINE__, "\"%s\": alert without a reason", line);
        }
        if (!unchanged()) {
            tcheck_fail(__FILE__, __LINE__, "\"%s\" was rejected but changed the state", line);
        }
        s_seen[c->alert] = true;
    } else {
        CHECK_EQ(alerts, 0);
    }
}

/* Lines longer than the language's 127 characters are refused whole. */
static void test_long_line(void)
{
    char line[300];
    memset(line, 0, sizeof line);
    strcpy(line, "SET ROLL_AMP = 1");
    for (size_t i = strlen(line); i < 200; i++) {
        line[i] = '0';
    }
    boot();
    save();
    CHECK_EQ(outcome(line, 20), ALERT_INVALID_ENTRY);
    CHECK(unchanged());
    /* but blanks do not count: 120 characters plus 150 blanks is fine */
    char spaced[400];
    size_t n = 0;
    const char *cmd = "SET ROLL_AMP = 1";
    for (size_t i = 0; cmd[i] != '\0'; i++) {
        spaced[n++] = cmd[i];
        for (int b = 0; b < 9; b++) {
            spaced[n++] = ' ';
        }
    }
    spaced[n] = '\0';
    boot();
    CHECK_EQ(outcome(spaced, 20), OK);
}

/* The operator.md 2 examples, literally. */
static void test_examples(void)
{
    boot();
    CHECK_EQ(outcome("setroll_amp=5", 20), OK);
    CHECK(cmd_param_stage()->mask & ((uint64_t)1 << PARAM_ROLL_AMP));
    CHECK_NEAR(cmd_param_stage()->v[PARAM_ROLL_AMP], 5.0, 0.0);
    boot();
    CHECK_EQ(outcome("TURNTOPORTAT1UNTILCOURSE270", 20), OK);
    CHECK(ins_state()->motion.s.turning);
    CHECK_EQ(ins_state()->motion.s.turn_dir, MOTION_PORT);
    CHECK_NEAR(ins_state()->motion.s.turn_to_deg, 270.0, 0.0);
    CHECK_NEAR(ins_state()->motion.s.turn_rate_dps, 1.0, 0.0);
}

int main(void)
{
    size_t n = sizeof k_cases / sizeof k_cases[0];
    for (size_t i = 0; i < n; i++) {
        for (int k = 0; k < 4; k++) {
            run_case(&k_cases[i], k);
        }
    }
    test_long_line();
    test_examples();
    /* every alert of Table 2 a typed line can raise by itself */
    static const alert_id_t k_operator[] = {
        ALERT_INVALID_COURSE_CHANGE, ALERT_INVALID_SPEED_CHANGE, ALERT_INVALID_TURN_COMMAND,
        ALERT_INVALID_DX_FILE, ALERT_INVALID_SET, ALERT_INVALID_SHOW, ALERT_INVALID_FAULT,
        ALERT_INVALID_DX_REQUEST, ALERT_INVALID_ENTER, ALERT_INVALID_ENTRY,
    };
    for (size_t i = 0; i < sizeof k_operator / sizeof k_operator[0]; i++) {
        if (!s_seen[k_operator[i]]) {
            tcheck_fail(__FILE__, __LINE__, "alert \"%s\" never raised by the table",
                        alert_text(k_operator[i]));
        } else {
            tcheck_pass();
        }
    }
    printf("%zu inputs x 4 variants\n", n);
    return tcheck_done();
}
