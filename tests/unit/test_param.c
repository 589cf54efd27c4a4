/* test_param.c - the parameter database: Table 1 names and legal ranges,
 * Table 3 defaults for sea states 1-7 (and motion.md 8), staged changes
 * applied together at ENTER (spec 3.3.2.2, 3.5), and the parameter file of
 * operator.md 4 with its line-numbered errors. Tables 1 and 3 are typed in
 * again here from the specification, not read from param.c. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "alert.h"
#include "evt.h"
#include "ins.h"
#include "msg.h"
#include "param.h"
#include "tcheck.h"

typedef struct {
    const char *name;
    double lo, hi;
} t1_t;

/* Table 1 of the functional specification. */
static const t1_t k_table1[] = {
    {"HEAVE_AMP", 0, 11},     {"HEAVE_FREQ", 0, 0.4},  {"HEAVE_PHASE", 0, 360},
    {"LAC_A", -250, 250},     {"LAC_B", -25, 25},      {"LAC_C", -25, 25},
    {"LIST", -2, 2},          {"PITCH_AMP", 0, 3},     {"PITCH_FREQ", 0, 0.4},
    {"PITCH_PHASE", 0, 360},  {"ROLL_AMP", 0, 28.6},   {"ROLL_FREQ", 0, 0.4},
    {"ROLL_PHASE", 0, 360},   {"SHIP_COURSE", 0, 360}, {"SURGE_AMP", 0, 10},
    {"SURGE_FREQ", 0, 0.4},   {"SURGE_PHASE", 0, 360}, {"SWAY_AMP", 0, 15},
    {"SWAY_FREQ", 0, 0.4},    {"SWAY_PHASE", 0, 360},  {"TRIM", -2, 2},
    {"YAW_AMP", 0, 5},        {"YAW_FREQ", 0, 0.4},    {"YAW_PHASE", 0, 360},
};

/* Table 3, rows in the order of the specification, columns sea state 1-7. */
typedef struct {
    const char *name;
    double v[7];
} t3_t;
static const t3_t k_table3[] = {
    {"HEAVE_AMP", {0.0, 0.5, 0.8, 1.2, 2.1, 4.9, 10.7}},
    {"HEAVE_FREQ", {0.0, 0.21, 0.27, 0.32, 0.37, 0.37, 0.37}},
    {"HEAVE_PHASE", {0, 0, 0, 0, 0, 0, 0}},
    {"PITCH_AMP", {0.0, 0.2, 0.4, 0.7, 1.0, 1.7, 2.9}},
    {"PITCH_FREQ", {0.0, 0.21, 0.27, 0.32, 0.37, 0.37, 0.37}},
    {"PITCH_PHASE", {60, 60, 60, 60, 60, 60, 60}},
    {"ROLL_AMP", {0.0, 1.0, 3.0, 5.0, 13.4, 19.5, 28.6}},
    {"ROLL_FREQ", {0.0, 0.21, 0.27, 0.32, 0.37, 0.37, 0.37}},
    {"ROLL_PHASE", {120, 120, 120, 120, 120, 120, 120}},
    {"SWAY_AMP", {0.0, 1.0, 1.8, 2.6, 4.5, 7.9, 14.8}},
    {"SWAY_FREQ", {0.0, 0.21, 0.27, 0.32, 0.37, 0.37, 0.37}},
    {"SWAY_PHASE", {180, 180, 180, 180, 180, 180, 180}},
    {"YAW_AMP", {0.0, 0.3, 0.6, 0.9, 2.1, 3.2, 5.0}},
    {"YAW_FREQ", {0.0, 0.21, 0.27, 0.32, 0.37, 0.37, 0.37}},
    {"YAW_PHASE", {240, 240, 240, 240, 240, 240, 240}},
    {"SURGE_AMP", {0.0, 1.0, 1.9, 3.0, 3.2, 5.4, 9.7}},
    {"SURGE_FREQ", {0.0, 0.21, 0.27, 0.32, 0.37, 0.37, 0.37}},
    {"SURGE_PHASE", {300, 300, 300, 300, 300, 300, 300}},
};
/* motion.md 8: zero unless a file says otherwise */
static const char *k_zero_defaults[] = {"LIST", "TRIM", "LAC_A", "LAC_B", "LAC_C",
                                        "SHIP_COURSE", "LATITUDE", "LONGITUDE",
                                        "SPEED"};

static int id_of(const char *name)
{
    int id = param_lookup(name);
    if (id < 0) {
        fprintf(stderr, "no parameter %s\n", name);
    }
    CHECK(id >= 0);
    return id;
}

static void test_table1(void)
{
    size_t n = sizeof k_table1 / sizeof k_table1[0];
    CHECK_EQ(n, PARAM_TABLE1_COUNT);
    for (size_t i = 0; i < n; i++) {
        const t1_t *t = &k_table1[i];
        int id = id_of(t->name);
        if (id < 0) {
            continue;
        }
        const param_info_t *pi = param_info((param_id_t)id);
        CHECK_STR(pi->name, t->name);
        CHECK(pi->min == t->lo);
        CHECK(pi->max == t->hi);
        CHECK(pi->flags & PARAM_F_SET);
        CHECK(pi->flags & PARAM_F_FILE);
        /* inclusive ends; just outside refused; NaN refused */
        CHECK_EQ(param_check((param_id_t)id, t->lo), 0);
        CHECK_EQ(param_check((param_id_t)id, t->hi), 0);
        CHECK_EQ(param_check((param_id_t)id, (t->lo + t->hi) / 2), 0);
        CHECK_EQ(param_check((param_id_t)id, t->lo - 1e-9), PARAM_E_RANGE);
        CHECK_EQ(param_check((param_id_t)id, t->hi + 1e-9), PARAM_E_RANGE);
        CHECK_EQ(param_check((param_id_t)id, NAN), PARAM_E_RANGE);
        CHECK_EQ(param_check((param_id_t)id, INFINITY), PARAM_E_RANGE);
        /* SET-able */
        param_stage_t st;
        param_stage_clear(&st);
        CHECK_EQ(param_stage(&st, (param_id_t)id, t->hi), 0);
        CHECK_EQ(param_stage(&st, (param_id_t)id, t->hi + 1.0), PARAM_E_RANGE);
    }
    /* names are exact, upper case, blank free */
    CHECK_EQ(param_lookup("ROLL_AMP"), PARAM_ROLL_AMP);
    CHECK_EQ(param_lookup("roll_amp"), PARAM_E_NAME);
    CHECK_EQ(param_lookup("ROLL_AM"), PARAM_E_NAME);
    CHECK_EQ(param_lookup("ROLL_AMPS"), PARAM_E_NAME);
    CHECK_EQ(param_lookup(""), PARAM_E_NAME);
    CHECK(param_info((param_id_t)-1) == NULL);
    CHECK(param_info(PARAM_COUNT) == NULL);

    /* the file-only initial conditions are not SET-able (Table 1 only) */
    static const char *file_only[] = {"LATITUDE", "LONGITUDE", "SPEED", "SEA_STATE"};
    for (size_t i = 0; i < 4; i++) {
        int id = id_of(file_only[i]);
        if (id < 0) {
            continue;
        }
        const param_info_t *pi = param_info((param_id_t)id);
        CHECK(!(pi->flags & PARAM_F_SET));
        CHECK(pi->flags & PARAM_F_FILE);
        param_stage_t st;
        param_stage_clear(&st);
        CHECK_EQ(param_stage(&st, (param_id_t)id, 1.0), PARAM_E_NAME);
        CHECK(param_stage_empty(&st));
    }
    /* their ranges: motion.md 4 and 7, 1-7 whole sea states */
    CHECK_EQ(param_check(PARAM_LATITUDE, 89.99), 0);
    CHECK_EQ(param_check(PARAM_LATITUDE, -89.99), 0);
    CHECK_EQ(param_check(PARAM_LATITUDE, 89.991), PARAM_E_RANGE);
    CHECK_EQ(param_check(PARAM_LONGITUDE, -180.0), 0);
    CHECK_EQ(param_check(PARAM_LONGITUDE, 180.5), PARAM_E_RANGE);
    CHECK_EQ(param_check(PARAM_SPEED, 40.0), 0);
    CHECK_EQ(param_check(PARAM_SPEED, 40.01), PARAM_E_RANGE);
    CHECK_EQ(param_check(PARAM_SPEED, -0.01), PARAM_E_RANGE);
    CHECK_EQ(param_check(PARAM_SEA_STATE, 1.0), 0);
    CHECK_EQ(param_check(PARAM_SEA_STATE, 7.0), 0);
    CHECK_EQ(param_check(PARAM_SEA_STATE, 3.5), PARAM_E_RANGE);
    CHECK_EQ(param_check(PARAM_SEA_STATE, 0.0), PARAM_E_RANGE);
    CHECK_EQ(param_check(PARAM_SEA_STATE, 8.0), PARAM_E_RANGE);
}

static void check_table3(const param_set_t *p, int sea)
{
    for (size_t r = 0; r < sizeof k_table3 / sizeof k_table3[0]; r++) {
        int id = id_of(k_table3[r].name);
        if (id >= 0) {
            CHECK(p->v[id] == k_table3[r].v[sea - 1]);
        }
    }
    for (size_t i = 0; i < sizeof k_zero_defaults / sizeof k_zero_defaults[0]; i++) {
        int id = id_of(k_zero_defaults[i]);
        if (id >= 0) {
            CHECK(p->v[id] == 0.0);
        }
    }
    CHECK(p->v[PARAM_SEA_STATE] == (double)sea);
}

static void test_table3(void)
{
    for (int sea = 1; sea <= 7; sea++) {
        param_set_t p;
        memset(&p, 0x55, sizeof p);
        CHECK_EQ(param_defaults(&p, sea), 0);
        check_table3(&p, sea);
        /* every default is itself legal */
        for (int i = 0; i < PARAM_COUNT; i++) {
            CHECK_EQ(param_check((param_id_t)i, p.v[i]), 0);
        }
    }
    param_set_t p;
    CHECK_EQ(param_defaults(&p, 0), PARAM_E_SEA);
    CHECK_EQ(param_defaults(&p, 8), PARAM_E_SEA);
    CHECK_EQ(param_defaults(&p, -3), PARAM_E_SEA);
    CHECK_EQ(PARAM_SEA_STATE_DEFAULT, 3);
}

/* ---- staging: SET ... ENTER ---- */

typedef struct {
    int changed[PARAM_COUNT], rejected[PARAM_COUNT];
    int n_changed, n_rejected;
    double last[PARAM_COUNT];
} cb_log_t;

static void on_change(void *ctx, param_id_t id, double v)
{
    cb_log_t *l = ctx;
    l->changed[id]++;
    l->n_changed++;
    l->last[id] = v;
}

static void on_reject(void *ctx, param_id_t id, double v)
{
    cb_log_t *l = ctx;
    l->rejected[id]++;
    l->n_rejected++;
    l->last[id] = v;
}

static void test_staging(void)
{
    param_set_t db;
    CHECK_EQ(param_defaults(&db, 3), 0);
    param_set_t before = db;
    param_stage_t st;
    param_stage_clear(&st);
    CHECK(param_stage_empty(&st));
    CHECK_EQ(param_stage(&st, PARAM_ROLL_AMP, 10.0), 0);
    CHECK_EQ(param_stage(&st, PARAM_LAC_A, -100.0), 0);
    CHECK_EQ(param_stage(&st, PARAM_SHIP_COURSE, 270.0), 0);
    /* a refused SET stages nothing and keeps the others */
    CHECK_EQ(param_stage(&st, PARAM_YAW_AMP, 5.5), PARAM_E_RANGE);
    /* a later SET of the same name replaces the staged value */
    CHECK_EQ(param_stage(&st, PARAM_ROLL_AMP, 12.5), 0);
    CHECK(!param_stage_empty(&st));
    /* nothing changes before ENTER */
    CHECK(memcmp(&db, &before, sizeof db) == 0);

    cb_log_t log;
    memset(&log, 0, sizeof log);
    int applied = param_commit(&db, &st, on_change, on_reject, &log);
    CHECK_EQ(applied, 3);
    CHECK_EQ(log.n_changed, 3);
    CHECK_EQ(log.n_rejected, 0);
    CHECK_EQ(log.changed[PARAM_ROLL_AMP], 1);
    CHECK(log.last[PARAM_ROLL_AMP] == 12.5);
    CHECK(db.v[PARAM_ROLL_AMP] == 12.5);
    CHECK(db.v[PARAM_LAC_A] == -100.0);
    CHECK(db.v[PARAM_SHIP_COURSE] == 270.0);
    CHECK(db.v[PARAM_YAW_AMP] == before.v[PARAM_YAW_AMP]);
    /* everything else untouched; the stage is empty again */
    for (int i = 0; i < PARAM_COUNT; i++) {
        if (i != PARAM_ROLL_AMP && i != PARAM_LAC_A && i != PARAM_SHIP_COURSE) {
            CHECK(db.v[i] == before.v[i]);
        }
    }
    CHECK(param_stage_empty(&st));
    /* ENTER again with nothing staged changes nothing */
    memset(&log, 0, sizeof log);
    CHECK_EQ(param_commit(&db, &st, on_change, on_reject, &log), 0);
    CHECK_EQ(log.n_changed + log.n_rejected, 0);

    /* the database update checks every value again (spec 3.5): a staged
     * value that went bad is refused and reported, the others applied */
    param_stage_clear(&st);
    CHECK_EQ(param_stage(&st, PARAM_PITCH_AMP, 2.0), 0);
    CHECK_EQ(param_stage(&st, PARAM_TRIM, 1.0), 0);
    st.v[PARAM_TRIM] = 9.0;   /* corrupted after staging */
    memset(&log, 0, sizeof log);
    applied = param_commit(&db, &st, on_change, on_reject, &log);
    CHECK_EQ(applied, 1);
    CHECK_EQ(log.rejected[PARAM_TRIM], 1);
    CHECK(log.last[PARAM_TRIM] == 9.0);
    CHECK(db.v[PARAM_TRIM] == 0.0);
    CHECK(db.v[PARAM_PITCH_AMP] == 2.0);
    CHECK(param_stage_empty(&st));

    /* CANCEL: clearing discards everything staged */
    CHECK_EQ(param_stage(&st, PARAM_LIST, 1.5), 0);
    param_stage_clear(&st);
    CHECK(param_stage_empty(&st));
    param_set_t keep = db;
    CHECK_EQ(param_commit(&db, &st, NULL, NULL, NULL), 0);
    CHECK(memcmp(&db, &keep, sizeof db) == 0);

    /* every Table 1 parameter staged at once, applied together */
    param_stage_clear(&st);
    for (int i = 0; i < PARAM_TABLE1_COUNT; i++) {
        CHECK_EQ(param_stage(&st, (param_id_t)i, k_table1[i].hi), 0);
    }
    memset(&log, 0, sizeof log);
    CHECK_EQ(param_commit(&db, &st, on_change, NULL, &log), PARAM_TABLE1_COUNT);
    for (int i = 0; i < PARAM_TABLE1_COUNT; i++) {
        CHECK(db.v[i] == k_table1[i].hi);
        CHECK_EQ(log.changed[i], 1);
    }
}

/* ---- the parameter file ---- */

static int parse(const char *text, int def_sea, param_set_t *out, param_file_error_t *err)
{
    return param_parse_file(text, strlen(text), def_sea, out, err);
}

static void expect_error(const char *text, int code, int line, const char *name)
{
    param_set_t p;
    param_file_error_t err;
    memset(&err, 0, sizeof err);
    int rc = parse(text, 4, &p, &err);
    if (rc != code || err.line != line || strcmp(err.name, name) != 0) {
        fprintf(stderr, "file <<%s>>: rc %d line %d name \"%s\"; want %d, %d, \"%s\"\n",
                text, rc, err.line, err.name, code, line, name);
    }
    CHECK_EQ(rc, code);
    CHECK_EQ(err.code, code);
    CHECK_EQ(err.line, line);
    CHECK_STR(err.name, name);
    /* on error the output is the defaults of the default sea state */
    check_table3(&p, 4);
}

static void test_file_ok(void)
{
    param_set_t p;
    param_file_error_t err;
    /* empty file and comment-only file: the defaults */
    CHECK_EQ(parse("", 5, &p, &err), 0);
    check_table3(&p, 5);
    CHECK_EQ(err.line, 0);
    CHECK_EQ(parse("# nothing here\n\n   \t\n# SEA_STATE = 7\n", 2, &p, &err), 0);
    check_table3(&p, 2);

    /* case, blanks, tabs, comments, CRLF, no final newline */
    const char *f =
        "# a ship file\r\n"
        "  roll_amp = 5   # override\r\n"
        "\tLaC_a\t=\t-120.5\r\n"
        "S P E E D = 1 5\n"
        "latitude=-45.25\n"
        "LONGITUDE = 179.5\n"
        "ship_course = 359.9";
    CHECK_EQ(parse(f, 3, &p, &err), 0);
    CHECK(p.v[PARAM_ROLL_AMP] == 5.0);
    CHECK(p.v[PARAM_LAC_A] == -120.5);
    CHECK(p.v[PARAM_SPEED] == 15.0);
    CHECK(p.v[PARAM_LATITUDE] == -45.25);
    CHECK(p.v[PARAM_LONGITUDE] == 179.5);
    CHECK(p.v[PARAM_SHIP_COURSE] == 359.9);
    CHECK(p.v[PARAM_PITCH_AMP] == 0.4);      /* sea state 3 for the rest */
    CHECK(p.v[PARAM_SEA_STATE] == 3.0);

    /* SEA_STATE is applied first whatever its line: the override before it
     * is not lost, and the rest comes from its column */
    CHECK_EQ(parse("ROLL_AMP = 5\nYAW_PHASE = 10\n# then\nSEA_STATE = 6\n", 3, &p, &err), 0);
    CHECK(p.v[PARAM_ROLL_AMP] == 5.0);
    CHECK(p.v[PARAM_YAW_PHASE] == 10.0);
    CHECK(p.v[PARAM_SEA_STATE] == 6.0);
    CHECK(p.v[PARAM_ROLL_FREQ] == 0.37);
    CHECK(p.v[PARAM_HEAVE_AMP] == 4.9);
    CHECK(p.v[PARAM_YAW_AMP] == 3.2);
    CHECK(p.v[PARAM_PITCH_PHASE] == 60.0);
    /* and a file with only SEA_STATE is that column exactly */
    CHECK_EQ(parse("sea_state=7", 3, &p, &err), 0);
    check_table3(&p, 7);
    CHECK_EQ(parse("SEA_STATE = 1.0\n", 3, &p, &err), 0);
    check_table3(&p, 1);

    /* a later line wins */
    CHECK_EQ(parse("LIST = 1\nLIST = -1.5\n", 3, &p, &err), 0);
    CHECK(p.v[PARAM_LIST] == -1.5);

    /* every Table 1 name is accepted at both ends of its range */
    for (int i = 0; i < PARAM_TABLE1_COUNT; i++) {
        char line[160];
        snprintf(line, sizeof line, "%s = %.10g\n%s=%.10g\n", k_table1[i].name,
                 k_table1[i].hi, k_table1[i].name, k_table1[i].lo);
        CHECK_EQ(parse(line, 3, &p, &err), 0);
        CHECK(p.v[i] == k_table1[i].lo);
    }
}

static void test_file_errors(void)
{
    /* bad name: line number and the name as written (normalized) */
    expect_error("ROLL_AMP = 5\n\n# c\nrol_amp = 3\n", PARAM_E_NAME, 4, "ROL_AMP");
    expect_error("SEA_STATES = 3\n", PARAM_E_NAME, 1, "SEA_STATES");
    expect_error("TURN_RATE = 1\n", PARAM_E_NAME, 1, "TURN_RATE");
    /* bad numbers */
    expect_error("LIST = 0\nROLL_AMP = 5x\n", PARAM_E_NUMBER, 2, "ROLL_AMP");
    expect_error("ROLL_AMP =\n", PARAM_E_NUMBER, 1, "ROLL_AMP");
    expect_error("ROLL_AMP = 1e\n", PARAM_E_NUMBER, 1, "ROLL_AMP");
    /* numbers, out of range (not "not a number"), however large or small */
    expect_error("ROLL_AMP = 1e308\n", PARAM_E_RANGE, 1, "ROLL_AMP");
    expect_error("ROLL_AMP = 1e400\n", PARAM_E_RANGE, 1, "ROLL_AMP");
    expect_error("ROLL_AMP = 1e-400\n", PARAM_E_RANGE, 1, "ROLL_AMP");
    expect_error("SEA_STATE = 1e999\n", PARAM_E_SEA, 1, "SEA_STATE");
    expect_error("ROLL_AMP = 0x10\n", PARAM_E_NUMBER, 1, "ROLL_AMP");
    expect_error("ROLL_AMP = 1.2.3\n", PARAM_E_NUMBER, 1, "ROLL_AMP");
    expect_error("ROLL_AMP == 5\n", PARAM_E_NUMBER, 1, "ROLL_AMP");
    expect_error("ROLL_AMP = five\n", PARAM_E_NUMBER, 1, "ROLL_AMP");
    /* out of range, with the value */
    expect_error("\n\nROLL_AMP = 28.7\n", PARAM_E_RANGE, 3, "ROLL_AMP");
    expect_error("LAC_A = -250.001\n", PARAM_E_RANGE, 1, "LAC_A");
    expect_error("YAW_FREQ = 0.41\n", PARAM_E_RANGE, 1, "YAW_FREQ");
    expect_error("SPEED = 41\n", PARAM_E_RANGE, 1, "SPEED");
    expect_error("LATITUDE = 90\n", PARAM_E_RANGE, 1, "LATITUDE");
    expect_error("SHIP_COURSE = -1\n", PARAM_E_RANGE, 1, "SHIP_COURSE");
    /* sea state: 1-7, whole */
    expect_error("ROLL_AMP = 5\nSEA_STATE = 8\n", PARAM_E_SEA, 2, "SEA_STATE");
    expect_error("SEA_STATE = 2.5\n", PARAM_E_SEA, 1, "SEA_STATE");
    expect_error("SEA_STATE = 0\n", PARAM_E_SEA, 1, "SEA_STATE");
    /* not NAME = VALUE */
    expect_error("ROLL_AMP 5\n", PARAM_E_SYNTAX, 1, "ROLL_AMP5");
    expect_error("= 5\n", PARAM_E_SYNTAX, 1, "=5");
    /* the first error in line order is the one reported, even when a
     * SEA_STATE line comes after it */
    expect_error("ROLL_AMP = 99\nBOGUS = 1\nSEA_STATE = 9\n", PARAM_E_RANGE, 1, "ROLL_AMP");
    expect_error("LIST = 0\nBOGUS = 1\nSEA_STATE = 9\n", PARAM_E_NAME, 2, "BOGUS");
    /* a comment hides the rest of the line, including a would-be error */
    param_set_t p;
    param_file_error_t err;
    CHECK_EQ(parse("ROLL_AMP = 5 # = 99 BOGUS\n", 3, &p, &err), 0);
    CHECK(p.v[PARAM_ROLL_AMP] == 5.0);
    /* the value of a range error is reported */
    CHECK_EQ(parse("TRIM = -2.5\n", 3, &p, &err), PARAM_E_RANGE);
    CHECK(err.value == -2.5);
    /* CRLF does not disturb line numbers */
    expect_error("LIST = 0\r\nTRIM = 0\r\nLIST = 3\r\n", PARAM_E_RANGE, 3, "LIST");
    /* a line too long for the parser is an error, not a silent cut */
    char longline[400];
    memset(longline, 'A', sizeof longline);
    memcpy(longline + 390, " = 1\n", 6);
    CHECK_EQ(parse(longline, 3, &p, &err), PARAM_E_SYNTAX);
    CHECK_EQ(err.line, 1);
}

/* Through the application: the simulation does not start, and the alert
 * names the parameter (operator.md 3). */
static void test_ins_init_errors(void)
{
    const char *text = "SPEED = 10\nROLL_AMP = 40\n";
    ins_config_t cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.sea_state = 3;
    cfg.params_text = text;
    cfg.params_len = strlen(text);
    cfg.params_name = "ship.par";
    param_file_error_t perr;
    int rc = ins_init(&cfg, MSG_BW_IBIT_RUN, &perr);
    CHECK_EQ(rc, INS_E_PARAM);
    CHECK_EQ(perr.line, 2);
    CHECK_STR(perr.name, "ROLL_AMP");
    CHECK(perr.value == 40.0);
    evt_t e;
    int found = 0, init_complete = 0;
    while (evt_pop(&e)) {
        if (e.kind == EVT_ALERT && e.code == ALERT_INVALID_SET &&
            strcmp(e.name, "ROLL_AMP") == 0 && e.has_value && e.value == 40.0) {
            found++;
        }
        if (e.kind == EVT_ALERT && e.code == ALERT_PARAM_INIT_COMPLETE) {
            init_complete++;
        }
    }
    CHECK_EQ(found, 1);
    CHECK_EQ(init_complete, 0);

    /* a good file starts, "Parameter Initialization Complete" */
    text = "SEA_STATE = 5\nSPEED = 10\n";
    cfg.params_text = text;
    cfg.params_len = strlen(text);
    rc = ins_init(&cfg, MSG_BW_IBIT_RUN, &perr);
    CHECK_EQ(rc, 0);
    CHECK_EQ(ins_state()->sea_state, 5);
    CHECK(ins_state()->motion.s.speed_kt == 10.0);
    init_complete = 0;
    while (evt_pop(&e)) {
        if (e.kind == EVT_ALERT && e.code == ALERT_PARAM_INIT_COMPLETE) {
            init_complete++;
        }
    }
    CHECK_EQ(init_complete, 1);
    /* STATUS carries the sea state of the loaded defaults */
    CHECK_EQ((ins_status_word() & MSG_ST_SEA_MASK) >> MSG_ST_SEA_SHIFT, 5);

    /* no file and a bad sea state */
    cfg.params_text = NULL;
    cfg.params_len = 0;
    cfg.sea_state = 9;
    CHECK_EQ(ins_init(&cfg, MSG_BW_IBIT_RUN, &perr), INS_E_PARAM);
    CHECK_STR(perr.name, "SEA_STATE");
    while (evt_pop(&e)) {
    }
}

int main(void)
{
    test_table1();
    test_table3();
    test_staging();
    test_file_ok();
    test_file_errors();
    test_ins_init_errors();
    return tcheck_done();
}
