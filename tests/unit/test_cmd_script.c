/* test_cmd_script.c - timed command scripts (cmd.h, ins --script):
 *  - the grammar: "@<seconds> <command>", blanks (spaces, tabs, CR) around
 *    the parts, blank and comment lines skipped, every malformed line
 *    refused with its 1-based line number and the table left empty;
 *  - the time of a line: the first frame starting at or after it (to the
 *    microsecond); lines sorted by frame, lines of one time in file order;
 *  - execution by the frame, at most CMD_SCRIPT_PER_FRAME lines a frame,
 *    each echoed (EVT_REPLY, CMD_REPLY_ECHO) with the frame it ran in and
 *    its text split over the event's name and text; a scripted QUIT is
 *    requested in the frame it runs in;
 *  - the check at load (cmd_check, cmd_script_check): every command's dry
 *    run with the reason the INS would give, no effect at all, the first
 *    bad line named; the lines refused as they run counted. */
#include <stdio.h>
#include <string.h>

#include "cmd.h"
#include "evt.h"
#include "ins.h"
#include "tcheck.h"

static int load(const char *s, cmd_script_error_t *err)
{
    return cmd_script_load(s, strlen(s), err);
}

static void expect_error(const char *script, int line, int code)
{
    cmd_script_error_t err = {.line = -1, .code = 1};
    int rc = load(script, &err);
    if (rc != code || err.line != line || err.code != code) {
        tcheck_fail(__FILE__, __LINE__, "script \"%s\": rc %d line %d code %d, want line %d code %d",
                    script, rc, err.line, err.code, line, code);
    } else {
        tcheck_pass();
    }
    CHECK_EQ(cmd_script_lines(), 0u);
}

static void test_errors(void)
{
    expect_error("SHOW ALL\n", 1, CMD_E_SCRIPT_SYNTAX);
    expect_error("# c\n\n@1 SHOW ALL\n1 SHOW ALL\n", 4, CMD_E_SCRIPT_SYNTAX);
    expect_error("@5\n", 1, CMD_E_SCRIPT_SYNTAX);              /* no command */
    expect_error("@5 \t \r\n", 1, CMD_E_SCRIPT_SYNTAX);        /* only blanks after */
    expect_error("@ 5 SHOW ALL\n", 1, CMD_E_SCRIPT_TIME);      /* no time */
    expect_error("@x SHOW ALL\n", 1, CMD_E_SCRIPT_TIME);
    expect_error("@-1 SHOW ALL\n", 1, CMD_E_SCRIPT_TIME);
    expect_error("@1e10 SHOW ALL\n", 1, CMD_E_SCRIPT_TIME);     /* beyond 1e9 s */
    expect_error("@1.5s SHOW ALL\n", 1, CMD_E_SCRIPT_TIME);
    expect_error("@1 ok\n@2 ok\n@nan SHOW ALL\n", 3, CMD_E_SCRIPT_TIME);
    /* a NUL inside a command: never a C string cut short */
    static const char k_nul[] = "@1 SHOW\0ALL\n";
    cmd_script_error_t err;
    CHECK_EQ(cmd_script_load(k_nul, sizeof k_nul - 1, &err), CMD_E_SCRIPT_SYNTAX);
    CHECK_EQ(err.line, 1);
    /* 127 characters is the longest command */
    char s[300];
    char cmd[140];
    memset(cmd, 'A', 128);
    cmd[128] = '\0';
    snprintf(s, sizeof s, "@0 %s\n", cmd);
    expect_error(s, 1, CMD_E_SCRIPT_LONG);
    cmd[127] = '\0';
    snprintf(s, sizeof s, "@0 %s   \n", cmd);                /* trailing blanks do not count */
    CHECK_EQ(load(s, NULL), 0);
    CHECK_EQ(cmd_script_lines(), 1u);
    /* an error without a place to report it: still refused */
    CHECK_EQ(load("nonsense\n", NULL), CMD_E_SCRIPT_SYNTAX);
    CHECK_EQ(cmd_script_lines(), 0u);
}

static void test_full(void)
{
    static char s[256 * 16 + 64];
    size_t n = 0;
    n += (size_t)snprintf(s + n, sizeof s - n, "# %u lines\n", CMD_SCRIPT_MAX_LINES);
    for (unsigned i = 0; i < CMD_SCRIPT_MAX_LINES; i++) {
        n += (size_t)snprintf(s + n, sizeof s - n, "@%u X\n", i);
    }
    cmd_script_error_t err;
    CHECK_EQ(load(s, &err), 0);
    CHECK_EQ(cmd_script_lines(), CMD_SCRIPT_MAX_LINES);
    /* comments and blank lines after the last do not count */
    n += (size_t)snprintf(s + n, sizeof s - n, "\n# end\n");
    CHECK_EQ(load(s, &err), 0);
    n += (size_t)snprintf(s + n, sizeof s - n, "@9 one too many\n");
    expect_error(s, (int)CMD_SCRIPT_MAX_LINES + 4, CMD_E_SCRIPT_FULL);
}

static void test_strerror(void)
{
    CHECK_STR(cmd_script_strerror(0), "ok");
    CHECK_STR(cmd_script_strerror(CMD_E_SCRIPT_SYNTAX), "expected @<simulation seconds> <command>");
    CHECK_STR(cmd_script_strerror(CMD_E_SCRIPT_TIME), "time must be a number of seconds >= 0");
    CHECK_STR(cmd_script_strerror(CMD_E_SCRIPT_LONG), "command longer than 127 characters");
    CHECK_STR(cmd_script_strerror(CMD_E_SCRIPT_FULL), "more than 256 command lines");
    CHECK_STR(cmd_script_strerror(-1), "script error");
}

/* blanks, comments, CRLF, times to the microsecond, sorting */
static void test_layout_and_order(void)
{
    const char *s =
        "  # a comment after blanks\r\n"
        "\t\r\n"
        "\t @0.0025604\tSECOND-A \r\n"      /* 2560.4 us -> 2560 us: frame 1 */
        "@3 LAST\n"
        "@0.002561 THIRD\n"                 /* 2561 us: frame 2 */
        "@0 FIRST\n"
        "@0.00256 SECOND-B\n"               /* same frame as SECOND-A: file order */
        "@1e-7 ZERO-B\n"                    /* 0.1 us rounds to 0: frame 0 */
        "@1.0 MIDDLE";                      /* no newline at the end */
    cmd_script_error_t err;
    CHECK_EQ(load(s, &err), 0);
    CHECK_EQ(cmd_script_lines(), 7u);
    static const uint64_t k_frames[] = {0, 0, 1, 1, 2, 391, 1172};
    int ok = 1;
    for (uint32_t i = 0; i < 7; i++) {
        ok &= cmd_script_frame(i) == k_frames[i];
    }
    CHECK(ok);
    CHECK_EQ(cmd_script_frame(7), 0u);         /* beyond the table */
    CHECK_EQ(cmd_script_frame(1000), 0u);
}

typedef struct {
    uint64_t frame;
    char text[CMD_LINE_MAX + 1];
    int cut;
} echo_t;

static echo_t s_echo[64];
static int s_necho;

static void collect(void)
{
    evt_t e;
    while (evt_pop(&e)) {
        if (e.kind == EVT_REPLY && e.code == CMD_REPLY_ECHO && s_necho < 64) {
            echo_t *x = &s_echo[s_necho++];
            x->frame = e.frame;
            snprintf(x->text, sizeof x->text, "%s%s", e.name, e.text);
            x->cut = e.has_value;
        }
    }
}

static void test_execution(void)
{
    ins_config_t cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.sea_state = 3;
    CHECK_EQ(ins_init(&cfg, 0, NULL), 0);
    CHECK_EQ(cmd_script_lines(), 0u);           /* ins_init empties the table */
    collect();
    const char *s =
        "@0.01 L1\n@0.01 L2\n@0.01 L3\n@0.01 L4\n@0.01 L5\n@0.01 L6\n"
        "@0.05 0123456789012345678901234567890123456789012345678901234567890123456789\n"
        "@0.05 01234567890123456789012345678901234567890123456789012345678901\n"
        "@0.1 QUIT\n";
    CHECK_EQ(load(s, NULL), 0);
    CHECK_EQ(cmd_script_lines(), 9u);
    uint64_t quit_frame = 0;
    for (uint64_t f = 0; f < 60; f++) {
        ins_frame(NULL, f);
        if (quit_frame == 0 && cmd_quit_requested()) {
            quit_frame = f;
        }
        if (f == 3) {
            CHECK_EQ(cmd_script_done(), 0u);    /* 0.01 s is frame 4 */
        }
    }
    collect();
    CHECK_EQ(cmd_script_done(), 9u);
    CHECK_EQ(s_necho, 9);
    /* 0.01 s: frame 4 (10.24 ms); four lines, then the rest the next frame */
    static const uint64_t k_frame[] = {4, 4, 4, 4, 5, 5, 20, 20, 40};
    static const char *const k_text[] = {"L1", "L2", "L3", "L4", "L5", "L6", NULL, NULL, "QUIT"};
    int ok = 1;
    for (int i = 0; i < 9 && i < s_necho; i++) {
        ok &= s_echo[i].frame == k_frame[i];
        ok &= k_text[i] == NULL || strcmp(s_echo[i].text, k_text[i]) == 0;
    }
    CHECK(ok);
    /* 70 characters: the echo keeps 62 and says it was cut; 62: whole */
    CHECK(strncmp(s_echo[6].text, "0123456789012345678901234567890123456789012345678901234567890",
                  61) == 0);
    CHECK_EQ(strlen(s_echo[6].text), EVT_NAME_LEN - 1 + EVT_TEXT_LEN - 1);
    CHECK_EQ(s_echo[6].cut, 1);
    CHECK_EQ(strlen(s_echo[7].text), 62u);
    CHECK_EQ(s_echo[7].cut, 0);
    CHECK_EQ(quit_frame, 40u);                  /* 0.1 s: frame 40 (102.4 ms) */
}

/* cmd_check: accepted lines, no effect */
static void test_check_accepts(void)
{
    static const char *const k_ok[] = {
        "", "SET ROLL_AMP = 5", "set roll_amp=5", "ENTER", "CANCEL", "RESUME", "QUIT",
        "RESET GYRO", "FAULT ALL = OFF", "FAULT ROLL = OFF", "FAULT ROLL = 10", "SHOW ALL",
        "SHOW LINK", "SHOW ROLL_AMP", "DX ON RUN1.DX", "DX OFF",
        "TURN TO PORT AT 1 UNTIL COURSE 270", "INCREASE SPEED TO 20 IN 1",
        "DECREASE SPEED TO 0 IN 0",
        "TURN TO PORT AT 1e0 UNTIL COURSE 1e1", "INCREASE SPEED TO 2E1 IN 1",  /* exponents */
        "TURN TO PORT AT 5E-1 UNTIL COURSE 2.7e+2",
    };
    ins_config_t cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.sea_state = 3;
    CHECK_EQ(ins_init(&cfg, 0, NULL), 0);
    evt_t e;
    while (evt_pop(&e)) {
    }
    int ok = 1;
    char why[128];
    for (size_t i = 0; i < sizeof k_ok / sizeof k_ok[0]; i++) {
        strcpy(why, "x");
        if (cmd_check(k_ok[i], why, sizeof why) != 0 || why[0] != '\0') {
            printf("  refused: \"%s\": %s\n", k_ok[i], why);
            ok = 0;
        }
    }
    CHECK(ok);
    CHECK(!evt_pop(&e));                       /* no event */
    uint16_t p = 9, f = 9;
    cmd_staged(&p, &f);
    CHECK_EQ(p, 0);                            /* nothing staged */
    CHECK_EQ(f, 0);
    CHECK(!cmd_quit_requested());
    CHECK_EQ(cmd_dx_state(), CMD_DX_OFF);
    CHECK_EQ(cmd_dx_session(), 0u);
    CHECK_EQ(cmd_check("SHOW ALL", NULL, 0), 0);   /* no place for the reason */
    /* SHOW NAV too: valid, and nothing shown (fuzz_cmd found it posting) */
    CHECK_EQ(cmd_check("SHOW NAV", NULL, 0), 0);
    CHECK(!evt_pop(&e));
    CHECK_EQ(cmd_check("SHOW ALL", NULL, 0), 0);
    CHECK(!evt_pop(&e));
}

static void expect_refused(const char *line, const char *reason)
{
    char why[128];
    int rc = cmd_check(line, why, sizeof why);
    if (rc != CMD_E_REJECTED || strcmp(why, reason) != 0) {
        tcheck_fail(__FILE__, __LINE__, "\"%s\": rc %d \"%s\", want \"%s\"", line, rc, why,
                    reason);
    } else {
        tcheck_pass();
    }
}

static void test_check_refuses(void)
{
    expect_refused("SETT ROLL_AMP = 5",
                   "Invalid Set Parameter Change Request: TROLL_AMP (unknown, did you mean ROLL_AMP?)");
    expect_refused("SET ROLL_AMP = 500",
                   "Invalid Set Parameter Change Request: ROLL_AMP = 500 "
                   "(out of range [0, 28.6] DEG)");
    expect_refused("SET ROLL_AMP = x",
                   "Invalid Set Parameter Change Request: ROLL_AMP (value not a number)");
    expect_refused("FAULT NOPE = 1", "Invalid Fault Request: NOPE (unknown message field)");
    expect_refused("FAULT ALL = 1", "Invalid Fault Request: ALL (FAULT ALL takes only OFF)");
    expect_refused("SHOW NOPE", "Invalid Show Parameter Request: NOPE (unknown parameter)");
    expect_refused("TURN TO PORT AT 3 UNTIL COURSE 10",
                   "Invalid Turn Command: RATE = 3 (not in (0, 2] deg/s)");
    expect_refused("TURN TO PORT AT 1 UNTIL COURSE 400",
                   "Invalid Course Change: COURSE = 400 (not in [0, 360] deg)");
    expect_refused("TURN TO AFT", "Invalid Turn Command: expected PORT or STARBOARD");
    expect_refused("INCREASE SPEED TO 50 IN 1",
                   "Invalid Speed Change: SPEED = 50 (not in [0, 40] kt)");
    expect_refused("INCREASE SPEED TO 10 IN 200",
                   "Invalid Speed Change: MINUTES = 200 (not in [0, 120])");
    expect_refused("DX ON ../X", "Invalid DX File Specified: ../X (1-32 of A-Z 0-9 _ - . (no path))");
    expect_refused("DX", "Invalid Data Extract Request: expected DX ON <file> or DX OFF");
    expect_refused("HELLO", "Invalid Entry: HELLO");
    expect_refused("TURN TO PORT AT 1e UNTIL COURSE 1",          /* E without digits */
                   "Invalid Turn Command: expected UNTIL COURSE <course>");
    expect_refused("TURN TO PORT AT 3e0 UNTIL COURSE 1",
                   "Invalid Turn Command: RATE = 3 (not in (0, 2] deg/s)");
    evt_t e;
    CHECK(!evt_pop(&e));                       /* a refusal raises no alert either */
    char small[8];
    CHECK_EQ(cmd_check("HELLO", small, sizeof small), CMD_E_REJECTED);
    CHECK_STR(small, "Invalid");               /* cut to the room given */
}

static void test_script_check(void)
{
    char why[128];
    cmd_script_error_t err;
    const char *good = "# ok\n\n@1 SET ROLL_AMP = 5\n@1 ENTER\n@2 DX ON A.DX\n";
    CHECK_EQ(cmd_script_check(good, strlen(good), &err, why, sizeof why), 0);
    CHECK_STR(why, "");
    CHECK_EQ(err.line, 0);
    CHECK_EQ(cmd_script_lines(), 0u);          /* checked, not loaded */
    const char *bad = "# c\n@1 SET ROLL_AMP = 5\n\n@1 SETT ROLL_AMP = 5\n@2 HELLO\n";
    CHECK_EQ(cmd_script_check(bad, strlen(bad), &err, why, sizeof why), CMD_E_SCRIPT_COMMAND);
    CHECK_EQ(err.line, 4);
    CHECK_EQ(err.code, CMD_E_SCRIPT_COMMAND);
    CHECK_STR(why, "Invalid Set Parameter Change Request: TROLL_AMP (unknown, did you mean ROLL_AMP?)");
    const char *badtime = "@1 ENTER\n@x ENTER\n";
    CHECK_EQ(cmd_script_check(badtime, strlen(badtime), &err, why, sizeof why), CMD_E_SCRIPT_TIME);
    CHECK_EQ(err.line, 2);
    CHECK_STR(why, "time must be a number of seconds >= 0");
    CHECK_EQ(cmd_script_check("@1 X\n", 5, NULL, NULL, 0), CMD_E_SCRIPT_COMMAND);
    CHECK_STR(cmd_script_strerror(CMD_E_SCRIPT_COMMAND), "the INS would refuse the command");
    static char full[300 * 12];
    size_t n = 0;
    for (unsigned i = 0; i <= CMD_SCRIPT_MAX_LINES; i++) {
        n += (size_t)snprintf(full + n, sizeof full - n, "@%u ENTER\n", i);
    }
    CHECK_EQ(cmd_script_check(full, n, &err, why, sizeof why), CMD_E_SCRIPT_FULL);
    CHECK_EQ(err.line, (int)CMD_SCRIPT_MAX_LINES + 1);
}

/* lines the INS refuses as they run (what no check can know before) */
static void test_refused_at_run(void)
{
    ins_config_t cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.sea_state = 3;
    CHECK_EQ(ins_init(&cfg, 0, NULL), 0);
    const char *s = "@0.01 SHOW ALL\n@0.02 ENTER\n@0.03 DX OFF\n@0.04 SET ROLL_AMP = 5\n"
                    "@0.05 ENTER\n";
    CHECK_EQ(load(s, NULL), 0);
    CHECK_EQ(cmd_script_refused(), 0u);
    CHECK_STR(cmd_script_first_refused(), "");
    for (uint64_t f = 0; f < 30; f++) {
        ins_frame(NULL, f);
    }
    evt_t e;
    while (evt_pop(&e)) {
    }
    CHECK_EQ(cmd_script_done(), 5u);
    CHECK_EQ(cmd_script_refused(), 2u);        /* ENTER with nothing staged, DX OFF when off */
    CHECK_STR(cmd_script_first_refused(), "ENTER");
    CHECK_EQ(load("", NULL), 0);               /* a new load forgets them */
    CHECK_EQ(cmd_script_refused(), 0u);
}

int main(void)
{
    test_check_accepts();
    test_check_refuses();
    test_script_check();
    test_refused_at_run();
    test_errors();
    test_full();
    test_strerror();
    test_layout_and_order();
    test_execution();
    return tcheck_done();
}
