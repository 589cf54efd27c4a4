/* test_motion_cmd.c - the TURN and SPEED commands of motion.md 4, driven
 * through whole frames (ins_init + ins_frame, command lines through
 * ins_submit_line, executed by the commands task at the start of a frame):
 * turns to port and to starboard through 000 end exactly on the commanded
 * course at the right frame, the commanded way round; speed ramps up and
 * down, updated every 16 frames, and m = 0; rejected commands change
 * nothing. Expected end frames are worked out by hand in the comments. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "alert.h"
#include "evt.h"
#include "ins.h"
#include "motion.h"
#include "motion_testkit.h"
#include "msg.h"
#include "simtime.h"
#include "tcheck.h"

/* alerts raised since the last call */
static int s_alerts[ALERT_COUNT];

static void drain(void)
{
    evt_t e;
    while (evt_pop(&e)) {
        if (e.kind == EVT_ALERT && e.code < ALERT_COUNT) {
            s_alerts[e.code]++;
        }
    }
}

static void frames(uint64_t from, uint64_t to)
{
    for (uint64_t n = from; n < to; n++) {
        ins_frame(NULL, n);
        drain();
    }
}

/* A turn commanded in frame k0 from course `from`; dir -1 port, +1 stbd.
 * It must follow from + dir r (t - t0) every frame, and hold `to` exactly
 * from frame end_frame on (the first frame with r (t - t0) >= the turn). */
static void run_turn(const char *cmd, double from, int dir, double rate, double to,
                     uint64_t k0, uint64_t end_frame)
{
    char text[96];
    snprintf(text, sizeof text, "SEA_STATE = 1\nSHIP_COURSE = %.10g\n", from);
    ins_t *g = mkit_start(text, 1, 0);
    frames(0, k0);
    CHECK(g->motion.s.course_deg == from);
    CHECK_EQ(ins_submit_line(cmd), 0);
    memset(s_alerts, 0, sizeof s_alerts);
    uint64_t bad_path = 0, bad_flag = 0, first_done = 0;
    double t0 = simtime_s(k0);
    for (uint64_t n = k0; n < end_frame + 1000; n++) {
        ins_frame(NULL, n);
        drain();
        const motion_state_t *s = &g->motion.s;
        if (!s->turning && first_done == 0) {
            first_done = n;
        }
        if (n < end_frame) {
            double want = wrap360(from + dir * rate * (simtime_s(n) - t0));
            if (fabs(adiff(s->course_deg, want)) > 1e-9 ||
                s->course_rate_dps != dir * rate || s->heading_deg != s->course_deg ||
                s->heading_rate_dps != dir * rate) {
                bad_path++;
            }
            if (!s->turning || !(ins_status_word() & MSG_ST_TURN)) {
                bad_flag++;
            }
        } else {
            if (s->course_deg != to || s->course_rate_dps != 0.0 ||
                s->heading_rate_dps != 0.0 || s->turning ||
                (ins_status_word() & MSG_ST_TURN)) {
                bad_flag++;
            }
        }
        CHECK(s->course_deg >= 0.0 && s->course_deg < 360.0);
    }
    if (first_done != end_frame || bad_path || bad_flag) {
        fprintf(stderr, "%s from %g: ended in frame %llu, want %llu (k0 + %llu); "
                "%llu path errors, %llu flag errors\n", cmd, from,
                (unsigned long long)first_done, (unsigned long long)end_frame,
                (unsigned long long)(end_frame - k0), (unsigned long long)bad_path,
                (unsigned long long)bad_flag);
    }
    CHECK_EQ(first_done, end_frame);
    CHECK_EQ(bad_path, 0);
    CHECK_EQ(bad_flag, 0);
    CHECK(g->motion.s.course_deg == to);
    CHECK_EQ(s_alerts[ALERT_INVALID_TURN_COMMAND] + s_alerts[ALERT_INVALID_COURSE_CHANGE], 0);
}

static void test_turns(void)
{
    /* port from 010 through 000 to 350: 20 deg at 1 deg/s = 20 s =
     * 7812.5 frames: the course reaches 350 in frame k0 + 7813 */
    run_turn("TURN TO PORT AT 1 UNTIL COURSE 350", 10.0, -1, 1.0, 350.0, 4321, 4321 + 7813);
    /* starboard from 350 through 000 to 010 at 2 deg/s: 10 s = 3906.25
     * frames -> k0 + 3907 */
    run_turn("turn to starboard at 2 until course 10", 350.0, 1, 2.0, 10.0, 777, 777 + 3907);
    /* exactly a whole number of frames: 3.2 deg at 1.25 deg/s is 2.56 s =
     * 1000 frames, so the turn ends in frame k0 + 1000, not one later */
    run_turn("TURN TO STARBOARD AT 1.25 UNTIL COURSE 1.6", 358.4, 1, 1.25, 1.6, 12345,
             12345 + 1000);
    /* and to port: 3.2 deg at 0.5 deg/s = 6.4 s = 2500 frames */
    run_turn("TURNTOPORTAT0.5UNTILCOURSE358.4", 1.6, -1, 0.5, 358.4, 99999, 99999 + 2500);
    /* 0.64 deg at 0.25 deg/s = 2.56 s = 1000 frames, starting far out */
    run_turn("TURN TO STARBOARD AT 0.25 UNTIL COURSE 0.64", 0.0, 1, 0.25, 0.64, 3000001,
             3000001 + 1000);
    /* the commanded way round although the other is shorter: port from 010
     * to 020 is 350 deg; at 2 deg/s 175 s = 68359.375 frames -> + 68360 */
    run_turn("TURN TO PORT AT 2 UNTIL COURSE 20", 10.0, -1, 2.0, 20.0, 16, 16 + 68360);
    /* 360 means 000: starboard from 350 at 1 deg/s, 10 s -> + 3907, ends on 0 */
    run_turn("TURN TO STARBOARD AT 1 UNTIL COURSE 360", 350.0, 1, 1.0, 0.0, 5, 5 + 3907);
    /* a full circle less a little: starboard from 0.5 to 0.25, 359.75 deg */
    run_turn("TURN TO STARBOARD AT 2 UNTIL COURSE 0.25", 0.5, 1, 2.0, 0.25, 0, 70264);
}

static void test_turn_other(void)
{
    /* with sea motion: heading = course + yaw, rate = turn rate + yaw rate */
    ins_t *g = mkit_start(NULL, 7, 0);
    frames(0, 100);
    CHECK_EQ(ins_submit_line("TURN TO PORT AT 1.5 UNTIL COURSE 300"), 0);
    frames(100, 2000);
    const motion_state_t *s = &g->motion.s;
    double t = simtime_s(1999);
    double yaw = 5.0 * sin(0.37 * t + 240.0 * 3.14159265358979323846 / 180.0);
    double yaw_rate = 5.0 * 0.37 * cos(0.37 * t + 240.0 * 3.14159265358979323846 / 180.0);
    double course = wrap360(-1.5 * (t - simtime_s(100)));
    CHECK_NEAR(adiff(s->course_deg, course), 0.0, 1e-9);
    CHECK_NEAR(adiff(s->heading_deg, course + yaw), 0.0, 1e-9);
    CHECK_NEAR(s->heading_rate_dps, -1.5 + yaw_rate, 1e-12);

    /* a new turn during a turn starts from the course reached */
    double here = s->course_deg;
    CHECK_EQ(ins_submit_line("TURN TO STARBOARD AT 2 UNTIL COURSE 10"), 0);
    frames(2000, 2001);
    CHECK(s->turning);
    CHECK(s->turn_dir == MOTION_STARBOARD);
    CHECK(s->turn_from_deg == here);
    CHECK_NEAR(s->turn_total_deg, wrap360(10.0 - here), 1e-12);

    /* SET SHIP_COURSE at ENTER ends a turn */
    motion_set_course(&g->motion, 123.0);
    frames(2001, 2002);
    CHECK(!s->turning);
    CHECK(s->course_deg == 123.0);
    CHECK(s->course_rate_dps == 0.0);
    motion_set_course(&g->motion, 360.0);
    CHECK(s->course_deg == 0.0);

    /* a turn to the course already steered: nothing to turn */
    motion_set_course(&g->motion, 45.0);
    CHECK_EQ(ins_submit_line("TURN TO PORT AT 1 UNTIL COURSE 45"), 0);
    frames(2002, 2003);
    CHECK(!s->turning);
    CHECK(s->course_deg == 45.0);
    CHECK(s->course_rate_dps == 0.0);

    /* rejected turns change nothing (and raise their alerts) */
    motion_state_t before = g->motion.s;
    struct {
        motion_turn_dir_t dir;
        double rate, course;
        int rc;
    } bad[] = {
        {MOTION_PORT, 0.0, 10.0, MOTION_E_RATE},
        {MOTION_PORT, -1.0, 10.0, MOTION_E_RATE},
        {MOTION_STARBOARD, 2.0001, 10.0, MOTION_E_RATE},
        {MOTION_STARBOARD, NAN, 10.0, MOTION_E_RATE},
        {(motion_turn_dir_t)0, 1.0, 10.0, MOTION_E_RATE},
        {MOTION_PORT, 1.0, -0.001, MOTION_E_COURSE},
        {MOTION_PORT, 1.0, 360.001, MOTION_E_COURSE},
        {MOTION_PORT, 1.0, NAN, MOTION_E_COURSE},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        CHECK_EQ(motion_turn(&g->motion, bad[i].dir, bad[i].rate, bad[i].course, 5.0),
                 bad[i].rc);
        CHECK(memcmp(&before, &g->motion.s, sizeof before) == 0);
    }
    /* the ends of the ranges are legal */
    motion_t m2 = g->motion;
    CHECK_EQ(motion_turn(&m2, MOTION_PORT, 2.0, 0.0, 5.0), 0);
    CHECK_EQ(motion_turn(&m2, MOTION_PORT, 2.0, 360.0, 5.0), 0);
    CHECK(m2.s.turn_to_deg == 0.0);
    CHECK_EQ(motion_turn(&m2, MOTION_PORT, 1e-6, 100.0, 5.0), 0);

    memset(s_alerts, 0, sizeof s_alerts);
    CHECK_EQ(ins_submit_line("TURN TO PORT AT 3 UNTIL COURSE 10"), 0);
    CHECK_EQ(ins_submit_line("TURN TO PORT AT 1 UNTIL COURSE 400"), 0);
    frames(2003, 2005);
    CHECK_EQ(s_alerts[ALERT_INVALID_TURN_COMMAND], 1);
    CHECK_EQ(s_alerts[ALERT_INVALID_COURSE_CHANGE], 1);
    CHECK(!s->turning);
    CHECK(s->course_deg == 45.0);
}

/* ---- speed ---- */

/* A speed change commanded in frame k0: at every speed frame (n % 16 == 0)
 * from the first one at or after k0, v0 + (v - v0) (t - t0) / (60 m), and v
 * exactly from end_frame on; unchanged between speed frames. */
static void run_speed(const char *cmd, double v0, double v, double minutes, uint64_t k0,
                      uint64_t end_frame)
{
    char text[96];
    snprintf(text, sizeof text, "SEA_STATE = 1\nSPEED = %.10g\nSHIP_COURSE = 90\n", v0);
    ins_t *g = mkit_start(text, 1, 0);
    frames(0, k0);
    CHECK(g->motion.s.speed_kt == v0);
    CHECK_EQ(ins_submit_line(cmd), 0);
    memset(s_alerts, 0, sizeof s_alerts);
    double t0 = simtime_s(k0);
    uint64_t bad = 0, first_done = 0;
    double prev = v0;
    for (uint64_t n = k0; n < end_frame + 100; n++) {
        ins_frame(NULL, n);
        drain();
        const motion_state_t *s = &g->motion.s;
        if (!s->speed_changing && first_done == 0) {
            first_done = n;
        }
        if (n % 16 != 0) {
            if (s->speed_kt != prev) {
                bad++;   /* the speed only moves every 16 frames */
            }
        } else if (n < end_frame) {
            double want = v0 + (v - v0) * (simtime_s(n) - t0) / (60.0 * minutes);
            if (fabs(s->speed_kt - want) > 1e-9 || !s->speed_changing ||
                !(ins_status_word() & MSG_ST_SPEED_CHANGE)) {
                bad++;
            }
            /* the velocity of the same frame uses the new speed */
            if (fabs(s->vel_e_fps - s->speed_kt * 6076.115 / 3600.0) > 1e-9) {
                bad++;
            }
        }
        if (n >= end_frame && (s->speed_kt != v || s->speed_changing ||
                               (ins_status_word() & MSG_ST_SPEED_CHANGE))) {
            bad++;
        }
        prev = s->speed_kt;
    }
    if (first_done != end_frame || bad) {
        fprintf(stderr, "%s from %g: done in frame %llu, want %llu; %llu errors\n", cmd, v0,
                (unsigned long long)first_done, (unsigned long long)end_frame,
                (unsigned long long)bad);
    }
    CHECK_EQ(first_done, end_frame);
    CHECK_EQ(bad, 0);
    CHECK(g->motion.s.speed_kt == v);
    CHECK_EQ(s_alerts[ALERT_INVALID_SPEED_CHANGE], 0);
}

static void test_speed(void)
{
    /* up: 0 -> 20 kt in 1 min from frame 1000 (1000 % 16 = 8): the ramp
     * shows from frame 1008; 60 s = 23437.5 frames, so the first speed
     * frame at or after 24437.5 is 24448 */
    run_speed("INCREASE SPEED TO 20 IN 1", 0.0, 20.0, 1.0, 1000, 24448);
    /* down: 20 -> 5 kt in 2 min from frame 4096 (a speed frame): 120 s =
     * 46875 frames -> 50971, first speed frame at or after it 50976 */
    run_speed("decrease speed to 5 in 2", 20.0, 5.0, 2.0, 4096, 50976);
    /* a whole number of speed periods: 1.28 min = 76.8 s = 30000 frames =
     * 1875 x 16, from speed frame 160: exactly at 30160 */
    run_speed("INCREASE SPEED TO 10 IN 1.28", 2.0, 10.0, 1.28, 160, 30160);
    run_speed("DECREASE SPEED TO 0 IN 1.28", 40.0, 0.0, 1.28, 320, 30320);
    /* the same later in the run, where t and t0 carry rounding: still on
     * the exact speed frame (3.84 min = 90000 frames = 5625 x 16) */
    run_speed("INCREASE SPEED TO 10 IN 1.28", 2.0, 10.0, 1.28, 197520, 197520 + 30000);
    run_speed("DECREASE SPEED TO 1 IN 3.84", 30.0, 1.0, 3.84, 1600000, 1600000 + 90000);
    /* m = 0: at once, i.e. at the next speed update (frame 2016) */
    run_speed("INCREASE SPEED TO 15 IN 0", 3.0, 15.0, 0.0, 2005, 2016);
    /* m = 0 in a speed frame: the commands run first, so in that frame */
    run_speed("DECREASE SPEED TO 1 IN 0", 3.0, 1.0, 0.0, 2032, 2032);
    /* the same speed is a legal INCREASE and DECREASE */
    run_speed("INCREASE SPEED TO 7 IN 0", 7.0, 7.0, 0.0, 48, 48);
    /* the longest ramp: 0 -> 40 kt in 120 min = 2812500 frames from 16,
     * i.e. frame 2812516 = 4 mod 16: done at the speed frame 2812528 */
    run_speed("INCREASE SPEED TO 40 IN 120", 0.0, 40.0, 120.0, 16, 2812528);
}

static void test_speed_rejects(void)
{
    ins_t *g = mkit_start("SEA_STATE = 1\nSPEED = 10\n", 1, 0);
    frames(0, 10);
    motion_state_t before = g->motion.s;
    struct {
        motion_speed_dir_t dir;
        double v, m;
        int rc;
    } bad[] = {
        {MOTION_INCREASE, 9.0, 1.0, MOTION_E_SPEED},     /* lower than now */
        {MOTION_DECREASE, 11.0, 1.0, MOTION_E_SPEED},    /* higher than now */
        {MOTION_INCREASE, 40.5, 1.0, MOTION_E_SPEED},
        {MOTION_DECREASE, -1.0, 1.0, MOTION_E_SPEED},
        {MOTION_INCREASE, NAN, 1.0, MOTION_E_SPEED},
        {MOTION_INCREASE, 20.0, 120.5, MOTION_E_TIME},
        {MOTION_INCREASE, 20.0, -1.0, MOTION_E_TIME},
        {MOTION_INCREASE, 20.0, NAN, MOTION_E_TIME},
        {(motion_speed_dir_t)0, 20.0, 1.0, MOTION_E_SPEED},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        CHECK_EQ(motion_speed_change(&g->motion, bad[i].dir, bad[i].v, bad[i].m, 1.0),
                 bad[i].rc);
        CHECK(memcmp(&before, &g->motion.s, sizeof before) == 0);
    }
    motion_t m2 = g->motion;
    CHECK_EQ(motion_speed_change(&m2, MOTION_INCREASE, 40.0, 120.0, 1.0), 0);
    CHECK_EQ(motion_speed_change(&m2, MOTION_DECREASE, 0.0, 0.0, 1.0), 0);

    memset(s_alerts, 0, sizeof s_alerts);
    CHECK_EQ(ins_submit_line("INCREASE SPEED TO 5 IN 1"), 0);
    CHECK_EQ(ins_submit_line("DECREASE SPEED TO 50 IN 1"), 0);
    CHECK_EQ(ins_submit_line("INCREASE SPEED TO 20 IN 200"), 0);
    frames(10, 40);
    CHECK_EQ(s_alerts[ALERT_INVALID_SPEED_CHANGE], 3);
    CHECK(g->motion.s.speed_kt == 10.0);
    CHECK(!g->motion.s.speed_changing);

    /* a change during a change starts from the speed reached */
    CHECK_EQ(ins_submit_line("INCREASE SPEED TO 30 IN 1"), 0);
    frames(40, 40 + 16 * 100);
    double reached = g->motion.s.speed_kt;
    CHECK(reached > 10.0 && reached < 30.0);
    CHECK_EQ(ins_submit_line("DECREASE SPEED TO 0 IN 0.5"), 0);
    frames(1640, 1641);
    CHECK(g->motion.s.spd_from_kt == reached);
    CHECK(g->motion.s.spd_to_kt == 0.0);
    /* and a DECREASE above the speed reached is refused */
    CHECK_EQ(motion_speed_change(&g->motion, MOTION_DECREASE, reached + 1.0, 1.0, 7.0),
             MOTION_E_SPEED);
}

int main(void)
{
    test_turns();
    test_turn_other();
    test_speed();
    test_speed_rejects();
    return tcheck_done();
}
