/* test_ctl.c - the control port's portable half (ctl.h): every kind of
 * line and every refusal of the parser, the JSON writer (escapes, numbers,
 * nesting, an object that does not fit), the objects (STATUS, PARAMS,
 * LINK, each event class, a refused line), and the two hooks the port
 * uses in the INS (ins_observer_t): the events the console drains and the
 * typed lines' results, numbered by ins_submit_line_seq. */
#include <errno.h>
#include <math.h>
#include <string.h>

#include "con_testkit.h"
#include "ctl.h"
#include "ectest.h"
#include "simtime.h"
#include "tcheck.h"

static ctl_line_t L;

static int parse(const char *s)
{
    return ctl_parse(s, strlen(s), &L);
}

static void refused(const char *s, const char *why)
{
    CHECK_EQ(parse(s), -EINVAL);
    CHECK_EQ(L.kind, CTL_L_ERROR);
    CHECK(L.error != NULL && strstr(L.error, why) != NULL);
}

static void test_parse_kinds(void)
{
    CHECK_EQ(parse(""), 0);
    CHECK_EQ(L.kind, CTL_L_EMPTY);
    CHECK_EQ(parse("  \t \r"), 0);
    CHECK_EQ(L.kind, CTL_L_EMPTY);
    CHECK_EQ(parse("SET ROLL_AMP = 3"), 0);
    CHECK_EQ(L.kind, CTL_L_COMMAND);
    CHECK_EQ(parse("  show sea_state  \r"), 0);
    CHECK_EQ(L.kind, CTL_L_COMMAND);
    CHECK(L.start == 2u && L.len == 14u);      /* "show sea_state" */
    CHECK_EQ(parse("?STATUS"), 0);
    CHECK_EQ(L.kind, CTL_L_STATUS);
    CHECK_EQ(parse("?STATUS;"), 0);          /* gpsd's terminator */
    CHECK_EQ(L.kind, CTL_L_STATUS);
    CHECK_EQ(parse("?PARAMS"), 0);
    CHECK_EQ(L.kind, CTL_L_PARAMS);
    CHECK_EQ(parse("?LINK"), 0);
    CHECK_EQ(L.kind, CTL_L_LINK);
    CHECK_EQ(parse("?VERSION"), 0);
    CHECK_EQ(L.kind, CTL_L_VERSION);
    CHECK_EQ(parse("step 10"), 0);
    CHECK(L.kind == CTL_L_STEP && L.frames == 10u);
    CHECK_EQ(parse("STEP 100000000"), 0);
    CHECK_EQ(parse("RUN FOR 5 s"), 0);
    CHECK(L.kind == CTL_L_RUN_FOR && L.frames == simtime_frames(5.0));
    CHECK_EQ(parse("run for 0.0256 S"), 0);
    CHECK(L.kind == CTL_L_RUN_FOR && L.frames == 10u);
    CHECK_EQ(parse("RUN UNTIL 00:10:00"), 0);
    CHECK(L.kind == CTL_L_RUN_UNTIL && L.frames == 234375u);   /* 600 s / 2.56 ms exactly */
    CHECK_EQ(parse("RUN UNTIL 00:00:05"), 0);
    CHECK_EQ(L.frames, 1954u);          /* frame 1953 starts at 4.99968 s, before 5 s */
    CHECK_EQ(parse("RUN UNTIL 00:00:00.000"), 0);
    CHECK_EQ(L.frames, 0u);
    CHECK_EQ(parse("EC TEST all"), 0);
    CHECK_EQ(L.kind, CTL_L_EC_TEST);
    CHECK_EQ(L.ect.cases, (1u << ectest_count()) - 1u);
    CHECK_EQ(parse("ECHO"), 0);             /* a word that starts like one */
    CHECK_EQ(L.kind, CTL_L_COMMAND);
    CHECK_EQ(parse("EC TESTS"), 0);
    CHECK_EQ(L.kind, CTL_L_COMMAND);
    CHECK_EQ(parse("STEPS 3"), 0);
    CHECK_EQ(L.kind, CTL_L_COMMAND);
    CHECK_EQ(parse("RUNNING"), 0);
    CHECK_EQ(L.kind, CTL_L_COMMAND);
    CHECK_EQ(parse("ESC"), 0);
    CHECK_EQ(L.kind, CTL_L_ESC);
    CHECK_EQ(parse(" \tesc  \r"), 0);       /* any case, blanks around it */
    CHECK(L.kind == CTL_L_ESC && L.start == 2u && L.len == 3u);
    CHECK_EQ(parse("Esc"), 0);
    CHECK_EQ(L.kind, CTL_L_ESC);
    CHECK_EQ(parse("ESCAPE"), 0);           /* a word that starts like it */
    CHECK_EQ(L.kind, CTL_L_COMMAND);
}

static void test_parse_refusals(void)
{
    char big[CTL_LINE_MAX + 2u];
    memset(big, 'x', sizeof big);
    CHECK_EQ(ctl_parse(big, CTL_LINE_MAX + 1u, &L), -EINVAL);
    CHECK_STR(L.error, "line too long");
    CHECK_EQ(ctl_parse(big, CTL_LINE_MAX, &L), -EINVAL);      /* fits, but not a command */
    CHECK(strstr(L.error, "console's line") != NULL);
    CHECK_EQ(ctl_parse(big, CMD_LINE_MAX, &L), 0);
    CHECK_EQ(L.kind, CTL_L_COMMAND);
    CHECK_EQ(ctl_parse("SHOW\0X", 6u, &L), -EINVAL);
    refused("SHOW\rX", "control byte");
    refused("?NOPE", "unknown query");
    refused("?STATUSX", "unknown query");
    refused("?STATUS now", "no argument");
    refused("?STATUS;;", "no argument");
    refused("STEP", "STEP wants");
    refused("STEP 0", "STEP wants");
    refused("STEP -1", "STEP wants");
    refused("STEP 100000001", "STEP wants");
    refused("STEP 1234567890123", "STEP wants");
    refused("STEP 1 2", "STEP wants");
    refused("RUN", "RUN wants");
    refused("RUN SOON", "RUN wants");
    refused("RUN FOR", "RUN wants");
    refused("RUN FOR 12345678901234567890123456789012345 s", "RUN wants");
    refused("RUN FOR 5", "RUN FOR wants");
    refused("RUN FOR 5 min", "RUN FOR wants");
    refused("RUN FOR -1 s", "RUN FOR wants");
    refused("RUN FOR nan s", "RUN FOR wants");
    refused("RUN FOR 86401 s", "RUN FOR wants");
    refused("RUN FOR 5x s", "RUN FOR wants");
    refused("RUN UNTIL 25:00:00", "RUN UNTIL wants");
    refused("RUN UNTIL 00:00:01 s", "RUN UNTIL wants");
    refused("ESC 1", "ESC takes nothing");
    refused("esc now", "ESC takes nothing");
}

static void test_parse_watch(void)
{
    CHECK_EQ(parse("?WATCH"), 0);
    CHECK(L.kind == CTL_L_WATCH && L.watch_on && L.watch == CTL_W_ALL);
    CHECK_EQ(parse("?WATCH={}"), 0);
    CHECK(L.watch_on && L.watch == CTL_W_ALL);
    CHECK_EQ(parse("?WATCH={\"enable\":true}"), 0);
    CHECK(L.watch_on && L.watch == CTL_W_ALL);
    CHECK_EQ(parse("?WATCH={\"enable\":false}"), 0);
    CHECK(!L.watch_on && L.watch == 0u);
    CHECK_EQ(parse("?WATCH={ \"alert\" : true , \"link\":true, \"dx\":false }"), 0);
    CHECK(L.watch_on && L.watch == (CTL_W_ALERT | CTL_W_LINK));
    CHECK_EQ(parse("?WATCH={\"select\":true,\"reply\":true,\"ectest\":true,\"alert\":false}"), 0);
    CHECK_EQ(L.watch, CTL_W_SELECT | CTL_W_REPLY | CTL_W_ECTEST);
    refused("?WATCH=", "?WATCH wants");
    refused("?WATCH={", "?WATCH wants");
    refused("?WATCH=[]", "?WATCH wants");
    refused("?WATCH={\"alert\"}", "?WATCH wants");
    refused("?WATCH={\"alert\":1}", "?WATCH wants");
    refused("?WATCH={\"alert:true}", "?WATCH wants");
    refused("?WATCH={alert:true}", "?WATCH wants");
    refused("?WATCH={\"nope\":true}", "?WATCH wants");
    refused("?WATCH={\"alert\":true,}", "?WATCH wants");
    refused("?WATCH={\"alert\":true} x", "?WATCH wants");
    refused("?WATCH={\"alert\":true", "?WATCH wants");
    refused("?WATCH={\"alert\" true}", "?WATCH wants");
    refused("?WATCH={\"alert\":tru}", "?WATCH wants");
}

static void test_json(void)
{
    char b[256];
    ctl_json_t j;
    ctl_json_begin(&j, b, sizeof b);
    ctl_json_str(&j, "s", "a\"b\\c\n\x01\xc3\xa9");
    ctl_json_str(&j, "null", NULL);
    ctl_json_num(&j, "x", 0.1);
    ctl_json_num(&j, "inf", INFINITY);
    ctl_json_num(&j, "nan", NAN);
    ctl_json_int(&j, "i", -5);
    ctl_json_uint(&j, "u", 18446744073709551615ull);
    ctl_json_bool(&j, "t", true);
    ctl_json_bool(&j, "f", false);
    ctl_json_open(&j, "o");
    ctl_json_open(&j, "p");
    ctl_json_uint(&j, "k", 1);
    ctl_json_close(&j);
    ctl_json_open(&j, "q");                   /* closed by the end */
    int n = ctl_json_end(&j);
    CHECK_STR(b, "{\"s\":\"a\\\"b\\\\c\\u000a\\u0001\\u00c3\\u00a9\",\"null\":\"\","
                 "\"x\":0.10000000000000001,\"inf\":null,\"nan\":null,\"i\":-5,"
                 "\"u\":18446744073709551615,\"t\":true,\"f\":false,"
                 "\"o\":{\"p\":{\"k\":1},\"q\":{}}}\n");
    CHECK_EQ(n, (int)strlen(b));
    ctl_json_close(&j);                       /* nothing open: nothing happens */

    /* too deep: unusable */
    ctl_json_begin(&j, b, sizeof b);
    ctl_json_open(&j, "a");
    ctl_json_open(&j, "b");
    ctl_json_open(&j, "c");
    ctl_json_open(&j, "d");
    CHECK(j.overflow);
    CHECK_EQ(ctl_json_end(&j), -ENOSPC);
    CHECK(strstr(b, "object too long") != NULL);

    /* too long: the error object instead, or nothing in a tiny buffer */
    char small[60];
    ctl_json_begin(&j, small, sizeof small);
    ctl_json_str(&j, "k", "a long value that cannot fit in sixty bytes with its key");
    CHECK_EQ(ctl_json_end(&j), -ENOSPC);
    CHECK_STR(small, "{\"class\":\"ERROR\",\"error\":\"object too long\"}\n");
    char tiny[8] = "unused";
    ctl_json_begin(&j, tiny, 2u);
    CHECK(j.overflow);
    CHECK_EQ(ctl_json_end(&j), -ENOSPC);
    CHECK_STR(tiny, "unused");
    /* exactly full: "{}\n" in 4 bytes */
    ctl_json_begin(&j, tiny, 4u);
    CHECK_EQ(ctl_json_end(&j), 3);
    CHECK_STR(tiny, "{}\n");
}

static ins_snapshot_t S;

static void test_objects(void)
{
    char b[CTL_JSON_MAX];
    kit_boot(&kit_lines_port, 12u * 3600000u);
    kit_run(3);
    ins_snapshot_take(&S);
    int n = ctl_fmt_status(b, sizeof b, &S, 2u);
    CHECK(n > 0 && b[n - 1] == '\n');
    CHECK(strstr(b, "{\"class\":\"STATUS\",\"frame\":2,") == b);
    CHECK(strstr(b, "\"gmt\":\"12:00:00.005\"") != NULL);
    CHECK(strstr(b, "\"alerts_pending\":2,") != NULL);
    CHECK(strstr(b, "\"nav_mode\":\"AIDED\"") != NULL);
    CHECK(strstr(b, "\"sea_state\":3,") != NULL);
    CHECK(strstr(b, "\"link\":\"DOWN\"") != NULL);
    CHECK(strstr(b, "\"dx\":\"OFF\"") != NULL);
    CHECK(strstr(b, "\"counters\":{\"BYTES RX\":0,") != NULL);
    S.dx = (cmd_dx_state_t)7;                 /* out of range: ERROR, not past the table */
    S.sea_state = -1;
    S.db.v[PARAM_NAV_MODE] = 99.0;
    CHECK(ctl_fmt_status(b, sizeof b, &S, 0u) > 0);
    CHECK(strstr(b, "\"dx\":\"ERROR\"") != NULL && strstr(b, "\"sea_state\":0,") != NULL);
    CHECK(strstr(b, "\"nav_mode\":\"?\"") != NULL);
    CHECK_EQ(ctl_fmt_status(b, 200u, &S, 0u), -ENOSPC);

    n = ctl_fmt_params(b, sizeof b, &S);
    CHECK(n > 0 && strstr(b, "{\"class\":\"PARAMS\",") == b);
    CHECK(strstr(b, "\"params\":{\"HEAVE_AMP\":") != NULL);
    CHECK(strstr(b, "\"NAV_HEAVE_SIGMA\":") != NULL);
    n = ctl_fmt_link(b, sizeof b, &S);
    CHECK(n > 0 && strstr(b, "{\"class\":\"LINK\",") == b);
    CHECK(strstr(b, "\"state\":\"DOWN\",\"data_id\":0,\"counters\":{") != NULL);

    n = ctl_fmt_error(b, sizeof b, "why", "SHOW\"X", 6u);
    CHECK_STR(b, "{\"class\":\"REPLY\",\"ok\":false,\"error\":\"why\",\"line\":\"SHOW\\\"X\"}\n");
    char big[CTL_LINE_MAX + 10u];
    memset(big, 'y', sizeof big);
    CHECK(ctl_fmt_error(b, sizeof b, "long", big, sizeof big) > (int)CTL_LINE_MAX);
    con_close(&kit_con);
}

static void test_events(void)
{
    char b[CTL_JSON_MAX];
    uint32_t cls = 99u;
    evt_t e;
    memset(&e, 0, sizeof e);
    e.frame = 5;
    e.gmt_ms = 1000;
    e.kind = EVT_ALERT;
    e.code = ALERT_NAK_RECEIVED;
    CHECK(ctl_fmt_event(b, sizeof b, &e, 0, &cls) > 0);
    CHECK_EQ(cls, CTL_W_ALERT);
    CHECK_STR(b, "{\"class\":\"ALERT\",\"frame\":5,\"sim_s\":0.012800000000000001,"
                 "\"gmt\":\"00:00:01.000\",\"alert\":\"NAK Received from EC\",\"detail\":\"\"}\n");
    CHECK_EQ(ctl_fmt_event(b, sizeof b, &e, 1, &cls), 0);     /* no second object */
    CHECK_EQ(cls, 0u);
    e.code = 999;                                             /* beyond the table */
    CHECK(ctl_fmt_event(b, sizeof b, &e, 0, &cls) > 0);
    CHECK(strstr(b, "\"alert\":\"Invalid Entry\"") != NULL);
    e.code = ALERT_SELECT_RECEIVED;
    e.has_value = 1;
    e.value = 3.0;
    (void)snprintf(e.name, sizeof e.name, "DATA_ID");
    CHECK(ctl_fmt_event(b, sizeof b, &e, 0, &cls) > 0 && cls == CTL_W_ALERT);
    CHECK(ctl_fmt_event(b, sizeof b, &e, 1, &cls) > 0 && cls == CTL_W_SELECT);
    CHECK(strstr(b, "{\"class\":\"SELECT\",") == b && strstr(b, "\"data_id\":3}") != NULL);
    e.has_value = 0;
    CHECK(ctl_fmt_event(b, sizeof b, &e, 1, &cls) > 0 && strstr(b, "\"data_id\":0}") != NULL);

    memset(&e, 0, sizeof e);
    e.kind = EVT_DX;
    e.code = DX_EV_COMMS;
    (void)snprintf(e.text, sizeof e.text, "ENABLED");
    CHECK(ctl_fmt_event(b, sizeof b, &e, 0, &cls) > 0 && cls == CTL_W_LINK);
    CHECK(strstr(b, "{\"class\":\"LINK_STATE\",") == b && strstr(b, "\"state\":\"ENABLED\"}") != NULL);
    e.code = DX_EV_PARAM;                                     /* a DX record: not streamed */
    CHECK_EQ(ctl_fmt_event(b, sizeof b, &e, 0, &cls), 0);
    CHECK_EQ(cls, 0u);
    e.kind = EVT_DX_CTRL;
    e.code = EVT_DX_ON;
    (void)snprintf(e.text, sizeof e.text, "dx1.csv");
    CHECK(ctl_fmt_event(b, sizeof b, &e, 0, &cls) > 0 && cls == CTL_W_DX);
    CHECK(strstr(b, "\"state\":\"ON\",\"file\":\"dx1.csv\"}") != NULL);
    e.code = EVT_DX_OFF;
    CHECK(ctl_fmt_event(b, sizeof b, &e, 0, &cls) > 0 && strstr(b, "\"state\":\"OFF\"") != NULL);
    e.kind = EVT_REPLY;
    e.code = CMD_REPLY_SHOW;
    e.has_value = 1;
    e.value = 6.0;
    (void)snprintf(e.name, sizeof e.name, "SEA_STATE");
    e.text[0] = '\0';
    CHECK(ctl_fmt_event(b, sizeof b, &e, 0, &cls) > 0 && cls == CTL_W_REPLY);
    CHECK(strstr(b, "{\"class\":\"ANSWER\",") == b && strstr(b, "\"text\":\"SEA_STATE = 6") != NULL);
    e.kind = EVT_CONSOLE;
    CHECK_EQ(ctl_fmt_event(b, sizeof b, &e, 0, &cls), 0);
    CHECK_EQ(ctl_fmt_event(b, 20u, &e, 0, &cls), 0);
    e.kind = EVT_ALERT;
    CHECK_EQ(ctl_fmt_event(b, 20u, &e, 0, &cls), -ENOSPC);
}

/* ---- the INS's hooks ---- */

static int s_tapped, s_tapped_alerts;

static void tap(const evt_t *e)
{
    s_tapped++;
    s_tapped_alerts += e->kind == (uint8_t)EVT_ALERT ? 1 : 0;
}

static int s_hooked, s_hook_rc[8], s_hook_alert[8];
static uint64_t s_hook_frame[8];

static void hook(int rc, alert_id_t alert, uint64_t frame)
{
    if (s_hooked < 8) {
        s_hook_rc[s_hooked] = rc;
        s_hook_alert[s_hooked] = (int)alert;
        s_hook_frame[s_hooked] = frame;
    }
    s_hooked++;
}

static void test_results_and_tap(void)
{
    kit_boot(&kit_lines_port, 0u);
    static const ins_observer_t k_obs = {.line_done = hook, .event = tap};
    static const ins_observer_t k_none = {.line_done = NULL, .event = NULL};
    ins_set_observer(&k_obs);
    uint32_t a = 99, b = 99;
    CHECK_EQ(ins_submit_line_seq("SHOW SEA_STATE", &a), 0);
    CHECK_EQ(ins_submit_line_seq("SHOW NOPE", &b), 0);
    CHECK_EQ(a, 0u);                 /* numbered from ins_init */
    CHECK_EQ(b, 1u);
    CHECK_EQ(s_hooked, 0);
    kit_run(1);
    CHECK_EQ(s_hooked, 2);           /* in the order queued, at the frame that ran them */
    CHECK(s_hook_rc[0] == 0 && s_hook_alert[0] == (int)ALERT_COUNT && s_hook_frame[0] == 0u);
    CHECK(s_hook_rc[1] == CMD_E_REJECTED && s_hook_alert[1] == (int)ALERT_INVALID_SHOW);
    CHECK(s_tapped >= 2 && s_tapped_alerts >= 1);    /* every event drained went by the tap */
    /* the console's own lines count in the same order */
    CHECK_EQ(ins_submit_line("SHOW SEA_STATE"), 0);
    uint32_t c = 0;
    CHECK_EQ(ins_submit_line_seq("SHOW SEA_STATE", &c), 0);
    CHECK_EQ(c, 3u);
    /* a full queue: refused, no number taken */
    int full = 0;
    uint32_t d = 0, last = 0;
    for (int i = 0; i < 40 && full == 0; i++) {
        full = ins_submit_line_seq("SHOW SEA_STATE", &d) == -ENOSPC ? 1 : 0;
        last = full == 0 ? d : last;
    }
    CHECK_EQ(full, 1);
    kit_run(10);
    CHECK_EQ(s_hooked, (int)last + 1);
    CHECK_EQ(ins_submit_line_seq("SHOW SEA_STATE", &d), 0);
    CHECK_EQ(d, last + 1u);
    ins_set_observer(&k_none);       /* nobody told: the lines still run */
    int tapped = s_tapped;
    CHECK_EQ(ins_submit_line_seq("SHOW SEA_STATE", &d), 0);
    kit_run(1);
    CHECK_EQ(s_hooked, (int)last + 1);
    CHECK_EQ(s_tapped, tapped);
    ins_set_observer(NULL);
    CHECK_EQ(ins_submit_line_seq("SHOW SEA_STATE", &d), 0);
    kit_run(1);
    CHECK(ins_observer() == NULL);
    con_close(&kit_con);
}

/* EC TEST SPEC [settings] and EC TEST STOP: the mask, the settings and
 * every refusal */
static void test_parse_ectest(void)
{
    CHECK_EQ(parse("ec test ENABLE,rtr_ack"), 0);
    CHECK_EQ(L.kind, CTL_L_EC_TEST);
    CHECK_EQ(L.ect.cases, (1u << (unsigned)ectest_find("enable", 6)) |
                          (1u << (unsigned)ectest_find("rtr_ack", 7)));
    CHECK(!L.ect.stop && L.ect.junit[0] == '\0' && L.ect.wait_s == 0u && L.ect.repeat == 0u);
    CHECK_EQ(parse("EC TEST all JUNIT Run-1.xml wait 20  PERIOD 5 REPEAT 3 REPEAT_NAV 1 "), 0);
    CHECK_STR(L.ect.junit, "run-1.xml");        /* folded as DX names are */
    CHECK(L.ect.wait_s == 20u && L.ect.period_s == 5u && L.ect.repeat == 3u &&
          L.ect.repeat_nav == 1u);
    CHECK_EQ(parse("EC TEST all WAIT 1 WAIT 86400 PERIOD 3600 REPEAT 1000"), 0);
    CHECK(L.ect.wait_s == 86400u && L.ect.period_s == 3600u && L.ect.repeat == 1000u);
    CHECK_EQ(parse("EC TEST stop"), 0);
    CHECK(L.kind == CTL_L_EC_TEST && L.ect.stop);
    refused("EC TEST", "EC TEST wants all, case names");
    refused("EC TEST   \t", "EC TEST wants all, case names");
    refused("EC TEST STOP now", "EC TEST STOP takes nothing more");
    refused("EC TEST nosuch", "an unknown case name");
    refused("EC TEST enable,", "an unknown case name");
    refused("EC TEST enable,,rtr_ack", "an unknown case name");
    char many[600];
    (void)memset(many, 'a', sizeof many);
    (void)memcpy(many, "EC TEST ", 8);
    many[250] = '\0';
    refused(many, "an unknown case name");
    refused("EC TEST all JUNIT ../x.xml", "JUNIT wants a file name");
    refused("EC TEST all JUNIT .hidden", "JUNIT wants a file name");
    refused("EC TEST all JUNIT /tmp/x", "JUNIT wants a file name");
    refused("EC TEST all JUNIT abcdefghijabcdefghijabcdefghijabc", "JUNIT wants a file name");
    refused("EC TEST all JUNIT", "a setting without its value");
    refused("EC TEST all REPEAT", "a setting without its value");
    refused("EC TEST all LOUDLY", "settings are JUNIT NAME");
    refused("EC TEST all WAIT 0", "WAIT 1-86400 s");
    refused("EC TEST all WAIT 86401", "WAIT 1-86400 s");
    refused("EC TEST all PERIOD 3601", "PERIOD 1-3600 s");
    refused("EC TEST all REPEAT 1001", "REPEAT");
    refused("EC TEST all REPEAT_NAV 0", "REPEAT");
    refused("EC TEST all WAIT 2x", "WAIT 1-86400 s");
    refused("EC TEST all WAIT -1", "WAIT 1-86400 s");
    refused("EC TEST all LOUDLY 3", "settings are JUNIT NAME");
}

int main(void)
{
    test_parse_kinds();
    test_parse_refusals();
    test_parse_watch();
    test_parse_ectest();
    test_json();
    test_objects();
    test_events();
    test_results_and_tap();
    return tcheck_done();
}
