/* dx.h - data extraction (spec 3.15, operator.md 5): the file name rules,
 * the CSV records, and the writer that owns the file.
 *
 * Contexts: the records are posted by the frame and link contexts as events
 * (evt_dx*, the bounded event queue); the background takes them and hands
 * them to the writer, which alone opens, writes and closes the file, through
 * a sink the platform provides (host: a file in the DX directory). The
 * frame-side state (ins_t.dx, STATUS bit 6) follows what the writer
 * achieved: every DX ON starts a numbered session (cmd.c); when the open or
 * a write of a session fails the writer reports that session number
 * (dx_report_failure, an atomic) and the frame context, which polls it
 * (cmd_frame), goes to CMD_DX_ERROR.
 *
 * The writer never blocks a frame: it runs in the background only; its
 * output buffer is bounded (DX_BUF_LEN) and written out at least once per
 * background step. Records the event queue had to drop (real time, queue
 * full) are counted and written as an ALERT record when room returns. */
#ifndef DX_H
#define DX_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "evt.h"
#include "ins_config.h"      /* DX_BUF_LEN, DX_LINE_MAX */

#define DX_NAME_MAX 32u        /* characters of a DX file name */

/* ---- any context ---- */
/* operator.md 2: 1-32 characters of letters, digits, '_', '-', '.', not
 * starting with '.'; never a path. out (cap > DX_NAME_MAX) receives the name
 * folded to lower case. Returns 0 or -EINVAL. */
int dx_name_check(const char *name, char *out, size_t cap);

/* ---- frame <-> background ---- */
/* Background: session n failed (open or write); the frame goes to ERROR. */
void dx_report_failure(uint32_t session);
/* Frame: the last session reported failed (0 = none yet). */
uint32_t dx_failed_session(void);

/* ---- the file (background) ---- */
/* A sink's open found something that is not a regular file under the name
 * (a FIFO, a device, a directory): refused, never opened for writing. */
#define DX_E_NOT_REGULAR (-6001)

/* What the platform provides. Every function returns 0 or a negative errno
 * (or DX_E_NOT_REGULAR). open creates (or truncates) NAME in the DX
 * directory, never blocks, and refuses anything but a regular file; write
 * writes all of buf or fails; close flushes and closes. */
typedef struct {
    int (*open)(void *ctx, const char *name);
    int (*write)(void *ctx, const char *buf, size_t len);
    int (*close)(void *ctx);
    void *ctx;
} dx_sink_t;

typedef enum {
    DX_STATE_OFF = 0,
    DX_STATE_ON,
    DX_STATE_ERROR,      /* open or write failed: closed; DX ON may be retried */
} dx_state_t;

typedef struct {
    dx_sink_t sink;
    dx_state_t state;
    uint32_t session;            /* the session of the file (or of the failure) */
    char name[DX_NAME_MAX + 1u];  /* the file */
    int err;                     /* negative errno of the failure (ERROR) */
    const char *err_op;          /* "open", "write" or "close" */
    uint64_t records;            /* records written in this session */
    uint64_t lost;               /* records of this session lost by a failure */
    char buf[DX_BUF_LEN];
    size_t n;                    /* bytes in buf */
    uint32_t buf_records;        /* records in buf */
    /* remembered so that every file starts with the context it needs */
    bool have_dataset, have_comms;
    evt_t dataset, comms;
    char dataset_name[128];      /* full name of the dataset (may be longer than evt) */
    uint32_t evt_lost_seen;      /* event-queue drops already accounted for */
} dx_writer_t;

/* dataset_name: the parameter file name as given at start (NULL: take the
 * DATASET event's name). */
void dx_init(dx_writer_t *w, const dx_sink_t *sink, const char *dataset_name);
/* Open a file for session n (EVT_DX_ON). It starts with the header, the
 * DATASET record and the last COMMS state, at their own times. Returns 0 or
 * the negative errno (state ERROR, failure reported). */
int dx_start(dx_writer_t *w, uint32_t session, const char *name);
/* EVT_DX_OFF: write out and close. Returns 0 or the negative errno of a
 * failed final write or close (state ERROR, failure reported); from ERROR
 * it just returns to OFF. */
int dx_stop(dx_writer_t *w);
/* A DX record event (EVT_DX): remembered (DATASET, COMMS) and written when
 * on. Returns 0 or the negative errno of a new failure. */
int dx_event(dx_writer_t *w, const evt_t *e);
/* A record the background makes itself (ALERT, ALERT_REMOVED). value may be
 * NULL. Returns 0 or the negative errno of a new failure. */
int dx_record(dx_writer_t *w, dx_kind_t kind, uint32_t gmt_ms, uint64_t frame,
              const char *name, const char *value);
/* Account for events the queue dropped (total so far, evt_dropped()): when
 * on, an ALERT record says how many since the last report. */
int dx_note_lost(dx_writer_t *w, uint32_t evt_dropped_total, uint32_t gmt_ms,
                 uint64_t frame);
/* Write the buffer out (end of each background step). 0 or -errno. */
int dx_flush(dx_writer_t *w);

/* ---- formatting (pure) ---- */
const char *dx_header(void);              /* "gmt,sim_time_s,event,name,value\n" */
const char *dx_kind_name(dx_kind_t kind); /* "DATASET", ... */
const char *dx_state_name(dx_state_t s);  /* "OFF", "ON", "ERROR" */
/* Text of a sink's error: strerror, or "not a regular file". */
const char *dx_strerror(int rc);
/* One CSV line with newline; fields quoted when they need it. Returns the
 * length or -ENOSPC. */
int dx_format(char *out, size_t cap, dx_kind_t kind, uint32_t gmt_ms,
              uint64_t frame, const char *name, const char *value);
/* The value column of an event: the number (%.10g) or the text. */
void dx_event_value(const evt_t *e, char *out, size_t cap);

#endif
