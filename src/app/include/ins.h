/* ins.h - the INS application: initialization (BIT, parameters), the frame
 * (the schedule table of ins_sched.c), and the interfaces between the frame
 * context and the background (console, DX writer, trace writer):
 *   background -> frame : command lines (ins_submit_line)
 *   frame -> background : events (evt.h), trace samples, state snapshots
 * Platform entry points (drivers/<port>/main) call these. */
#ifndef INS_H
#define INS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "cmd.h"
#include "errm.h"
#include "evt.h"
#include "exec.h"
#include "motion.h"
#include "msg.h"
#include "param.h"
#include "pio.h"
#include "proto.h"
#include "trace.h"

typedef struct {
    int sea_state;              /* 1..7, used when the file has no SEA_STATE */
    const char *params_name;    /* dataset name for DX, NULL = "defaults" */
    const char *params_text;    /* parameter file contents, NULL = none */
    size_t params_len;
    uint32_t gmt0_ms;           /* GMT at frame 0, ms of day */
    uint32_t trace_every;       /* frames between trace samples, 0 = off */
    bool ignore_bit;            /* start even if initial BIT failed */
    bool block_when_full;       /* virtual time: the frame waits for the background */
    bool real_time;             /* frames follow the clock: the protocol measures
                                 * how long the EC had when T_RESP expires */
} ins_config_t;

#define INS_E_PARAM (-4001)     /* parameter file error (see perr) */
#define INS_E_BIT   (-4002)     /* initial BIT failed and not ignored */
#define INS_E_SCHED (-4003)     /* the schedule table failed its check */


/* A consistent copy of the state for the background, taken by the frame
 * context at the end of one frame (never torn between two frames). */
typedef struct {
    uint64_t frame;
    double t_s;
    uint32_t gmt_ms, tgr_ms;
    motion_state_t motion;
    int sea_state;
    proto_link_t link;
    uint16_t data_id;
    proto_counters_t proto;
    uint16_t status, bit_word;
    uint32_t fault_active;      /* msg_faults_t.active */
    cmd_dx_state_t dx;
    uint32_t events_dropped;      /* evt_dropped() */
    uint32_t trace_dropped;
    uint32_t cmd_dropped;
    pio_counters_t pio;         /* word driver: link errors, words */
    param_set_t db;             /* the parameter database in force */
    uint16_t staged_params;     /* SET waiting for ENTER (cmd.h) */
    uint16_t staged_faults;     /* FAULT names waiting for ENTER */
} ins_snapshot_t;

/* The whole application state (one instance; exposed for tests). */
typedef struct {
    ins_config_t cfg;
    param_set_t db;
    motion_t motion;
    errm_t errm;                /* the error model (ERRORS = 1): reported - true */
    bool trace_true;            /* ERRORS = 1 at the start: the trace has true_ twins */
    exec_t exec;
    int sea_state;
    uint32_t gmt0_ms;
    uint32_t tgr_ms;
    uint64_t frame;             /* current frame */
    uint16_t bit_word;          /* BIT_WORD of interface.md 3.6 (initial BIT;
                                 * bit 4 comes from rtbit_latched()) */
    bool ibit_passed;
    /* the data of each type's latest message, taken in the frame it fell
     * due, fault holds applied (fields of the three types are disjoint) */
    double sample[MSG_F_COUNT];
    msg_buf_t out_att, out_nav; /* the output buffers runtime BIT checks */
    bool out_att_valid, out_nav_valid;
    uint64_t built_frame;       /* the last frame that built one of them */
    bool rtbit_deferred;        /* runtime BIT's pass moved to the next frame */
    bool sampled_now;           /* this frame sampled a message (ins_task_errm) */
} ins_t;

/* Initialize: initial BIT (bit.h) result given, parameters, motion at frame
 * 0, the executive. Returns 0, INS_E_PARAM (perr filled), INS_E_BIT or
 * INS_E_SCHED. Posts the start-up alerts and the DX DATASET record. */
int ins_init(const ins_config_t *cfg, uint16_t bit_word, param_file_error_t *perr);
/* The frame function (port_frame_fn_t). */
void ins_frame(void *ctx, uint64_t frame);
ins_t *ins_state(void);
const exec_t *ins_exec(void);

/* The schedule (ins_sched.c) and the rates it must meet (motion.md 2). */
extern const exec_row_t ins_schedule[];
extern const uint32_t ins_schedule_rows;
extern const exec_rate_t ins_required_rates[];
extern const uint32_t ins_required_rate_count;

/* The error model was on at the start (ERRORS = 1 in the parameters): the
 * trace has the true_ twins for the whole run (trace_header_for), equal
 * to the reported values while the model is off. */
bool ins_errors_on(void);

/* Current STATUS word and BIT_WORD (interface.md 3.6). */
uint16_t ins_status_word(void);
uint16_t ins_bit_word(void);
/* One runtime BIT pass over the buffers being sent (frame context). */
int ins_rtbit_pass(void);

/* ---- background side ---- */
/* Queue an operator command line for the frame context. Returns 0 or
 * -ENOSPC (queue full: the line is refused, counted). */
int ins_submit_line(const char *line);
/* The same, and the line's number in the order of queueing (every line
 * queued, from any source, counts: the queue's own count of pushes). */
int ins_submit_line_seq(const char *line, uint32_t *seq);
/* An observer of the INS (the host's control port, ctl_posix.c; one
 * pointer of RAM, the board has none):
 *   line_done - told by the frame of every typed line it executed, in the
 *               order they were queued: cmd_execute's result, the alert of
 *               a rejection (ALERT_COUNT when accepted), the frame. Frame
 *               context: it may only store.
 *   event     - every event the console drains, before the console takes
 *               it (background context).
 * Either may be NULL. Set before the frames start; NULL: none. */
typedef struct {
    void (*line_done)(int rc, alert_id_t alert, uint64_t frame);
    void (*event)(const evt_t *e);
} ins_observer_t;
void ins_set_observer(const ins_observer_t *obs);
const ins_observer_t *ins_observer(void);
/* Frame side: take the next queued line (the command task). */
bool ins_take_line(char *buf, size_t len);
/* Ask for a snapshot; returns true with *out filled once the frame context
 * has published one taken after the request (poll until then). */
void ins_snapshot_request(void);
bool ins_snapshot_ready(ins_snapshot_t *out);
/* Fill a snapshot directly (frame context, or when no frame runs). */
void ins_snapshot_take(ins_snapshot_t *out);
bool ins_trace_pop(trace_sample_t *out);
uint32_t ins_trace_dropped(void);

#endif
