/* test_cmd_help - HELP and "did you mean" (cmd.h, issue 26):
 *  - HELP replies with the command words (two replies), HELP <word> with
 *    that command's form; an unknown word is an Invalid Entry; nothing
 *    else happens (no stage, no alert);
 *  - a parameter, field or command word within one edit (two for words
 *    longer than 4 letters: a letter changed, dropped, added or two
 *    swapped) is named in the reason; a far one is not. */
#include <stdio.h>
#include <string.h>

#include "cmd.h"
#include "evt.h"
#include "ins.h"
#include "param.h"
#include "tcheck.h"

static char s_reply[16][80];
static int s_nreply;
static int s_nalert;

static void collect(void)
{
    evt_t e;
    s_nreply = 0;
    s_nalert = 0;
    while (evt_pop(&e)) {
        if (e.kind == EVT_REPLY && s_nreply < 16) {
            snprintf(s_reply[s_nreply++], sizeof s_reply[0], "%s %s", e.name, e.text);
        } else if (e.kind == EVT_ALERT) {
            s_nalert++;
        }
    }
}

static void test_help(void)
{
    ins_config_t cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.sea_state = 3;
    CHECK_EQ(ins_init(&cfg, 0, NULL), 0);
    collect();
    CHECK_EQ(cmd_execute("HELP", 1, NULL), 0);
    collect();
    CHECK_EQ(s_nreply, 3);
    CHECK_EQ(s_nalert, 0);
    CHECK_STR(s_reply[0], "commands: SET FAULT SHOW ENTER CANCEL DX TURN");
    CHECK_STR(s_reply[1], "INCREASE DECREASE RESET GYRO RESUME QUIT; HELP <word>");
    CHECK_STR(s_reply[2], "error model: NAVSAT FIX, EMLOG ON|OFF");
    CHECK_EQ(cmd_execute("HELP NAVSAT", 1, NULL), 0);
    collect();
    CHECK_STR(s_reply[0], "NAVSAT FIX [<ft>] position fix: error to accuracy");
    CHECK_EQ(cmd_execute("HELP EMLOG", 1, NULL), 0);
    collect();
    CHECK_STR(s_reply[0], "EMLOG ON|OFF EM-log damps the Schuler loop");
    CHECK_EQ(cmd_execute("help turn", 1, NULL), 0);
    collect();
    CHECK_EQ(s_nreply, 1);
    CHECK_STR(s_reply[0], "TURN TO PORT|STARBOARD AT <deg/s> UNTIL COURSE <deg>");
    CHECK_EQ(cmd_execute("HELP RESET GYRO", 1, NULL), 0);
    collect();
    CHECK_STR(s_reply[0], "RESET GYRO TGR, velocity integrals to 0");
    CHECK_EQ(cmd_execute("HELP SET", 1, NULL), 0);
    collect();
    CHECK_STR(s_reply[0], "SET <NAME> = <value> stages; ENTER applies");
    alert_id_t a = ALERT_COUNT;
    CHECK_EQ(cmd_execute("HELP NOPE", 1, &a), CMD_E_REJECTED);
    CHECK_EQ(a, ALERT_INVALID_ENTRY);
    collect();
    CHECK_EQ(s_nalert, 1);
    uint16_t p = 9, f = 9;
    cmd_staged(&p, &f);
    CHECK_EQ(p, 0);
    CHECK_EQ(f, 0);
    char why[128];
    CHECK_EQ(cmd_check("HELP", why, sizeof why), 0);        /* a script may hold it */
    collect();
    CHECK_EQ(s_nreply, 0);                                  /* the dry run posts nothing */
}

static void expect(const char *line, const char *reason)
{
    char why[128];
    int rc = cmd_check(line, why, sizeof why);
    if (rc != CMD_E_REJECTED || strcmp(why, reason) != 0) {
        tcheck_fail(__FILE__, __LINE__, "\"%s\": rc %d \"%s\", want \"%s\"", line, rc, why, reason);
    } else {
        tcheck_pass();
    }
}

static void test_did_you_mean(void)
{
    expect("TRUN TO PORT AT 1 UNTIL COURSE 10",
           "Invalid Entry: TRUN TO PORT AT 1 UNTIL (did you mean TURN?)");   /* swapped */
    expect("SET ROL_AMP = 3",
           "Invalid Set Parameter Change Request: ROL_AMP (unknown, did you mean ROLL_AMP?)");
    expect("SHOW ROLLAMP",
           "Invalid Show Parameter Request: ROLLAMP (unknown, did you mean ROLL_AMP?)");
    expect("SHOW ROLL_AMPXX",                                               /* two added */
           "Invalid Show Parameter Request: ROLL_AMPXX (unknown, did you mean ROLL_AMP?)");
    expect("SHOW ROLL_AMPXXX", "Invalid Show Parameter Request: ROLL_AMPXXX (unknown parameter)");
    expect("FAULT HEADNG = 1", "Invalid Fault Request: HEADNG (unknown, did you mean HEADING?)");
    expect("FAULT VEL_INT_NORHT = 1",
           "Invalid Fault Request: VEL_INT_NORHT (unknown, did you mean VEL_INT_NORTH?)");
    expect("FAULT NOPE = 1", "Invalid Fault Request: NOPE (unknown message field)");
    expect("DC ON A", "Invalid Entry: DC ON A (did you mean DX?)");        /* one for DX */
    expect("AB ON A", "Invalid Entry: AB ON A");                          /* two: too far */
    expect("enterr", "Invalid Entry: enterr (did you mean ENTER?)");
    expect("QUITE", "Invalid Entry: QUITE (did you mean QUIT?)");
    expect("XYZZY", "Invalid Entry: XYZZY");
    char why[8] = "x";
    CHECK_EQ(cmd_check("   ", why, sizeof why), 0);        /* blank: no command */
    CHECK_STR(why, "");
}

/* every one- and two-edit misspelling of every parameter finds a name;
 * a name far from all finds none */
static void test_misspellings(void)
{
    int missed = 0, tried = 0;
    char v[40], line[64], why[128];
    for (int i = 0; i < (int)PARAM_COUNT; i++) {
        const char *n = param_info((param_id_t)i)->name;
        size_t len = strlen(n);
        if (len <= 4) {
            continue;
        }
        for (size_t k = 0; k < len; k++) {
            for (int kind = 0; kind < 5; kind++) {
                strcpy(v, n);
                if (kind == 0 && k + 1 < len) {            /* swap neighbours */
                    v[k] = n[k + 1];
                    v[k + 1] = n[k];
                } else if (kind == 1) {                    /* drop */
                    memmove(v + k, v + k + 1, len - k);
                } else if (kind == 2) {                    /* add */
                    memmove(v + k + 1, v + k, len - k + 1);
                    v[k] = 'Q';
                } else if (kind == 3) {                    /* change */
                    v[k] = v[k] == 'Q' ? 'Z' : 'Q';
                } else if (kind == 4 && k + 2 < len) {     /* two: change and drop */
                    v[k] = v[k] == 'Q' ? 'Z' : 'Q';
                    memmove(v + k + 1, v + k + 2, len - k - 1);
                } else {
                    continue;
                }
                if (strcmp(v, n) == 0 || param_lookup(v) >= 0) {
                    continue;
                }
                snprintf(line, sizeof line, "SHOW %s", v);
                tried++;
                if (cmd_check(line, why, sizeof why) != CMD_E_REJECTED ||
                    strstr(why, "did you mean") == NULL) {
                    printf("  no suggestion for %s: %s\n", v, why);
                    missed++;
                }
            }
        }
    }
    CHECK(tried > 200);
    CHECK_EQ(missed, 0);
    expect("SHOW QQQQQQQQ", "Invalid Show Parameter Request: QQQQQQQQ (unknown parameter)");
    expect("SHOW RLLO_AMP",  /* two edits: O dropped, O added */
           "Invalid Show Parameter Request: RLLO_AMP (unknown, did you mean ROLL_AMP?)");
    expect("SHOW RXLXO_AMP", "Invalid Show Parameter Request: RXLXO_AMP (unknown parameter)");
    expect("  \tTRUN TO PORT", "Invalid Entry:   \tTRUN TO PORT (did you mean TURN?)");
    expect("TURNINGPOINTX", "Invalid Turn Command: expected TURN TO PORT|STARBOARD");
    expect("ABCDEFGHIJKLMNOPQRSTUVWXYZ", "Invalid Entry: ABCDEFGHIJKLMNOPQRSTUVWXYZ");
}

/* numbers inside a line, and the dry run's ranges */
static void test_dry_ranges(void)
{
    char why[128];
    CHECK_EQ(cmd_check("TURN TO PORT AT 1E+0 UNTIL COURSE 10", why, sizeof why), 0);
    expect("TURN TO PORT AT 1E.5 UNTIL COURSE 10",
           "Invalid Turn Command: expected UNTIL COURSE <course>");
    expect("TURN TO PORT AT 0 UNTIL COURSE 10", "Invalid Turn Command: RATE = 0 (not in (0, 2] deg/s)");
    expect("TURN TO PORT AT 1 UNTIL COURSE -5",
           "Invalid Course Change: COURSE = -5 (not in [0, 360] deg)");
    expect("INCREASE SPEED TO -1 IN 1", "Invalid Speed Change: SPEED = -1 (not in [0, 40] kt)");
    expect("INCREASE SPEED TO 10 IN -1", "Invalid Speed Change: MINUTES = -1 (not in [0, 120])");
    char longline[200];
    memset(longline, 'A', sizeof longline - 1);
    longline[sizeof longline - 1] = '\0';
    expect(longline, "Invalid Entry: line too long");
    CHECK_EQ(cmd_check("HELLO", why, 0), CMD_E_REJECTED);      /* no room: nothing written */
}

int main(void)
{
    test_help();
    test_did_you_mean();
    test_misspellings();
    test_dry_ranges();
    return tcheck_done();
}
