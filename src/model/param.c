/* param.c - parameter database, staging and the parameter file (param.h). */
#include "param.h"

#include <errno.h>
#include <string.h>

#include "txt.h"

#define S PARAM_F_SET
#define F PARAM_F_FILE

static const param_info_t k_info[PARAM_COUNT] = {
    [PARAM_HEAVE_AMP]   = {"HEAVE_AMP", "FT", 0.0, 11.0, S | F},
    [PARAM_HEAVE_FREQ]  = {"HEAVE_FREQ", "RAD/S", 0.0, 0.4, S | F},
    [PARAM_HEAVE_PHASE] = {"HEAVE_PHASE", "DEG", 0.0, 360.0, S | F},
    [PARAM_LAC_A]       = {"LAC_A", "FT", -250.0, 250.0, S | F},
    [PARAM_LAC_B]       = {"LAC_B", "FT", -25.0, 25.0, S | F},
    [PARAM_LAC_C]       = {"LAC_C", "FT", -25.0, 25.0, S | F},
    [PARAM_LIST]        = {"LIST", "DEG", -2.0, 2.0, S | F},
    [PARAM_PITCH_AMP]   = {"PITCH_AMP", "DEG", 0.0, 3.0, S | F},
    [PARAM_PITCH_FREQ]  = {"PITCH_FREQ", "RAD/S", 0.0, 0.4, S | F},
    [PARAM_PITCH_PHASE] = {"PITCH_PHASE", "DEG", 0.0, 360.0, S | F},
    [PARAM_ROLL_AMP]    = {"ROLL_AMP", "DEG", 0.0, 28.6, S | F},
    [PARAM_ROLL_FREQ]   = {"ROLL_FREQ", "RAD/S", 0.0, 0.4, S | F},
    [PARAM_ROLL_PHASE]  = {"ROLL_PHASE", "DEG", 0.0, 360.0, S | F},
    [PARAM_SHIP_COURSE] = {"SHIP_COURSE", "DEG", 0.0, 360.0, S | F},
    [PARAM_SURGE_AMP]   = {"SURGE_AMP", "FT", 0.0, 10.0, S | F},
    [PARAM_SURGE_FREQ]  = {"SURGE_FREQ", "RAD/S", 0.0, 0.4, S | F},
    [PARAM_SURGE_PHASE] = {"SURGE_PHASE", "DEG", 0.0, 360.0, S | F},
    [PARAM_SWAY_AMP]    = {"SWAY_AMP", "FT", 0.0, 15.0, S | F},
    [PARAM_SWAY_FREQ]   = {"SWAY_FREQ", "RAD/S", 0.0, 0.4, S | F},
    [PARAM_SWAY_PHASE]  = {"SWAY_PHASE", "DEG", 0.0, 360.0, S | F},
    [PARAM_TRIM]        = {"TRIM", "DEG", -2.0, 2.0, S | F},
    [PARAM_YAW_AMP]     = {"YAW_AMP", "DEG", 0.0, 5.0, S | F},
    [PARAM_YAW_FREQ]    = {"YAW_FREQ", "RAD/S", 0.0, 0.4, S | F},
    [PARAM_YAW_PHASE]   = {"YAW_PHASE", "DEG", 0.0, 360.0, S | F},
    /* ship position is held inside +-89.99 deg (motion.md 7) */
    [PARAM_LATITUDE]    = {"LATITUDE", "DEG", -89.99, 89.99, F},
    [PARAM_LONGITUDE]   = {"LONGITUDE", "DEG", -180.0, 180.0, F},
    [PARAM_SPEED]       = {"SPEED", "KT", 0.0, 40.0, F},
    [PARAM_SEA_STATE]   = {"SEA_STATE", "", 1.0, 7.0, F | PARAM_F_INT},
    /* the navigation state (nav.h): one-sigma accuracies; the angles to
     * 9.999 deg, the most PASHR's fields hold (docs/nmea-pcap.md) */
    [PARAM_NAV_MODE]        = {"NAV_MODE", "", 0.0, 2.0, S | F | PARAM_F_INT | PARAM_F_ENUM},
    [PARAM_NAV_POS_SIGMA]   = {"NAV_POS_SIGMA", "M", 0.0, 10000.0, S | F},
    [PARAM_NAV_VEL_SIGMA]   = {"NAV_VEL_SIGMA", "M/S", 0.0, 100.0, S | F},
    [PARAM_NAV_HDG_SIGMA]   = {"NAV_HDG_SIGMA", "DEG", 0.0, 9.999, S | F},
    [PARAM_NAV_ROLL_SIGMA]  = {"NAV_ROLL_SIGMA", "DEG", 0.0, 9.999, S | F},
    [PARAM_NAV_PITCH_SIGMA] = {"NAV_PITCH_SIGMA", "DEG", 0.0, 9.999, S | F},
    [PARAM_NAV_HEAVE_SIGMA] = {"NAV_HEAVE_SIGMA", "M", 0.0, 10.0, S | F},
    /* the error model (docs/errors.md, the parameters: ranges and why) */
    [PARAM_ERRORS]          = {"ERRORS", "", 0.0, 1.0, S | F | PARAM_F_INT},
    [PARAM_GYRO_DRIFT_N]    = {"GYRO_DRIFT_N", "DEG/H", -1.0, 1.0, S | F},
    [PARAM_GYRO_DRIFT_E]    = {"GYRO_DRIFT_E", "DEG/H", -1.0, 1.0, S | F},
    [PARAM_GYRO_DRIFT_V]    = {"GYRO_DRIFT_V", "DEG/H", -1.0, 1.0, S | F},
    [PARAM_ACCEL_BIAS_N]    = {"ACCEL_BIAS_N", "UG", -1000.0, 1000.0, S | F},
    [PARAM_ACCEL_BIAS_E]    = {"ACCEL_BIAS_E", "UG", -1000.0, 1000.0, S | F},
    [PARAM_GYRO_ARW]        = {"GYRO_ARW", "DEG/RTH", 0.0, 0.1, S | F},
    [PARAM_ACCEL_VRW]       = {"ACCEL_VRW", "FT/S/RTH", 0.0, 1.0, S | F},
    [PARAM_NAVSAT_INTERVAL] = {"NAVSAT_INTERVAL", "S", 0.0, 86400.0, S | F},
    [PARAM_NAVSAT_ACCURACY] = {"NAVSAT_ACCURACY", "FT", 0.0, 32808.0, S | F},
    [PARAM_ALIGN_TIME]      = {"ALIGN_TIME", "S", 0.0, 86400.0, S | F},
    [PARAM_ERR_SEED]        = {"ERR_SEED", "", 0.0, 4294967295.0, S | F | PARAM_F_INT},
};

/* NAV_MODE's words, by value */
static const char *const k_nav_words[PARAM_NAV_UNAIDED + 1] = {
    [PARAM_NAV_ALIGNING] = "ALIGNING",
    [PARAM_NAV_AIDED] = "AIDED",
    [PARAM_NAV_UNAIDED] = "UNAIDED",
};

/* The default navigation state: a healthy INS, navigating, aided by GPS,
 * with accuracies representative of a marine ring-laser-gyro INS of the
 * AN/WSN-5 class (docs/nmea-pcap.md, the navigation state, says where
 * they come from). */
static const struct {
    param_id_t id;
    double v;
} k_nav_defaults[] = {
    {PARAM_NAV_MODE, (double)PARAM_NAV_AIDED},
    {PARAM_NAV_POS_SIGMA, 10.0},
    {PARAM_NAV_VEL_SIGMA, 0.05},
    {PARAM_NAV_HDG_SIGMA, 0.05},
    {PARAM_NAV_ROLL_SIGMA, 0.02},
    {PARAM_NAV_PITCH_SIGMA, 0.02},
    {PARAM_NAV_HEAVE_SIGMA, 0.05},
    /* the error model: off; the figures of docs/errors.md (a navigation
     * grade RLG INS: assumptions, not a published AN/WSN-5 datum) */
    {PARAM_ERRORS, 0.0},
    {PARAM_GYRO_DRIFT_N, 0.003},
    {PARAM_GYRO_DRIFT_E, 0.003},
    {PARAM_GYRO_DRIFT_V, 0.003},
    {PARAM_ACCEL_BIAS_N, 25.0},
    {PARAM_ACCEL_BIAS_E, 25.0},
    {PARAM_GYRO_ARW, 0.001},
    {PARAM_ACCEL_VRW, 0.001},
    {PARAM_NAVSAT_INTERVAL, 0.0},
    {PARAM_NAVSAT_ACCURACY, 30.0},
    {PARAM_ALIGN_TIME, 600.0},
    {PARAM_ERR_SEED, 1.0},
};

#undef S
#undef F

/* Table 3 (appendix 12), columns sea state 1..7. */
enum { T3_A, T3_W, T3_P };
static const double k_heave[3][7] = {
    {0.0, 0.5, 0.8, 1.2, 2.1, 4.9, 10.7},
    {0.0, 0.21, 0.27, 0.32, 0.37, 0.37, 0.37},
    {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0}};
static const double k_pitch[3][7] = {
    {0.0, 0.2, 0.4, 0.7, 1.0, 1.7, 2.9},
    {0.0, 0.21, 0.27, 0.32, 0.37, 0.37, 0.37},
    {60.0, 60.0, 60.0, 60.0, 60.0, 60.0, 60.0}};
static const double k_roll[3][7] = {
    {0.0, 1.0, 3.0, 5.0, 13.4, 19.5, 28.6},
    {0.0, 0.21, 0.27, 0.32, 0.37, 0.37, 0.37},
    {120.0, 120.0, 120.0, 120.0, 120.0, 120.0, 120.0}};
static const double k_sway[3][7] = {
    {0.0, 1.0, 1.8, 2.6, 4.5, 7.9, 14.8},
    {0.0, 0.21, 0.27, 0.32, 0.37, 0.37, 0.37},
    {180.0, 180.0, 180.0, 180.0, 180.0, 180.0, 180.0}};
static const double k_yaw[3][7] = {
    {0.0, 0.3, 0.6, 0.9, 2.1, 3.2, 5.0},
    {0.0, 0.21, 0.27, 0.32, 0.37, 0.37, 0.37},
    {240.0, 240.0, 240.0, 240.0, 240.0, 240.0, 240.0}};
static const double k_surge[3][7] = {
    {0.0, 1.0, 1.9, 3.0, 3.2, 5.4, 9.7},
    {0.0, 0.21, 0.27, 0.32, 0.37, 0.37, 0.37},
    {300.0, 300.0, 300.0, 300.0, 300.0, 300.0, 300.0}};

const param_info_t *param_info(param_id_t id)
{
    if ((unsigned)id >= (unsigned)PARAM_COUNT) {
        return NULL;
    }
    return &k_info[id];
}

int param_lookup(const char *name)
{
    for (int i = 0; i < (int)PARAM_COUNT; i++) {
        if (strcmp(k_info[i].name, name) == 0) {
            return i;
        }
    }
    return PARAM_E_NAME;
}

int param_check(param_id_t id, double value)
{
    const param_info_t *pi = param_info(id);
    if (pi == NULL) {
        return PARAM_E_NAME;
    }
    /* written so that NaN fails */
    if (!(value >= pi->min && value <= pi->max)) {
        return PARAM_E_RANGE;
    }
    if ((pi->flags & PARAM_F_INT) && value != (double)(int64_t)value) {
        return PARAM_E_RANGE;
    }
    return 0;
}

static void load_sine(param_set_t *p, param_id_t amp, const double t[3][7], int col)
{
    p->v[amp] = t[T3_A][col];
    p->v[(unsigned)amp + 1u] = t[T3_W][col];
    p->v[(unsigned)amp + 2u] = t[T3_P][col];
}

int param_defaults(param_set_t *out, int sea_state)
{
    if (sea_state < PARAM_SEA_STATE_MIN || sea_state > PARAM_SEA_STATE_MAX) {
        return PARAM_E_SEA;
    }
    int c = sea_state - 1;
    (void)memset(out, 0, sizeof *out);
    load_sine(out, PARAM_HEAVE_AMP, k_heave, c);
    load_sine(out, PARAM_PITCH_AMP, k_pitch, c);
    load_sine(out, PARAM_ROLL_AMP, k_roll, c);
    load_sine(out, PARAM_SURGE_AMP, k_surge, c);
    load_sine(out, PARAM_SWAY_AMP, k_sway, c);
    load_sine(out, PARAM_YAW_AMP, k_yaw, c);
    /* motion.md 8: list, trim, lever arm, course, position, speed all zero */
    out->v[PARAM_SEA_STATE] = (double)sea_state;
    for (size_t i = 0; i < sizeof k_nav_defaults / sizeof k_nav_defaults[0]; i++) {
        out->v[k_nav_defaults[i].id] = k_nav_defaults[i].v;
    }
    return 0;
}

int param_stage(param_stage_t *st, param_id_t id, double value)
{
    const param_info_t *pi = param_info(id);
    if (pi == NULL || !(pi->flags & PARAM_F_SET)) {
        return PARAM_E_NAME;
    }
    int rc = param_check(id, value);
    if (rc != 0) {
        return rc;
    }
    st->v[id] = value;
    st->mask |= (uint64_t)1 << (unsigned)id;
    return 0;
}

void param_stage_clear(param_stage_t *st)
{
    st->mask = 0;
}

bool param_stage_empty(const param_stage_t *st)
{
    return st->mask == 0u;
}

int param_commit(param_set_t *db, param_stage_t *st, param_cb_t on_change,
                 param_cb_t on_reject, void *ctx)
{
    int applied = 0;
    for (int i = 0; i < (int)PARAM_COUNT; i++) {
        if ((st->mask & ((uint64_t)1 << (unsigned)i)) == 0u) {
            continue;
        }
        if (param_check((param_id_t)i, st->v[i]) != 0) {
            if (on_reject != NULL) {
                on_reject(ctx, (param_id_t)i, st->v[i]);
            }
            continue;
        }
        db->v[i] = st->v[i];
        applied++;
        if (on_change != NULL) {
            on_change(ctx, (param_id_t)i, st->v[i]);
        }
    }
    st->mask = 0;
    return applied;
}

const char *param_strerror(int code)
{
    switch (code) {
    case 0: return "ok";
    case PARAM_E_NAME: return "unknown parameter name";
    case PARAM_E_NUMBER: return "not a number";
    case PARAM_E_RANGE: return "value out of range";
    case PARAM_E_SYNTAX: return "expected NAME = VALUE";
    case PARAM_E_SEA: return "sea state must be a whole number from 1 to 7";
    default: return "unknown parameter error";
    }
}

const char *param_enum_name(param_id_t id, double v)
{
    const char *name = NULL;
    const size_t n = sizeof k_nav_words / sizeof k_nav_words[0];
    /* written so that NaN names nothing */
    if (id == PARAM_NAV_MODE && v >= 0.0 && v < (double)n && v == (double)(long)v) {
        name = k_nav_words[(size_t)v];
    }
    return name;
}

int param_enum_parse(param_id_t id, const char *word, double *v)
{
    if (id != PARAM_NAV_MODE) {
        return PARAM_E_NAME;
    }
    for (size_t i = 0; i < sizeof k_nav_words / sizeof k_nav_words[0]; i++) {
        if (strcmp(k_nav_words[i], word) == 0) {
            *v = (double)i;
            return 0;
        }
    }
    return PARAM_E_NUMBER;
}

/* One line, normalized. Returns 0 with *id and *value, 1 for a blank line,
 * or a PARAM_E_ code with err->name filled. */
static int parse_line(const char *line, size_t n, int *id, double *value,
                      param_file_error_t *err)
{
    char buf[96];
    size_t cut = n;
    for (size_t i = 0; i < n; i++) {
        if (line[i] == '#') {
            cut = i;
            break;
        }
    }
    int len = txt_normalize(line, cut, buf, sizeof buf);
    if (len < 0) {
        (void)txt_copy(err->name, sizeof err->name, "(line too long)");
        return PARAM_E_SYNTAX;
    }
    if (len == 0) {
        return 1;
    }
    char *eq = strchr(buf, '=');
    if (eq == NULL || eq == buf) {
        (void)txt_copy(err->name, sizeof err->name, buf);
        return PARAM_E_SYNTAX;
    }
    *eq = '\0';
    (void)txt_copy(err->name, sizeof err->name, buf);
    int pid = param_lookup(buf);
    if (pid < 0 || !(k_info[pid].flags & PARAM_F_FILE)) {
        return PARAM_E_NAME;
    }
    const char *num = eq + 1;
    int nr = txt_parse_number(num, strlen(num), value);
    if (nr != 0 && (k_info[pid].flags & PARAM_F_ENUM) != 0u &&
        param_enum_parse((param_id_t)pid, num, value) == 0) {
        nr = 0;     /* NAV_MODE = UNAIDED */
    }
    if (nr == -ERANGE) {
        /* a number, but beyond what a double holds: out of every range */
        err->value = 0.0;
        err->beyond = true;
        return pid == (int)PARAM_SEA_STATE ? PARAM_E_SEA : PARAM_E_RANGE;
    }
    if (nr != 0) {
        return PARAM_E_NUMBER;
    }
    err->value = *value;
    if (param_check((param_id_t)pid, *value) != 0) {
        return pid == (int)PARAM_SEA_STATE ? PARAM_E_SEA : PARAM_E_RANGE;
    }
    *id = pid;
    return 0;
}

/* Walk the lines; pass 0 applies SEA_STATE only, pass 1 everything else. */
static int file_pass(const char *text, size_t len, int pass, param_set_t *out,
                     param_file_error_t *err)
{
    size_t pos = 0, n;
    const char *line;
    int lineno = 0;
    while (txt_next_line(text, len, &pos, &line, &n)) {
        lineno++;
        int id = -1;
        double v = 0.0;
        int rc = parse_line(line, n, &id, &v, err);
        if (rc < 0) {
            err->line = lineno;
            err->code = rc;
            return rc;
        }
        if (rc == 0) {
            if (pass == 0 && id == (int)PARAM_SEA_STATE) {
                (void)param_defaults(out, (int)v);
            } else if (pass == 1 && id != (int)PARAM_SEA_STATE) {
                out->v[id] = v;
            } else { /* otherwise nothing to do */ }
        }
    }
    return 0;
}

int param_parse_file(const char *text, size_t len, int default_sea_state,
                     param_set_t *out, param_file_error_t *err)
{
    (void)memset(err, 0, sizeof *err);
    int rc = param_defaults(out, default_sea_state);
    if (rc != 0) {
        err->code = rc;
        (void)txt_copy(err->name, sizeof err->name, "SEA_STATE");
        return rc;
    }
    rc = file_pass(text, len, 0, out, err);
    if (rc == 0) {
        rc = file_pass(text, len, 1, out, err);
    }
    if (rc != 0) {
        (void)param_defaults(out, default_sea_state);
    }
    return rc;
}
