/* ctl.h - the control port's portable half (docs/control.md): the line
 * parser (what a harness's line asks for) and the JSON writer of the
 * replies and events. The sockets, the clients and their queues are the
 * host's (drivers/posix/ctl_posix.c); nothing here does I/O or allocates,
 * so it is unit-tested and fuzzed (fuzz/fuzz_ctl.c). Background context. */
#ifndef CTL_H
#define CTL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "dx.h"
#include "evt.h"
#include "ins.h"

#define CTL_LINE_MAX 256u        /* bytes of one control line, the newline excluded */
#define CTL_JSON_MAX 4096u       /* bytes of one reply or event object, its newline included */

/* What a line asks for. */
typedef enum {
    CTL_L_EMPTY = 0,   /* blank: ignored, no reply */
    CTL_L_COMMAND,     /* a console command line: to the INS's command queue */
    CTL_L_STATUS,      /* ?STATUS */
    CTL_L_PARAMS,      /* ?PARAMS */
    CTL_L_LINK,        /* ?LINK */
    CTL_L_VERSION,     /* ?VERSION */
    CTL_L_WATCH,       /* ?WATCH={...}: watch, classes */
    CTL_L_STEP,        /* STEP N: frames = N */
    CTL_L_RUN_UNTIL,   /* RUN UNTIL hh:mm:ss[.mmm]: frames = those starting before it */
    CTL_L_RUN_FOR,     /* RUN FOR X s: frames = simtime_frames(X) */
    CTL_L_EC_TEST,     /* EC TEST ...: the acceptance run */
    CTL_L_ESC,         /* ESC: the console's ESC key (the alert displayed removed) */
    CTL_L_ERROR,       /* refused: error says why */
} ctl_kind_t;

/* ?WATCH classes (bits of ctl_line_t.watch) */
#define CTL_W_ALERT  0x01u       /* alerts as raised */
#define CTL_W_LINK   0x02u       /* link state changes */
#define CTL_W_DX     0x04u       /* DX ON / OFF */
#define CTL_W_SELECT 0x08u       /* the EC's selection */
#define CTL_W_REPLY  0x10u       /* the command language's answers (SHOW, notices) */
#define CTL_W_ECTEST 0x20u       /* acceptance run progress and verdicts */
#define CTL_W_ALL    0x3Fu

/* EC TEST SPEC [JUNIT NAME] [WAIT S] [PERIOD S] [REPEAT N] [REPEAT_NAV N],
 * or EC TEST STOP (docs/control.md). */
typedef struct {
    bool stop;                   /* EC TEST STOP */
    uint32_t cases;              /* ectest_parse's mask of SPEC */
    char junit[DX_NAME_MAX + 1u];    /* the report's name (lower case), "" none */
    uint32_t wait_s, period_s;   /* seconds, 0: not given */
    uint32_t repeat, repeat_nav; /* probes, 0: not given */
} ctl_ectest_t;

typedef struct {
    ctl_kind_t kind;
    uint64_t frames;             /* STEP, RUN UNTIL, RUN FOR */
    bool watch_on;               /* ?WATCH: "enable" (default true) */
    uint32_t watch;              /* ?WATCH: CTL_W_* (default all when enabled) */
    ctl_ectest_t ect;            /* EC TEST */
    const char *error;           /* CTL_L_ERROR: why (a constant string) */
    size_t start, len;           /* the line without its leading and trailing blanks */
} ctl_line_t;

/* Parse one line (len bytes, no newline; need not be NUL terminated; a
 * trailing '\r' is ignored). Returns 0 (out filled) or -EINVAL with
 * out->kind CTL_L_ERROR and out->error set; a line longer than
 * CTL_LINE_MAX is refused so. */
int ctl_parse(const char *line, size_t len, ctl_line_t *out);

/* ---- the JSON writer: one object into a caller's buffer ---- */
#define CTL_JSON_DEPTH 4
typedef struct {
    char *buf;
    size_t cap, len;
    bool overflow;               /* something did not fit: the object is unusable */
    int depth;
    bool first[CTL_JSON_DEPTH];  /* no member yet at that depth */
} ctl_json_t;

void ctl_json_begin(ctl_json_t *j, char *buf, size_t cap);
void ctl_json_str(ctl_json_t *j, const char *key, const char *val);
void ctl_json_num(ctl_json_t *j, const char *key, double val);   /* non-finite: null */
void ctl_json_uint(ctl_json_t *j, const char *key, uint64_t val);
void ctl_json_int(ctl_json_t *j, const char *key, int64_t val);
void ctl_json_bool(ctl_json_t *j, const char *key, bool val);
void ctl_json_open(ctl_json_t *j, const char *key);   /* a nested object */
void ctl_json_close(ctl_json_t *j);
/* Closes the object and adds the newline. Returns its length, or -ENOSPC
 * (it did not fit; buf then holds an error object if cap allows). */
int ctl_json_end(ctl_json_t *j);

/* ---- the objects (docs/control.md) ---- */
/* ?STATUS from a snapshot; pending: alerts pending on the console. */
int ctl_fmt_status(char *buf, size_t cap, const ins_snapshot_t *s, uint32_t pending);
int ctl_fmt_params(char *buf, size_t cap, const ins_snapshot_t *s);
int ctl_fmt_link(char *buf, size_t cap, const ins_snapshot_t *s);
/* An event of the INS (evt.h) for the watchers (part 0; part 1: its second
 * object, SELECT of the select alert); *cls is set to the watch
 * class it belongs to (0: not streamed, nothing written, returns 0). */
int ctl_fmt_event(char *buf, size_t cap, const evt_t *e, int part, uint32_t *cls);
/* A refused line: {"class":"REPLY","ok":false,"error":...,"line":...}. */
int ctl_fmt_error(char *buf, size_t cap, const char *error, const char *line, size_t len);

#endif
