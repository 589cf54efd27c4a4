/* ins_tasks.h - the task functions of the schedule (private to src/). */
#ifndef INS_TASKS_H
#define INS_TASKS_H

#include <stdint.h>

void ins_task_link_timers(uint64_t frame);
void ins_task_commands(uint64_t frame);
void ins_task_attitude(uint64_t frame);
void ins_task_heading(uint64_t frame);
void ins_task_speed(uint64_t frame);
void ins_task_displacement(uint64_t frame);
void ins_task_velocity(uint64_t frame);
void ins_task_position(uint64_t frame);
void ins_task_msg_output(uint64_t frame);
void ins_task_rtbit(uint64_t frame);
void ins_task_rtbit_late(uint64_t frame);   /* the pass rtbit moved on */
void ins_task_trace(uint64_t frame);
void ins_task_snapshot(uint64_t frame);
/* nmea_feed.c: the NMEA samples (10 Hz, when ins --nmea is on) */
void ins_task_nmea(uint64_t frame);
void ins_task_motion_ahead(uint64_t frame);
/* the error model's step, a slice a call (errm.h) */
void ins_task_errm(uint64_t frame);
/* The navigation state from the model now (init, ERRORS turned on, RESET
 * GYRO): ins.c. */
void ins_errm_started(void);

#endif
