/* cmd.h - the operator command language (operator.md 2), executed in the
 * frame context: lines arrive through ins_submit_line() (typed) or from the
 * script table (cmd_script_*); results leave as events: alerts with the
 * reason (name / value / text), replies for the input display area, console
 * requests, DX control requests and DX records. No stdio, no allocation.
 *
 * Staging (spec 3.3.2.2, 3.3.2.4, 3.5): SET and FAULT stage, ENTER applies
 * (parameters range checked again; "Parameter Changes Completed" / "Fault
 * Changes Completed"; DX PARAM / FAULT records at the ENTER's time; the
 * runtime BIT latch is cleared), CANCEL discards. A rejected command changes
 * nothing. */
#ifndef CMD_H
#define CMD_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "alert.h"
#include "ins_config.h"      /* CMD_LINE_MAX, CMD_SCRIPT_* */
#include "motion.h"
#include "msg.h"
#include "param.h"


/* EVT_REPLY codes (evt_t.code) */
#define CMD_REPLY_SHOW 0u          /* SHOW <NAME>: name, value, text = unit */
#define CMD_REPLY_ALL 1u           /* one parameter of SHOW ALL */
#define CMD_REPLY_ECHO 2u          /* a script line being executed: text */

/* The frame-side DX state (STATUS bit 6): it follows what the DX writer
 * achieved (dx.h). Owned here. */
typedef enum { CMD_DX_OFF = 0, CMD_DX_ON, CMD_DX_ERROR } cmd_dx_state_t;

/* What the commands change in the application, which owns that data (the
 * motion, the parameter database, TGR): the application (ins.c) gives
 * these at cmd_init. Frame context. */
typedef struct {
    /* motion.md 4; t = the frame's time. 0 or MOTION_E_* */
    int (*turn)(motion_turn_dir_t dir, double rate_dps, double course_deg, uint64_t frame);
    int (*speed_change)(motion_speed_dir_t dir, double kt, double minutes, uint64_t frame);
    /* ENTER: apply the stage to the database in force (param_commit);
     * returns the number of parameters changed */
    int (*commit)(param_stage_t *stage, param_cb_t on_change, param_cb_t on_reject, void *ctx);
    /* the commanded course takes effect now (a turn ends) */
    void (*set_course)(double course_deg);
    /* RESET GYRO at this frame: TGR, the velocity integrals, one more time
     * and status message */
    void (*reset_gyro)(uint64_t frame);
    /* NAVSAT FIX [accuracy ft] at this frame (acc_ft < 0: NAVSAT_ACCURACY):
     * 0 or ERRM_E_ACCURACY (errm.h) */
    int (*navsat_fix)(double acc_ft, uint64_t frame);
    /* EMLOG ON / OFF: the EM-log's velocity damps the Schuler loop */
    void (*emlog)(bool on);
    /* the value SHOW reports: live course, position, speed, sea state */
    double (*value)(param_id_t id);
} cmd_app_t;

/* Reset staging, the faults, the DX state and session and the script table
 * (ins_init calls it). app must stay valid. */
void cmd_init(const cmd_app_t *app);
/* The fault holds in force (applied by ENTER; msg_build uses them). */
const msg_faults_t *cmd_faults(void);
/* Tests only: the holds in force, writable (production code goes through
 * FAULT and ENTER). */
msg_faults_t *cmd_faults_for_test(void);
cmd_dx_state_t cmd_dx_state(void);
/* Execute one command line at this frame. Returns 0 if accepted, or
 * CMD_E_REJECTED when rejected: the alert it raised (with its reason) is
 * then in *rejected (may be NULL). An alert is never a return value. */
#define CMD_E_REJECTED (-5010)
int cmd_execute(const char *line, uint64_t frame, alert_id_t *rejected);
/* The dry run of one line (a script is checked with it at load): every
 * check cmd_execute makes that does not depend on the state the lines
 * before leave (what is staged, DX on or off, the ship's speed for
 * INCREASE / DECREASE), and no effect at all: no event, no staging, no
 * motion. Returns 0 if the line would be taken, else CMD_E_REJECTED with
 * "<alert>: <detail>" in reason (cap bytes, may be NULL; "" when
 * accepted). Not while frames run: background, before the start. */
int cmd_check(const char *line, char *reason, size_t cap);
/* Start of the commands task: follow the DX writer's reports (a failed
 * session puts the frame-side state to CMD_DX_ERROR) and run the script
 * lines due at this frame. */
void cmd_frame(uint64_t frame);

/* ---- staged state (for the snapshot and for tests) ---- */
typedef struct {
    uint32_t set_mask;             /* bit i: field i to be held at value[i] */
    uint32_t off_mask;             /* bit i: hold of field i to be removed */
    int all_off;                   /* FAULT ALL = OFF staged */
    double value[MSG_F_COUNT];
} cmd_fault_stage_t;

param_stage_t *cmd_param_stage(void);
cmd_fault_stage_t *cmd_fault_stage(void);
/* Number of staged parameters and of staged fault names (ALL counts one). */
void cmd_staged(uint16_t *params, uint16_t *faults);
/* The current DX session number (incremented by every accepted DX ON). */
uint32_t cmd_dx_session(void);
/* QUIT was executed (frame context). The host's frame function stops the
 * timer after that frame, so a scripted QUIT ends a virtual-time run at
 * the same frame every time; the background also gets EVT_CON_QUIT. */
bool cmd_quit_requested(void);

/* ---- scripts (ins --script): "@<simulation seconds> <command>" lines ----
 * Loaded once before the frames start (background), executed by the frame
 * context at the first frame starting at or after the time (a few lines per
 * frame: a burst runs in consecutive frames, always the same ones). */

#define CMD_E_SCRIPT_SYNTAX (-5001)  /* not "@<seconds> <command>" */
#define CMD_E_SCRIPT_TIME   (-5002)  /* time not a number >= 0 */
#define CMD_E_SCRIPT_LONG   (-5003)  /* command longer than CMD_LINE_MAX */
#define CMD_E_SCRIPT_FULL   (-5004)  /* more than CMD_SCRIPT_MAX_LINES lines */
#define CMD_E_SCRIPT_COMMAND (-5005) /* a command the INS would refuse (cmd_check) */

typedef struct {
    int line;                      /* 1-based line of the first error */
    int code;                      /* CMD_E_SCRIPT_* */
} cmd_script_error_t;

/* Parse a whole script held in memory into the table (blank lines and
 * lines starting with '#' are skipped). Returns 0 or CMD_E_SCRIPT_* with
 * *err filled; on error the table is left empty. */
int cmd_script_load(const char *text, size_t len, cmd_script_error_t *err);
const char *cmd_script_strerror(int code);
/* The whole script checked, nothing loaded: the grammar of
 * cmd_script_load and each command's dry run (cmd_check). Returns 0 or
 * the first error's CMD_E_SCRIPT_* with *err filled and its reason in
 * reason (cap bytes; cmd_check's "<alert>: <detail>" for
 * CMD_E_SCRIPT_COMMAND, else cmd_script_strerror's). Background, before
 * the frames start (ins --script calls it, then cmd_script_load). */
int cmd_script_check(const char *text, size_t len, cmd_script_error_t *err,
                     char *reason, size_t cap);
/* Frame context: execute the lines due at this frame. */
void cmd_script_run(uint64_t frame);
uint32_t cmd_script_lines(void);       /* lines loaded */
uint32_t cmd_script_done(void);        /* lines executed so far */
/* Lines the INS refused as they ran (a state the check cannot know: ENTER
 * with nothing staged, DX ON twice, INCREASE below the current speed) and
 * the text of the first ("" when none). */
uint32_t cmd_script_refused(void);
const char *cmd_script_first_refused(void);
/* Frame of line i (sorted order), for tests. */
uint64_t cmd_script_frame(uint32_t i);

#endif
