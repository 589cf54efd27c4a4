/* motion.h - the ship motion model (motion.md 3-7), double precision.
 * Units: angles deg, rates deg/s, translations ft, velocities ft/s, speed kt,
 * time s. Each update function is one row of the schedule; t_s is the
 * simulation time of the frame (simtime_s). */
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
    double vel_t_prev_s;          /* time of the last velocity update */
    double pos_t_prev_s;          /* time of the last position step (0 at start) */
    uint64_t pos_updates;
} motion_state_t;

typedef struct {
    motion_state_t s;
    const param_set_t *p;         /* the database in force (not owned) */
} motion_t;

/* Initial state from the database: course, speed, position (motion.md 8),
 * and every quantity evaluated at t = 0. */
void motion_init(motion_t *m, const param_set_t *p);

void motion_attitude_update(motion_t *m, double t_s);
void motion_heading_update(motion_t *m, double t_s);
void motion_speed_update(motion_t *m, double t_s);
void motion_displacement_update(motion_t *m, double t_s);
void motion_velocity_update(motion_t *m, double t_s);
/* One rhumb-line step of MOTION_POS_DT_S with the heading and speed now. */
void motion_position_update(motion_t *m, double t_s);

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

#endif
