/* ins_sched.c - the one schedule table of the INS (motion.md 2).
 * Within a frame the order is: attitude, heading, speed, displacement,
 * velocity, position, then message output; exec_init() checks it. */
#include "ins.h"

#include "ectest.h"
#include "errm.h"
#include "ins_config.h"
#include "ins_tasks.h"
#include "motion.h"

/* Budgets are the host's, with a margin over the measured maxima
 * (docs/performance.md); a slower CPU scales them (the board: its soft
 * double precision is about ten times the host's budget), never beyond the
 * minor frame. */
#define BUDGET_SCALED(us) ((uint32_t)(us) * (uint32_t)INS_BUDGET_SCALE)
#define BUDGET(us) (BUDGET_SCALED(us) > EXEC_FRAME_US ? EXEC_FRAME_US : BUDGET_SCALED(us))

const exec_row_t ins_schedule[] = {
    /* name           function            period offset budget_us */
    /* first: T_RESP expiries at a fixed point just after the boundary */
    {"link_timers",  ins_task_link_timers,   1,   0, BUDGET(100)},
    {"commands",     ins_task_commands,      1,   0, BUDGET(200)},
    {"attitude",     ins_task_attitude,      1,   0, BUDGET(100)},
    {"heading",      ins_task_heading,       1,   0, BUDGET(50)},
    {"speed",        ins_task_speed,        MOTION_BLOCK_FRAMES, 0, BUDGET(50)},
    {"displacement", ins_task_displacement, MOTION_BLOCK_FRAMES, 0, BUDGET(100)},
    {"velocity",     ins_task_velocity,     MOTION_BLOCK_FRAMES, 0, BUDGET(100)},
    /* offset 1: an odd offset never meets the 16-frame rows (508 = 12 mod
     * 16); the look-ahead prepares the step in the block before */
    {"position",     ins_task_position,    MOTION_POS_FRAMES, MOTION_POS_OFFSET, BUDGET(150)},
    {"msg_output",   ins_task_msg_output,    1,   0, BUDGET(300)},
    /* the acceptance run of the EC (ins --ec-test), right after the
     * message output it judges; returns at once when no run is armed */
    {"ectest",       ectest_frame,           1,   0, BUDGET(100)},
    /* offset 200: even (never a position frame) and 8 mod 16 (never a
     * 16-frame row) */
    {"rtbit",        ins_task_rtbit,       384, 200, BUDGET(500)},
    /* the pass, when rtbit's frame built a message: 201 is 9 mod 16 (never
     * a 16-frame row); a position frame may meet it (each is light) */
    {"rtbit_late",   ins_task_rtbit_late,  384, 201, BUDGET(500)},
    {"trace",        ins_task_trace,         1,   0, BUDGET(100)},
    /* the NMEA samples (nmea_feed.c): a test every frame, a copy of the
     * state in the first frame of every 100 ms of GMT */
    {"nmea",         ins_task_nmea,          1,   0, BUDGET(50)},
    /* the console's snapshot (1 Hz, on request) costs 0.14 ms on the board:
     * offset 4 is even (never a position frame), not 0 mod 16 (never the
     * 16-frame rows) and not 8 mod 16 (never runtime BIT) */
    {"snapshot",     ins_task_snapshot,     16,   4, BUDGET(100)},
    {"motion_ahead", ins_task_motion_ahead,  1,   0, BUDGET(100)},
    /* the error model (errm.h): a slice of its step of 400 frames (1.024 s,
     * 12 slices) every 16 frames, at 5 mod 16 - never a 16-frame row (0),
     * the snapshot (4) or runtime BIT (8, 9) - and none in a frame that
     * built a message. Nothing when ERRORS = 0. */
    {"errm",         ins_task_errm,         16, ERRM_STEP_OFFSET, BUDGET(50)},
};
const uint32_t ins_schedule_rows = sizeof ins_schedule / sizeof ins_schedule[0];

/* motion.md 2: these rows, at these periods, in this order (and the
 * protocol's timers before them, interface.md 4) */
const exec_rate_t ins_required_rates[] = {
    {"link_timers", 1},
    {"attitude", 1},
    {"heading", 1},
    {"speed", 16},
    {"displacement", 16},
    {"velocity", 16},
    {"position", 508},
    {"msg_output", 1},
    {"rtbit", 384},
};
const uint32_t ins_required_rate_count =
    sizeof ins_required_rates / sizeof ins_required_rates[0];
