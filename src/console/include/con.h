/* con.h - the operator console (operator.md 1-3, 5; spec 3.3, 3.4, 3.15):
 * the background's side of the operator interface. It drains the events of
 * the frame and link contexts (evt_pop) into
 *   - the prioritized alert list (alert.h): shown at once when none is
 *     displayed, else the pending count; ESC shows the next and removes the
 *     one displayed; every new alert rings the bell for two seconds;
 *   - the DX writer (dx.h): records, DX ON / DX OFF, ALERT and
 *     ALERT_REMOVED records, write errors ("DX Disk File Write Error") and
 *     open errors ("Unable To Open DX File");
 *   - the screen model (con_screen.h) or plain lines (headless);
 * and feeds typed lines to the frame context (ins_submit_line). The status
 * area is refreshed once per second from a snapshot taken at the end of one
 * frame (never torn). Nothing here runs in a frame.
 *
 * Stopped (con_set_stopped; operator.md 6: initial BIT failed and no
 * override): the frames do not run, but the console and the alerts stay
 * available. The status area says why, ESC works, QUIT ends the program
 * (con_quit_requested) and every other line is refused with a notice. */
#ifndef CON_H
#define CON_H

#include <stdbool.h>
#include <stdint.h>

#include "alert.h"
#include "con_edit.h"
#include "con_screen.h"
#include "dx.h"
#include "evt.h"
#include "ins.h"
#include "port_console.h"

#define CON_STATUS_PERIOD_NS 1000000000ull   /* the status display, 1 Hz */
#define CON_BELL_NS 2000000000ull            /* a new alert rings for 2 s */
#define CON_BELL_PERIOD_NS 250000000ull      /* four bells a second */

typedef struct {
    const port_con_t *port;      /* the terminal back end */
    const dx_sink_t *dx_sink;    /* where DX files go (NULL: DX ON fails) */
    const char *dataset_name;    /* parameter file name as given, NULL = defaults */
    const char *link_desc;       /* port_link_describe() */
    bool status_lines;           /* lines mode: the status once per second */
    /* Input from a pipe or a file, not a person: a line the command queue
     * cannot take now waits (and the input with it) instead of being
     * refused, so that a piped script loses nothing. */
    bool input_waits;
} con_cfg_t;

typedef struct {
    con_cfg_t cfg;
    const port_con_t *port;
    alert_list_t alerts;
    con_edit_t edit;
    dx_writer_t dx;
    con_screen_t *scr;           /* the port's screen model; NULL in lines mode */
    bool show_all;
    bool show_link;             /* SHOW LINK page (RESUME ends it) */
    bool have_held;              /* input_waits: a line waiting for room */
    char held[CON_EDIT_MAX + 1u];
    bool have_snap;
    ins_snapshot_t snap;
    bool snap_wanted;            /* a snapshot was requested and not yet used */
    uint64_t next_snap_ns;
    uint64_t bell_until_ns, next_bell_ns;
    uint64_t bells;              /* bells rung */
    /* a DX failure's alert, raised by the loop of raise_dx_failures (no
     * recursion: adding that alert writes a DX record, which may fail) */
    bool dx_alert_pending;
    alert_t dx_alert;
    uint64_t dx_alert_ns;
    char reply[CON_COLS + 1];    /* the input area's answer line */
    bool quit;                   /* QUIT was executed (or typed while stopped) */
    bool stopped;                /* the frames do not run (con_set_stopped) */
    char stop_why[CON_COLS + 1]; /* e.g. "Initial BIT failed (BIT_WORD 0x8001)" */
    char stop_hint[CON_COLS + 1];/* e.g. how to start anyway; may be "" */
    bool eof;                    /* the input ended */
    bool alerts_dirty, input_dirty, status_dirty;
    uint32_t lines_submitted, lines_refused;
} con_t;

/* Opens the back end. Returns 0 or its negative errno. */
int con_init(con_t *c, const con_cfg_t *cfg);
/* DX off (written out and closed), the back end closed. */
void con_close(con_t *c);

/* One event from evt_pop(). now_ns: port_clock_ns(). */
void con_event(con_t *c, const evt_t *e, uint64_t now_ns);
/* Drain every pending event into con_event. Returns how many. */
uint32_t con_drain(con_t *c, uint64_t now_ns);
/* One key (con_edit.h codes). */
void con_key(con_t *c, int key, uint64_t now_ns);
/* Read every key the back end has, then con_step. */
void con_poll_input(con_t *c, uint64_t now_ns);
/* Periodic work: snapshot requests (1 Hz, when the screen or the status
 * lines show them) and display, the bell, DX buffer
 * written out and lost events accounted for, the screen drawn. */
void con_step(con_t *c, uint64_t now_ns);
/* A snapshot arrived (con_step polls ins_snapshot_ready itself; tests and
 * the end of a run call this directly). */
void con_snapshot(con_t *c, const ins_snapshot_t *s);

/* An alert raised by the background itself (time: the frame now). */
void con_raise(con_t *c, alert_id_t id, const char *detail, uint64_t now_ns);
/* A line for the operator: lines mode prints it, screen mode shows it in
 * the input area's answer line. */
void con_notice(con_t *c, const char *text);
/* Simulate a line typed and ENTERed (headless and tests). Returns 0, or
 * -ENOSPC (command queue full) or -EPERM (stopped, not QUIT): refused. */
int con_submit(con_t *c, const char *line);

/* The simulation is stopped for good (frames never started): why (one
 * line, e.g. "Initial BIT failed (BIT_WORD 0x8001)") and a hint (how to
 * run anyway; NULL for none) fill the status area (screen) or one notice
 * (lines). The state is read directly (no frame publishes snapshots). */
void con_set_stopped(con_t *c, const char *why, const char *hint);
bool con_stopped(const con_t *c);

/* QUIT was executed by the frame, or typed while stopped. */
bool con_quit_requested(const con_t *c);
/* The input ended (CON_KEY_EOF: headless stdin closed). */
bool con_input_ended(const con_t *c);
const alert_list_t *con_alerts(const con_t *c);
const dx_writer_t *con_dx(const con_t *c);
const con_screen_t *con_screen(const con_t *c);

#endif
