/* test_motion_frames.c - the frame path of motion.h (motion_*_frame and the
 * look-ahead, as the INS's schedule runs them) against the closed forms
 * (motion_*_update at t = simtime_s(n)) driven through the same frames, the
 * same operator commands and the same parameter changes; and the module's
 * own sine, cosine and log1p against the C library, with a few results
 * pinned to the bit (the board must compute the same bits: tests/board). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "motion.h"
#include "param.h"
#include "simtime.h"
#include "tcheck.h"

#define PI 3.14159265358979323846
#define D2R (PI / 180.0)

/* distance in units in the last place of the reference */
static double ulps(double got, double ref)
{
    if (got == ref) {
        return 0.0;
    }
    int e;
    (void)frexp(ref, &e);
    return fabs(got - ref) / ldexp(1.0, e - 53);
}

static uint64_t bits(double x)
{
    uint64_t b;
    memcpy(&b, &x, sizeof b);
    return b;
}

/* ---- the functions of our own ---- */

static void test_sincos(void)
{
    tcheck_seed(11);
    double worst_r = 0, worst_d = 0;
    static const double ranges[][2] = {{-7, 7}, {0, 35000}, {0, 3.2e6}, {3.2e6, 1.0e8},
                                       {0, 0.02}};
    for (size_t k = 0; k < sizeof ranges / sizeof ranges[0]; k++) {
        for (int i = 0; i < 200000; i++) {
            double x = tcheck_uniform(ranges[k][0], ranges[k][1]);
            double s, c;
            motion_sincos_rad(x, &s, &c);
            /* glibc's are within 1 ulp: ours within 3.2 (bench/motion_poly.py) */
            worst_r = fmax(worst_r, fmax(ulps(s, sin(x)), ulps(c, cos(x))));
        }
    }
    /* in degrees against long double (x87: 64-bit mantissa) after the exact
     * reduction by 90 deg: sin(x D2R) of the rounded radian argument would
     * be off by far more near the zeros (at 180 deg the rounding of
     * x pi/180 alone is 2.5e-16, absolute) */
    for (int i = 0; i < 400000; i++) {
        double x = tcheck_uniform(-400, 400);
        if (i % 4 == 0) {
            x = 90.0 * floor(x / 90.0) + tcheck_uniform(-1e-6, 1e-6);   /* near the axes */
        }
        double s, c;
        motion_sincos_deg(x, &s, &c);
        double q = nearbyint(x / 90.0), r = x - 90.0 * q;      /* both exact */
        long double rr = (long double)r * (3.14159265358979323846264338327950288L / 180.0L);
        long double sr = sinl(rr), cr = cosl(rr), rs, rc;
        switch ((int)fmod(q, 4.0) & 3) {
        case 0: rs = sr; rc = cr; break;
        case 1: rs = cr; rc = -sr; break;
        case 2: rs = -sr; rc = -cr; break;
        default: rs = -cr; rc = sr; break;
        }
        worst_d = fmax(worst_d, fmax(ulps(s, (double)rs), ulps(c, (double)rc)));
    }
    printf("sincos: worst %.2f ulp (rad, from the C library), %.2f ulp (deg, from long "
           "double)\n", worst_r, worst_d);
    CHECK(worst_r <= 5.0);
    CHECK(worst_d <= 5.0);
    /* the quarter turns in degrees are exact */
    double s, c;
    motion_sincos_deg(90.0, &s, &c);
    CHECK(s == 1.0 && c == 0.0);
    motion_sincos_deg(180.0, &s, &c);
    CHECK(s == 0.0 && c == -1.0);
    motion_sincos_deg(-270.0, &s, &c);
    CHECK(s == 1.0 && c == 0.0);
    motion_sincos_deg(0.0, &s, &c);
    CHECK(s == 0.0 && c == 1.0);
    /* not finite: NaN, as the library */
    motion_sincos_rad(NAN, &s, &c);
    CHECK(isnan(s) && isnan(c));
    motion_sincos_deg(INFINITY, &s, &c);
    CHECK(isnan(s) && isnan(c));
}

static void test_log1p(void)
{
    tcheck_seed(12);
    double worst = 0;
    static const double ranges[][2] = {{-1e-12, 1e-12}, {-0.0625, 0.0625}, {-0.99, 4},
                                       {4, 1e6}, {-0.999999, -0.9}};
    for (size_t k = 0; k < sizeof ranges / sizeof ranges[0]; k++) {
        for (int i = 0; i < 200000; i++) {
            double x = tcheck_uniform(ranges[k][0], ranges[k][1]);
            worst = fmax(worst, ulps(motion_log1p(x), log1p(x)));
        }
    }
    printf("log1p: worst %.2f ulp from the C library's\n", worst);
    CHECK(worst <= 4.0);
    CHECK(motion_log1p(0.0) == 0.0);
    CHECK(isinf(motion_log1p(-1.0)) && motion_log1p(-1.0) < 0);
    CHECK(isnan(motion_log1p(-2.0)));
}

/* Results pinned to the bit: additions, multiplications and divisions
 * only, in a fixed order, so every IEEE-754 machine without fused
 * multiply-add (the host's x86-64 SSE2, the board's soft float) computes
 * these. A build that contracts or reorders the arithmetic fails here. */
static void test_pinned_bits(void)
{
    double s, c;
    motion_sincos_rad(1.0, &s, &c);
    printf("pinned: sin(1) %016llx cos(1) %016llx\n", (unsigned long long)bits(s),
           (unsigned long long)bits(c));
    CHECK_EQ(bits(s), 0x3feaed548f090ceeull);
    CHECK_EQ(bits(c), 0x3fe14a280fb5068bull);
    motion_sincos_rad(31415.9265, &s, &c);
    printf("pinned: sin(31415.9265) %016llx cos %016llx\n", (unsigned long long)bits(s),
           (unsigned long long)bits(c));
    CHECK_EQ(bits(s), 0xbf02d22384344c47ull);
    CHECK_EQ(bits(c), 0x3fefffffffa771a1ull);
    motion_sincos_deg(123.456, &s, &c);
    printf("pinned: sind(123.456) %016llx cosd %016llx\n", (unsigned long long)bits(s),
           (unsigned long long)bits(c));
    CHECK_EQ(bits(s), 0x3feab2a9b25a9ab9ull);
    CHECK_EQ(bits(c), 0xbfe1a43870d371f9ull);
    double l = motion_log1p(0.01);
    printf("pinned: log1p(0.01) %016llx\n", (unsigned long long)bits(l));
    CHECK_EQ(bits(l), 0x3f8460d6ccca3678ull);
}

/* ---- the frame path against the closed forms ---- */

/* The look-ahead is busy in this share of the frames (randomly): the
 * work waits, and is done in the frame itself when it could not be */
static double s_busy_share;

/* The rows of the INS's schedule that touch the motion, in its order */
static void frame_path(motion_t *m, uint64_t n)
{
    motion_attitude_frame(m, n);
    motion_heading_frame(m, n);
    if (n % 16 == 0) {
        motion_speed_frame(m, n);
        motion_displacement_frame(m, n);
        motion_velocity_frame(m, n);
    }
    if (n % MOTION_POS_FRAMES == MOTION_POS_OFFSET) {
        motion_position_frame(m, n);
    }
    motion_ahead_frame(m, n, s_busy_share > 0 && tcheck_uniform(0, 1) < s_busy_share);
}

/* The same rows from the closed forms */
static void closed_path(motion_t *m, uint64_t n)
{
    double t = simtime_s(n);
    motion_attitude_update(m, t);
    motion_heading_update(m, t);
    if (n % 16 == 0) {
        motion_speed_update(m, t);
        motion_displacement_update(m, t);
        motion_velocity_update(m, t);
    }
    if (n % MOTION_POS_FRAMES == MOTION_POS_OFFSET) {
        motion_position_update(m, t);
    }
}

typedef struct {
    double att, heading, disp, vel, vi, pos;   /* worst |frame - closed| / tolerance */
    double att_abs;                             /* worst |frame - closed|, attitude */
} worst_t;

static void note(double *worst, double err, double tol)
{
    if (err / tol > *worst) {
        *worst = err / tol;
    }
}

static double adiff(double a, double b)
{
    double d = fmod(a - b, 360.0);
    if (d >= 180.0) {
        d -= 360.0;
    } else if (d < -180.0) {
        d += 360.0;
    }
    return fabs(d);
}

/* Frame n of both paths against each other. The closed form in doubles
 * rounds its argument w t + phi to its own ulp (3.6e-12 rad at 24 h): the
 * frame path follows the exact phase, so the tolerance grows with t. */
static void compare(const motion_t *f, const motion_t *c, const param_set_t *p, uint64_t n,
                    worst_t *w)
{
    const motion_state_t *a = &f->s, *b = &c->s;
    double t = simtime_s(n);
    double arg_ulp = (0.4 * t + 7.0) * 2.3e-16;
    double amax = 30.0;
    double tol_att = 1e-12 + amax * 4.0 * arg_ulp;
    w->att_abs = fmax(w->att_abs, fmax(fabs(a->roll_deg - b->roll_deg),
                                       fabs(a->roll_rate_dps - b->roll_rate_dps)));
    note(&w->att, fabs(a->roll_deg - b->roll_deg), tol_att);
    note(&w->att, fabs(a->pitch_deg - b->pitch_deg), tol_att);
    note(&w->att, fabs(a->yaw_deg - b->yaw_deg), tol_att);
    note(&w->att, fabs(a->roll_rate_dps - b->roll_rate_dps), tol_att);
    note(&w->att, fabs(a->pitch_rate_dps - b->pitch_rate_dps), tol_att);
    note(&w->heading, adiff(a->heading_deg, b->heading_deg), tol_att);
    note(&w->heading, fabs(a->heading_rate_dps - b->heading_rate_dps), tol_att);
    CHECK(a->course_deg == b->course_deg && a->speed_kt == b->speed_kt &&
          a->turning == b->turning);
    if (n % 16 == 0) {
        double tol_d = 1e-12 + 16.0 * 4.0 * arg_ulp;
        note(&w->disp, fabs(a->surge_ft - b->surge_ft), tol_d);
        note(&w->disp, fabs(a->heave_vel_fps - b->heave_vel_fps), tol_d);
        note(&w->disp, fabs(a->sway_ft - b->sway_ft), tol_d);
        double tol_v = 1e-10 + 300.0 * 4.0 * arg_ulp;
        note(&w->vel, fabs(a->vel_n_fps - b->vel_n_fps), tol_v);
        note(&w->vel, fabs(a->vel_e_fps - b->vel_e_fps), tol_v);
        note(&w->vel, fabs(a->vel_z_fps - b->vel_z_fps), tol_v);
        double tol_vi = 1e-7 + 1e-11 * fabs(b->vi_n_ft) + 1e-11 * fabs(b->vi_e_ft) + t * tol_v;
        note(&w->vi, fabs(a->vi_n_ft - b->vi_n_ft), tol_vi);
        note(&w->vi, fabs(a->vi_e_ft - b->vi_e_ft), tol_vi);
    }
    note(&w->pos, fabs(a->lat_rad - b->lat_rad), 1e-12);
    note(&w->pos, fabs(fmod(a->lon_rad - b->lon_rad + 3 * PI, 2 * PI) - PI), 1e-12);
    CHECK_EQ(a->pos_updates, b->pos_updates);
    (void)p;
}

static void random_params(param_set_t *p)
{
    CHECK_EQ(param_defaults(p, 1 + (int)tcheck_uniform(0, 7)), 0);
    for (int i = 0; i < PARAM_TABLE1_COUNT; i++) {
        const param_info_t *pi = param_info((param_id_t)i);
        p->v[i] = tcheck_uniform(pi->min, pi->max);
    }
    p->v[PARAM_SPEED] = tcheck_uniform(0, 40);
    p->v[PARAM_LATITUDE] = tcheck_uniform(-80, 80);
    p->v[PARAM_LONGITUDE] = tcheck_uniform(-180, 180);
}

static void check_worst(const char *what, const worst_t *w)
{
    printf("%s: worst of tolerance: attitude %.3f heading %.3f displacement %.3f velocity "
           "%.3f integrals %.3f position %.3f; roll and roll rate within %.2g\n", what, w->att,
           w->heading, w->disp, w->vel, w->vi, w->pos, w->att_abs);
    CHECK(w->att <= 1.0 && w->heading <= 1.0 && w->disp <= 1.0);
    CHECK(w->vel <= 1.0 && w->vi <= 1.0 && w->pos <= 1.0);
}

/* An hour of a ship holding course and speed, several parameter sets;
 * the last runs with the look-ahead busy in a third or two thirds of the
 * frames */
static void test_steady(void)
{
    tcheck_seed(21);
    worst_t w = {0};
    for (int run = 0; run < 6; run++) {
        s_busy_share = run < 4 ? 0.0 : run == 4 ? 0.33 : 0.67;
        param_set_t p;
        random_params(&p);
        motion_t f, c;
        motion_init(&f, &p);
        motion_init(&c, &p);
        const uint64_t N = run == 0 ? 1406250u : 200000u;   /* 1 h, then 8.5 min */
        for (uint64_t n = 0; n < N; n++) {
            frame_path(&f, n);
            closed_path(&c, n);
            if (n % 7 == 0 || n % 16 == 0 || n % 508 == 1) {
                compare(&f, &c, &p, n, &w);
            }
        }
    }
    check_worst("steady", &w);
}

/* Far into a run: the frame path started at frame 24 h - 1 min (as after a
 * jump: the first frame is evaluated in closed form) */
static void test_late(void)
{
    tcheck_seed(22);
    worst_t w = {0};
    param_set_t p;
    random_params(&p);
    motion_t f, c;
    motion_init(&f, &p);
    motion_init(&c, &p);
    const uint64_t n0 = 33750000u - 23438u;
    for (uint64_t n = n0; n < n0 + 23438u; n++) {
        frame_path(&f, n);
        closed_path(&c, n);
        compare(&f, &c, &p, n, &w);
    }
    check_worst("24 h", &w);
}

/* Operator commands and parameter changes at random frames, mid-block, on
 * block starts and on position frames; frames skipped now and then (the
 * host timer after a stall). Each shortcut of the frame path must notice
 * that its inputs changed. */
static void test_commands(void)
{
    tcheck_seed(23);
    worst_t w = {0};
    for (int run = 0; run < 6; run++) {
        s_busy_share = run % 2 ? 0.25 : 0.0;
        param_set_t p;
        random_params(&p);
        motion_t f, c;
        motion_init(&f, &p);
        motion_init(&c, &p);
        uint64_t n = 0;
        uint64_t turns = 0, ramps = 0, sets = 0, params = 0, skips = 0;
        while (n < 120000u) {
            double t = simtime_s(n);
            double r = tcheck_uniform(0, 1);
            if (r < 0.002) {
                motion_turn_dir_t dir = tcheck_uniform(0, 1) < 0.5 ? MOTION_PORT : MOTION_STARBOARD;
                double rate = tcheck_uniform(0.1, 2.0), to = tcheck_uniform(0, 360);
                CHECK_EQ(motion_turn(&f, dir, rate, to, t), motion_turn(&c, dir, rate, to, t));
                turns++;
            } else if (r < 0.003) {
                double kt = tcheck_uniform(0, 40), mins = tcheck_uniform(0, 2);
                motion_speed_dir_t dir = kt >= f.s.speed_kt ? MOTION_INCREASE : MOTION_DECREASE;
                CHECK_EQ(motion_speed_change(&f, dir, kt, mins, t),
                         motion_speed_change(&c, dir, kt, mins, t));
                ramps++;
            } else if (r < 0.0035) {
                double course = tcheck_uniform(0, 360);
                motion_set_course(&f, course);
                motion_set_course(&c, course);
                sets++;
            } else if (r < 0.0045) {
                /* SET + ENTER of a Table 1 parameter: both paths see it */
                int id = (int)tcheck_uniform(0, PARAM_TABLE1_COUNT);
                const param_info_t *pi = param_info((param_id_t)id);
                p.v[id] = tcheck_uniform(pi->min, pi->max);
                params++;
            } else if (r < 0.0047) {
                motion_reset_gyro(&f);
                motion_reset_gyro(&c);
            }
            frame_path(&f, n);
            closed_path(&c, n);
            compare(&f, &c, &p, n, &w);
            uint64_t step = 1;
            if (tcheck_uniform(0, 1) < 0.0005) {
                step = 2 + (uint64_t)tcheck_uniform(0, 40);
                skips++;
            }
            n += step;
        }
        CHECK(turns > 0 && ramps > 0 && sets > 0 && params > 0 && skips > 0);
    }
    s_busy_share = 0.0;
    check_worst("commands", &w);
}

int main(void)
{
    test_sincos();
    test_log1p();
    test_pinned_bits();
    test_steady();
    test_late();
    test_commands();
    return tcheck_done();
}
