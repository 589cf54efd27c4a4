/* test_position.c - the rhumb-line position of motion.md 7 against
 * independent references: due north and south against the great-circle
 * (haversine) distance, due east and west against the arc of the parallel,
 * diagonal courses against the isometric latitude asinh(tan phi) (the
 * same function as ln tan(pi/4 + phi/2), computed another way), crossings of
 * longitude 180 both ways, the 89.99 deg latitude limit, and the step of
 * 1.30048 s every 508 frames through ins_init + ins_frame. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "evt.h"
#include "ins.h"
#include "motion.h"
#include "motion_testkit.h"
#include "msg.h"
#include "simtime.h"
#include "tcheck.h"

/* the position row's offset in the schedule table */
static uint64_t position_offset(void)
{
    for (uint32_t i = 0; i < ins_schedule_rows; i++) {
        if (strcmp(ins_schedule[i].name, "position") == 0) {
            return ins_schedule[i].offset;
        }
    }
    return 0;
}

#define PI 3.14159265358979323846
#define D2R (PI / 180.0)
#define RE_FT 20925646.3                   /* 6 378 137 m in ft */
#define FPS_PER_KT (6076.115 / 3600.0)
#define LIMIT (89.99 * D2R)

static double haversine_ft(double f1, double l1, double f2, double l2)
{
    double a = sin((f2 - f1) / 2) * sin((f2 - f1) / 2) +
               cos(f1) * cos(f2) * sin((l2 - l1) / 2) * sin((l2 - l1) / 2);
    return 2.0 * RE_FT * asin(sqrt(a));
}

/* isometric latitude as asinh(tan f): well conditioned up to the 89.99 deg
 * limit, unlike atanh(sin f), whose 1 - sin f loses digits there */
static double iso_lat(double f)
{
    return asinh(tan(f));
}

/* longitude difference wrapped to [-pi, pi) */
static double ldiff(double a, double b)
{
    double d = fmod(a - b, 2 * PI);
    if (d >= PI) {
        d -= 2 * PI;
    } else if (d < -PI) {
        d += 2 * PI;
    }
    return d;
}

static void test_north_south(void)
{
    tcheck_seed(1);
    double worst_d = 0, worst_l = 0;
    for (int k = 0; k < 20000; k++) {
        double f1 = tcheck_uniform(-80, 80) * D2R, l1 = tcheck_uniform(-179.9, 179.9) * D2R;
        double d = tcheck_uniform(0, 200000);
        int south = k & 1;
        double f = f1, l = l1;
        motion_rhumb_step(&f, &l, south ? 180.0 : 0.0, d);
        double dist = haversine_ft(f1, l1, f, l);
        worst_d = fmax(worst_d, fabs(dist - d));
        worst_l = fmax(worst_l, fabs(l - l1));
        CHECK(south ? f <= f1 : f >= f1);
    }
    if (worst_d > 1e-5 || worst_l > 1e-15) {
        fprintf(stderr, "north/south: distance error %.3g ft, longitude drift %.3g rad\n",
                worst_d, worst_l);
    }
    CHECK(worst_d <= 1e-5);
    CHECK(worst_l <= 1e-15);
    /* 1 nautical mile north at the equator is one minute of arc on this
     * sphere only approximately; 60 nmi along a meridian is R x angle */
    double f = 0, l = 0;
    motion_rhumb_step(&f, &l, 0.0, RE_FT * D2R);
    CHECK_NEAR(f, D2R, 1e-15);
    CHECK(l == 0.0);
}

static void test_east_west(void)
{
    tcheck_seed(2);
    double worst = 0;
    for (int k = 0; k < 20000; k++) {
        double f1 = tcheck_uniform(-85, 85) * D2R, l1 = tcheck_uniform(-170, 170) * D2R;
        double d = tcheck_uniform(0, 200000);
        int west = k & 1;
        double f = f1, l = l1;
        motion_rhumb_step(&f, &l, west ? 270.0 : 90.0, d);
        CHECK(f == f1);                         /* stays on the parallel */
        double arc = RE_FT * cos(f1) * ldiff(l, l1);
        worst = fmax(worst, fabs(arc - (west ? -d : d)));
    }
    if (worst > 1e-5) {
        fprintf(stderr, "east/west: arc error %.3g ft\n", worst);
    }
    CHECK(worst <= 1e-5);
    /* at 60 deg the parallel is half the equator: d east moves 2 d / R */
    double f = 60 * D2R, l = 0;
    motion_rhumb_step(&f, &l, 90.0, 1000.0);
    CHECK_NEAR(l, 2000.0 / RE_FT, 1e-15);
}

static void test_diagonal(void)
{
    tcheck_seed(3);
    double worst_f = 0, worst_l = 0;
    for (int k = 0; k < 50000; k++) {
        double f1 = tcheck_uniform(-80, 80) * D2R, l1 = tcheck_uniform(-170, 170) * D2R;
        double a = tcheck_uniform(0, 360);
        if (fabs(fmod(a, 180.0) - 90.0) < 1.0) {
            continue;   /* near east/west: the parallel case, below */
        }
        double d = tcheck_uniform(1, 200000);
        double f = f1, l = l1;
        motion_rhumb_step(&f, &l, a, d);
        double f2 = f1 + d * cos(a * D2R) / RE_FT;
        double l2 = l1 + tan(a * D2R) * (iso_lat(f2) - iso_lat(f1));
        worst_f = fmax(worst_f, fabs(f - f2));
        worst_l = fmax(worst_l, fabs(ldiff(l, l2)));
    }
    if (worst_f > 1e-15 || worst_l > 1e-12) {
        fprintf(stderr, "diagonal: latitude error %.3g, longitude error %.3g rad\n",
                worst_f, worst_l);
    }
    CHECK(worst_f <= 1e-15);
    CHECK(worst_l <= 1e-12);

    /* a known rhumb line: 045 from the equator, 100 000 ft */
    double f = 0, l = 0;
    motion_rhumb_step(&f, &l, 45.0, 100000.0);
    double df = 100000.0 * sqrt(0.5) / RE_FT;
    CHECK_NEAR(f, df, 1e-16);
    CHECK_NEAR(l, iso_lat(df), 1e-15);

    /* close to east (case 1 with a tiny latitude step, and case 2): the
     * longitude step is continuous with the parallel's d sin a / (R cos f) */
    static const double near90[] = {89.9, 89.999, 89.99995, 89.99999, 89.9999999, 90.0,
                                    90.0000001, 90.00005, 90.001, 269.99995, 269.99999,
                                    270.0000001, 270.1};
    for (size_t i = 0; i < sizeof near90 / sizeof near90[0]; i++) {
        double f1 = 40 * D2R;
        f = f1;
        l = 0;
        double d = 20.0 * FPS_PER_KT * 1.30048;
        motion_rhumb_step(&f, &l, near90[i], d);
        double want = d * sin(near90[i] * D2R) / (RE_FT * cos((f + f1) / 2));
        if (fabs(l - want) > 1e-9 * fabs(want)) {
            fprintf(stderr, "heading %.9g: dlon %.17g, want %.17g\n", near90[i], l, want);
        }
        CHECK(fabs(l - want) <= 1e-9 * fabs(want));
    }
}

static void test_antimeridian(void)
{
    /* east across 180: from 179.9999 E to about 179.99 W */
    double f1 = 10 * D2R, l1 = 179.9999 * D2R;
    double f = f1, l = l1;
    double d = 5000.0;
    motion_rhumb_step(&f, &l, 90.0, d);
    double dl = d / (RE_FT * cos(f1));
    CHECK(l < 0.0);
    CHECK(l >= -PI);
    CHECK_NEAR(l, l1 + dl - 2 * PI, 1e-13);
    /* and west back across it */
    double f2 = f, l2 = l;
    motion_rhumb_step(&f2, &l2, 270.0, d);
    CHECK_NEAR(l2, l1, 1e-13);
    CHECK(l2 > 0.0);
    /* north-east across it */
    f = -30 * D2R;
    l = 179.99 * D2R;
    motion_rhumb_step(&f, &l, 60.0, 10000.0);
    double fr = -30 * D2R + 10000.0 * cos(60 * D2R) / RE_FT;
    double lr = 179.99 * D2R + tan(60 * D2R) * (iso_lat(fr) - iso_lat(-30 * D2R));
    CHECK(lr > PI);
    CHECK_NEAR(l, lr - 2 * PI, 1e-13);
    /* landing exactly on 180: reported as -180 */
    f = 0;
    l = PI - 1000.0 / RE_FT;
    motion_rhumb_step(&f, &l, 90.0, 1000.0);
    CHECK(l >= -PI && l < PI);
    CHECK_NEAR(fabs(l), PI, 1e-12);
    /* many steps round the world along the equator: always in range, and
     * the total is the distance sailed */
    f = 0;
    l = 0;
    double total = 0, prev = 0;
    int wraps = 0;
    for (int k = 0; k < 3000; k++) {
        motion_rhumb_step(&f, &l, 90.0, 50000.0);
        CHECK(l >= -PI && l < PI);
        if (l < prev) {
            wraps++;
        }
        total += ldiff(l, prev);
        prev = l;
    }
    CHECK_EQ(wraps, (int)(3000 * 50000.0 / (2 * PI * RE_FT) + 0.5));
    CHECK_NEAR(total * RE_FT, 3000 * 50000.0, 1e-3);
    CHECK(f == 0.0);
}

static void test_pole_limit(void)
{
    /* north towards the pole stops at 89.99 */
    double f = 89.98 * D2R, l = 0.3;
    motion_rhumb_step(&f, &l, 0.0, 100000.0);
    CHECK(f == LIMIT);
    CHECK(l == 0.3);
    /* held there by more northing */
    motion_rhumb_step(&f, &l, 0.0, 100000.0);
    CHECK(f == LIMIT);
    CHECK(l == 0.3);
    /* south likewise at -89.99 */
    f = -89.985 * D2R;
    motion_rhumb_step(&f, &l, 180.0, 1e6);
    CHECK(f == -LIMIT);
    /* a diagonal that would cross the limit stops on it, on its rhumb line */
    double f1 = 89.98 * D2R, l1 = 1.0;
    f = f1;
    l = l1;
    motion_rhumb_step(&f, &l, 30.0, 1e6);
    CHECK(f == LIMIT);
    CHECK_NEAR(l, l1 + tan(30 * D2R) * (iso_lat(LIMIT) - iso_lat(f1)), 1e-9);
    /* a step that ends just inside does not stop */
    f = 89.98 * D2R;
    l = 0;
    double d = 0.005 * D2R * RE_FT;
    motion_rhumb_step(&f, &l, 0.0, d);
    CHECK_NEAR(f, 89.985 * D2R, 1e-15);
    CHECK(f < LIMIT);
    /* and south from the limit moves off it normally */
    f = LIMIT;
    motion_rhumb_step(&f, &l, 180.0, d);
    CHECK_NEAR(f, 89.985 * D2R, 1e-15);
    /* random steps near the poles never leave [-89.99, 89.99] */
    tcheck_seed(4);
    f = 89.9 * D2R;
    l = 0;
    uint64_t out = 0;
    for (int k = 0; k < 100000; k++) {
        motion_rhumb_step(&f, &l, tcheck_uniform(0, 360), tcheck_uniform(0, 5e4));
        if (!(f >= -LIMIT && f <= LIMIT) || !(l >= -PI && l < PI)) {
            out++;
        }
    }
    CHECK_EQ(out, 0);
}

/* ---- through the frames ---- */

static void test_frames(int sea_state)
{
    char text[160];
    snprintf(text, sizeof text,
             "SEA_STATE = %d\nSPEED = 25\nSHIP_COURSE = 135\nLATITUDE = 30\nLONGITUDE = -60\n",
             sea_state);
    ins_t *g = mkit_start(text, 3, 0);
    const param_set_t *p = &g->db;
    double f = 30 * D2R, l = -60 * D2R;
    CHECK(g->motion.s.lat_rad == f);
    CHECK(g->motion.s.lon_rad == l);
    /* the position frames: n % 508 == offset of the schedule's row, but
     * not frame 0; each step covers the time since the previous one */
    const uint64_t off = position_offset();
    uint64_t moved_off_schedule = 0, steps = 0;
    double worst = 0;
    double pf = f, pl = l;
    for (uint64_t n = 0; n <= 508u * 200u + off; n++) {
        mkit_frame(n);
        const motion_state_t *s = &g->motion.s;
        if (n % 508 == off && n > 0) {
            /* the heading of this frame: course + yaw at t */
            double t = simtime_s(n);
            double d = 25.0 * FPS_PER_KT * (steps == 0 ? t : 1.30048);
            double yaw = p->v[PARAM_YAW_AMP] *
                         sin(p->v[PARAM_YAW_FREQ] * t + p->v[PARAM_YAW_PHASE] * D2R);
            double a = (135.0 + yaw) * D2R;
            double f2 = f + d * cos(a) / RE_FT;
            l = l + tan(a) * (iso_lat(f2) - iso_lat(f));
            f = f2;
            steps++;
            worst = fmax(worst, fmax(fabs(s->lat_rad - f), fabs(ldiff(s->lon_rad, l))));
        } else if (s->lat_rad != pf || s->lon_rad != pl) {
            moved_off_schedule++;
        }
        pf = s->lat_rad;
        pl = s->lon_rad;
    }
    CHECK_EQ(moved_off_schedule, 0);
    CHECK_EQ(steps, 200 + (off == 0 ? 0 : 1));
    CHECK_EQ(g->motion.s.pos_updates, steps);
    if (worst > 1e-12) {
        fprintf(stderr, "sea state %d: position error %.3g rad\n", sea_state, worst);
    }
    CHECK(worst <= 1e-12);
    CHECK_NEAR(motion_lat_deg(&g->motion), f / D2R, 1e-10);
    CHECK_NEAR(motion_lon_deg(&g->motion), l / D2R, 1e-10);
    if (sea_state == 1) {
        /* a straight rhumb line: the distance sailed from frame 0 */
        double dist = (f - 30 * D2R) * RE_FT / cos(135 * D2R);
        CHECK_NEAR(dist, 25.0 * FPS_PER_KT * simtime_s(508u * 200u + off), 1e-6);
    }
}

static void test_update_rules(void)
{
    param_set_t p;
    CHECK_EQ(param_defaults(&p, 1), 0);
    p.v[PARAM_SPEED] = 30.0;
    p.v[PARAM_LATITUDE] = 12.0;
    p.v[PARAM_LONGITUDE] = 180.0;   /* the file allows 180: it is -180 */
    motion_t m;
    motion_init(&m, &p);
    CHECK_NEAR(motion_lon_deg(&m), -180.0, 1e-12);
    CHECK_NEAR(motion_lat_deg(&m), 12.0, 1e-12);
    /* frame 0 (t = 0) is the initial position: no step */
    motion_position_update(&m, 0.0);
    CHECK_EQ(m.s.pos_updates, 0);
    CHECK_NEAR(motion_lat_deg(&m), 12.0, 1e-12);
    /* a step is d = s x 1.30048 s on the heading */
    motion_heading_update(&m, 1.30048);
    motion_position_update(&m, 1.30048);
    CHECK_EQ(m.s.pos_updates, 1);
    CHECK_NEAR((m.s.lat_rad - 12.0 * D2R) * RE_FT, 30.0 * FPS_PER_KT * 1.30048, 1e-7);
    /* speed 0: no move */
    p.v[PARAM_SPEED] = 0.0;
    motion_init(&m, &p);
    motion_position_update(&m, 1.30048);
    CHECK_NEAR(motion_lat_deg(&m), 12.0, 1e-12);
}

/* Frames skipped by the host timer after a stall (the counter jumps, frame
 * n is still t = n x 2.56 ms): a skipped position frame must not lose its
 * step; the next step covers the time since the last one. */
static void test_skipped_frames(void)
{
    ins_t *g = mkit_start("SEA_STATE = 1\nSPEED = 30\nSHIP_COURSE = 0\nLATITUDE = 10\n", 3, 0);
    const uint64_t off = position_offset();
    for (uint64_t n = 0; n <= 1524 + off; n++) {
        if (n >= 505 + off && n < 512 + off) {
            continue;   /* position frame 508 + offset never runs */
        }
        mkit_frame(n);
        if (n == 1016 + off) {
            /* sailed due north since frame 0 */
            double want = 10 * D2R + 30.0 * FPS_PER_KT * simtime_s(1016 + off) / RE_FT;
            CHECK_NEAR(g->motion.s.lat_rad, want, 1e-15);
        }
    }
    double want = 10 * D2R + 30.0 * FPS_PER_KT * simtime_s(1524 + off) / RE_FT;
    CHECK_NEAR(g->motion.s.lat_rad, want, 1e-15);
}

int main(void)
{
    test_north_south();
    test_east_west();
    test_diagonal();
    test_antimeridian();
    test_pole_limit();
    test_frames(1);
    test_frames(7);
    test_update_rules();
    test_skipped_frames();
    return tcheck_done();
}
