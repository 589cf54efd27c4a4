/* motion.c - ship motion model (motion.md 3-7; see motion.h). */
#include "motion.h"

#include <math.h>
#include <string.h>

#define DEG2RAD (3.14159265358979323846 / 180.0)
#define RAD2DEG (180.0 / 3.14159265358979323846)

/* Frame times are n x 2.56 ms held in doubles, so t - t0 carries rounding
 * of a few ulps of t (1.5e-11 s at 24 h). A turn or ramp whose end falls on
 * a frame start must end in that frame, not one update later: an end within
 * 1 us after the time of an update belongs to that update (frames are
 * 2560 us apart, and ulp(t) stays below 1 us for over a century). */
#define END_EPS_S 1e-6

double motion_wrap360(double deg)
{
    double r = fmod(deg, 360.0);
    if (r < 0.0) {
        r += 360.0;
    }
    /* fmod of a tiny negative number plus 360 can round to 360 */
    return r >= 360.0 ? 0.0 : r;
}

double motion_wrap180(double deg)
{
    double r = motion_wrap360(deg + 180.0) - 180.0;
    return r;
}

/* A sin(w t + phi), and its derivative, for one degree of freedom. */
static void sine(const param_set_t *p, param_id_t amp, double t, double *x,
                 double *dx)
{
    double a = p->v[amp], w = p->v[amp + 1], ph = p->v[amp + 2] * DEG2RAD;
    double arg = w * t + ph;
    *x = a * sin(arg);
    *dx = a * w * cos(arg);
}

void motion_attitude_update(motion_t *m, double t)
{
    motion_state_t *s = &m->s;
    sine(m->p, PARAM_ROLL_AMP, t, &s->roll_deg, &s->roll_rate_dps);
    s->roll_deg += m->p->v[PARAM_LIST];
    sine(m->p, PARAM_PITCH_AMP, t, &s->pitch_deg, &s->pitch_rate_dps);
    s->pitch_deg += m->p->v[PARAM_TRIM];
    sine(m->p, PARAM_YAW_AMP, t, &s->yaw_deg, &s->yaw_rate_dps);
}

void motion_heading_update(motion_t *m, double t)
{
    motion_state_t *s = &m->s;
    if (s->turning) {
        double elapsed = t - s->turn_t0_s;
        double swept = s->turn_rate_dps * elapsed;
        if (elapsed >= s->turn_total_deg / s->turn_rate_dps - END_EPS_S) {
            s->course_deg = s->turn_to_deg;   /* held exactly */
            s->course_rate_dps = 0.0;
            s->turning = false;
        } else {
            s->course_deg = motion_wrap360(s->turn_from_deg + s->turn_dir * swept);
            s->course_rate_dps = s->turn_dir * s->turn_rate_dps;
        }
    }
    s->heading_deg = motion_wrap360(s->course_deg + s->yaw_deg);
    s->heading_rate_dps = s->course_rate_dps + s->yaw_rate_dps;
}

void motion_speed_update(motion_t *m, double t)
{
    motion_state_t *s = &m->s;
    if (!s->speed_changing) {
        return;
    }
    double elapsed = t - s->spd_t0_s;
    if (elapsed >= s->spd_dur_s - END_EPS_S) {
        s->speed_kt = s->spd_to_kt;
        s->speed_changing = false;
    } else {
        double frac = elapsed / s->spd_dur_s;
        s->speed_kt = s->spd_from_kt + (s->spd_to_kt - s->spd_from_kt) * frac;
    }
}

void motion_displacement_update(motion_t *m, double t)
{
    motion_state_t *s = &m->s;
    sine(m->p, PARAM_SURGE_AMP, t, &s->surge_ft, &s->surge_vel_fps);
    sine(m->p, PARAM_SWAY_AMP, t, &s->sway_ft, &s->sway_vel_fps);
    sine(m->p, PARAM_HEAVE_AMP, t, &s->heave_ft, &s->heave_vel_fps);
}

/* The time since the previous update: exactly the nominal interval when it
 * is one (t - t_prev of two frame times carries rounding), else the time
 * that passed (frames skipped by the host timer after a stall). */
static double interval(double elapsed, double nominal)
{
    return fabs(elapsed - nominal) < END_EPS_S ? nominal : elapsed;
}

void motion_velocity_update(motion_t *m, double t)
{
    motion_state_t *s = &m->s;
    const param_set_t *p = m->p;
    double a = p->v[PARAM_LAC_A], b = p->v[PARAM_LAC_B], c = p->v[PARAM_LAC_C];
    double wp = s->roll_rate_dps * DEG2RAD;
    double wq = s->pitch_rate_dps * DEG2RAD;
    double wr = s->heading_rate_dps * DEG2RAD;
    /* body axes x fwd, y stbd, z down; omega x r for the lever arm */
    double vx = s->speed_kt * MOTION_FPS_PER_KT + s->surge_vel_fps + (wq * c - wr * b);
    double vy = s->sway_vel_fps + (wr * a - wp * c);
    double vz = -s->heave_vel_fps + (wp * b - wq * a);
    /* C = Rz(alpha) Ry(theta) Rx(phi) */
    double ca = cos(s->heading_deg * DEG2RAD), sa = sin(s->heading_deg * DEG2RAD);
    double ct = cos(s->pitch_deg * DEG2RAD), st = sin(s->pitch_deg * DEG2RAD);
    double cf = cos(s->roll_deg * DEG2RAD), sf = sin(s->roll_deg * DEG2RAD);
    /* Rx(phi) v */
    double y1 = cf * vy - sf * vz;
    double z1 = sf * vy + cf * vz;
    /* Ry(theta) */
    double x2 = ct * vx + st * z1;
    double z2 = -st * vx + ct * z1;
    /* Rz(alpha) */
    s->vel_n_fps = ca * x2 - sa * y1;
    s->vel_e_fps = sa * x2 + ca * y1;
    s->vel_z_fps = z2;
    /* trapezoid integrals over the 40.96 ms since the previous update, or
     * over the time since it when the host timer skipped frames */
    if (s->vi_have_prev) {
        double dt = interval(t - s->vel_t_prev_s, MOTION_VEL_DT_S);
        s->vi_n_ft += (s->vel_n_prev + s->vel_n_fps) * 0.5 * dt;
        s->vi_e_ft += (s->vel_e_prev + s->vel_e_fps) * 0.5 * dt;
    }
    s->vel_n_prev = s->vel_n_fps;
    s->vel_e_prev = s->vel_e_fps;
    s->vel_t_prev_s = t;
    s->vi_have_prev = true;
}

void motion_rhumb_step(double *lat_rad, double *lon_rad, double alpha_deg,
                       double d_ft)
{
    const double limit = MOTION_LAT_LIMIT_DEG * DEG2RAD;
    const double pi = 3.14159265358979323846;
    double al = alpha_deg * DEG2RAD;
    double f1 = *lat_rad, l1 = *lon_rad;
    /* the latitude step as intended, not as the rounded difference of two
     * stored latitudes: near 090/270 tan(alpha) multiplies that rounding */
    double dphi = d_ft * cos(al) / MOTION_RE_FT;
    double f2 = f1 + dphi;
    if (f2 > limit) {
        f2 = limit;      /* a ship does not sail over the pole */
        dphi = f2 - f1;
    } else if (f2 < -limit) {
        f2 = -limit;
        dphi = f2 - f1;
    }
    double l2;
    if (fabs(dphi) < 1e-12) {
        /* case 2: along the parallel, phi2 = phi1 exactly */
        f2 = f1;
        l2 = l1 + d_ft * sin(al) / (MOTION_RE_FT * cos(f1));
    } else {
        /* case 1: tan(alpha) (ln tan(A) - ln tan(B)), A = pi/4 + phi2/2,
         * B = pi/4 + phi1/2, written as log1p(tan A / tan B - 1) with
         * tan A - tan B = sin(A - B) / (cos A cos B): the difference of the
         * two logarithms cancels to a few digits when the step is short in
         * latitude (headings near 090/270), this form does not */
        double a = pi / 4.0 + f2 / 2.0, b = pi / 4.0 + f1 / 2.0;
        double dpsi = log1p(sin(dphi / 2.0) / (cos(a) * sin(b)));
        l2 = l1 + tan(al) * dpsi;
    }
    /* wrap to [-pi, pi) in radians: no round trip through degrees */
    while (l2 >= pi) {
        l2 -= 2.0 * pi;
    }
    while (l2 < -pi) {
        l2 += 2.0 * pi;
    }
    *lat_rad = f2;
    *lon_rad = l2;
}

void motion_position_update(motion_t *m, double t)
{
    motion_state_t *s = &m->s;
    /* frame 0 (t = 0) holds the initial position; each step covers the
     * interval just ended: 1.30048 s, or more if the host timer skipped
     * the previous position frame */
    double dt = t - s->pos_t_prev_s;
    if (dt <= 0.0) {
        return;
    }
    double d = s->speed_kt * MOTION_FPS_PER_KT * interval(dt, MOTION_POS_DT_S);
    motion_rhumb_step(&s->lat_rad, &s->lon_rad, s->heading_deg, d);
    s->pos_t_prev_s = t;
    s->pos_updates++;
}

void motion_init(motion_t *m, const param_set_t *p)
{
    memset(m, 0, sizeof *m);
    m->p = p;
    motion_state_t *s = &m->s;
    s->course_deg = motion_wrap360(p->v[PARAM_SHIP_COURSE]);
    s->speed_kt = p->v[PARAM_SPEED];
    s->lat_rad = p->v[PARAM_LATITUDE] * DEG2RAD;
    s->lon_rad = motion_wrap180(p->v[PARAM_LONGITUDE]) * DEG2RAD;
    motion_attitude_update(m, 0.0);
    motion_heading_update(m, 0.0);
    motion_displacement_update(m, 0.0);
    motion_velocity_update(m, 0.0);
    s->vi_n_ft = s->vi_e_ft = 0.0;
    s->vi_have_prev = false;
}

int motion_turn(motion_t *m, motion_turn_dir_t dir, double rate_dps,
                double course_deg, double t)
{
    motion_state_t *s = &m->s;
    if (!(rate_dps > 0.0 && rate_dps <= MOTION_TURN_RATE_MAX_DPS) ||
        (dir != MOTION_PORT && dir != MOTION_STARBOARD)) {
        return MOTION_E_RATE;
    }
    if (!(course_deg >= 0.0 && course_deg <= 360.0)) {
        return MOTION_E_COURSE;
    }
    double to = course_deg >= 360.0 ? 0.0 : course_deg;
    double from = s->course_deg;
    /* the commanded way round, even when the other way is shorter */
    double total = dir == MOTION_STARBOARD ? motion_wrap360(to - from)
                                           : motion_wrap360(from - to);
    s->turn_dir = dir;
    s->turn_rate_dps = rate_dps;
    s->turn_from_deg = from;
    s->turn_to_deg = to;
    s->turn_total_deg = total;
    s->turn_t0_s = t;
    s->turning = true;
    return 0;
}

int motion_speed_change(motion_t *m, motion_speed_dir_t dir, double speed_kt,
                        double minutes, double t)
{
    motion_state_t *s = &m->s;
    if (!(speed_kt >= 0.0 && speed_kt <= MOTION_SPEED_MAX_KT)) {
        return MOTION_E_SPEED;
    }
    if (!(minutes >= 0.0 && minutes <= MOTION_SPEED_MINUTES_MAX)) {
        return MOTION_E_TIME;
    }
    if ((dir == MOTION_INCREASE && speed_kt < s->speed_kt) ||
        (dir == MOTION_DECREASE && speed_kt > s->speed_kt) ||
        (dir != MOTION_INCREASE && dir != MOTION_DECREASE)) {
        return MOTION_E_SPEED;
    }
    s->spd_from_kt = s->speed_kt;
    s->spd_to_kt = speed_kt;
    s->spd_dur_s = minutes * 60.0;
    s->spd_t0_s = t;
    s->speed_changing = true;
    return 0;
}

void motion_set_course(motion_t *m, double course_deg)
{
    m->s.course_deg = course_deg >= 360.0 ? 0.0 : motion_wrap360(course_deg);
    m->s.turning = false;
    m->s.course_rate_dps = 0.0;
}

void motion_reset_gyro(motion_t *m)
{
    m->s.vi_n_ft = 0.0;
    m->s.vi_e_ft = 0.0;
    m->s.vi_have_prev = false;
}

double motion_lat_deg(const motion_t *m)
{
    return m->s.lat_rad * RAD2DEG;
}

double motion_lon_deg(const motion_t *m)
{
    return m->s.lon_rad * RAD2DEG;
}
