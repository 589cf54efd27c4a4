/* motion.c - ship motion model (motion.md 3-7; see motion.h).
 *
 * The frame path, in short (figures: docs/performance.md, board section):
 * - roll, pitch, yaw every frame: the phasor A (sin, cos) of w t + phi
 *   of each is rotated by w x 2.56 ms (4 multiplications, 2 additions);
 *   at each 16-frame block start it is replaced by the phasor of that
 *   frame prepared ahead (the previous block start rotated by w x 40.96 ms,
 *   or, every 16 blocks, the closed form), so that at most 15 rotations and
 *   16 block rotations separate a value from the closed form: a relative
 *   error of a few 1e-15 (tests/unit/test_motion_frames.c), where a
 *   message's LSB is 3e-5 of its field's range and the trace check allows
 *   2e-11. The phasor carries the amplitude: the value is its sine part,
 *   the rate w times its cosine part.
 * - surge, sway, heave (16 frames): the same phasors, block to block.
 * - velocity (16 frames) and position (508 frames): computed ahead in
 *   slices by motion_ahead_frame() from the predicted inputs of their frame
 *   (the phasors above, the turn and speed ramps), and used in that frame
 *   only if the inputs there are those predicted, bit for bit; the same
 *   functions compute them in the frame otherwise, so either way the result
 *   is the same.
 * - every sine, cosine and logarithm: motion_sincos_rad/_deg and
 *   motion_log1p below (additions, multiplications, divisions only), so the
 *   host and the board get the same bits. */
#include "motion.h"

#include <math.h>
#include <string.h>

#include "simtime.h"

#define DEG2RAD (3.14159265358979323846 / 180.0)
#define RAD2DEG (180.0 / 3.14159265358979323846)

/* Frame times are n x 2.56 ms held in doubles, so t - t0 carries rounding
 * of a few ulps of t (1.5e-11 s at 24 h). A turn or ramp whose end falls on
 * a frame start must end in that frame, not one update later: an end within
 * 1 us after the time of an update belongs to that update (frames are
 * 2560 us apart, and ulp(t) stays below 1 us for over a century). */
#define END_EPS_S 1e-6

/* The block chain is re-anchored to the closed form every ANCHOR_BLOCKS
 * blocks (one sinusoid per block); a phasor that has gone AGE_MAX roundings
 * without (the look-ahead never ran) is evaluated in closed form. */
#define ANCHOR_BLOCKS 16u
#define AGE_MAX 1024u

static bool same(double a, double b)
{
    uint64_t x, y;
    (void)memcpy(&x, &a, sizeof x);
    (void)memcpy(&y, &b, sizeof y);
    return x == y;
}

/* ---- sine, cosine and ln(1 + x) of our own ---- */

/* x = k pi/64 + r (in degrees k 2.8125 + r), |r| <= pi/128:
 *   sin x = T[k] cos r + T'[k] sin r,  cos x = T'[k] cos r - T[k] sin r,
 * T a table of sin(j pi/64) (T' its mirror, the quadrant by symmetry), and
 *   sin r = r + r z S(z),  cos r = 1 - z/2 + z^2 C(z),  z = r^2,
 * S and C near-minimax. Beyond 3.2e6 rad the reduction is by pi/2 and the
 * polynomials longer ("full", |r| <= 0.786). bench/motion_poly.py derives
 * these constants and checks the functions: at most 3.2 ulp. */
static const double k_sin64[33] = {
    0x0.0p+0, 0x1.91f65f10dd814p-5, 0x1.917a6bc29b42cp-4, 0x1.2c8106e8e613ap-3,
    0x1.8f8b83c69a60bp-3, 0x1.f19f97b215f1bp-3, 0x1.294062ed59f06p-2, 0x1.58f9a75ab1fddp-2,
    0x1.87de2a6aea963p-2, 0x1.b5d1009e15cc0p-2, 0x1.e2b5d3806f63bp-2, 0x1.073879922ffeep-1,
    0x1.1c73b39ae68c8p-1, 0x1.30ff7fce17035p-1, 0x1.44cf325091dd6p-1, 0x1.57d69348ceca0p-1,
    0x1.6a09e667f3bcdp-1, 0x1.7b5df226aafafp-1, 0x1.8bc806b151741p-1, 0x1.9b3e047f38741p-1,
    0x1.a9b66290ea1a3p-1, 0x1.b728345196e3ep-1, 0x1.c38b2f180bdb1p-1, 0x1.ced7af43cc773p-1,
    0x1.d906bcf328d46p-1, 0x1.e212104f686e5p-1, 0x1.e9f4156c62ddap-1, 0x1.f0a7efb9230d7p-1,
    0x1.f6297cff75cb0p-1, 0x1.fa7557f08a517p-1, 0x1.fd88da3d12526p-1, 0x1.ff621e3796d7ep-1,
    0x1.0000000000000p+0};
static const double k_s_tab[3] = {-0x1.5555555555555p-3, 0x1.11111110c1df1p-7,
                                  -0x1.a018ab5447ab4p-13};
static const double k_c_tab[2] = {0x1.555555552dbc5p-5, -0x1.6c15c0b333e20p-10};
static const double k_s_full[6] = {-0x1.5555555555555p-3, 0x1.1111111110ba8p-7,
                                   -0x1.a01a019e812c9p-13, 0x1.71de37934ee9ap-19,
                                   -0x1.ae6007a56aa8dp-26, 0x1.5e09e3f1cd7b0p-33};
static const double k_c_full[6] = {0x1.5555555555555p-5, -0x1.6c16c16c16962p-10,
                                   0x1.a01a019f4d709p-16, -0x1.27e4fa163c142p-22,
                                   0x1.1eeb673a2e0cap-29, -0x1.907c6d159beaap-37};

/* |x| <= pi/128 */
static void poly_tab(double x, double *s, double *c)
{
    double z = x * x;
    double ps = k_s_tab[0] + z * (k_s_tab[1] + z * k_s_tab[2]);
    double pc = k_c_tab[0] + z * k_c_tab[1];
    *s = x + (x * z) * ps;
    *c = (1.0 - 0.5 * z) + (z * z) * pc;
}

/* |x| <= 0.786 */
static void poly_full(double x, double *s, double *c)
{
    double z = x * x;
    double ps = k_s_full[0] +
                z * (k_s_full[1] +
                     z * (k_s_full[2] + z * (k_s_full[3] + z * (k_s_full[4] + z * k_s_full[5]))));
    double pc = k_c_full[0] +
                z * (k_c_full[1] +
                     z * (k_c_full[2] + z * (k_c_full[3] + z * (k_c_full[4] + z * k_c_full[5]))));
    *s = x + (x * z) * ps;
    *c = (1.0 - 0.5 * z) + (z * z) * pc;
}

/* x = q pi/2 + r: sin and cos of x from those of r */
static void quadrant(uint32_t q, double sr, double cr, double *s, double *c)
{
    switch (q & 3u) {
    case 0: *s = sr; *c = cr; break;
    case 1: *s = cr; *c = -sr; break;
    case 2: *s = -sr; *c = -cr; break;
    default: *s = -cr; *c = sr; break;
    }
}

/* x = k pi/64 + r */
static void table_sincos(uint32_t k, double r, double *s, double *c)
{
    double sr, cr;
    poly_tab(r, &sr, &cr);
    uint32_t j = k & 31u;
    double st = k_sin64[j], ct = k_sin64[32u - j];
    quadrant(k >> 5, st * cr + ct * sr, ct * cr - st * sr, s, c);
}

/* Rounding to the nearest integer by adding and removing 1.5 x 2^52 (no
 * library call; IEEE doubles without extended precision) */
#define ROUND_MAGIC 0x1.8p52

/* pi/2 in four parts, the first three of 27 bits: q x part is exact for
 * |q| < 2^26, and x - q pi/2 loses nothing for |x| < 1.05e8; the parts / 32
 * for pi/64, |x| < 3.2e6 */
#define PIO2_1 0x1.921fb54000000p+0
#define PIO2_2 0x1.10b4610000000p-30
#define PIO2_3 0x1.a626330000000p-58
#define PIO2_4 0x1.45c06e0e68948p-86
#define INV_PIO2 0x1.45f306dc9c883p-1
#define INV_PIO64 0x1.45f306dc9c883p+4

void motion_sincos_rad(double x, double *s, double *c)
{
    double ax = fabs(x);
    if (ax < 3.2e6) {
        double fk = x * INV_PIO64 + ROUND_MAGIC;
        fk -= ROUND_MAGIC;
        double r = (((x - fk * (PIO2_1 / 32.0)) - fk * (PIO2_2 / 32.0)) - fk * (PIO2_3 / 32.0)) -
                   fk * (PIO2_4 / 32.0);
        table_sincos((uint32_t)(int64_t)fk, r, s, c);
        return;
    }
    if (!(ax < 1.05e8)) {
        *s = sin(x);        /* beyond 8 years at 0.4 rad/s, or not finite */
        *c = cos(x);
        return;
    }
    double fq = x * INV_PIO2 + ROUND_MAGIC;
    fq -= ROUND_MAGIC;
    double r = (((x - fq * PIO2_1) - fq * PIO2_2) - fq * PIO2_3) - fq * PIO2_4;
    double sr, cr;
    poly_full(r, &sr, &cr);
    quadrant((uint32_t)(int64_t)fq, sr, cr, s, c);
}

/* In degrees the reduction x - 2.8125 k is exact (|x| < 2^47): only r deg
 * -> rad rounds */
void motion_sincos_deg(double x, double *s, double *c)
{
    if (!(fabs(x) < 1e14)) {
        motion_sincos_rad(x * DEG2RAD, s, c);
        return;
    }
    double fk = x * (16.0 / 45.0) + ROUND_MAGIC;
    fk -= ROUND_MAGIC;
    table_sincos((uint32_t)(int64_t)fk, (x - fk * 2.8125) * DEG2RAD, s, c);
}

#define LN2_HI 0x1.62e42fee00000p-1     /* 32 bits: e LN2_HI is exact */
#define LN2_LO 0x1.a39ef35793c76p-33
#define SQRT2 1.41421356237309504880

/* 2 atanh(y) = 2 (y + y^3/3 + y^5/5 + ...), |y| small; n odd terms after y */
static double atanh2(double y, int n)
{
    static const double k_inv_odd[10] = {1.0 / 3.0,  1.0 / 5.0,  1.0 / 7.0,  1.0 / 9.0,
                                         1.0 / 11.0, 1.0 / 13.0, 1.0 / 15.0, 1.0 / 17.0,
                                         1.0 / 19.0, 1.0 / 21.0};
    double y2 = y * y;
    double p = k_inv_odd[n - 1];
    for (int i = n - 2; i >= 0; i--) {
        p = k_inv_odd[i] + y2 * p;
    }
    double y2y = 2.0 * y;
    return y2y + y2y * (y2 * p);
}

double motion_log1p(double x)
{
    if (!(x > -1.0) || isinf(x)) {
        return log1p(x);    /* -1, below, NaN, +inf: the library's answer */
    }
    if (fabs(x) < 0.0625) {
        /* log(1 + x) = 2 atanh(x / (2 + x)), |y| < 0.033: 6 terms to 1e-19 */
        return atanh2(x / (2.0 + x), 6);
    }
    /* v = 1 + x = 2^e f, f in (sqrt(1/2), sqrt(2)]: log v = e ln 2 +
     * 2 atanh((f - 1) / (f + 1)), |y| <= 0.172: 10 terms to 1e-17; plus the
     * rounding of 1 + x, (x - (v - 1)) / v */
    double v = 1.0 + x;
    double corr = (x - (v - 1.0)) / v;
    uint64_t b;
    (void)memcpy(&b, &v, sizeof b);
    const uint64_t biased = (b >> 52) & 0x7ffu;   /* the exponent field */
    int e = (int)biased - 1023;
    b = (b & 0x000fffffffffffffull) | 0x3ff0000000000000ull;
    double f;
    (void)memcpy(&f, &b, sizeof f);
    if (f > SQRT2) {
        f *= 0.5;
        e++;
    }
    double lf = atanh2((f - 1.0) / (f + 1.0), 10);
    return (double)e * LN2_HI + (lf + ((double)e * LN2_LO + corr));
}

/* ---- pure pieces shared by both paths ---- */

static uint64_t bits_of(double x)
{
    uint64_t b;
    (void)memcpy(&b, &x, sizeof b);
    return b;
}

double motion_wrap360(double deg)
{
    /* [0, 360) and [360, 720), the heading's cases, without fmod and by
     * the bits (a non-negative double orders as its bits): the same result,
     * fmod being exact and deg - 360 exact there */
    uint64_t b = bits_of(deg);
    if (b < 0x4076800000000000ull) {                /* +0 <= deg < 360 */
        return deg;
    }
    if (b < 0x4086800000000000ull) {                /* 360 <= deg < 720 */
        return deg - 360.0;
    }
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

/* The time since the previous update: exactly the nominal interval when it
 * is one (t - t_prev of two frame times carries rounding), else the time
 * that passed (frames skipped by the host timer after a stall). */
static double interval(double elapsed, double nominal)
{
    return fabs(elapsed - nominal) < END_EPS_S ? nominal : elapsed;
}

/* The course and its rate at t during a turn; true when the turn has ended
 * (the course is then the commanded one, held exactly). */
static bool turn_at(const motion_state_t *s, double t, double *course, double *rate)
{
    double elapsed = t - s->turn_t0_s;
    double swept = s->turn_rate_dps * elapsed;
    if (elapsed >= s->turn_total_deg / s->turn_rate_dps - END_EPS_S) {
        *course = s->turn_to_deg;
        *rate = 0.0;
        return true;
    }
    *course = motion_wrap360(s->turn_from_deg + (double)s->turn_dir * swept);
    *rate = s->turn_dir * s->turn_rate_dps;
    return false;
}

/* The speed at t during a ramp; true when the ramp has ended. */
static bool ramp_at(const motion_state_t *s, double t, double *speed)
{
    double elapsed = t - s->spd_t0_s;
    if (elapsed >= s->spd_dur_s - END_EPS_S) {
        *speed = s->spd_to_kt;
        return true;
    }
    double frac = elapsed / s->spd_dur_s;
    *speed = s->spd_from_kt + (s->spd_to_kt - s->spd_from_kt) * frac;
    return false;
}

void motion_velocity_eval(const motion_vel_in_t *in, const motion_vel_trig_t *tr,
                          double *vn_fps, double *ve_fps, double *vz_fps)
{
    double a = in->lac_a, b = in->lac_b, c = in->lac_c;
    double wp = in->roll_rate_dps * DEG2RAD;
    double wq = in->pitch_rate_dps * DEG2RAD;
    double wr = in->heading_rate_dps * DEG2RAD;
    /* body axes x fwd, y stbd, z down; omega x r for the lever arm */
    double vx = in->speed_kt * MOTION_FPS_PER_KT + in->surge_vel_fps + (wq * c - wr * b);
    double vy = in->sway_vel_fps + (wr * a - wp * c);
    double vz = -in->heave_vel_fps + (wp * b - wq * a);
    /* C = Rz(alpha) Ry(theta) Rx(phi); Rx(phi) v */
    double y1 = tr->cf * vy - tr->sf * vz;
    double z1 = tr->sf * vy + tr->cf * vz;
    /* Ry(theta) */
    double x2 = tr->ct * vx + tr->st * z1;
    double z2 = -tr->st * vx + tr->ct * z1;
    /* Rz(alpha) */
    *vn_fps = tr->ca * x2 - tr->sa * y1;
    *ve_fps = tr->sa * x2 + tr->ca * y1;
    *vz_fps = z2;
}

static void vel_gather(const motion_t *m, motion_vel_in_t *in)
{
    const motion_state_t *s = &m->s;
    const double *v = m->p->v;
    in->roll_deg = s->roll_deg;
    in->pitch_deg = s->pitch_deg;
    in->heading_deg = s->heading_deg;
    in->roll_rate_dps = s->roll_rate_dps;
    in->pitch_rate_dps = s->pitch_rate_dps;
    in->heading_rate_dps = s->heading_rate_dps;
    in->speed_kt = s->speed_kt;
    in->surge_vel_fps = s->surge_vel_fps;
    in->sway_vel_fps = s->sway_vel_fps;
    in->heave_vel_fps = s->heave_vel_fps;
    in->lac_a = v[PARAM_LAC_A];
    in->lac_b = v[PARAM_LAC_B];
    in->lac_c = v[PARAM_LAC_C];
}

static void vel_trig(const motion_vel_in_t *in, motion_vel_trig_t *tr)
{
    motion_sincos_deg(in->roll_deg, &tr->sf, &tr->cf);
    motion_sincos_deg(in->pitch_deg, &tr->st, &tr->ct);
    motion_sincos_deg(in->heading_deg, &tr->sa, &tr->ca);
}

/* The trapezoid integrals over dt since the previous velocity update */
static void vel_integrate(motion_state_t *s, double dt)
{
    if (s->vi_have_prev) {
        s->vi_n_ft += (s->vel_n_prev + s->vel_n_fps) * 0.5 * dt;
        s->vi_e_ft += (s->vel_e_prev + s->vel_e_fps) * 0.5 * dt;
    }
    s->vel_n_prev = s->vel_n_fps;
    s->vel_e_prev = s->vel_e_fps;
    s->vi_have_prev = true;
}

/* ---- the rhumb line, in stages ---- */

enum { RH_TRIG, RH_DPHI, RH_CASE1_A, RH_CASE1_B, RH_CASE1_END, RH_CASE2_A, RH_CASE2_END,
       RH_DONE };

static void rhumb_begin(motion_rhumb_t *r, double lat_rad, double lon_rad, double alpha_deg,
                        double d_ft)
{
    r->f1 = lat_rad;
    r->l1 = lon_rad;
    r->alpha_deg = alpha_deg;
    r->d_ft = d_ft;
    r->stage = RH_TRIG;
}

static void rhumb_finish(motion_rhumb_t *r, double l2)
{
    const double pi = 3.14159265358979323846;
    /* wrap to [-pi, pi) in radians: no round trip through degrees */
    while (l2 >= pi) {
        l2 -= 2.0 * pi;
    }
    while (l2 < -pi) {
        l2 += 2.0 * pi;
    }
    r->l2_out = l2;
    r->stage = RH_DONE;
}

/* One stage (at most two sines and cosines or a logarithm); true when the
 * step is done (f2_out, l2_out). */
static bool rhumb_stage(motion_rhumb_t *r)
{
    const double limit = MOTION_LAT_LIMIT_DEG * DEG2RAD;
    const double pi = 3.14159265358979323846;
    double sx, cx;
    switch (r->stage) {
    case RH_TRIG:
        motion_sincos_deg(r->alpha_deg, &r->sa, &r->ca);
        r->stage = RH_DPHI;
        break;
    case RH_DPHI:
        /* the latitude step as intended, not as the rounded difference of
         * two stored latitudes: near 090/270 tan(alpha) multiplies that
         * rounding */
        r->dphi = r->d_ft * r->ca / MOTION_RE_FT;
        r->f2 = r->f1 + r->dphi;
        if (r->f2 > limit) {
            r->f2 = limit;      /* a ship does not sail over the pole */
            r->dphi = r->f2 - r->f1;
        } else if (r->f2 < -limit) {
            r->f2 = -limit;
            r->dphi = r->f2 - r->f1;
        } else { /* otherwise nothing to do */ }
        if (fabs(r->dphi) < 1e-12) {
            r->f2 = r->f1;      /* case 2: along the parallel, phi2 = phi1 exactly */
            r->stage = RH_CASE2_A;
        } else {
            motion_sincos_rad(r->dphi / 2.0, &r->sdp, &cx);
            r->stage = RH_CASE1_A;
        }
        r->f2_out = r->f2;
        break;
    case RH_CASE1_A:
        /* case 1: tan(alpha) (ln tan(A) - ln tan(B)), A = pi/4 + phi2/2,
         * B = pi/4 + phi1/2, written as log1p(tan A / tan B - 1) with
         * tan A - tan B = sin(A - B) / (cos A cos B): the difference of the
         * two logarithms cancels to a few digits when the step is short in
         * latitude (headings near 090/270), this form does not */
        motion_sincos_rad(pi / 4.0 + r->f2 / 2.0, &sx, &cx);
        r->u = cx;                          /* cos A, for now */
        r->stage = RH_CASE1_B;
        break;
    case RH_CASE1_B:
        motion_sincos_rad(pi / 4.0 + r->f1 / 2.0, &sx, &cx);
        r->u = r->sdp / (r->u * sx);
        r->stage = RH_CASE1_END;
        break;
    case RH_CASE1_END:
        rhumb_finish(r, r->l1 + r->sa / r->ca * motion_log1p(r->u));
        break;
    case RH_CASE2_A:
        motion_sincos_rad(r->f1, &sx, &cx);
        r->u = cx;                          /* cos phi1 */
        r->stage = RH_CASE2_END;
        break;
    case RH_CASE2_END:
        rhumb_finish(r, r->l1 + r->d_ft * r->sa / (MOTION_RE_FT * r->u));
        break;
    default:
        break;
    }
    return r->stage == RH_DONE;
}

void motion_rhumb_step(double *lat_rad, double *lon_rad, double alpha_deg, double d_ft)
{
    motion_rhumb_t r;
    rhumb_begin(&r, *lat_rad, *lon_rad, alpha_deg, d_ft);
    while (!rhumb_stage(&r)) {
    }
    *lat_rad = r.f2_out;
    *lon_rad = r.l2_out;
}

/* ---- the closed forms at time t ---- */

static const param_id_t k_osc_param[MOTION_OSC_COUNT] = {
    PARAM_ROLL_AMP, PARAM_PITCH_AMP, PARAM_YAW_AMP,
    PARAM_SURGE_AMP, PARAM_SWAY_AMP, PARAM_HEAVE_AMP};

/* sine() reads a degree of freedom's frequency and phase as the two
 * parameters after its amplitude: param.h must keep that order. */
#define MOTION_DOF_ORDER(AMP, FREQ, PHASE) \
    (((int)(FREQ) == ((int)(AMP) + 1)) && ((int)(PHASE) == ((int)(AMP) + 2)))
_Static_assert(MOTION_DOF_ORDER(PARAM_ROLL_AMP, PARAM_ROLL_FREQ, PARAM_ROLL_PHASE), "roll");
_Static_assert(MOTION_DOF_ORDER(PARAM_PITCH_AMP, PARAM_PITCH_FREQ, PARAM_PITCH_PHASE), "pitch");
_Static_assert(MOTION_DOF_ORDER(PARAM_YAW_AMP, PARAM_YAW_FREQ, PARAM_YAW_PHASE), "yaw");
_Static_assert(MOTION_DOF_ORDER(PARAM_SURGE_AMP, PARAM_SURGE_FREQ, PARAM_SURGE_PHASE), "surge");
_Static_assert(MOTION_DOF_ORDER(PARAM_SWAY_AMP, PARAM_SWAY_FREQ, PARAM_SWAY_PHASE), "sway");
_Static_assert(MOTION_DOF_ORDER(PARAM_HEAVE_AMP, PARAM_HEAVE_FREQ, PARAM_HEAVE_PHASE), "heave");

/* A sin(w t + phi), and its derivative, for one degree of freedom. */
static void sine(const param_set_t *p, param_id_t amp, double t, double *x, double *dx)
{
    double a = p->v[amp], w = p->v[(unsigned)amp + 1u], ph = p->v[(unsigned)amp + 2u] * DEG2RAD;
    double arg = w * t + ph;
    double sn, cs;
    motion_sincos_rad(arg, &sn, &cs);
    *x = a * sn;
    *dx = a * w * cs;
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

static void heading_turn(motion_state_t *s, double t)
{
    double course, rate;
    if (turn_at(s, t, &course, &rate)) {
        s->turning = false;
    }
    s->course_deg = course;
    s->course_rate_dps = rate;
}

static void heading_out(motion_state_t *s)
{
    s->heading_deg = motion_wrap360(s->course_deg + s->yaw_deg);
    s->heading_rate_dps = s->course_rate_dps + s->yaw_rate_dps;
}

void motion_heading_update(motion_t *m, double t)
{
    motion_state_t *s = &m->s;
    if (s->turning) {
        heading_turn(s, t);
    }
    heading_out(s);
}

void motion_speed_update(motion_t *m, double t)
{
    motion_state_t *s = &m->s;
    if (s->speed_changing && ramp_at(s, t, &s->speed_kt)) {
        s->speed_changing = false;
    }
}

void motion_displacement_update(motion_t *m, double t)
{
    motion_state_t *s = &m->s;
    sine(m->p, PARAM_SURGE_AMP, t, &s->surge_ft, &s->surge_vel_fps);
    sine(m->p, PARAM_SWAY_AMP, t, &s->sway_ft, &s->sway_vel_fps);
    sine(m->p, PARAM_HEAVE_AMP, t, &s->heave_ft, &s->heave_vel_fps);
}

void motion_velocity_update(motion_t *m, double t)
{
    motion_state_t *s = &m->s;
    motion_vel_in_t in;
    motion_vel_trig_t tr;
    vel_gather(m, &in);
    vel_trig(&in, &tr);
    motion_velocity_eval(&in, &tr, &s->vel_n_fps, &s->vel_e_fps, &s->vel_z_fps);
    /* trapezoid integrals over the 40.96 ms since the previous update, or
     * over the time since it when the host timer skipped frames */
    vel_integrate(s, interval(t - s->vel_t_prev_s, MOTION_VEL_DT_S));
    s->vel_t_prev_s = t;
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

/* ---- the frame path: phasors ---- */

static void rotate(double s, double c, double cr, double sr, double *s2, double *c2)
{
    *s2 = s * cr + c * sr;
    *c2 = c * cr - s * sr;
}

static void rot_frames(double w, uint32_t frames, double *c, double *s)
{
    motion_sincos_rad(w * ((double)frames * MOTION_FRAME_S), s, c);
}

/* The closed form's phasor at frame n: A (sin, cos) of the argument of
 * sine() */
static void osc_closed(const motion_osc_t *o, uint64_t n, double *s, double *c)
{
    double ph = o->ph_deg * DEG2RAD;
    double sn, cs;
    motion_sincos_rad(o->w * simtime_s(n) + ph, &sn, &cs);
    *s = o->a * sn;
    *c = o->a * cs;
}

/* Take the parameters in force: a new one invalidates the phasors (the
 * closed form is evaluated where they were needed), a new frequency the
 * rotations too. */
static void osc_sync_change(motion_osc_t *o, const double *pv)
{
    bool w_same = same(o->w, pv[1]);
    o->a = pv[0];
    o->w = pv[1];
    o->ph_deg = pv[2];
    if (!w_same) {
        rot_frames(o->w, 1, &o->c1, &o->s1);
        rot_frames(o->w, MOTION_BLOCK_FRAMES, &o->cb, &o->sb);
    }
    o->n = o->bn = o->xn = MOTION_NO_FRAME;
}

static inline void osc_sync(motion_osc_t *o, const double *pv)
{
    if (!same(o->a, pv[0]) || !same(o->w, pv[1]) || !same(o->ph_deg, pv[2])) {
        osc_sync_change(o, pv);
    }
}

static const double *osc_params(const motion_t *m, int i)
{
    return &m->p->v[k_osc_param[i]];
}

/* The yaw at a position frame n = 16 k + r prepared ahead (m->pos_n) comes
 * from the block start rotated by r frames in one step, so that the
 * look-ahead could predict it (and the heading, and the step) exactly. */
static void yaw_rot(motion_t *m, uint32_t r, double *c, double *s)
{
    const motion_osc_t *o = &m->osc[MOTION_OSC_YAW];
    if (!same(m->yaw_rot_w, o->w) || m->yaw_rot_r != r) {
        rot_frames(o->w, r, &m->yaw_rot_c, &m->yaw_rot_s);
        m->yaw_rot_w = o->w;
        m->yaw_rot_r = r;
    }
    *c = m->yaw_rot_c;
    *s = m->yaw_rot_s;
}

/* Bring an attitude phasor to frame n */
static void att_osc_frame(motion_t *m, int i, uint64_t n)
{
    motion_osc_t *o = &m->osc[i];
    osc_sync(o, osc_params(m, i));
    if (o->n == n) {
        return;
    }
    uint32_t r = (uint32_t)(n % MOTION_BLOCK_FRAMES);
    if (r == 0u && o->xn == n) {
        o->s = o->xs;           /* the block start prepared ahead */
        o->c = o->xc;
        o->age = o->xage;
    } else if (o->n != MOTION_NO_FRAME && n == o->n + 1u && o->age < AGE_MAX) {
        if (i == MOTION_OSC_YAW && r > 1u && n == m->pos_n && o->bn == n - r) {
            double cr, sr;
            yaw_rot(m, r, &cr, &sr);
            rotate(o->bs, o->bc, cr, sr, &o->s, &o->c);
            o->age = o->bage + 1u;
        } else {
            rotate(o->s, o->c, o->c1, o->s1, &o->s, &o->c);
            o->age++;
        }
    } else {
        osc_closed(o, n, &o->s, &o->c);
        o->age = 0;
    }
    o->n = n;
    if (r == 0u) {
        o->bs = o->s;
        o->bc = o->c;
        o->bn = n;
        o->bage = o->age;
    }
}

/* Bring a 16-frame phasor (displacement) to block start n */
static void blk_osc_frame(motion_t *m, int i, uint64_t n)
{
    motion_osc_t *o = &m->osc[i];
    osc_sync(o, osc_params(m, i));
    if (o->n == n) {
        return;
    }
    if (o->xn == n) {
        o->s = o->xs;
        o->c = o->xc;
        o->age = o->xage;
    } else if (o->n != MOTION_NO_FRAME && n == o->n + MOTION_BLOCK_FRAMES && o->age < AGE_MAX) {
        rotate(o->s, o->c, o->cb, o->sb, &o->s, &o->c);
        o->age++;
    } else {
        osc_closed(o, n, &o->s, &o->c);
        o->age = 0;
    }
    o->n = n;
}

void motion_attitude_frame(motion_t *m, uint64_t n)
{
    motion_state_t *s = &m->s;
    const double *v = m->p->v;
    const motion_osc_t *o = m->osc;
    for (int i = MOTION_OSC_ROLL; i <= MOTION_OSC_YAW; i++) {
        att_osc_frame(m, i, n);
    }
    s->roll_deg = o[MOTION_OSC_ROLL].s + v[PARAM_LIST];
    s->roll_rate_dps = o[MOTION_OSC_ROLL].w * o[MOTION_OSC_ROLL].c;
    s->pitch_deg = o[MOTION_OSC_PITCH].s + v[PARAM_TRIM];
    s->pitch_rate_dps = o[MOTION_OSC_PITCH].w * o[MOTION_OSC_PITCH].c;
    s->yaw_deg = o[MOTION_OSC_YAW].s;
    s->yaw_rate_dps = o[MOTION_OSC_YAW].w * o[MOTION_OSC_YAW].c;
}

void motion_heading_frame(motion_t *m, uint64_t n)
{
    motion_state_t *s = &m->s;
    if (s->turning) {
        heading_turn(s, simtime_s(n));
    }
    heading_out(s);
}

void motion_speed_frame(motion_t *m, uint64_t n)
{
    if (m->s.speed_changing) {
        motion_speed_update(m, simtime_s(n));
    }
}

void motion_displacement_frame(motion_t *m, uint64_t n)
{
    motion_state_t *s = &m->s;
    const motion_osc_t *o = m->osc;
    for (int i = MOTION_OSC_SURGE; i <= MOTION_OSC_HEAVE; i++) {
        blk_osc_frame(m, i, n);
    }
    s->surge_ft = o[MOTION_OSC_SURGE].s;
    s->surge_vel_fps = o[MOTION_OSC_SURGE].w * o[MOTION_OSC_SURGE].c;
    s->sway_ft = o[MOTION_OSC_SWAY].s;
    s->sway_vel_fps = o[MOTION_OSC_SWAY].w * o[MOTION_OSC_SWAY].c;
    s->heave_ft = o[MOTION_OSC_HEAVE].s;
    s->heave_vel_fps = o[MOTION_OSC_HEAVE].w * o[MOTION_OSC_HEAVE].c;
}

#define VEL_TRIG_ROLL 1u
#define VEL_TRIG_PITCH 2u
#define VEL_TRIG_HEADING 4u
#define VEL_OUT 8u
#define VEL_STEP 16u

void motion_velocity_frame(motion_t *m, uint64_t n)
{
    motion_state_t *s = &m->s;
    motion_vel_in_t in;
    vel_gather(m, &in);
    /* the same bits, not equal values: -0.0 is not 0.0 here (docs/misra.md, R-21.16) */
    /* NOLINTNEXTLINE(bugprone-suspicious-memory-comparison,cert-exp42-c,cert-flp37-c) */
    if (m->vel_n == n && (m->vel_done & VEL_OUT) && memcmp(&in, &m->vel_in, sizeof in) == 0) {
        s->vel_n_fps = m->vel_n_fps;        /* prepared ahead from these inputs */
        s->vel_e_fps = m->vel_e_fps;
        s->vel_z_fps = m->vel_z_fps;
    } else {
        /* computed now; a sine and cosine prepared for the same angle is
         * the same function of the same bits */
        motion_vel_trig_t tr;
        bool ahead = m->vel_n == n;
        if (ahead && (m->vel_done & VEL_TRIG_ROLL) && same(in.roll_deg, m->vel_in.roll_deg)) {
            tr.sf = m->vel_tr.sf;
            tr.cf = m->vel_tr.cf;
        } else {
            motion_sincos_deg(in.roll_deg, &tr.sf, &tr.cf);
        }
        if (ahead && (m->vel_done & VEL_TRIG_PITCH) && same(in.pitch_deg, m->vel_in.pitch_deg)) {
            tr.st = m->vel_tr.st;
            tr.ct = m->vel_tr.ct;
        } else {
            motion_sincos_deg(in.pitch_deg, &tr.st, &tr.ct);
        }
        if (ahead && (m->vel_done & VEL_TRIG_HEADING) &&
            same(in.heading_deg, m->vel_in.heading_deg)) {
            tr.sa = m->vel_tr.sa;
            tr.ca = m->vel_tr.ca;
        } else {
            motion_sincos_deg(in.heading_deg, &tr.sa, &tr.ca);
        }
        motion_velocity_eval(&in, &tr, &s->vel_n_fps, &s->vel_e_fps, &s->vel_z_fps);
    }
    bool nominal = n - m->vel_prev_n == MOTION_BLOCK_FRAMES;
    if (m->vel_n == n && (m->vel_done & VEL_STEP) && s->vi_have_prev && nominal &&
        same(s->vel_n_fps, m->vel_n_fps) && same(s->vel_e_fps, m->vel_e_fps) &&
        same(s->vi_n_ft, m->vi_n_from) && same(s->vi_e_ft, m->vi_e_from)) {
        /* the trapezoid step prepared ahead from these values (vel_integrate's
         * expressions), RESET GYRO not since */
        s->vi_n_ft = m->vi_n_next;
        s->vi_e_ft = m->vi_e_next;
        s->vel_n_prev = s->vel_n_fps;
        s->vel_e_prev = s->vel_e_fps;
    } else {
        double dt = MOTION_VEL_DT_S;
        if (s->vi_have_prev && !nominal) {
            dt = interval(simtime_s(n) - simtime_s(m->vel_prev_n), MOTION_VEL_DT_S);
        }
        vel_integrate(s, dt);
    }
    m->vel_prev_n = n;
}

void motion_position_frame(motion_t *m, uint64_t n)
{
    motion_state_t *s = &m->s;
    uint64_t prev = m->pos_prev_n;
    if (n <= prev) {
        return;             /* frame 0 holds the initial position */
    }
    double dt = MOTION_POS_DT_S;
    if (n - prev != MOTION_POS_FRAMES) {
        dt = interval(simtime_s(n) - simtime_s(prev), MOTION_POS_DT_S);
    }
    double d = s->speed_kt * MOTION_FPS_PER_KT * dt;
    const motion_rhumb_t *r = &m->pos;
    if (m->pos_n == n && r->stage == RH_DONE && same(r->f1, s->lat_rad) &&
        same(r->l1, s->lon_rad) && same(r->alpha_deg, s->heading_deg) && same(r->d_ft, d)) {
        s->lat_rad = r->f2_out;             /* prepared ahead from these inputs */
        s->lon_rad = r->l2_out;
    } else {
        motion_rhumb_step(&s->lat_rad, &s->lon_rad, s->heading_deg, d);
    }
    m->pos_prev_n = n;
    s->pos_updates++;
}

/* ---- the look-ahead ---- */

/* The next block start's phasor: the block start rotated by one block, or
 * the closed form (every ANCHOR_BLOCKS blocks, or when there is no chain) */
static void prepare_next(motion_osc_t *o, uint64_t from_n, double from_s, double from_c,
                         uint32_t from_age, uint64_t next_n, bool anchor)
{
    if (!anchor && from_n == next_n - MOTION_BLOCK_FRAMES && from_age < AGE_MAX) {
        rotate(from_s, from_c, o->cb, o->sb, &o->xs, &o->xc);
        o->xage = from_age + 1u;
    } else {
        osc_closed(o, next_n, &o->xs, &o->xc);
        o->xage = 0;
    }
    o->xn = next_n;
}

/* The course and heading at frame n as motion_heading_frame() will give
 * them, from the yaw there (the turn state as it is now) */
static void predict_heading(const motion_state_t *s, uint64_t n, double yaw, double yaw_rate,
                            double *heading, double *heading_rate)
{
    double course = s->course_deg, rate = s->course_rate_dps;
    if (s->turning) {
        (void)turn_at(s, simtime_s(n), &course, &rate);
    }
    *heading = motion_wrap360(course + yaw);
    *heading_rate = rate + yaw_rate;
}

static double predict_speed(const motion_state_t *s, uint64_t n)
{
    double speed = s->speed_kt;
    if (s->speed_changing) {
        (void)ramp_at(s, simtime_s(n), &speed);
    }
    return speed;
}

/* The velocity inputs of block start n, from the prepared phasors; false
 * if one of them is not prepared. */
static bool predict_velocity(motion_t *m, uint64_t n)
{
    const motion_osc_t *o = m->osc;
    for (int i = 0; i < MOTION_OSC_COUNT; i++) {
        if (o[i].xn != n) {
            return false;
        }
    }
    const double *v = m->p->v;
    motion_vel_in_t *in = &m->vel_in;
    in->roll_deg = o[MOTION_OSC_ROLL].xs + v[PARAM_LIST];
    in->roll_rate_dps = o[MOTION_OSC_ROLL].w * o[MOTION_OSC_ROLL].xc;
    in->pitch_deg = o[MOTION_OSC_PITCH].xs + v[PARAM_TRIM];
    in->pitch_rate_dps = o[MOTION_OSC_PITCH].w * o[MOTION_OSC_PITCH].xc;
    predict_heading(&m->s, n, o[MOTION_OSC_YAW].xs,
                    o[MOTION_OSC_YAW].w * o[MOTION_OSC_YAW].xc, &in->heading_deg,
                    &in->heading_rate_dps);
    in->speed_kt = predict_speed(&m->s, n);
    in->surge_vel_fps = o[MOTION_OSC_SURGE].w * o[MOTION_OSC_SURGE].xc;
    in->sway_vel_fps = o[MOTION_OSC_SWAY].w * o[MOTION_OSC_SWAY].xc;
    in->heave_vel_fps = o[MOTION_OSC_HEAVE].w * o[MOTION_OSC_HEAVE].xc;
    in->lac_a = v[PARAM_LAC_A];
    in->lac_b = v[PARAM_LAC_B];
    in->lac_c = v[PARAM_LAC_C];
    return true;
}

/* The inputs of position frame n (in the block after this one, n = N + r):
 * the yaw from the prepared block start N rotated by r frames. */
static bool predict_position(motion_t *m, uint64_t n, uint64_t block_n)
{
    const motion_osc_t *y = &m->osc[MOTION_OSC_YAW];
    const motion_state_t *s = &m->s;
    if (y->xn != block_n || n <= m->pos_prev_n) {
        return false;
    }
    uint32_t r = (uint32_t)(n - block_n);
    double ys = y->xs, yc = y->xc;
    if (r > 1u) {
        double cr, sr;
        yaw_rot(m, r, &cr, &sr);
        rotate(y->xs, y->xc, cr, sr, &ys, &yc);
    } else if (r == 1u) {
        rotate(y->xs, y->xc, y->c1, y->s1, &ys, &yc);
    } else { /* otherwise nothing to do */ }
    double heading, heading_rate;
    predict_heading(s, n, ys, y->w * yc, &heading, &heading_rate);
    /* the speed of frame n is that of its block start */
    double dt = MOTION_POS_DT_S;
    if (n - m->pos_prev_n != MOTION_POS_FRAMES) {
        dt = interval(simtime_s(n) - simtime_s(m->pos_prev_n), MOTION_POS_DT_S);
    }
    double d = predict_speed(s, block_n) * MOTION_FPS_PER_KT * dt;
    rhumb_begin(&m->pos, s->lat_rad, s->lon_rad, heading, d);
    m->pos_n = n;
    return true;
}

/* The work of the next block start N and of a position frame in N's
 * block, in the order it must be done, an item a frame (each at most one
 * sine and cosine, or a logarithm). The frames of the block but its first
 * (the 16-frame rows) take them in turn, unless busy: 13 items at most
 * (a position block) in 15 frames, 7 in the others. */
enum {
    ITEM_ATT,               /* the attitude phasors of N by rotation */
    ITEM_ANCHOR,            /* the sinusoid anchored at N, closed form */
    ITEM_DISP,              /* the displacement phasors of N; the velocity inputs */
    ITEM_TRIG_ROLL,
    ITEM_TRIG_PITCH,
    ITEM_TRIG_HEADING,
    ITEM_VEL,               /* the velocity of N and its integration step */
    ITEM_POS_IN,            /* the inputs of the position frame in N's block */
    ITEM_POS_STAGE          /* ... its stages, until done */
};

/* The velocity of N from its prepared trigonometry, and its integration
 * step when the block before was N's predecessor. */
static bool ahead_velocity(motion_t *m, uint64_t N)
{
    if (m->vel_n != N || m->vel_done != (VEL_TRIG_ROLL | VEL_TRIG_PITCH | VEL_TRIG_HEADING)) {
        return false;
    }
    motion_velocity_eval(&m->vel_in, &m->vel_tr, &m->vel_n_fps, &m->vel_e_fps, &m->vel_z_fps);
    m->vel_done |= VEL_OUT;
    const motion_state_t *s = &m->s;
    if (s->vi_have_prev && m->vel_prev_n == N - MOTION_BLOCK_FRAMES) {
        m->vi_n_from = s->vi_n_ft;
        m->vi_e_from = s->vi_e_ft;
        m->vi_n_next = s->vi_n_ft + (s->vel_n_prev + m->vel_n_fps) * 0.5 * MOTION_VEL_DT_S;
        m->vi_e_next = s->vi_e_ft + (s->vel_e_prev + m->vel_e_fps) * 0.5 * MOTION_VEL_DT_S;
        m->vel_done |= VEL_STEP;
    }
    return true;
}

/* One item; false if it had nothing to do (the next is taken at once) */
static bool ahead_item(motion_t *m, int item, uint64_t n, uint64_t N)
{
    /* one sinusoid re-anchored per block (6 of every ANCHOR_BLOCKS) */
    const uint64_t block = (N / MOTION_BLOCK_FRAMES) % ANCHOR_BLOCKS;
    int anchor = (int)block;
    motion_osc_t *o = m->osc;
    switch (item) {
    case ITEM_ATT:
        for (int i = MOTION_OSC_ROLL; i <= MOTION_OSC_YAW; i++) {
            if (i != anchor) {
                osc_sync(&o[i], osc_params(m, i));
                prepare_next(&o[i], o[i].bn, o[i].bs, o[i].bc, o[i].bage, N, false);
            }
        }
        return true;
    case ITEM_ANCHOR:
        if (anchor >= MOTION_OSC_COUNT) {
            return false;
        }
        osc_sync(&o[anchor], osc_params(m, anchor));
        prepare_next(&o[anchor], 0, 0.0, 0.0, 0, N, true);
        return true;
    case ITEM_DISP:
        for (int i = MOTION_OSC_SURGE; i <= MOTION_OSC_HEAVE; i++) {
            if (i != anchor) {
                osc_sync(&o[i], osc_params(m, i));
                prepare_next(&o[i], o[i].n, o[i].s, o[i].c, o[i].age, N, false);
            }
        }
        m->vel_done = 0;
        m->vel_n = predict_velocity(m, N) ? N : MOTION_NO_FRAME;
        return true;
    case ITEM_TRIG_ROLL:
        if (m->vel_n != N) {
            return false;
        }
        motion_sincos_deg(m->vel_in.roll_deg, &m->vel_tr.sf, &m->vel_tr.cf);
        m->vel_done |= VEL_TRIG_ROLL;
        return true;
    case ITEM_TRIG_PITCH:
        if (m->vel_n != N) {
            return false;
        }
        motion_sincos_deg(m->vel_in.pitch_deg, &m->vel_tr.st, &m->vel_tr.ct);
        m->vel_done |= VEL_TRIG_PITCH;
        return true;
    case ITEM_TRIG_HEADING:
        if (m->vel_n != N) {
            return false;
        }
        motion_sincos_deg(m->vel_in.heading_deg, &m->vel_tr.sa, &m->vel_tr.ca);
        m->vel_done |= VEL_TRIG_HEADING;
        return true;
    case ITEM_VEL:
        return ahead_velocity(m, N);
    case ITEM_POS_IN: {
        /* the next position frame, if it is in N's block */
        uint64_t p = n - n % MOTION_POS_FRAMES + MOTION_POS_OFFSET;
        if (p <= n) {
            p += MOTION_POS_FRAMES;
        }
        return p - p % MOTION_BLOCK_FRAMES == N && predict_position(m, p, N);
    }
    default:
        if (m->pos_n > n && m->pos_n < N + MOTION_BLOCK_FRAMES && m->pos.stage != RH_DONE) {
            (void)rhumb_stage(&m->pos);
            return true;
        }
        return false;
    }
}

void motion_ahead_frame(motion_t *m, uint64_t n, bool busy)
{
    uint32_t slot = (uint32_t)(n % MOTION_BLOCK_FRAMES);
    uint64_t N = n - slot + MOTION_BLOCK_FRAMES;
    if (m->ahead_n != N) {
        m->ahead_n = N;             /* a new block: its list from the start */
        m->ahead_item = ITEM_ATT;
    }
    if (slot == 0u || busy) {
        return;
    }
    while (m->ahead_item <= ITEM_POS_STAGE) {
        int item = m->ahead_item;
        bool worked = ahead_item(m, item, n, N);
        if (item < ITEM_POS_STAGE || !worked) {
            m->ahead_item++;        /* the stages stay the last item until done */
        }
        if (worked) {
            break;
        }
    }
}

/* ---- initialization and commands ---- */

void motion_init(motion_t *m, const param_set_t *p)
{
    (void)memset(m, 0, sizeof *m);
    m->p = p;
    motion_state_t *s = &m->s;
    s->course_deg = motion_wrap360(p->v[PARAM_SHIP_COURSE]);
    s->speed_kt = p->v[PARAM_SPEED];
    s->lat_rad = p->v[PARAM_LATITUDE] * DEG2RAD;
    s->lon_rad = motion_wrap180(p->v[PARAM_LONGITUDE]) * DEG2RAD;

    /* every quantity at frame 0 (t = 0) from the closed forms, as the frame
     * path has them: its phasors there, the velocity of frame 0 and the
     * position step of the first position frame as the look-ahead would
     * have prepared them (frame 0 and 1 then take them as they are) */
    for (int i = 0; i < MOTION_OSC_COUNT; i++) {
        motion_osc_t *o = &m->osc[i];
        o->w = NAN;                         /* not yet seen: osc_sync takes all */
        osc_sync(o, osc_params(m, i));
        osc_closed(o, 0, &o->s, &o->c);
        o->n = o->bn = 0;
        o->bs = o->xs = o->s;               /* block start 0, as the "next" one */
        o->bc = o->xc = o->c;
        o->xn = 0;
    }
    m->yaw_rot_w = NAN;
    motion_attitude_frame(m, 0);
    motion_heading_frame(m, 0);
    motion_displacement_frame(m, 0);
    vel_gather(m, &m->vel_in);
    vel_trig(&m->vel_in, &m->vel_tr);
    motion_velocity_eval(&m->vel_in, &m->vel_tr, &m->vel_n_fps, &m->vel_e_fps, &m->vel_z_fps);
    s->vel_n_fps = s->vel_n_prev = m->vel_n_fps;
    s->vel_e_fps = s->vel_e_prev = m->vel_e_fps;
    s->vel_z_fps = m->vel_z_fps;
    s->vi_have_prev = false;            /* the integrals start at frame 0 */
    m->vel_n = 0;
    m->vel_done = VEL_TRIG_ROLL | VEL_TRIG_PITCH | VEL_TRIG_HEADING | VEL_OUT;
    m->vel_prev_n = 0;
    m->pos_prev_n = 0;
    m->pos_n = MOTION_NO_FRAME;
    if (predict_position(m, MOTION_POS_OFFSET, 0)) {
        while (!rhumb_stage(&m->pos)) {
        }
    }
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
