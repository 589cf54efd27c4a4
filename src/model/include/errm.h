/* errm.h - the INS error model (docs/errors.md): the error of what the INS
 * reports against the ship's true motion. Two horizontal Schuler loops
 * (position, velocity and tilt errors driven by accelerometer bias and gyro
 * drift), the azimuth error driven by the vertical gyro's drift, the
 * Earth-rate coupling of the three (the 24-hour terms), the gyro's angle
 * random walk and the accelerometers' velocity random walk as seeded noise
 * (errm's own PRNG: the same bits on every IEEE-754 machine), NAVSAT fixes,
 * EM-log damping and the alignment of RESET GYRO.
 *
 * Units: position error ft (north, east), velocity error ft/s, angles rad
 * inside the state (deg in the reports), time s. One step of
 * ERRM_STEP_FRAMES frames (1.024 s), done in ERRM_SLICES slices, one in
 * each call of the model's row (errm_slice; ins.c skips a frame that built
 * a message), so that no frame carries more than a few dozen soft-float
 * operations of it.
 * The frame context owns the state. */
#ifndef ERRM_H
#define ERRM_H

#include <stdbool.h>
#include <stdint.h>

#include "param.h"

#define ERRM_STEP_FRAMES 400u           /* frames of one step: 1.024 s */
#define ERRM_STEP_S      1.024
#define ERRM_SLICES      12u            /* row calls a step is spread over */
#define ERRM_G_FPS2      32.174         /* gravity at sea level, ft/s^2 */
#define ERRM_WIE_RPS     7.292115e-5    /* the Earth's rate, rad/s (WGS-84) */
#define ERRM_DAMP_ZETA   0.5            /* EM-log damping ratio of the Schuler loop */
#define ERRM_MANUAL_WINDOW_S 600.0      /* aided after a manual fix, NAVSAT_INTERVAL 0 */
#define ERRM_TILT0_DEG   0.02           /* roll, pitch sigma right after the alignment */
#define ERRM_HDG0_DEG    0.05           /* heading sigma right after the alignment */
#define ERRM_ACC_MAX_FT  32808.0        /* a fix's accuracy: 10 km at most */

/* the state vector */
enum { ERRM_PN, ERRM_PE, ERRM_VN, ERRM_VE, ERRM_TN, ERRM_TE, ERRM_TD, ERRM_VIN, ERRM_VIE,
       ERRM_NX };
#define ERRM_ND 7u                      /* the states the dynamics feed back (not the vi) */

#define ERRM_E_ACCURACY (-9001)         /* fix accuracy not in [0, 32808] ft */

/* What the outputs add to the truth: the error, reported - true. */
typedef struct {
    double lat_rad, lon_rad;            /* position */
    double vn_fps, ve_fps;              /* velocity */
    double vin_ft, vie_ft;              /* velocity integrals since RESET GYRO */
    double hdg_deg, roll_deg, pitch_deg;
    double speed_kt;                    /* the velocity error along the heading */
} errm_delta_t;

/* The INS's statement of its own state (nav.h's mode and sigmas). */
typedef struct {
    int mode;                           /* PARAM_NAV_* */
    double pos_m, vel_mps, hdg_deg, tilt_deg;
} errm_nav_t;

typedef struct {
    bool on;                            /* ERRORS = 1 */
    bool damping;                       /* EM-log damping ON */
    /* coefficients from the parameters and the latitude of the last step */
    double eps_n, eps_e, eps_d;         /* gyro drifts, rad/s */
    double b_n, b_e;                    /* accelerometer biases, ft/s^2 */
    double arw_step, vrw_step;          /* one step's noise sigma: rad, ft/s */
    double arw2, vrw2;                  /* ARW^2 rad^2/s, VRW^2 ft^2/s^3 */
    double eh, bh;                      /* rms of the horizontal drifts, biases */
    double ws, wsl, wcl;                /* Schuler rate; Earth rate sin L, cos L */
    const param_set_t *db;              /* NAVSAT_*, ALIGN_TIME, ERR_SEED read here */
    /* the state and the step in progress */
    double x[ERRM_NX];
    double xm[ERRM_ND];                 /* the midpoint state (slice 0 -> 1) */
    uint64_t next_start;                /* the frame the next step may start */
    uint64_t rng;                       /* xorshift64* state, never 0 */
    uint64_t align_end;                 /* frame the alignment ends (or ended) */
    uint64_t fix_frame;                 /* frame of the last fix */
    double fix_sigma_ft;                /* the accuracy of the last fix */
    bool fixed;                         /* a fix since the alignment */
    uint32_t slice;                     /* next slice of the step: 0..ERRM_SLICES-1 */
    errm_delta_t d;                     /* the error the outputs add */
    double rep_lat_deg, rep_lon_deg;    /* reported position (errm_position) */
    errm_nav_t nav;
} errm_t;

/* Configure from the database (ERRORS, GYRO_*, ACCEL_*; NAVSAT_*,
 * ALIGN_TIME and ERR_SEED are read from db when used: db must outlive e).
 * The state is kept (a parameter change mid-run acts from the
 * next step); the latitude's terms are the last report's (no sine here:
 * ENTER's frame, the board's stack). */
void errm_configure(errm_t *e, const param_set_t *db);
/* At ins_init: configure at latitude lat_rad, errors zero, aligned at
 * frame (no alignment at start: the INS was aligned before the run
 * began), the seed ERR_SEED. */
void errm_init(errm_t *e, const param_set_t *db, double lat_rad, uint64_t frame);
/* ERRORS turned on at frame: configure, the errors from zero, ERR_SEED
 * again; the latitude's terms kept. */
void errm_start(errm_t *e, const param_set_t *db, uint64_t frame);
/* RESET GYRO at frame: the errors restart from zero, the seed again, the
 * INS aligning for ALIGN_TIME s. */
void errm_align(errm_t *e, uint64_t frame);
/* A NAVSAT fix at frame with accuracy acc_ft (< 0: NAVSAT_ACCURACY): the
 * horizontal position error becomes a seeded point within acc_ft. Returns
 * 0 or ERRM_E_ACCURACY (nothing changed). */
int errm_fix(errm_t *e, double acc_ft, uint64_t frame);
void errm_damping(errm_t *e, bool on);
/* The model's row (ins_sched.c: every ERRM_SLICE_FRAMES frames, none in a
 * frame that built a message): the next slice of the step in progress, or the first
 * of the next step once its frame (a step every ERRM_STEP_FRAMES frames
 * from the alignment's end) has come; nothing while aligning. The truth's
 * heading (deg) and latitude (rad) project the errors onto the outputs. */
void errm_slice(errm_t *e, uint64_t frame, double heading_deg, double lat_rad);
/* Whole steps, slices in order (tests, tools): n steps from frame, the
 * row's calls every ERRM_SLICE_FRAMES frames of each. */
void errm_run(errm_t *e, uint64_t frame, uint32_t steps, double heading_deg, double lat_rad);
/* The reported latitude and longitude (deg: truth + error) again, after
 * the truth's position step (ins_task_position) and the model's own
 * changes: the navigation message copies them (the board's frame). */
void errm_position(errm_t *e, double lat_rad, double lon_rad);
/* The model's PRNG: the next value, and a unit normal (a sum of four
 * uniforms, scaled). */
uint64_t errm_rand(uint64_t *s);
double errm_normal(uint64_t *s);

#define ERRM_STEP_OFFSET 5u             /* the row's frame in each 16 (ins_sched.c) */
#define ERRM_SLICE_FRAMES 16u           /* the row's period: frames between slices */

#endif
