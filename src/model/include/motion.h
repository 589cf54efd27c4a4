/* motion.h - the ship motion model (motion.md 3-7), double precision.
 * Units: angles deg, rates deg/s, translations ft, velocities ft/s, speed kt,
 * time s.
 *
 * Two entry points to the same equations:
 * - motion_*_update(m, t_s): every quantity from its closed form at the
 *   simulation time t_s (any t; initialization and tests).
 * - motion_*_frame(m, n): the INS's frames (ins_task_*), frame n at
 *   t = simtime_s(n). The per-frame sinusoids are advanced by a rotation
 *   (a complex multiply per frame), re-anchored to the closed form at every
 *   16-frame block start (the block starts chained by a rotation of 16
 *   frames, that chain re-anchored to the closed form every 16 blocks), and
 *   the 16- and 508-frame rows use results that motion_ahead_frame()
 *   prepared in slices during the frames before, used only when every input
 *   they were computed from is, to the bit, the input of the frame itself
 *   (otherwise they are computed in that frame). Any frame sequence works
 *   (skipped frames, operator commands, parameter changes): where a shortcut
 *   does not apply the closed form is evaluated.
 * Do not mix the two on one motion_t after motion_init.
 *
 * Every sine, cosine and logarithm is this module's own (motion_sincos_*,
 * motion_log1p), built from IEEE-754 additions, multiplications and
 * divisions only, so the host and the board compute the same bits (ISO C,
 * -std=c11: GCC contracts nothing into fused multiply-adds;
 * tests/unit/test_motion_frames.c pins some results to the bit). */
#ifndef MOTION_H
#define MOTION_H

#include <stdbool.h>
#include <stdint.h>

#include "param.h"

#define MOTION_RE_FT       20925646.3          /* earth radius, 6 378 137 m */
#define MOTION_FPS_PER_KT  (6076.115 / 3600.0)
#define MOTION_VEL_DT_S    0.04096             /* velocity update interval */
#define MOTION_POS_DT_S    1.30048             /* position update interval */
#define MOTION_LAT_LIMIT_DEG 89.99
#define MOTION_TURN_RATE_MAX_DPS 2.0
#define MOTION_SPEED_MAX_KT 40.0
#define MOTION_SPEED_MINUTES_MAX 120.0

/* The schedule of the frame path (ins_sched.c uses these): the 16-frame
 * rows (speed, displacement, velocity) run in the frames n % 16 == 0, the
 * position row in the frames n % 508 == 1 (an odd offset never meets the
 * 16-frame rows). */
#define MOTION_FRAME_S       0.00256           /* the minor frame, s */
#define MOTION_BLOCK_FRAMES  16u
#define MOTION_POS_FRAMES    508u
#define MOTION_POS_OFFSET    1u

typedef enum { MOTION_PORT = -1, MOTION_STARBOARD = 1 } motion_turn_dir_t;
typedef enum { MOTION_DECREASE = -1, MOTION_INCREASE = 1 } motion_speed_dir_t;

#define MOTION_E_RATE   (-3001)  /* turn rate not in (0, 2] deg/s */
#define MOTION_E_COURSE (-3002)  /* course not in [0, 360] deg */
#define MOTION_E_SPEED  (-3003)  /* speed not in [0, 40] kt or wrong direction */
#define MOTION_E_TIME   (-3004)  /* minutes not in [0, 120] */

typedef struct {
    /* attitude, every frame */
    double roll_deg, roll_rate_dps;     /* + starboard down */
    double pitch_deg, pitch_rate_dps;   /* + bow up */
    double yaw_deg, yaw_rate_dps;       /* + clockwise */
    /* heading, every frame */
    double course_deg;                  /* beta, commanded course [0, 360) */
    double course_rate_dps;             /* 0 or +-turn rate */
    double heading_deg;                 /* alpha = beta + yaw, [0, 360) */
    double heading_rate_dps;
    /* speed, every 16 frames */
    double speed_kt;
    /* displacement, every 16 frames */
    double surge_ft, sway_ft, heave_ft;             /* + fwd, stbd, up */
    double surge_vel_fps, sway_vel_fps, heave_vel_fps;
    /* velocity at the INS, every 16 frames; NED, V_Z + down */
    double vel_n_fps, vel_e_fps, vel_z_fps;
    double vi_n_ft, vi_e_ft;                        /* integrals since reset */
    /* position, every 508 frames */
    double lat_rad, lon_rad;

    /* TURN command state */
    bool turning;
    int turn_dir;                 /* motion_turn_dir_t */
    double turn_rate_dps, turn_from_deg, turn_to_deg, turn_total_deg;
    double turn_t0_s;
    /* SPEED command state */
    bool speed_changing;
    double spd_from_kt, spd_to_kt, spd_dur_s, spd_t0_s;
    /* velocity integral state */
    bool vi_have_prev;
    double vel_n_prev, vel_e_prev;
    double vel_t_prev_s;          /* time of the last velocity update (t path) */
    double pos_t_prev_s;          /* time of the last position step (0 at start; t path) */
    uint64_t pos_updates;
} motion_state_t;

/* ---- the frame path's own state (motion.c) ---- */

#define MOTION_NO_FRAME UINT64_MAX

/* One sinusoid A sin(w t + phi): its parameters as last seen, and its
 * phasor A (sin, cos) of w t + phi (the value, and the rate / w) at three
 * frames: now, at the start of the current 16-frame block, and at the next
 * block start (prepared ahead). age counts the roundings since the phasor
 * was the closed form. */
typedef struct {
    double a, w, ph_deg;          /* parameters in force */
    double c1, s1;                /* rotation by one frame, w 2.56 ms */
    double cb, sb;                /* rotation by one block, w 40.96 ms */
    double s, c;                  /* at frame n */
    double bs, bc;                /* at the block start bn */
    double xs, xc;                /* at the next block start xn */
    uint64_t n, bn, xn;           /* MOTION_NO_FRAME: not known */
    uint32_t age, bage, xage;
} motion_osc_t;

enum { MOTION_OSC_ROLL, MOTION_OSC_PITCH, MOTION_OSC_YAW,
       MOTION_OSC_SURGE, MOTION_OSC_SWAY, MOTION_OSC_HEAVE, MOTION_OSC_COUNT };

/* The inputs of the velocity at the INS (motion.md 6), and the sines and
 * cosines of its three angles. */
typedef struct {
    double roll_deg, pitch_deg, heading_deg;
    double roll_rate_dps, pitch_rate_dps, heading_rate_dps;
    double speed_kt, surge_vel_fps, sway_vel_fps, heave_vel_fps;
    double lac_a, lac_b, lac_c;
} motion_vel_in_t;

typedef struct {
    double sf, cf, st, ct, sa, ca;  /* roll phi, pitch theta, heading alpha */
} motion_vel_trig_t;

/* The rhumb-line step (motion.md 7) as a sequence of stages, so that the
 * look-ahead can spread it over several frames. */
typedef struct {
    double f1, l1, alpha_deg, d_ft;     /* inputs */
    double sa, ca, f2, dphi, sdp, u;    /* intermediate */
    double f2_out, l2_out;              /* result */
    int stage;
} motion_rhumb_t;

typedef struct {
    motion_state_t s;
    const param_set_t *p;         /* the database in force (not owned) */

    /* the frame path (motion_*_frame), see the top of this file */
    motion_osc_t osc[MOTION_OSC_COUNT];
    double yaw_rot_w, yaw_rot_c, yaw_rot_s;   /* yaw rotation by yaw_rot_r frames */
    uint32_t yaw_rot_r;
    uint64_t vel_prev_n;          /* frame of the last velocity update */
    uint64_t pos_prev_n;          /* frame of the last position step (0 at start) */
    /* velocity of frame vel_n prepared ahead: inputs, trig, result */
    motion_vel_in_t vel_in;
    motion_vel_trig_t vel_tr;
    double vel_n_fps, vel_e_fps, vel_z_fps;
    double vi_n_from, vi_e_from, vi_n_next, vi_e_next;  /* its integration step */
    uint64_t vel_n;
    uint32_t vel_done;            /* bits: trig of roll, pitch, heading; result; step */
    /* position step of frame pos_n prepared ahead */
    motion_rhumb_t pos;
    uint64_t pos_n;
    /* the look-ahead's place: the next item of block start ahead_n */
    uint64_t ahead_n;
    int ahead_item;
} motion_t;

/* Initial state from the database: course, speed, position (motion.md 8),
 * and every quantity evaluated at t = 0 (frame 0). */
void motion_init(motion_t *m, const param_set_t *p);

/* The closed forms at time t_s. Each update function is one row of the
 * schedule. */
void motion_attitude_update(motion_t *m, double t_s);
void motion_heading_update(motion_t *m, double t_s);
void motion_speed_update(motion_t *m, double t_s);
void motion_displacement_update(motion_t *m, double t_s);
void motion_velocity_update(motion_t *m, double t_s);
/* One rhumb-line step of MOTION_POS_DT_S with the heading and speed now. */
void motion_position_update(motion_t *m, double t_s);

/* The frame path: frame n, the same quantities as motion_*_update(m,
 * simtime_s(n)) within a few units in the last place. */
void motion_attitude_frame(motion_t *m, uint64_t frame);
void motion_heading_frame(motion_t *m, uint64_t frame);
void motion_speed_frame(motion_t *m, uint64_t frame);
void motion_displacement_frame(motion_t *m, uint64_t frame);
void motion_velocity_frame(motion_t *m, uint64_t frame);
void motion_position_frame(motion_t *m, uint64_t frame);
/* Every frame, after the motion rows: one slice of the work of the next
 * 16-frame block start and of the next position frame, none when busy
 * (the frame is long already: the slice waits for the next frame). Changes
 * none of the quantities above. */
void motion_ahead_frame(motion_t *m, uint64_t frame, bool busy);

/* Operator commands, applied at time t_s. Return 0 or a MOTION_E_* code,
 * changing nothing on error. */
int motion_turn(motion_t *m, motion_turn_dir_t dir, double rate_dps,
                double course_deg, double t_s);
int motion_speed_change(motion_t *m, motion_speed_dir_t dir, double speed_kt,
                        double minutes, double t_s);
/* SET SHIP_COURSE at ENTER: the course is set, a turn in progress ends. */
void motion_set_course(motion_t *m, double course_deg);
/* RESET GYRO: the velocity integrals restart from zero. */
void motion_reset_gyro(motion_t *m);

double motion_lat_deg(const motion_t *m);
double motion_lon_deg(const motion_t *m);

/* Pure helpers, exposed for tests and tools. */
double motion_wrap360(double deg);     /* [0, 360) */
double motion_wrap180(double deg);     /* [-180, 180) */
/* Rhumb-line step of distance d_ft on heading alpha_deg (motion.md 7). */
void motion_rhumb_step(double *lat_rad, double *lon_rad, double alpha_deg,
                       double d_ft);
/* sin and cos of x rad (of x deg), within 3.2 units in the last place; the
 * same bits on every IEEE-754 machine for |x| < 1.05e8 rad (deg: below
 * 1e14), beyond that the C library's. */
void motion_sincos_rad(double x, double *s, double *c);
void motion_sincos_deg(double x_deg, double *s, double *c);
/* ln(1 + x), x > -1, within a few units in the last place. */
double motion_log1p(double x);
/* The velocity at the INS (motion.md 6) from its inputs and their trig. */
void motion_velocity_eval(const motion_vel_in_t *in, const motion_vel_trig_t *tr,
                          double *vn_fps, double *ve_fps, double *vz_fps);

#endif
