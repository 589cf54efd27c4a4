/* param.h - the parameter database (spec 3.2, 3.3.2.2, 3.5, Table 1, Table 3;
 * operator.md 4). Values in the units of Table 1: amplitudes deg or ft,
 * circular frequencies rad/s, phases and angles deg, speed kt. */
#ifndef PARAM_H
#define PARAM_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

typedef enum {
    /* Table 1, in its (alphabetical) order: SET, SHOW and the file */
    PARAM_HEAVE_AMP = 0,
    PARAM_HEAVE_FREQ,
    PARAM_HEAVE_PHASE,
    PARAM_LAC_A,
    PARAM_LAC_B,
    PARAM_LAC_C,
    PARAM_LIST,
    PARAM_PITCH_AMP,
    PARAM_PITCH_FREQ,
    PARAM_PITCH_PHASE,
    PARAM_ROLL_AMP,
    PARAM_ROLL_FREQ,
    PARAM_ROLL_PHASE,
    PARAM_SHIP_COURSE,
    PARAM_SURGE_AMP,
    PARAM_SURGE_FREQ,
    PARAM_SURGE_PHASE,
    PARAM_SWAY_AMP,
    PARAM_SWAY_FREQ,
    PARAM_SWAY_PHASE,
    PARAM_TRIM,
    PARAM_YAW_AMP,
    PARAM_YAW_FREQ,
    PARAM_YAW_PHASE,
    /* initial conditions: the parameter file only (operator.md 4) */
    PARAM_LATITUDE,
    PARAM_LONGITUDE,
    PARAM_SPEED,
    PARAM_SEA_STATE,
    /* the INS's navigation state (nav.h; docs/nmea-pcap.md): SET and the
     * file, after Table 1's (not one of the spec's parameters) */
    PARAM_NAV_MODE,
    PARAM_NAV_POS_SIGMA,
    PARAM_NAV_VEL_SIGMA,
    PARAM_NAV_HDG_SIGMA,
    PARAM_NAV_ROLL_SIGMA,
    PARAM_NAV_PITCH_SIGMA,
    PARAM_NAV_HEAVE_SIGMA,
    /* the INS error model (errm.h; docs/errors.md): SET and the file */
    PARAM_ERRORS,
    PARAM_GYRO_DRIFT_N,
    PARAM_GYRO_DRIFT_E,
    PARAM_GYRO_DRIFT_V,
    PARAM_ACCEL_BIAS_N,
    PARAM_ACCEL_BIAS_E,
    PARAM_GYRO_ARW,
    PARAM_ACCEL_VRW,
    PARAM_NAVSAT_INTERVAL,
    PARAM_NAVSAT_ACCURACY,
    PARAM_ALIGN_TIME,
    PARAM_ERR_SEED,
    PARAM_COUNT
} param_id_t;

/* the stage's mask holds one bit a parameter */
_Static_assert((int)PARAM_COUNT <= 64, "param_stage_t.mask: 64 parameters at most");

#define PARAM_TABLE1_COUNT ((int)PARAM_YAW_PHASE + 1)

#define PARAM_F_SET  0x1u   /* Table 1: SET-able by the operator */
#define PARAM_F_FILE 0x2u   /* may appear in the parameter file */
#define PARAM_F_INT  0x4u   /* whole numbers only */
#define PARAM_F_ENUM 0x8u   /* also a word (param_enum_parse): NAV_MODE */

/* NAV_MODE's values (nav.h names them nav_mode_t) */
#define PARAM_NAV_ALIGNING 0
#define PARAM_NAV_AIDED    1
#define PARAM_NAV_UNAIDED  2

typedef struct {
    const char *name;     /* upper case, as typed */
    const char *unit;     /* "FT", "DEG", "RAD/S", "KT", "" */
    double min, max;      /* legal range, inclusive */
    uint32_t flags;
} param_info_t;

typedef struct {
    double v[PARAM_COUNT];
} param_set_t;

/* Staged changes (SET before ENTER). */
typedef struct {
    double v[PARAM_COUNT];
    uint64_t mask;        /* bit i: PARAM i staged */
} param_stage_t;

#define PARAM_E_NAME   (-2001)  /* not a parameter name (or not allowed here) */
#define PARAM_E_NUMBER (-2002)  /* not a number */
#define PARAM_E_RANGE  (-2003)  /* outside the legal range */
#define PARAM_E_SYNTAX (-2004)  /* not NAME = VALUE */
#define PARAM_E_SEA    (-2005)  /* sea state not 1..7 */

#define PARAM_SEA_STATE_MIN 1
#define PARAM_SEA_STATE_MAX 7
#define PARAM_SEA_STATE_DEFAULT 3

const param_info_t *param_info(param_id_t id);
/* Look up an upper-case, blank-free name. Returns the id or PARAM_E_NAME. */
int param_lookup(const char *name);
/* Range (and integer) check. Returns 0 or PARAM_E_RANGE. */
int param_check(param_id_t id, double value);
/* Table 3 defaults for sea state 1..7 plus motion.md 8 initial conditions.
 * Returns 0 or PARAM_E_SEA. */
int param_defaults(param_set_t *out, int sea_state);

/* Stage a SET: checks the range now. Returns 0, PARAM_E_NAME (not SET-able)
 * or PARAM_E_RANGE. */
int param_stage(param_stage_t *st, param_id_t id, double value);
void param_stage_clear(param_stage_t *st);
bool param_stage_empty(const param_stage_t *st);
/* Apply the staged values to db (the database update, spec 3.5): each value
 * is range checked again; on_change is called for every applied parameter,
 * on_reject for every one refused. The stage is cleared. Returns the number
 * of parameters applied. */
typedef void (*param_cb_t)(void *ctx, param_id_t id, double value);
int param_commit(param_set_t *db, param_stage_t *st, param_cb_t on_change,
                 param_cb_t on_reject, void *ctx);

/* Parameter file (operator.md 4). */
typedef struct {
    int line;             /* 1-based line of the first error, 0 = none */
    int code;             /* PARAM_E_* */
    char name[32];        /* the parameter (or the text) at fault */
    double value;         /* the value, for PARAM_E_RANGE */
    bool beyond;          /* PARAM_E_RANGE: a number no double holds (value unset) */
} param_file_error_t;

/* Parse a whole parameter file held in memory. SEA_STATE is applied first,
 * whatever its line; then every other line in order (a later line wins).
 * default_sea_state is used when the file has no SEA_STATE line.
 * On error returns the PARAM_E_* code with err filled and leaves out as the
 * defaults of default_sea_state. */
int param_parse_file(const char *text, size_t len, int default_sea_state,
                     param_set_t *out, param_file_error_t *err);
const char *param_strerror(int code);

/* Enumerated parameters (PARAM_F_ENUM): the word for a value ("AIDED"),
 * or NULL when id is not enumerated or v names no word; and the value of
 * an upper-case word. Returns 0, PARAM_E_NAME (not enumerated) or
 * PARAM_E_NUMBER (no such word). */
const char *param_enum_name(param_id_t id, double v);
int param_enum_parse(param_id_t id, const char *word, double *v);

#endif
