/* errm.c - the INS error model (errm.h; the equations: docs/errors.md).
 * Additions, multiplications, divisions and sqrt only (IEEE-754 rounds
 * each exactly), the sines and cosines motion.c's own: the same bits on
 * the host and the board. */
#include "errm.h"

#include <math.h>
#include <string.h>

#include "motion.h"

#define PI_D 3.14159265358979323846
#define DEG2RAD (PI_D / 180.0)
#define RAD2DEG (180.0 / PI_D)
#define M_PER_FT 0.3048
#define R_FT MOTION_RE_FT

static double frames_s(uint64_t n)
{
    return (double)n * MOTION_FRAME_S;
}

uint64_t errm_rand(uint64_t *s)
{
    /* xorshift64* (Vigna 2016): 64-bit integer operations only */
    uint64_t x = *s;
    x ^= x >> 12;
    x ^= x << 25;
    x ^= x >> 27;
    *s = x;
    return x * 0x2545F4914F6CDD1DULL;
}

double errm_normal(uint64_t *s)
{
    /* Irwin-Hall: four uniforms on [0, 1) have mean 2 and variance 1/3;
     * summed as 53-bit integers (exact), one conversion */
    uint64_t sum = 0;
    for (int i = 0; i < 4; i++) {
        sum += errm_rand(s) >> 11;
    }
    return (((double)sum * 0x1p-53) - 2.0) * 1.7320508075688772;
}

static uint64_t seed_state(double seed)
{
    const uint64_t k = (uint64_t)seed;
    const uint64_t s = (k * 0x9E3779B97F4A7C15ULL) ^ 0xD1B54A32D192ED03ULL;
    return s != 0u ? s : 1u;
}

void errm_configure(errm_t *e, const param_set_t *db)
{
    const double dph = DEG2RAD / 3600.0;            /* deg/h -> rad/s */
    const double ug = 1e-6 * ERRM_G_FPS2;           /* micro-g -> ft/s^2 */
    const double arw = db->v[PARAM_GYRO_ARW] * DEG2RAD / 60.0;   /* rad/sqrt(s) */
    const double vrw = db->v[PARAM_ACCEL_VRW] / 60.0;            /* ft/s/sqrt(s) */
    e->on = db->v[PARAM_ERRORS] != 0.0;
    e->eps_n = db->v[PARAM_GYRO_DRIFT_N] * dph;
    e->eps_e = db->v[PARAM_GYRO_DRIFT_E] * dph;
    e->eps_d = db->v[PARAM_GYRO_DRIFT_V] * dph;
    e->b_n = db->v[PARAM_ACCEL_BIAS_N] * ug;
    e->b_e = db->v[PARAM_ACCEL_BIAS_E] * ug;
    e->arw2 = arw * arw;
    e->vrw2 = vrw * vrw;
    e->arw_step = arw * sqrt(ERRM_STEP_S);
    e->vrw_step = vrw * sqrt(ERRM_STEP_S);
    e->ws = sqrt(ERRM_G_FPS2 / R_FT);
    e->eh = sqrt(0.5 * ((e->eps_n * e->eps_n) + (e->eps_e * e->eps_e)));
    e->bh = sqrt(0.5 * ((e->b_n * e->b_n) + (e->b_e * e->b_e)));
    e->db = db;
}

static void restart(errm_t *e, double seed, uint64_t align_end)
{
    (void)memset(e->x, 0, sizeof e->x);
    (void)memset(e->xm, 0, sizeof e->xm);
    (void)memset(&e->d, 0, sizeof e->d);
    e->next_start = align_end;
    e->rng = seed_state(seed);
    e->align_end = align_end;
    e->fix_frame = align_end;
    e->fix_sigma_ft = e->db->v[PARAM_NAVSAT_ACCURACY];
    e->fixed = false;
    e->slice = 0;
}

void errm_start(errm_t *e, const param_set_t *db, uint64_t frame)
{
    errm_configure(e, db);
    restart(e, db->v[PARAM_ERR_SEED], frame);
    e->nav.mode = PARAM_NAV_UNAIDED;
    e->nav.pos_m = e->fix_sigma_ft * M_PER_FT;
    e->nav.hdg_deg = ERRM_HDG0_DEG;
    e->nav.tilt_deg = ERRM_TILT0_DEG;
}

void errm_init(errm_t *e, const param_set_t *db, double lat_rad, uint64_t frame)
{
    double sl = 0.0, cl = 1.0;
    (void)memset(e, 0, sizeof *e);
    motion_sincos_rad(lat_rad, &sl, &cl);
    e->wsl = ERRM_WIE_RPS * sl;
    e->wcl = ERRM_WIE_RPS * cl;
    errm_start(e, db, frame);
}

void errm_align(errm_t *e, uint64_t frame)
{
    const double align_s = e->db->v[PARAM_ALIGN_TIME];
    const double n = align_s / MOTION_FRAME_S;
    restart(e, e->db->v[PARAM_ERR_SEED], frame + (uint64_t)n);
    if (align_s > 0.0) {
        e->nav.mode = PARAM_NAV_ALIGNING;
    } else {
        e->nav.mode = PARAM_NAV_UNAIDED;
    }
}

int errm_fix(errm_t *e, double acc_ft, uint64_t frame)
{
    const double acc = acc_ft < 0.0 ? e->db->v[PARAM_NAVSAT_ACCURACY] : acc_ft;
    int rc = 0;
    if (!(acc >= 0.0 && acc <= ERRM_ACC_MAX_FT)) {
        rc = ERRM_E_ACCURACY;
    } else {
        /* a uniform point of the square inscribed in the accuracy's circle */
        const double half = acc * 0.7071067811865476;
        const double un = (double)(errm_rand(&e->rng) >> 11) * 0x1p-53;
        const double ue = (double)(errm_rand(&e->rng) >> 11) * 0x1p-53;
        e->x[ERRM_PN] = half * (2.0 * un - 1.0);
        e->x[ERRM_PE] = half * (2.0 * ue - 1.0);
        /* the outputs of the frame after have it (not the next report's) */
        e->d.lat_rad = e->x[ERRM_PN] / R_FT;
        e->d.lon_rad = e->x[ERRM_PE] * ERRM_WIE_RPS / (R_FT * e->wcl);   /* wcl = W cos L */
        e->fix_frame = frame;
        e->fix_sigma_ft = acc;
        e->fixed = true;
    }
    return rc;
}

void errm_damping(errm_t *e, bool on)
{
    e->damping = on;
}

/* One row of the error dynamics (docs/errors.md, (1)-(7)): dx_i = f_i(x). */
static double deriv_row(const errm_t *e, const double *x, uint32_t i)
{
    const double c = e->damping ? 2.0 * ERRM_DAMP_ZETA * e->ws : 0.0;
    double d;
    switch (i) {
    case ERRM_PN: d = x[ERRM_VN]; break;
    case ERRM_PE: d = x[ERRM_VE]; break;
    case ERRM_VN:
        d = (ERRM_G_FPS2 * x[ERRM_TE]) + e->b_n - (2.0 * e->wsl * x[ERRM_VE]) - (c * x[ERRM_VN]);
        break;
    case ERRM_VE:
        d = (-ERRM_G_FPS2 * x[ERRM_TN]) + e->b_e + (2.0 * e->wsl * x[ERRM_VN]) - (c * x[ERRM_VE]);
        break;
    case ERRM_TN:
        d = (-e->wsl * x[ERRM_TE]) + (x[ERRM_VE] / R_FT) - (e->wsl * x[ERRM_PN] / R_FT) - e->eps_n;
        break;
    case ERRM_TE:
        d = (e->wsl * x[ERRM_TN]) + (e->wcl * x[ERRM_TD]) - (x[ERRM_VN] / R_FT) - e->eps_e;
        break;
    default:    /* ERRM_TD */
        d = (-e->wcl * x[ERRM_TE]) - (e->wcl * x[ERRM_PN] / R_FT) - e->eps_d;
        break;
    }
    return d;
}

/* The midpoint of the step (explicit midpoint rule, 2nd order) for the
 * rows [a, b): xm = x + dt/2 f(x). x is not changed while the rows are
 * done, so any split of them gives the same bits. */
static void mid_rows(errm_t *e, uint32_t a, uint32_t b)
{
    for (uint32_t i = a; i < b; i++) {
        e->xm[i] = e->x[i] + (0.5 * ERRM_STEP_S * deriv_row(e, e->x, i));
    }
}

/* The step's end for the rows [a, b): x += dt f(xm) (each row writes only
 * its own x, which the others do not read). */
static void end_rows(errm_t *e, uint32_t a, uint32_t b)
{
    for (uint32_t i = a; i < b; i++) {
        e->x[i] += ERRM_STEP_S * deriv_row(e, e->xm, i);
    }
}

static void noise(errm_t *e)
{
    e->x[ERRM_VIN] += ERRM_STEP_S * e->xm[ERRM_VN];
    e->x[ERRM_VIE] += ERRM_STEP_S * e->xm[ERRM_VE];
    if (e->arw_step > 0.0) {
        e->x[ERRM_TN] += e->arw_step * errm_normal(&e->rng);
        e->x[ERRM_TE] += e->arw_step * errm_normal(&e->rng);
        e->x[ERRM_TD] += e->arw_step * errm_normal(&e->rng);
    }
    if (e->vrw_step > 0.0) {
        e->x[ERRM_VN] += e->vrw_step * errm_normal(&e->rng);
        e->x[ERRM_VE] += e->vrw_step * errm_normal(&e->rng);
    }
}

static double cap(double v, double max)
{
    return v < max ? v : max;
}

/* The INS's own accuracy: a one-sigma envelope per axis from the
 * parameters (docs/errors.md, the accuracies), one square root a slice:
 * position, velocity, heading, tilt. */
static void sigma_pos(errm_t *e, uint64_t frame)
{
    const double tp = frames_s(frame - e->fix_frame);
    const double ws2 = e->ws * e->ws;
    const double pd = R_FT * e->eh * tp;
    const double pb = e->bh * cap(0.5 * tp * tp, 2.0 / ws2);
    const double p2 = (e->fix_sigma_ft * e->fix_sigma_ft) + (pd * pd) + (pb * pb) +
                      (e->vrw2 * tp * tp * tp / 3.0);
    e->nav.pos_m = cap(sqrt(p2) * M_PER_FT, 10000.0);
}

static void sigma_vel(errm_t *e, uint64_t frame)
{
    const double tp = frames_s(frame - e->fix_frame);
    const double vd = R_FT * e->eh * cap(e->ws * tp, 2.0);
    const double vb = e->bh * cap(tp, 1.0 / e->ws);
    const double v2 = (vd * vd) + (vb * vb) + (e->vrw2 * tp);
    e->nav.vel_mps = cap(sqrt(v2) * M_PER_FT, 100.0);
}

static void sigma_hdg(errm_t *e, uint64_t frame)
{
    const double ta = frames_s(frame - e->align_end);
    const double hd = fabs(e->eps_d) * cap(ta, 1.0 / ERRM_WIE_RPS);
    const double h0 = ERRM_HDG0_DEG * DEG2RAD;
    const double h2 = (h0 * h0) + (hd * hd) + (e->arw2 * ta);
    e->nav.hdg_deg = cap(sqrt(h2) * RAD2DEG, 9.999);
}

static void sigma_tilt(errm_t *e, uint64_t frame)
{
    const double ta = frames_s(frame - e->align_end);
    const double t0 = ERRM_TILT0_DEG * DEG2RAD;
    const double tb = e->bh / ERRM_G_FPS2;
    const double te = e->eh / e->ws;
    const double t2 = (t0 * t0) + (tb * tb) + (te * te) + (e->arw2 * cap(ta, 1.0 / e->ws));
    e->nav.tilt_deg = cap(sqrt(t2) * RAD2DEG, 9.999);
}

/* the attitude and speed errors the outputs add, at the heading now */
static void delta_att(errm_t *e, double heading_deg)
{
    double sh = 0.0, ch = 1.0;
    const double *x = e->x;
    motion_sincos_deg(heading_deg, &sh, &ch);
    /* reported - true is minus the computed frame's error angle */
    e->d.hdg_deg = -x[ERRM_TD] * RAD2DEG;
    e->d.roll_deg = -((x[ERRM_TN] * ch) + (x[ERRM_TE] * sh)) * RAD2DEG;
    e->d.pitch_deg = -((x[ERRM_TE] * ch) - (x[ERRM_TN] * sh)) * RAD2DEG;
    e->d.speed_kt = ((x[ERRM_VN] * ch) + (x[ERRM_VE] * sh)) / MOTION_FPS_PER_KT;
}

/* the position and velocity errors, at the latitude now (also the
 * latitude terms of the next step) */
static void delta_pos(errm_t *e, double lat_rad)
{
    double sl = 0.0, cl = 1.0;
    const double *x = e->x;
    motion_sincos_rad(lat_rad, &sl, &cl);
    e->wsl = ERRM_WIE_RPS * sl;
    e->wcl = ERRM_WIE_RPS * cl;
    e->d.lat_rad = x[ERRM_PN] / R_FT;
    e->d.lon_rad = x[ERRM_PE] / (R_FT * cl);
    e->d.vn_fps = x[ERRM_VN];
    e->d.ve_fps = x[ERRM_VE];
    e->d.vin_ft = x[ERRM_VIN];
    e->d.vie_ft = x[ERRM_VIE];
}

/* the periodic fix (the first in the first step after the alignment) and
 * the mode */
static void fix_and_mode(errm_t *e, uint64_t frame)
{
    const double interval_s = e->db->v[PARAM_NAVSAT_INTERVAL];
    const double win = interval_s > 0.0 ? interval_s : ERRM_MANUAL_WINDOW_S;
    if (interval_s > 0.0 && (!e->fixed || frames_s(frame - e->fix_frame) >= interval_s)) {
        (void)errm_fix(e, -1.0, frame);   /* NAVSAT_ACCURACY is in range */
    }
    if (e->fixed && frames_s(frame - e->fix_frame) <= win + ERRM_STEP_S) {
        e->nav.mode = PARAM_NAV_AIDED;
    } else {
        e->nav.mode = PARAM_NAV_UNAIDED;
    }
}

/* One slice k of the step: a few dozen soft-float operations at most (the
 * board's frame), in this order. */
static void slice_work(errm_t *e, uint32_t k, uint64_t frame, double heading_deg, double lat_rad)
{
    switch (k) {
    case 0u: mid_rows(e, ERRM_PN, ERRM_TN); break;
    case 1u: mid_rows(e, ERRM_TN, ERRM_ND); break;
    case 2u: end_rows(e, ERRM_PN, ERRM_TN); break;
    case 3u: end_rows(e, ERRM_TN, ERRM_ND); break;
    case 4u: noise(e); break;
    case 5u: fix_and_mode(e, frame); break;
    case 6u: delta_pos(e, lat_rad); break;
    case 7u: delta_att(e, heading_deg); break;
    case 8u: sigma_pos(e, frame); break;
    case 9u: sigma_vel(e, frame); break;
    case 10u: sigma_hdg(e, frame); break;
    default: sigma_tilt(e, frame); break;
    }
}

void errm_slice(errm_t *e, uint64_t frame, double heading_deg, double lat_rad)
{
    if (frame < e->align_end) {
        e->slice = 0;       /* aligning: the errors stay as they restarted */
    } else if (e->slice != 0u || frame >= e->next_start) {
        if (e->slice == 0u) {
            e->next_start += ERRM_STEP_FRAMES;   /* a step every 1.024 s */
        }
        slice_work(e, e->slice, frame, heading_deg, lat_rad);
        e->slice = (e->slice + 1u) % ERRM_SLICES;
    } else { /* the step is done: wait for the next */ }
}

void errm_run(errm_t *e, uint64_t frame, uint32_t steps, double heading_deg, double lat_rad)
{
    uint64_t n = frame;
    for (uint32_t i = 0; i < steps; i++) {
        for (uint32_t k = 0; k < ERRM_SLICES; k++) {
            errm_slice(e, n + ((uint64_t)k * ERRM_SLICE_FRAMES), heading_deg, lat_rad);
        }
        n += ERRM_STEP_FRAMES;
    }
}

void errm_position(errm_t *e, double lat_rad, double lon_rad)
{
    const double pi = 3.14159265358979323846;
    double lon = lon_rad + e->d.lon_rad;
    if (lon >= pi) {
        lon -= 2.0 * pi;
    } else if (lon < -pi) {
        lon += 2.0 * pi;
    } else { /* in range */ }
    e->rep_lat_deg = (lat_rad + e->d.lat_rad) * (180.0 / pi);
    e->rep_lon_deg = lon * (180.0 / pi);
}
