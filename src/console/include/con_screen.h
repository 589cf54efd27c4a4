/* con_screen.h - the operator console's screen model (operator.md 1): what
 * goes where on the 80 x 24 screen, and the formatting of every area from a
 * state snapshot (ins_snapshot_t, one frame, never torn) and the
 * background's own state (alert list, DX writer, input line). Also the
 * plain-line forms the headless console and a board's line mode print.
 * Background only (formats text); no terminal I/O here. */
#ifndef CON_SCREEN_H
#define CON_SCREEN_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "alert.h"
#include "dx.h"
#include "evt.h"
#include "ins.h"
#include "port_console.h"   /* con_screen_t, CON_ROWS, CON_COLS */

/* The four areas, top to bottom (rows, 0-based). */
#define CON_STATUS_ROW 0          /* status display area, 12 rows */
#define CON_STATUS_ROWS 12
#define CON_INPUT_LABEL_ROW 12    /* input display area */
#define CON_INPUT_ROW 13          /* "> " and the line being typed */
#define CON_REPLY_ROW 14          /* the answer to SHOW, notices */
#define CON_ALERT_LABEL_ROW 15    /* alert display area */
#define CON_ALERT_ROW 16          /* time, text, pending count */
#define CON_ALERT_DETAIL_ROW 17   /* the alert's detail */
#define CON_DX_LABEL_ROW 18       /* DX and interface status area */
#define CON_DX_ROW 19
#define CON_LINK_ROW 20
#define CON_MSG_ROW 21
#define CON_ERR_ROW 22
#define CON_HELP_ROW 23

#define CON_PROMPT "> "

void con_screen_init(con_screen_t *s);
/* Set row r to text (cut at 80 columns, blank padded); marks it dirty only
 * when it changed. */
void con_screen_put(con_screen_t *s, int r, const char *text);
/* The terminal's size: smaller than 80 x 24 shows a message instead. */
void con_screen_size(con_screen_t *s, int rows, int cols);

/* ---- areas ---- */
/* Status display area (12 lines) from a snapshot. */
void con_fmt_status(char rows[CON_STATUS_ROWS][CON_COLS + 1], const ins_snapshot_t *s);
/* SHOW ALL: every parameter and its value, in the status area. */
/* The navigation state's row (nav.h): mode and one-sigma accuracies, at
 * most 80 characters. */
void con_fmt_nav(char *out, size_t cap, const param_set_t *db);
void con_fmt_show_all(char rows[CON_STATUS_ROWS][CON_COLS + 1], const ins_snapshot_t *s);
/* SHOW LINK: every link counter (linkstat.h), in the status area. */
void con_fmt_show_link(char rows[CON_STATUS_ROWS][CON_COLS + 1], const ins_snapshot_t *s);
/* The DX / interface area's label row, naming the link's channel. */
void con_fmt_dx_label(char *out, size_t cap, const char *link_desc);
/* The value SHOW reports for parameter i: live course, position, speed. */
double con_param_value(const ins_snapshot_t *s, param_id_t id);
/* Alert display area: two rows (time, text and pending count; detail). */
void con_fmt_alert(char rows[2][CON_COLS + 1], const alert_list_t *l);
/* DX and interface status area: four rows. dx may be NULL (no writer). */
void con_fmt_dx_link(char rows[4][CON_COLS + 1], const ins_snapshot_t *s,
                     bool have_snap, const dx_writer_t *dx, const char *link_desc);
/* The input row: prompt and line, scrolled so that the cursor shows;
 * *cur_col receives the cursor's column. */
void con_fmt_input(char *row, size_t cap, const char *line, uint32_t cursor, int *cur_col);

/* ---- pieces and plain lines ---- */
/* "N 36 51.1234'" (lat) or "W 076 17.5678'" (lon). */
void con_fmt_latlon(char *out, size_t cap, double deg, bool is_lat);
/* The detail of an alert event: name [= value] [(text)]. */
void con_fmt_alert_detail(char *out, size_t cap, const evt_t *e);
/* A whole alert as one line: "hh:mm:ss.mmm ALERT <text>[: <detail>]". */
void con_fmt_alert_line(char *out, size_t cap, const alert_t *a);
/* A reply (SHOW, staged, SHOW ALL item): "NAME = value TEXT" or "NAME TEXT". */
void con_fmt_reply(char *out, size_t cap, const evt_t *e);
/* Every link counter as one line, "link counters: NAME n, NAME n, ..."
 * (the exit summary). */
void con_fmt_link_counters(char *out, size_t cap, const proto_counters_t *p,
                           const pio_counters_t *io);
/* The once-per-second status as one line (headless). */
void con_fmt_status_line(char *out, size_t cap, const ins_snapshot_t *s,
                         const dx_writer_t *dx);

#endif
