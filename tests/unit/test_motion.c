/* test_motion.c - the motion equations of motion.md 3, 5 and 6 against
 * references written here: the closed forms at random times (seeded), the
 * velocity at the INS with the rotation built as explicit matrices, physical
 * special cases (zero motion, pure pitch, roll, heave, each lever-arm term),
 * and the velocity integrals over constant and sinusoidal velocities, also
 * through whole frames (ins_init + ins_frame) with RESET GYRO. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "evt.h"
#include "ins.h"
#include "motion.h"
#include "motion_testkit.h"
#include "msg.h"
#include "param.h"
#include "simtime.h"
#include "tcheck.h"

#define PI 3.14159265358979323846
#define D2R (PI / 180.0)
#define FPS_PER_KT (6076.115 / 3600.0)   /* motion.md 6 */

/* ---- references ---- */

typedef double mat3[3][3];

static void mat_mul(mat3 a, mat3 b, mat3 out)
{
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            out[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
}

static void rot_x(double r, mat3 m)
{
    mat3 t = {{1, 0, 0}, {0, cos(r), -sin(r)}, {0, sin(r), cos(r)}};
    memcpy(m, t, sizeof t);
}

static void rot_y(double r, mat3 m)
{
    mat3 t = {{cos(r), 0, sin(r)}, {0, 1, 0}, {-sin(r), 0, cos(r)}};
    memcpy(m, t, sizeof t);
}

static void rot_z(double r, mat3 m)
{
    mat3 t = {{cos(r), -sin(r), 0}, {sin(r), cos(r), 0}, {0, 0, 1}};
    memcpy(m, t, sizeof t);
}

static void cross(const double a[3], const double b[3], double out[3])
{
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

typedef struct {
    double roll, roll_rate, pitch, pitch_rate, yaw, yaw_rate;
    double heading, heading_rate;
    double surge, sway, heave, v_surge, v_sway, v_heave;
    double vn, ve, vz;
} ref_t;

/* A sin(w t + phi deg) and its derivative */
static void sinus(double a, double w, double ph_deg, double t, double *x, double *dx)
{
    *x = a * sin(w * t + ph_deg * PI / 180.0);
    *dx = a * w * cos(w * t + ph_deg * PI / 180.0);
}

static void reference(const param_set_t *p, double course, double course_rate,
                      double speed_kt, double t, ref_t *r)
{
    const double *v = p->v;
    sinus(v[PARAM_ROLL_AMP], v[PARAM_ROLL_FREQ], v[PARAM_ROLL_PHASE], t, &r->roll, &r->roll_rate);
    r->roll += v[PARAM_LIST];
    sinus(v[PARAM_PITCH_AMP], v[PARAM_PITCH_FREQ], v[PARAM_PITCH_PHASE], t, &r->pitch,
          &r->pitch_rate);
    r->pitch += v[PARAM_TRIM];
    sinus(v[PARAM_YAW_AMP], v[PARAM_YAW_FREQ], v[PARAM_YAW_PHASE], t, &r->yaw, &r->yaw_rate);
    r->heading = wrap360(course + r->yaw);
    r->heading_rate = course_rate + r->yaw_rate;
    sinus(v[PARAM_SURGE_AMP], v[PARAM_SURGE_FREQ], v[PARAM_SURGE_PHASE], t, &r->surge,
          &r->v_surge);
    sinus(v[PARAM_SWAY_AMP], v[PARAM_SWAY_FREQ], v[PARAM_SWAY_PHASE], t, &r->sway, &r->v_sway);
    sinus(v[PARAM_HEAVE_AMP], v[PARAM_HEAVE_FREQ], v[PARAM_HEAVE_PHASE], t, &r->heave,
          &r->v_heave);
    double w[3] = {r->roll_rate * D2R, r->pitch_rate * D2R, r->heading_rate * D2R};
    double arm[3] = {v[PARAM_LAC_A], v[PARAM_LAC_B], v[PARAM_LAC_C]};
    double wxr[3];
    cross(w, arm, wxr);
    double body[3] = {speed_kt * FPS_PER_KT + r->v_surge + wxr[0], r->v_sway + wxr[1],
                      -r->v_heave + wxr[2]};
    mat3 rz, ry, rx, zy, c;
    rot_z(r->heading * D2R, rz);
    rot_y(r->pitch * D2R, ry);
    rot_x(r->roll * D2R, rx);
    mat_mul(rz, ry, zy);
    mat_mul(zy, rx, c);
    r->vn = c[0][0] * body[0] + c[0][1] * body[1] + c[0][2] * body[2];
    r->ve = c[1][0] * body[0] + c[1][1] * body[1] + c[1][2] * body[2];
    r->vz = c[2][0] * body[0] + c[2][1] * body[1] + c[2][2] * body[2];
}

static void random_params(param_set_t *p)
{
    CHECK_EQ(param_defaults(p, 1), 0);
    for (int i = 0; i < PARAM_TABLE1_COUNT; i++) {
        const param_info_t *pi = param_info((param_id_t)i);
        p->v[i] = tcheck_uniform(pi->min, pi->max);
    }
}

static void update_all(motion_t *m, double t)
{
    motion_attitude_update(m, t);
    motion_heading_update(m, t);
    motion_speed_update(m, t);
    motion_displacement_update(m, t);
    motion_velocity_update(m, t);
}

/* ---- closed forms at random times ---- */

static void test_closed_forms(void)
{
    tcheck_seed(20240601);
    double worst[8] = {0};
    for (int k = 0; k < 4000; k++) {
        param_set_t p;
        random_params(&p);
        p.v[PARAM_SPEED] = tcheck_uniform(0.0, 40.0);
        motion_t m;
        motion_init(&m, &p);
        double course = p.v[PARAM_SHIP_COURSE] >= 360.0 ? 0.0 : p.v[PARAM_SHIP_COURSE];
        for (int j = 0; j < 5; j++) {
            /* half on frame times across several days, half anywhere */
            double t = (j & 1) ? simtime_s((uint64_t)tcheck_uniform(0, 3.0 * 33750000.0))
                               : tcheck_uniform(0.0, 3.0 * 86400.0);
            update_all(&m, t);
            ref_t r;
            reference(&p, course, 0.0, p.v[PARAM_SPEED], t, &r);
            const motion_state_t *s = &m.s;
            double e[8] = {
                fabs(s->roll_deg - r.roll) + fabs(s->roll_rate_dps - r.roll_rate),
                fabs(s->pitch_deg - r.pitch) + fabs(s->pitch_rate_dps - r.pitch_rate),
                fabs(s->yaw_deg - r.yaw) + fabs(s->yaw_rate_dps - r.yaw_rate),
                fabs(adiff(s->heading_deg, r.heading)) +
                    fabs(s->heading_rate_dps - r.heading_rate),
                fabs(s->surge_ft - r.surge) + fabs(s->surge_vel_fps - r.v_surge),
                fabs(s->sway_ft - r.sway) + fabs(s->sway_vel_fps - r.v_sway),
                fabs(s->heave_ft - r.heave) + fabs(s->heave_vel_fps - r.v_heave),
                fabs(s->vel_n_fps - r.vn) + fabs(s->vel_e_fps - r.ve) +
                    fabs(s->vel_z_fps - r.vz),
            };
            for (int q = 0; q < 8; q++) {
                if (e[q] > worst[q]) {
                    worst[q] = e[q];
                }
            }
            /* heading stays in [0, 360), the course is held */
            CHECK(s->heading_deg >= 0.0 && s->heading_deg < 360.0);
            CHECK(s->course_deg == course);
            CHECK(s->speed_kt == p.v[PARAM_SPEED]);
        }
    }
    static const char *what[8] = {"roll", "pitch", "yaw", "heading", "surge",
                                  "sway", "heave", "velocity"};
    for (int q = 0; q < 8; q++) {
        if (worst[q] > 1e-9) {
            fprintf(stderr, "%s: worst error %.3g\n", what[q], worst[q]);
        }
        CHECK(worst[q] <= 1e-9);
    }
}

/* ---- physical special cases of the velocity ---- */

/* All amplitudes zero: the ship sits still in the water. */
static void calm(param_set_t *p)
{
    CHECK_EQ(param_defaults(p, 1), 0);
}

static void vel_at(param_set_t *p, double course, double speed, double t, motion_t *m)
{
    p->v[PARAM_SHIP_COURSE] = course;
    p->v[PARAM_SPEED] = speed;
    motion_init(m, p);
    update_all(m, t);
}

static void test_velocity_cases(void)
{
    param_set_t p;
    motion_t m;
    /* zero motion: the velocity is s on the heading, V_Z = 0 */
    tcheck_seed(99);
    for (int k = 0; k < 2000; k++) {
        calm(&p);
        double h = tcheck_uniform(0.0, 360.0), s = tcheck_uniform(0.0, 40.0);
        vel_at(&p, h, s, tcheck_uniform(0, 86400), &m);
        double sf = s * 6076.115 / 3600.0;
        CHECK_NEAR(m.s.vel_n_fps, sf * cos(h * PI / 180.0), 1e-12 * (1 + sf));
        CHECK_NEAR(m.s.vel_e_fps, sf * sin(h * PI / 180.0), 1e-12 * (1 + sf));
        CHECK_NEAR(m.s.vel_z_fps, 0.0, 1e-12);
        CHECK(m.s.heading_deg == h);
    }
    /* the four cardinal headings, 20 kt = 33.7562 ft/s */
    calm(&p);
    vel_at(&p, 0.0, 20.0, 10.0, &m);
    CHECK_NEAR(m.s.vel_n_fps, 33.756194444, 1e-8);
    CHECK_NEAR(m.s.vel_e_fps, 0.0, 1e-12);
    vel_at(&p, 90.0, 20.0, 10.0, &m);
    CHECK_NEAR(m.s.vel_n_fps, 0.0, 1e-12);
    CHECK_NEAR(m.s.vel_e_fps, 33.756194444, 1e-8);
    vel_at(&p, 180.0, 20.0, 10.0, &m);
    CHECK_NEAR(m.s.vel_n_fps, -33.756194444, 1e-8);
    vel_at(&p, 270.0, 20.0, 10.0, &m);
    CHECK_NEAR(m.s.vel_e_fps, -33.756194444, 1e-8);
    /* SHIP_COURSE = 360 is north */
    vel_at(&p, 360.0, 20.0, 10.0, &m);
    CHECK(m.s.course_deg == 0.0);
    CHECK_NEAR(m.s.vel_n_fps, 33.756194444, 1e-8);

    /* pure trim (bow up 2 deg) at speed: climbing, V_Z = -s sin(theta) */
    calm(&p);
    p.v[PARAM_TRIM] = 2.0;
    vel_at(&p, 0.0, 30.0, 1.0, &m);
    double sf = 30.0 * FPS_PER_KT;
    CHECK_NEAR(m.s.vel_z_fps, -sf * sin(2.0 * D2R), 1e-12);
    CHECK_NEAR(m.s.vel_n_fps, sf * cos(2.0 * D2R), 1e-12);
    /* pure list (starboard down 2 deg) with a sway velocity to starboard:
     * moving starboard is moving down, V_Z = v sin(phi) */
    calm(&p);
    p.v[PARAM_LIST] = 2.0;
    p.v[PARAM_SWAY_AMP] = 10.0;
    p.v[PARAM_SWAY_FREQ] = 0.2;
    p.v[PARAM_SWAY_PHASE] = 0.0;   /* at t = 0 the sway velocity is A w = 2 ft/s */
    vel_at(&p, 0.0, 0.0, 0.0, &m);
    CHECK_NEAR(m.s.sway_vel_fps, 2.0, 1e-15);
    CHECK_NEAR(m.s.vel_z_fps, 2.0 * sin(2.0 * D2R), 1e-12);
    CHECK_NEAR(m.s.vel_e_fps, 2.0 * cos(2.0 * D2R), 1e-12);
    /* pure heave up: V_Z = -V_heave */
    calm(&p);
    p.v[PARAM_HEAVE_AMP] = 5.0;
    p.v[PARAM_HEAVE_FREQ] = 0.3;
    vel_at(&p, 45.0, 0.0, 0.0, &m);
    CHECK_NEAR(m.s.heave_vel_fps, 1.5, 1e-15);
    CHECK_NEAR(m.s.vel_z_fps, -1.5, 1e-12);
    CHECK_NEAR(m.s.vel_n_fps, 0.0, 1e-12);
    /* pure surge forward on heading 090: east */
    calm(&p);
    p.v[PARAM_SURGE_AMP] = 4.0;
    p.v[PARAM_SURGE_FREQ] = 0.25;
    p.v[PARAM_SURGE_PHASE] = 0.0;
    vel_at(&p, 90.0, 0.0, 0.0, &m);
    CHECK_NEAR(m.s.vel_e_fps, 1.0, 1e-12);
    CHECK_NEAR(m.s.vel_n_fps, 0.0, 1e-12);
}

/* Lever arm (motion.md 6): each term of omega x r on its own, heading 000,
 * level ship, at an instant where only one rate is non-zero. */
static void test_lever_arm(void)
{
    param_set_t p;
    motion_t m;
    /* a pure yaw rate with a = 100 ft on heading 000: V_E = r_z a */
    calm(&p);
    p.v[PARAM_LAC_A] = 100.0;
    p.v[PARAM_YAW_AMP] = 2.0;
    p.v[PARAM_YAW_FREQ] = 0.3;
    p.v[PARAM_YAW_PHASE] = 0.0;          /* t = 0: yaw 0, yaw rate 0.6 deg/s */
    vel_at(&p, 0.0, 0.0, 0.0, &m);
    double rz = 0.6 * PI / 180.0;
    CHECK(m.s.heading_deg == 0.0);
    CHECK_NEAR(m.s.heading_rate_dps, 0.6, 1e-15);
    CHECK_NEAR(m.s.vel_e_fps, rz * 100.0, 1e-12);
    CHECK_NEAR(m.s.vel_n_fps, 0.0, 1e-12);
    CHECK_NEAR(m.s.vel_z_fps, 0.0, 1e-12);
    /* the same from a turn: starboard at 1 deg/s, at its first frame */
    calm(&p);
    p.v[PARAM_LAC_A] = 100.0;
    p.v[PARAM_SHIP_COURSE] = 0.0;
    motion_init(&m, &p);
    CHECK_EQ(motion_turn(&m, MOTION_STARBOARD, 1.0, 90.0, 5.0), 0);
    update_all(&m, 5.0);
    CHECK(m.s.heading_deg == 0.0);
    CHECK_NEAR(m.s.vel_e_fps, 1.0 * PI / 180.0 * 100.0, 1e-12);
    CHECK_NEAR(m.s.vel_n_fps, 0.0, 1e-12);
    /* with b = 10 ft to starboard, the yaw rate moves the INS aft: -r b */
    p.v[PARAM_LAC_A] = 0.0;
    p.v[PARAM_LAC_B] = 10.0;
    motion_init(&m, &p);
    CHECK_EQ(motion_turn(&m, MOTION_STARBOARD, 2.0, 90.0, 0.0), 0);
    update_all(&m, 0.0);
    CHECK_NEAR(m.s.vel_n_fps, -2.0 * D2R * 10.0, 1e-12);
    CHECK_NEAR(m.s.vel_e_fps, 0.0, 1e-12);

    /* a pure roll rate p (phase 0: roll = 0, rate = A w), c = 20 ft below:
     * the INS swings to port, V_E = -p c; with b = 10 it goes down, V_Z = p b */
    calm(&p);
    p.v[PARAM_ROLL_AMP] = 10.0;
    p.v[PARAM_ROLL_FREQ] = 0.2;
    p.v[PARAM_ROLL_PHASE] = 0.0;
    p.v[PARAM_LAC_C] = 20.0;
    p.v[PARAM_LAC_B] = 10.0;
    vel_at(&p, 0.0, 0.0, 0.0, &m);
    double pr = 2.0 * D2R;
    CHECK_NEAR(m.s.roll_rate_dps, 2.0, 1e-15);
    CHECK_NEAR(m.s.vel_e_fps, -pr * 20.0, 1e-12);
    CHECK_NEAR(m.s.vel_z_fps, pr * 10.0, 1e-12);
    CHECK_NEAR(m.s.vel_n_fps, 0.0, 1e-12);
    /* a pure pitch rate q (bow rising), a = 100 ft forward, c = 20 below:
     * the INS rises, V_Z = -q a, and moves forward, V_N = q c */
    calm(&p);
    p.v[PARAM_PITCH_AMP] = 3.0;
    p.v[PARAM_PITCH_FREQ] = 0.1;
    p.v[PARAM_PITCH_PHASE] = 0.0;
    p.v[PARAM_LAC_A] = 100.0;
    p.v[PARAM_LAC_C] = 20.0;
    vel_at(&p, 0.0, 0.0, 0.0, &m);
    double q = 0.3 * D2R;
    CHECK_NEAR(m.s.vel_z_fps, -q * 100.0, 1e-12);
    CHECK_NEAR(m.s.vel_n_fps, q * 20.0, 1e-12);
    CHECK_NEAR(m.s.vel_e_fps, 0.0, 1e-12);
    /* rotation keeps the length: |V| = |v_body| with everything on */
    tcheck_seed(5);
    for (int k = 0; k < 1000; k++) {
        random_params(&p);
        p.v[PARAM_SPEED] = tcheck_uniform(0, 40);
        motion_init(&m, &p);
        double t = tcheck_uniform(0, 86400);
        update_all(&m, t);
        ref_t r;
        reference(&p, m.s.course_deg, 0.0, p.v[PARAM_SPEED], t, &r);
        double w[3] = {r.roll_rate * D2R, r.pitch_rate * D2R, r.heading_rate * D2R};
        double arm[3] = {p.v[PARAM_LAC_A], p.v[PARAM_LAC_B], p.v[PARAM_LAC_C]};
        double wxr[3];
        cross(w, arm, wxr);
        double b0 = p.v[PARAM_SPEED] * FPS_PER_KT + r.v_surge + wxr[0];
        double b1 = r.v_sway + wxr[1], b2 = -r.v_heave + wxr[2];
        double lb = sqrt(b0 * b0 + b1 * b1 + b2 * b2);
        double ln = sqrt(m.s.vel_n_fps * m.s.vel_n_fps + m.s.vel_e_fps * m.s.vel_e_fps +
                         m.s.vel_z_fps * m.s.vel_z_fps);
        CHECK_NEAR(ln, lb, 1e-10 * (1 + lb));
    }
}

/* ---- velocity integrals ---- */

static void test_integrals_direct(void)
{
    param_set_t p;
    motion_t m;
    calm(&p);
    p.v[PARAM_SHIP_COURSE] = 30.0;
    p.v[PARAM_SPEED] = 12.0;
    motion_init(&m, &p);
    const double dt = 0.04096;
    double vn = 12.0 * FPS_PER_KT * cos(30.0 * D2R), ve = 12.0 * FPS_PER_KT * sin(30.0 * D2R);
    /* the first update only takes the starting value */
    update_all(&m, 0.0);
    CHECK(m.s.vi_n_ft == 0.0 && m.s.vi_e_ft == 0.0);
    for (int k = 1; k <= 10000; k++) {
        update_all(&m, k * dt);
    }
    CHECK_NEAR(m.s.vi_n_ft, vn * 10000 * dt, 1e-8);
    CHECK_NEAR(m.s.vi_e_ft, ve * 10000 * dt, 1e-8);
    /* RESET GYRO: zero at once, and the next update restarts the sum */
    motion_reset_gyro(&m);
    CHECK(m.s.vi_n_ft == 0.0 && m.s.vi_e_ft == 0.0);
    update_all(&m, 10001 * dt);
    CHECK(m.s.vi_n_ft == 0.0 && m.s.vi_e_ft == 0.0);
    update_all(&m, 10002 * dt);
    CHECK_NEAR(m.s.vi_n_ft, vn * dt, 1e-12);
    CHECK_NEAR(m.s.vi_e_ft, ve * dt, 1e-12);

    /* a sinusoidal surge on heading 000: the trapezoid sum follows the
     * exact integral s t + A (sin(w t + phi) - sin(phi)) within the
     * trapezoid rule's bound T dt^2 max|f''| / 12 */
    calm(&p);
    p.v[PARAM_SPEED] = 10.0;
    p.v[PARAM_SURGE_AMP] = 9.7;
    p.v[PARAM_SURGE_FREQ] = 0.37;
    p.v[PARAM_SURGE_PHASE] = 300.0;
    motion_init(&m, &p);
    update_all(&m, 0.0);
    const int K = 2109375;   /* 24 h of 40.96 ms updates */
    double worst = 0.0;
    double sf = 10.0 * FPS_PER_KT, A = 9.7, w = 0.37, ph = 300.0 * D2R;
    for (int k = 1; k <= K; k++) {
        double t = k * dt;
        update_all(&m, t);
        double exact = sf * t + A * (sin(w * t + ph) - sin(ph));
        double e = fabs(m.s.vi_n_ft - exact);
        if (e > worst) {
            worst = e;
        }
    }
    /* f = A w cos(.), |f''| <= A w^3; the error also oscillates, so bound
     * by one period's worth plus rounding of a 2-million-term sum */
    double bound = (2.0 * PI / w) * dt * dt * A * w * w * w / 12.0 * 2.0 + 1e-6;
    if (worst > bound) {
        fprintf(stderr, "surge integral: worst %.3g > %.3g\n", worst, bound);
    }
    CHECK(worst <= bound);
    CHECK_NEAR(m.s.vi_e_ft, 0.0, 1e-6);
}

/* Through whole frames: the velocity (and its integral) changes only every
 * 16 frames, VI = V t exactly at those frames, and RESET GYRO (a command
 * line) zeroes the integrals, sets TGR to the GMT of its frame, and the sum
 * restarts at the next velocity update. */
static void test_integrals_frames(void)
{
    ins_t *g = mkit_start("SEA_STATE = 1\nSPEED = 20\nSHIP_COURSE = 120\n", 3, 3600000u);
    double vn = 20.0 * FPS_PER_KT * cos(120.0 * D2R), ve = 20.0 * FPS_PER_KT * sin(120.0 * D2R);
    evt_t e;
    uint64_t bad_const = 0, bad_vi = 0;
    double prev_vi = -1.0;
    for (uint64_t n = 0; n < 1000; n++) {
        mkit_frame(n);
        const motion_state_t *s = &g->motion.s;
        if (n % 16 == 0) {
            if (fabs(s->vi_n_ft - vn * simtime_s(n)) > 1e-9 ||
                fabs(s->vi_e_ft - ve * simtime_s(n)) > 1e-9) {
                bad_vi++;
            }
        } else if (s->vi_n_ft != prev_vi) {
            bad_const++;
        }
        prev_vi = s->vi_n_ft;
    }
    CHECK_EQ(bad_vi, 0);
    CHECK_EQ(bad_const, 0);
    CHECK_NEAR(g->motion.s.vel_n_fps, vn, 1e-12);
    CHECK_NEAR(g->motion.s.vel_e_fps, ve, 1e-12);
    CHECK_EQ(g->tgr_ms, 3600000u);   /* spec 3.1: TGR = the clock at start */

    /* RESET GYRO in frame 1000 (1000 % 16 == 8) */
    CHECK_EQ(ins_submit_line("reset gyro"), 0);
    ins_frame(NULL, 1000);
    CHECK(g->motion.s.vi_n_ft == 0.0 && g->motion.s.vi_e_ft == 0.0);
    CHECK_EQ(g->tgr_ms, simtime_gmt_ms(3600000u, 1000));
    CHECK_EQ(g->tgr_ms, 3602560u);
    for (uint64_t n = 1001; n <= 1008; n++) {
        ins_frame(NULL, n);
    }
    /* frame 1008: the first update after the reset takes the starting value */
    CHECK(g->motion.s.vi_n_ft == 0.0);
    for (uint64_t n = 1009; n <= 1024; n++) {
        ins_frame(NULL, n);
    }
    CHECK_NEAR(g->motion.s.vi_n_ft, vn * 0.04096, 1e-12);
    CHECK_NEAR(g->motion.s.vi_e_ft, ve * 0.04096, 1e-12);
    while (evt_pop(&e)) {
    }
}

/* Frames the host timer skips after a stall beyond its catch-up bound
 * (timer_posix.c: the counter jumps so that frame n is still t = n x 2.56 ms)
 * must not lose motion: the trapezoid spans the time since the last update
 * that ran, so a constant velocity still integrates to V t. */
static void test_integrals_skipped_frames(void)
{
    ins_t *g = mkit_start("SEA_STATE = 1\nSPEED = 20\nSHIP_COURSE = 30\n", 3, 0);
    double vn = 20.0 * FPS_PER_KT * cos(30.0 * D2R), ve = 20.0 * FPS_PER_KT * sin(30.0 * D2R);
    for (uint64_t n = 0; n <= 1024; n++) {
        if (n >= 500 && n < 530) {
            continue;   /* skipped: velocity frames 512 and 528 never run */
        }
        mkit_frame(n);
    }
    CHECK_NEAR(g->motion.s.vi_n_ft, vn * simtime_s(1024), 1e-9);
    CHECK_NEAR(g->motion.s.vi_e_ft, ve * simtime_s(1024), 1e-9);
}

int main(void)
{
    test_closed_forms();
    test_velocity_cases();
    test_lever_arm();
    test_integrals_direct();
    test_integrals_frames();
    test_integrals_skipped_frames();
    return tcheck_done();
}
