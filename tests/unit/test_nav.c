/* test_nav.c - the navigation state (nav.h) and its parameters (param.h
 * NAV_*): the defaults (a healthy INS: AIDED, the documented accuracies),
 * the mode's words both ways, a mode that is none (ALIGNING, claims
 * nothing), the parameter file with a word, SET by word and by number,
 * a word that is none refused with the words it takes, SHOW with the word
 * (also of a staged value), SHOW NAV beside SHOW ALL (each burst within
 * the board's event queue), and the state reaching the outputs: the NMEA
 * sample and the trace sample of the frames after ENTER. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "alert.h"
#include "cmd.h"
#include "evt.h"
#include "ins.h"
#include "nav.h"
#include "nmea_feed.h"
#include "tcheck.h"

static void test_defaults(void)
{
    param_set_t db;
    for (int sea = 1; sea <= 7; sea++) {
        CHECK_EQ(param_defaults(&db, sea), 0);
        nav_state_t n;
        CHECK_EQ(nav_state(&db, &n), 0);
        CHECK_EQ(n.mode, NAV_AIDED);
        CHECK(n.pos_m == 10.0 && n.vel_mps == 0.05 && n.hdg_deg == 0.05);
        CHECK(n.roll_deg == 0.02 && n.pitch_deg == 0.02 && n.heave_m == 0.05);
    }
    /* every default inside its own range */
    for (int i = PARAM_NAV_MODE; i <= PARAM_NAV_HEAVE_SIGMA; i++) {
        CHECK_EQ(param_check((param_id_t)i, db.v[i]), 0);
        CHECK(param_info((param_id_t)i)->flags & PARAM_F_SET);
        CHECK(param_info((param_id_t)i)->flags & PARAM_F_FILE);
    }
}

static void test_words(void)
{
    CHECK_STR(nav_mode_name(NAV_ALIGNING), "ALIGNING");
    CHECK_STR(nav_mode_name(NAV_AIDED), "AIDED");
    CHECK_STR(nav_mode_name(NAV_UNAIDED), "UNAIDED");
    CHECK_STR(nav_mode_name(NAV_MODE_COUNT), "?");
    CHECK(!nav_aligned(NAV_ALIGNING) && nav_aligned(NAV_AIDED) && nav_aligned(NAV_UNAIDED));
    CHECK(!nav_aided(NAV_ALIGNING) && nav_aided(NAV_AIDED) && !nav_aided(NAV_UNAIDED));
    double v = -1.0;
    CHECK_EQ(param_enum_parse(PARAM_NAV_MODE, "UNAIDED", &v), 0);
    CHECK(v == 2.0);
    CHECK_EQ(param_enum_parse(PARAM_NAV_MODE, "ALIGNING", &v), 0);
    CHECK(v == 0.0);
    CHECK_EQ(param_enum_parse(PARAM_NAV_MODE, "aided", &v), PARAM_E_NUMBER);  /* upper case only */
    CHECK_EQ(param_enum_parse(PARAM_NAV_MODE, "", &v), PARAM_E_NUMBER);
    CHECK_EQ(param_enum_parse(PARAM_ROLL_AMP, "AIDED", &v), PARAM_E_NAME);    /* not enumerated */
    CHECK(param_enum_name(PARAM_NAV_MODE, 1.0) != NULL);
    CHECK(param_enum_name(PARAM_NAV_MODE, 1.5) == NULL);
    CHECK(param_enum_name(PARAM_NAV_MODE, 3.0) == NULL);
    CHECK(param_enum_name(PARAM_NAV_MODE, -1.0) == NULL);
    CHECK(param_enum_name(PARAM_NAV_MODE, NAN) == NULL);
    CHECK(param_enum_name(PARAM_ROLL_AMP, 1.0) == NULL);
    /* the mode's range: whole numbers 0..2 */
    CHECK_EQ(param_check(PARAM_NAV_MODE, 2.0), 0);
    CHECK_EQ(param_check(PARAM_NAV_MODE, 1.5), PARAM_E_RANGE);
    CHECK_EQ(param_check(PARAM_NAV_MODE, 3.0), PARAM_E_RANGE);
    CHECK_EQ(param_check(PARAM_NAV_HDG_SIGMA, 9.999), 0);
    CHECK_EQ(param_check(PARAM_NAV_HDG_SIGMA, 10.0), PARAM_E_RANGE);   /* PASHR's field */
    CHECK_EQ(param_check(PARAM_NAV_POS_SIGMA, -0.1), PARAM_E_RANGE);
}

static void test_no_mode(void)
{
    param_set_t db;
    CHECK_EQ(param_defaults(&db, 3), 0);
    const double bad[] = {NAN, 3.0, -1.0, 0.5};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        db.v[PARAM_NAV_MODE] = bad[i];
        nav_state_t n;
        CHECK_EQ(nav_state(&db, &n), NAV_E_MODE);
        CHECK_EQ(n.mode, NAV_ALIGNING);     /* claims nothing */
        CHECK(n.hdg_deg == 0.05);           /* the accuracies still read */
    }
}

static void test_file(void)
{
    param_set_t p;
    param_file_error_t e;
    static const char ok[] = "nav_mode = unaided\nNAV_HDG_SIGMA = 0.5\nNAV_POS_SIGMA = 1852\n";
    CHECK_EQ(param_parse_file(ok, strlen(ok), 3, &p, &e), 0);
    CHECK(p.v[PARAM_NAV_MODE] == (double)NAV_UNAIDED);
    CHECK(p.v[PARAM_NAV_HDG_SIGMA] == 0.5 && p.v[PARAM_NAV_POS_SIGMA] == 1852.0);
    static const char num[] = "NAV_MODE = 0\n";
    CHECK_EQ(param_parse_file(num, strlen(num), 3, &p, &e), 0);
    CHECK(p.v[PARAM_NAV_MODE] == (double)NAV_ALIGNING);
    static const char word[] = "NAV_MODE = SIDEWAYS\n";
    CHECK_EQ(param_parse_file(word, strlen(word), 3, &p, &e), PARAM_E_NUMBER);
    CHECK_EQ(e.line, 1);
    CHECK_STR(e.name, "NAV_MODE");
    CHECK(p.v[PARAM_NAV_MODE] == (double)NAV_AIDED);   /* the defaults again */
    static const char far[] = "\nNAV_ROLL_SIGMA = 10\n";
    CHECK_EQ(param_parse_file(far, strlen(far), 3, &p, &e), PARAM_E_RANGE);
    CHECK_EQ(e.line, 2);
    /* a word is for an enumerated parameter only */
    static const char other[] = "ROLL_AMP = AIDED\n";
    CHECK_EQ(param_parse_file(other, strlen(other), 3, &p, &e), PARAM_E_NUMBER);
}

static uint64_t s_frame = 1;

/* a command; the first alert (or -1) into *text */
static int run(const char *line, char *text, size_t cap)
{
    evt_t e;
    while (evt_pop(&e)) {
    }
    int id = -1;
    (void)cmd_execute(line, s_frame++, NULL);
    while (evt_pop(&e)) {
        if (e.kind == EVT_ALERT && id < 0 && e.code != ALERT_PARAM_CHANGES_COMPLETED) {
            id = e.code;
            if (text != NULL) {
                snprintf(text, cap, "%s", e.text);
            }
        }
    }
    return id;
}

/* SHOW NAME's reply text */
static void show_is(const char *name, const char *want)
{
    char line[64];
    snprintf(line, sizeof line, "SHOW %s", name);
    evt_t e;
    while (evt_pop(&e)) {
    }
    CHECK_EQ(cmd_execute(line, s_frame++, NULL), 0);
    int n = 0;
    while (evt_pop(&e)) {
        if (e.kind == EVT_REPLY && strcmp(e.name, name) == 0) {
            n++;
            if (strcmp(e.text, want) != 0) {
                tcheck_fail(__FILE__, __LINE__, "SHOW %s: \"%s\", want \"%s\"", name, e.text, want);
            } else {
                tcheck_pass();
            }
        }
    }
    CHECK_EQ(n, 1);
}

/* SHOW ALL / SHOW NAV: the replies (names) and every event of the burst:
 * each must fit the board's event queue (32) */
static void show_burst(const char *line, int *replies, int *navs, int *events)
{
    evt_t e;
    while (evt_pop(&e)) {
    }
    CHECK_EQ(cmd_execute(line, s_frame++, NULL), 0);
    *replies = *navs = *events = 0;
    while (evt_pop(&e)) {
        (*events)++;
        if (e.kind == EVT_REPLY) {
            (*replies)++;
            *navs += strncmp(e.name, "NAV_", 4) == 0;
        }
    }
}

static nmea_sample_t s_store[64];

static void test_commands_and_outputs(void)
{
    ins_config_t cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.sea_state = 3;
    cfg.trace_every = 1;
    CHECK_EQ(ins_init(&cfg, 0, NULL), 0);
    CHECK_EQ(nmea_feed_init(s_store, 64, 20000), 0);
    show_is("NAV_MODE", "AIDED");
    show_is("NAV_HDG_SIGMA", "DEG");
    int replies, navs, events;
    show_burst("SHOW ALL", &replies, &navs, &events);
    CHECK_EQ(replies, (int)PARAM_NAV_MODE);     /* the specification's 28 */
    CHECK_EQ(navs, 0);
    CHECK(events <= 32);
    show_burst("SHOW NAV", &replies, &navs, &events);
    CHECK_EQ(replies, 7);
    CHECK_EQ(navs, 7);
    CHECK(events <= 32);
    char why[EVT_TEXT_LEN];
    CHECK_EQ(run("SET NAV_MODE = SIDEWAYS", why, sizeof why), ALERT_INVALID_SET);
    CHECK_STR(why, "expected ALIGNING, AIDED or UNAIDED");
    CHECK_EQ(run("SET NAV_MODE = 3", why, sizeof why), ALERT_INVALID_SET);
    CHECK(strstr(why, "out of range [0, 2]") != NULL);
    CHECK_EQ(run("SET NAV_HDG_SIGMA = 12", why, sizeof why), ALERT_INVALID_SET);
    CHECK_EQ(run("set nav_mode = unaided", NULL, 0), -1);     /* the line is upper-cased */
    CHECK_EQ(run("SET NAV_ROLL_SIGMA = 0.5", NULL, 0), -1);
    show_is("NAV_MODE", "AIDED (staged UNAIDED)");
    CHECK(ins_state()->db.v[PARAM_NAV_MODE] == (double)NAV_AIDED);   /* not before ENTER */
    CHECK_EQ(run("ENTER", NULL, 0), -1);
    CHECK(ins_state()->db.v[PARAM_NAV_MODE] == (double)NAV_UNAIDED);
    show_is("NAV_MODE", "UNAIDED");

    /* the outputs of the frames from now on */
    trace_sample_t t;
    while (ins_trace_pop(&t)) {
    }
    nmea_sample_t s;
    while (nmea_feed_pop(&s)) {
    }
    int samples = 0, bad = 0, traced = 0;
    for (int i = 0; i < 200; i++) {
        ins_frame(NULL, s_frame++);
        while (nmea_feed_pop(&s)) {
            samples++;
            bad += s.nav_mode != (uint8_t)NAV_UNAIDED || s.roll_sigma_deg != 0.5 ||
                   s.pitch_sigma_deg != 0.02 || s.hdg_sigma_deg != 0.05;
        }
        while (ins_trace_pop(&t)) {
            traced++;
            bad += t.nav_mode != (uint8_t)NAV_UNAIDED;
        }
    }
    CHECK(samples >= 4);
    CHECK(traced >= 190);
    CHECK_EQ(bad, 0);
    /* by number too: 1 is AIDED */
    CHECK_EQ(run("SET NAV_MODE = 1", NULL, 0), -1);
    CHECK_EQ(run("ENTER", NULL, 0), -1);
    show_is("NAV_MODE", "AIDED");
}

int main(void)
{
    test_defaults();
    test_words();
    test_no_mode();
    test_file();
    test_commands_and_outputs();
    return tcheck_done();
}
