/* evt.h - events from the frame and handler contexts to the background:
 * alerts (into the alert list), DX records, replies for the input display
 * area, console and DX control requests. Bounded, never allocates; each event
 * is time-stamped with the frame and GMT current when it was posted.
 * Producers (frame, link handler) serialise with port_crit; the only consumer
 * is the background. */
#ifndef EVT_H
#define EVT_H

#include <stdbool.h>
#include <stdint.h>

#include "alert.h"

typedef enum {
    EVT_ALERT = 1,     /* code: alert_id_t; detail in name/value/text */
    EVT_DX = 2,        /* code: dx_kind_t; name, then value or text */
    EVT_REPLY = 3,     /* answer for the input display area: name, value/text */
    EVT_CONSOLE = 4,   /* code: evt_console_t */
    EVT_DX_CTRL = 5,   /* code: evt_dx_ctrl_t; text: the file name */
} evt_kind_t;

/* Data-extraction record kinds (operator.md 5). */
typedef enum {
    DX_EV_DATASET = 0,
    DX_EV_PARAM,
    DX_EV_FAULT,
    DX_EV_COMMS,
    DX_EV_ALERT,
    DX_EV_ALERT_REMOVED,
    DX_EV_RTBIT_ENTRY,
    DX_EV_RTBIT_EXIT,
    DX_EV_COUNT
} dx_kind_t;

typedef enum {
    EVT_CON_SHOW_ALL = 0,
    EVT_CON_RESUME,
    EVT_CON_QUIT,
    EVT_CON_SHOW_LINK,
} evt_console_t;

typedef enum {
    EVT_DX_ON = 0,
    EVT_DX_OFF,
} evt_dx_ctrl_t;

#define EVT_NAME_LEN 24
#define EVT_TEXT_LEN 40

typedef struct {
    uint8_t kind;          /* evt_kind_t */
    uint8_t has_value;     /* value is meaningful */
    uint16_t code;
    uint32_t gmt_ms;       /* INS GMT when posted */
    uint64_t frame;        /* frame current when posted */
    double value;
    char name[EVT_NAME_LEN];
    char text[EVT_TEXT_LEN];
} evt_t;

/* block_when_full: the frame context waits for room (host virtual time,
 * where a background thread drains); otherwise a full queue counts a drop. */
void evt_init(bool block_when_full);
/* Post a filled event (kind, code, detail); the time stamp is set here. */
bool evt_post(evt_t *e);
/* Background: take the oldest event. */
bool evt_pop(evt_t *e);
uint32_t evt_dropped(void);
uint32_t evt_pending(void);

/* Conveniences; name and text may be NULL. */
bool evt_alert(alert_id_t id, const char *name, const char *text);
bool evt_alert_value(alert_id_t id, const char *name, double value);
bool evt_dx(dx_kind_t kind, const char *name, const char *text);
bool evt_dx_value(dx_kind_t kind, const char *name, double value);
bool evt_reply(const char *name, const char *text, bool has_value, double value);
bool evt_simple(evt_kind_t kind, uint16_t code, const char *text);

#endif
