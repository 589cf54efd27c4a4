/* test_errm.c - the INS error model (errm.h) against closed forms of the
 * error equations (docs/errors.md), written here from the equations, not
 * from the model's code: at the equator the two Schuler loops and the
 * Earth-rate loop (x = tilt_E + pN/R with the azimuth) separate, so each
 * error source has an exact solution:
 *   bias b:            p = (b/ws^2)(1 - cos ws t)
 *   drift eps_N:       pE = R eps (t - sin(ws t)/ws)
 *   drift eps_E:       pN = -g eps/W / (ws^2 - W^2) (sin W t - (W/ws) sin ws t)
 *   drift eps_D:       heading error (eps/W) sin W t (~ eps t at the start),
 *                      pN = F (1 - cos ws t)/ws^2 - F (cos W t - cos ws t)/(ws^2 - W^2),
 *                      F = -g eps/W
 * (W the Earth's rate). The 24-hour run with the documented example
 * (0.01 deg/h on every gyro, 50 micro-g on both accelerometers) within 1 %
 * of their sum; the Schuler period measured from a 6-hour run to 0.1 %;
 * fixes, the alignment, damping, the random walks' variance, determinism. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "errm.h"
#include "motion.h"
#include "param.h"
#include "tcheck.h"

#define PI_D 3.14159265358979323846
#define G_FPS2 32.174              /* the same sea-level g as docs/errors.md */
#define R_FT 20925646.3
#define W_IE 7.292115e-5
#define DPH (PI_D / 180.0 / 3600.0)
#define UG (1e-6 * G_FPS2)

static double ws(void)
{
    return sqrt(G_FPS2 / R_FT);
}

/* A database with the model on and every error source zero but those set. */
static void quiet_db(param_set_t *db)
{
    CHECK_EQ(param_defaults(db, 3), 0);
    db->v[PARAM_ERRORS] = 1.0;
    db->v[PARAM_GYRO_DRIFT_N] = 0.0;
    db->v[PARAM_GYRO_DRIFT_E] = 0.0;
    db->v[PARAM_GYRO_DRIFT_V] = 0.0;
    db->v[PARAM_ACCEL_BIAS_N] = 0.0;
    db->v[PARAM_ACCEL_BIAS_E] = 0.0;
    db->v[PARAM_GYRO_ARW] = 0.0;
    db->v[PARAM_ACCEL_VRW] = 0.0;
}

/* the closed forms at the equator, t in s */
static double cf_bias(double b_fps2, double t)
{
    const double w = ws();
    return b_fps2 / (w * w) * (1.0 - cos(w * t));
}

static double cf_drift_n(double eps, double t)
{
    const double w = ws();
    return R_FT * eps * (t - sin(w * t) / w);
}

static double cf_drift_e(double eps, double t)
{
    const double w = ws();
    const double a = -G_FPS2 * eps / W_IE / (w * w - W_IE * W_IE);
    return a * (sin(W_IE * t) - W_IE / w * sin(w * t));
}

static double cf_drift_d_pos(double eps, double t)
{
    const double w = ws();
    const double f = -G_FPS2 * eps / W_IE;
    return f * (1.0 - cos(w * t)) / (w * w) -
           f * (cos(W_IE * t) - cos(w * t)) / (w * w - W_IE * W_IE);
}

static double cf_drift_d_hdg_deg(double eps, double t)
{
    return eps / W_IE * sin(W_IE * t) * 180.0 / PI_D;
}

/* the reported-minus-true position, ft, after the report slice */
static double pos_n(const errm_t *e)
{
    return e->d.lat_rad * R_FT;
}

static double pos_e(const errm_t *e)
{
    return e->d.lon_rad * R_FT;   /* at the equator cos L = 1 */
}

/* The documented example over 24 hours, compared at every step. */
static void test_day(void)
{
    param_set_t db;
    quiet_db(&db);
    const double eps = 0.01, b = 50.0;
    db.v[PARAM_GYRO_DRIFT_N] = eps;
    db.v[PARAM_GYRO_DRIFT_E] = eps;
    db.v[PARAM_GYRO_DRIFT_V] = eps;
    db.v[PARAM_ACCEL_BIAS_N] = b;
    db.v[PARAM_ACCEL_BIAS_E] = b;
    static errm_t e;
    errm_init(&e, &db, 0.0, 0u);
    const uint32_t steps = (uint32_t)(86400.0 / ERRM_STEP_S);
    double worst_n = 0.0, worst_e = 0.0, worst_h = 0.0, max_n = 0.0, max_e = 0.0, max_h = 0.0;
    uint64_t n = 0;
    for (uint32_t i = 0; i < steps; i++) {
        errm_run(&e, n, 1u, 0.0, 0.0);
        n += ERRM_STEP_FRAMES;
        const double t = (double)n * MOTION_FRAME_S;   /* the state is at the step's end */
        const double cn = cf_bias(b * UG, t) + cf_drift_e(eps * DPH, t) +
                          cf_drift_d_pos(eps * DPH, t);
        const double ce = cf_bias(b * UG, t) + cf_drift_n(eps * DPH, t);
        /* the heading's closed form from tilt E and azimuth: eps_E and eps_D */
        const double ch = cf_drift_d_hdg_deg(eps * DPH, t) -
                          eps * DPH / W_IE * (1.0 - cos(W_IE * t)) * 180.0 / PI_D;
        worst_n = fmax(worst_n, fabs(pos_n(&e) - cn));
        worst_e = fmax(worst_e, fabs(pos_e(&e) - ce));
        worst_h = fmax(worst_h, fabs(e.d.hdg_deg - ch));
        max_n = fmax(max_n, fabs(cn));
        max_e = fmax(max_e, fabs(ce));
        max_h = fmax(max_h, fabs(ch));
    }
    fprintf(stderr, "day: N %g/%g E %g/%g H %g/%g\n", worst_n, max_n, worst_e, max_e, worst_h, max_h);
    /* 1 % of each closed form's largest value over the day */
    CHECK(max_n > 1000.0 && max_e > 1000.0 && max_h > 0.01);
    CHECK(worst_n <= 0.01 * max_n);
    CHECK(worst_e <= 0.01 * max_e);
    CHECK(worst_h <= 0.01 * max_h);
}

/* Each source alone, its closed form at a few times (1e-3 of the value). */
static void test_sources(void)
{
    param_set_t db;
    static errm_t e;
    const double times[] = {600.0, 2533.0, 5067.0, 20000.0};
    for (int src = 0; src < 4; src++) {
        quiet_db(&db);
        const param_id_t ids[] = {PARAM_ACCEL_BIAS_N, PARAM_ACCEL_BIAS_E, PARAM_GYRO_DRIFT_N,
                                  PARAM_GYRO_DRIFT_E};
        db.v[ids[src]] = src < 2 ? 100.0 : 0.01;
        errm_init(&e, &db, 0.0, 0u);
        uint64_t n = 0;
        for (size_t k = 0; k < sizeof times / sizeof times[0]; k++) {
            const uint32_t to = (uint32_t)(times[k] / ERRM_STEP_S);
            errm_run(&e, n, to - (uint32_t)(n / ERRM_STEP_FRAMES), 0.0, 0.0);
            n = (uint64_t)to * ERRM_STEP_FRAMES;
            const double t = (double)n * MOTION_FRAME_S;
            double want, got;
            if (src == 0) {
                want = cf_bias(100.0 * UG, t);
                got = pos_n(&e);
            } else if (src == 1) {
                want = cf_bias(100.0 * UG, t);
                got = pos_e(&e);
            } else if (src == 2) {
                want = cf_drift_n(0.01 * DPH, t);
                got = pos_e(&e);
            } else {
                want = cf_drift_e(0.01 * DPH, t);
                got = pos_n(&e);
            }
            CHECK_NEAR(got, want, 1e-3 * fabs(want) + 1e-3);   /* ft */
        }
    }
    /* vertical drift: the heading error grows as eps t at the start */
    quiet_db(&db);
    db.v[PARAM_GYRO_DRIFT_V] = 0.1;
    errm_init(&e, &db, 0.0, 0u);
    errm_run(&e, 0u, 600u, 0.0, 0.0);
    const double t = 600.0 * ERRM_STEP_S;
    CHECK_NEAR(e.d.hdg_deg, 0.1 * t / 3600.0, 1e-3 * 0.1 * t / 3600.0);
}

/* The Schuler period from the zero crossings of the velocity error in a
 * 6-hour run: 2 pi sqrt(R/g) to 0.1 %. */
static void test_period(void)
{
    param_set_t db;
    quiet_db(&db);
    db.v[PARAM_ACCEL_BIAS_N] = 100.0;
    static errm_t e;
    errm_init(&e, &db, 0.0, 0u);
    double prev = 0.0, first = -1.0, last = -1.0;
    int crossings = 0;
    const uint32_t steps = (uint32_t)(6.0 * 3600.0 / ERRM_STEP_S);
    uint64_t n = 0;
    for (uint32_t i = 0; i < steps; i++) {
        errm_run(&e, n, 1u, 0.0, 0.0);
        n += ERRM_STEP_FRAMES;
        const double v = e.d.vn_fps, t = (double)n * MOTION_FRAME_S;
        if (i > 0u && prev > 0.0 && v <= 0.0) {
            /* a downward crossing, linearly interpolated */
            const double tc = t - ERRM_STEP_S * v / (v - prev);
            if (first < 0.0) {
                first = tc;
            }
            last = tc;
            crossings++;
        }
        prev = v;
    }
    CHECK(crossings >= 4);
    const double period = (last - first) / (double)(crossings - 1);
    const double want = 2.0 * PI_D * sqrt(R_FT / G_FPS2);
    fprintf(stderr, "period: %.4f s measured, %.4f s = 2 pi sqrt(R/g)\n", period, want);
    CHECK_NEAR(want / 60.0, 84.4, 0.1);
    CHECK_NEAR(period, want, 1e-3 * want);
}

/* A fix: the position error within the accuracy at once; an hourly fix
 * keeps it within the accuracy and the growth between fixes; the mode. */
static void test_fixes(void)
{
    param_set_t db;
    quiet_db(&db);
    db.v[PARAM_GYRO_DRIFT_N] = 0.01;
    db.v[PARAM_GYRO_DRIFT_E] = 0.01;
    db.v[PARAM_ACCEL_BIAS_N] = 50.0;
    db.v[PARAM_NAVSAT_ACCURACY] = 30.0;
    static errm_t e;
    errm_init(&e, &db, 0.0, 0u);
    errm_run(&e, 0u, 3000u, 0.0, 0.0);
    CHECK(hypot(pos_n(&e), pos_e(&e)) > 1000.0);
    CHECK_EQ(e.nav.mode, PARAM_NAV_UNAIDED);
    const uint64_t at = 3000u * (uint64_t)ERRM_STEP_FRAMES + 100u;
    CHECK_EQ(errm_fix(&e, 10.0, at), 0);
    CHECK(hypot(pos_n(&e), pos_e(&e)) <= 10.0);
    CHECK(hypot(e.x[ERRM_PN], e.x[ERRM_PE]) <= 10.0);
    CHECK_EQ(errm_fix(&e, 40000.0, at), ERRM_E_ACCURACY);
    CHECK_EQ(errm_fix(&e, NAN, at), ERRM_E_ACCURACY);
    CHECK(hypot(pos_n(&e), pos_e(&e)) <= 10.0);      /* nothing changed */
    errm_run(&e, 3001u * (uint64_t)ERRM_STEP_FRAMES, 1u, 0.0, 0.0);
    CHECK_EQ(e.nav.mode, PARAM_NAV_AIDED);
    CHECK_NEAR(e.nav.pos_m, 3.048, 0.1);              /* the fix's 10 ft, grown a little */
    /* no periodic fix: a manual one aids for 600 s, then UNAIDED again */
    errm_run(&e, 3002u * (uint64_t)ERRM_STEP_FRAMES, 580u, 0.0, 0.0);
    CHECK_EQ(e.nav.mode, PARAM_NAV_AIDED);
    errm_run(&e, 3582u * (uint64_t)ERRM_STEP_FRAMES, 20u, 0.0, 0.0);
    CHECK_EQ(e.nav.mode, PARAM_NAV_UNAIDED);
    CHECK(e.nav.pos_m > 3.048);

    /* hourly: the growth of an hour is at most the largest velocity error
     * of the closed forms (2 R eps + b/ws) times the time since the fix */
    db.v[PARAM_NAVSAT_INTERVAL] = 3600.0;
    errm_init(&e, &db, 0.0, 0u);
    const double vmax = hypot(2.1 * R_FT * 0.01 * DPH + 50.0 * UG / ws(),
                              2.1 * R_FT * 0.01 * DPH);
    double worst = 0.0;
    int aided = 0;
    uint64_t n = 0;
    for (uint32_t i = 0; i < (uint32_t)(86400.0 / ERRM_STEP_S); i++) {
        errm_run(&e, n, 1u, 0.0, 0.0);
        n += ERRM_STEP_FRAMES;
        const double since = (double)(n - e.fix_frame) * MOTION_FRAME_S;
        const double bound = (e.fixed ? 30.0 : 0.0) + vmax * since;
        worst = fmax(worst, hypot(pos_n(&e), pos_e(&e)) - bound);
        aided += e.nav.mode == PARAM_NAV_AIDED ? 1 : 0;
    }
    CHECK(worst <= 0.0);
    CHECK(aided > 70000);   /* aided from the first fix, an hour in */
    CHECK(e.fixed);
}

/* RESET GYRO: aligning for ALIGN_TIME, errors zero, then they grow again. */
static void test_align(void)
{
    param_set_t db;
    quiet_db(&db);
    db.v[PARAM_GYRO_DRIFT_V] = 0.1;
    db.v[PARAM_ALIGN_TIME] = 100.0;
    static errm_t e;
    errm_init(&e, &db, 0.5, 0u);
    errm_run(&e, 0u, 100u, 90.0, 0.5);
    CHECK(fabs(e.d.hdg_deg) > 0.001);
    const uint64_t at = 100u * (uint64_t)ERRM_STEP_FRAMES;
    errm_align(&e, at);
    CHECK_EQ(e.nav.mode, PARAM_NAV_ALIGNING);
    CHECK(e.d.hdg_deg == 0.0 && e.x[ERRM_TD] == 0.0);
    /* 100 s: 39062.5 frames */
    errm_run(&e, at, 97u, 90.0, 0.5);
    CHECK_EQ(e.nav.mode, PARAM_NAV_ALIGNING);
    CHECK(e.d.hdg_deg == 0.0);
    errm_run(&e, at + 97u * (uint64_t)ERRM_STEP_FRAMES, 10u, 90.0, 0.5);
    CHECK_EQ(e.nav.mode, PARAM_NAV_UNAIDED);
    CHECK(e.d.hdg_deg > 0.0);
    /* no alignment time: navigating at once */
    db.v[PARAM_ALIGN_TIME] = 0.0;
    errm_configure(&e, &db);
    errm_align(&e, at);
    CHECK_EQ(e.nav.mode, PARAM_NAV_UNAIDED);
}

/* EM-log damping: the Schuler oscillation of a velocity error decays. */
static void test_damping(void)
{
    param_set_t db;
    quiet_db(&db);
    static errm_t e;
    errm_init(&e, &db, 0.3, 0u);
    e.x[ERRM_VN] = 1.0;
    errm_damping(&e, true);
    double late = 0.0;
    uint64_t n = 0;
    for (uint32_t i = 0; i < 20000u; i++) {
        errm_run(&e, n, 1u, 0.0, 0.3);
        n += ERRM_STEP_FRAMES;
        if (i > 15000u) {
            late = fmax(late, fabs(e.d.vn_fps));
        }
    }
    /* zeta 0.5: exp(-zeta ws t) at t = 15000 s is 1e-4 */
    CHECK(late < 1e-3);
    errm_damping(&e, false);
    CHECK(!e.damping);
}

/* The random walks: the variance of the heading (ARW) and of the velocity
 * (VRW) error over many seeds after a short time, against sigma^2 t; the
 * same seed gives the same bits, another seed other bits. */
static void test_noise(void)
{
    param_set_t db;
    quiet_db(&db);
    static errm_t e;
    const uint32_t steps = 60u, runs = 400u;
    double sh = 0.0, sv = 0.0;
    /* each alone: the tilt's walk feeds the velocity through g */
    for (int pass = 0; pass < 2; pass++) {
        db.v[PARAM_GYRO_ARW] = pass == 0 ? 0.05 : 0.0;     /* deg/sqrt(h) */
        db.v[PARAM_ACCEL_VRW] = pass == 1 ? 0.5 : 0.0;     /* ft/s/sqrt(h) */
        for (uint32_t r = 0; r < runs; r++) {
            db.v[PARAM_ERR_SEED] = (double)r;
            errm_init(&e, &db, 0.0, 0u);
            errm_run(&e, 0u, steps, 0.0, 0.0);
            if (pass == 0) {
                sh += e.d.hdg_deg * e.d.hdg_deg;
            } else {
                sv += e.d.ve_fps * e.d.ve_fps;
            }
        }
    }
    db.v[PARAM_GYRO_ARW] = 0.05;
    db.v[PARAM_ACCEL_VRW] = 0.5;
    const double t = steps * ERRM_STEP_S;
    const double want_h = 0.05 * 0.05 * t / 3600.0;   /* deg^2 */
    const double want_v = 0.5 * 0.5 * t / 3600.0;     /* (ft/s)^2 */
    CHECK_NEAR(sh / runs, want_h, 0.2 * want_h);
    CHECK_NEAR(sv / runs, want_v, 0.2 * want_v);
    /* determinism */
    errm_t a, b;
    db.v[PARAM_ERR_SEED] = 7.0;
    errm_init(&a, &db, 0.2, 0u);
    errm_init(&b, &db, 0.2, 0u);
    errm_run(&a, 0u, 50u, 30.0, 0.2);
    errm_run(&b, 0u, 50u, 30.0, 0.2);
    CHECK(memcmp(a.x, b.x, sizeof a.x) == 0);
    db.v[PARAM_ERR_SEED] = 8.0;
    errm_init(&b, &db, 0.2, 0u);
    errm_run(&b, 0u, 50u, 30.0, 0.2);
    CHECK(memcmp(a.x, b.x, sizeof a.x) != 0);
    /* the generator: a seed of 0 still runs; the normal's moments */
    uint64_t s = 1u;
    double m1 = 0.0, m2 = 0.0;
    for (int i = 0; i < 20000; i++) {
        const double z = errm_normal(&s);
        m1 += z;
        m2 += z * z;
    }
    CHECK_NEAR(m1 / 20000.0, 0.0, 0.03);
    CHECK_NEAR(m2 / 20000.0, 1.0, 0.04);
}

/* the parameters: defaults off and in range, names found */
static void test_params(void)
{
    param_set_t db;
    CHECK_EQ(param_defaults(&db, 7), 0);
    CHECK(db.v[PARAM_ERRORS] == 0.0);
    for (int i = PARAM_ERRORS; i <= PARAM_ERR_SEED; i++) {
        CHECK_EQ(param_check((param_id_t)i, db.v[i]), 0);
        CHECK_EQ(param_lookup(param_info((param_id_t)i)->name), i);
    }
    CHECK_EQ(param_check(PARAM_ERRORS, 0.5), PARAM_E_RANGE);
    CHECK_EQ(param_check(PARAM_ERR_SEED, 4294967295.0), 0);
    CHECK_EQ(param_check(PARAM_GYRO_DRIFT_V, 1.5), PARAM_E_RANGE);
    /* ERRORS = 0: the model reports no error */
    static errm_t e;
    errm_init(&e, &db, 0.0, 0u);
    CHECK(!e.on);
}

int main(void)
{
    test_params();
    test_sources();
    test_day();
    test_period();
    test_fixes();
    test_align();
    test_damping();
    test_noise();
    return tcheck_done();
}
