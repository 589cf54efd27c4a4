/* ins_sched.c - the one schedule table of the INS (motion.md 2).
 * Within a frame the order is: attitude, heading, speed, displacement,
 * velocity, position, then message output; exec_init() checks it. */
#include "ins.h"

#include <string.h>

#include "ins_tasks.h"
#include "motion.h"
#include "port_clock.h"

/* After the frame's own work: a slice of the next 16-frame block start's
 * and the next position frame's work (motion.h), which changes nothing the
 * other rows or the messages of this frame read. None in a frame made long
 * by the rows whose time varies - a message built, runtime BIT, a
 * snapshot, a command - more than AHEAD_BUSY_US together (they take 38 us
 * of the board's frame when idle, a message 150-450): the slice waits for
 * a lighter frame. Their time by the executive's own clock: what they
 * added to their totals in this frame. */
#define AHEAD_BUSY_US 100u

static const char *const k_varying_rows[] = {"commands", "msg_output", "rtbit", "snapshot"};
#define VARYING_ROWS (sizeof k_varying_rows / sizeof k_varying_rows[0])

static void task_motion_ahead(uint64_t frame)
{
    static const uint64_t *s_total[VARYING_ROWS];
    static uint32_t s_n;
    static uint64_t s_prev, s_busy_cyc;
    static motion_t *s_motion;
    if (s_motion == NULL) {
        const exec_t *ex = ins_exec();
        s_motion = &ins_state()->motion;
        s_busy_cyc = (uint64_t)((double)AHEAD_BUSY_US * port_cycles_per_us());
        for (uint32_t k = 0; k < VARYING_ROWS; k++) {
            for (uint32_t i = 0; i < ex->nrows; i++) {
                if (strcmp(ex->rows[i].name, k_varying_rows[k]) == 0) {
                    s_total[s_n++] = &ex->task[i].total_cyc;
                }
            }
        }
    }
    uint64_t sum = 0;
    for (uint32_t k = 0; k < s_n; k++) {
        sum += *s_total[k];
    }
    bool busy = sum - s_prev > s_busy_cyc;
    s_prev = sum;
    motion_ahead_frame(s_motion, frame, busy);
}

/* Budgets are the host's, with a margin over the measured maxima
 * (docs/performance.md); a slower CPU scales them (the board: its soft
 * double precision is about ten times the host's budget), never beyond the
 * minor frame. */
#ifndef INS_BUDGET_SCALE
#define INS_BUDGET_SCALE 1
#endif
#define BUDGET(us) ((us) * INS_BUDGET_SCALE > EXEC_FRAME_US ? EXEC_FRAME_US \
                                                            : (us) * INS_BUDGET_SCALE)

const exec_row_t ins_schedule[] = {
    /* name           function            period offset budget_us */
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
    /* offset 200: even (never a position frame) and 8 mod 16 (never a
     * 16-frame row) */
    {"rtbit",        ins_task_rtbit,       384, 200, BUDGET(500)},
    {"trace",        ins_task_trace,         1,   0, BUDGET(100)},
    /* the console's snapshot (1 Hz, on request) costs 0.14 ms on the board:
     * offset 4 is even (never a position frame), not 0 mod 16 (never the
     * 16-frame rows) and not 8 mod 16 (never runtime BIT) */
    {"snapshot",     ins_task_snapshot,     16,   4, BUDGET(100)},
    {"motion_ahead", task_motion_ahead,      1,   0, BUDGET(100)},
};
const uint32_t ins_schedule_rows = sizeof ins_schedule / sizeof ins_schedule[0];

/* motion.md 2: these rows, at these periods, in this order */
const exec_rate_t ins_required_rates[] = {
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
