/* ins_sched.c - the one schedule table of the INS (motion.md 2).
 * Within a frame the order is: attitude, heading, speed, displacement,
 * velocity, position, then message output; exec_init() checks it. */
#include "ins.h"

#include "ins_tasks.h"

/* budgets: generous multiples of the host's measured times (docs/performance.md) */
const exec_row_t ins_schedule[] = {
    /* name           function            period offset budget_us */
    {"commands",     ins_task_commands,      1,   0, 200},
    {"attitude",     ins_task_attitude,      1,   0, 100},
    {"heading",      ins_task_heading,       1,   0, 50},
    {"speed",        ins_task_speed,        16,   0, 50},
    {"displacement", ins_task_displacement, 16,   0, 100},
    {"velocity",     ins_task_velocity,     16,   0, 100},
    {"position",     ins_task_position,    508,   0, 100},
    {"msg_output",   ins_task_msg_output,    1,   0, 300},
    /* offset 192: away from the navigation message's first due frame */
    {"rtbit",        ins_task_rtbit,       384, 192, 500},
    {"publish",      ins_task_publish,       1,   0, 100},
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
