/* alert.h - the alerts of spec Table 2 with interface.md section 5's four
 * protocol alerts, in decreasing priority, and the prioritized alert list of
 * operator.md 3 (at least 50 entries; replacement of the lowest priority;
 * FIFO among equals; time of receipt kept). The list belongs to the
 * background; frame and handler contexts raise alerts through evt.h. */
#ifndef ALERT_H
#define ALERT_H

#include <stdbool.h>
#include <stdint.h>

#include "ins_config.h"      /* ALERT_LIST_CAP, ALERT_LIST_MIN, ALERT_DETAIL_LEN */

typedef enum {
    ALERT_RUNTIME_BIT_FAILURE = 0,     /* highest priority */
    ALERT_IBIT_REGISTER,
    ALERT_IBIT_ADDRESS,
    ALERT_IBIT_ARITHMETIC,
    ALERT_IBIT_CHECKSUM,
    ALERT_IBIT_OK,
    ALERT_FAULT_CHANGES_COMPLETED,
    ALERT_INVALID_MSG_TYPE,
    ALERT_INVALID_WORD_COUNT,
    ALERT_INVALID_TEST_PATTERN,
    ALERT_EC_RESPONSE_TIMEOUT,
    ALERT_ATTN1_RECEIVED,
    ALERT_NAK_RECEIVED,
    ALERT_RETRANSMISSION_FAILED,
    ALERT_EC_COMMS_UP,
    ALERT_EC_COMMS_DOWN,
    ALERT_EC_COMMS_ENABLED,
    ALERT_SELECT_RECEIVED,
    ALERT_INVALID_COURSE_CHANGE,
    ALERT_INVALID_SPEED_CHANGE,
    ALERT_INVALID_TURN_COMMAND,
    ALERT_INVALID_DX_FILE,
    ALERT_UNABLE_TO_OPEN_DX,
    ALERT_DX_WRITE_ERROR,
    ALERT_PARAM_INIT_COMPLETE,
    ALERT_PARAM_CHANGES_COMPLETED,
    ALERT_INVALID_SET,
    ALERT_INVALID_SHOW,
    ALERT_INVALID_FAULT,
    ALERT_INVALID_DX_REQUEST,
    ALERT_INVALID_ENTER,
    ALERT_INVALID_ENTRY,               /* lowest priority */
    ALERT_COUNT
} alert_id_t;

typedef struct {
    alert_id_t id;
    uint32_t gmt_ms;        /* INS GMT at receipt */
    uint64_t frame;         /* frame at receipt */
    uint32_t seq;           /* order of arrival (FIFO among equals) */
    char detail[ALERT_DETAIL_LEN];  /* e.g. the parameter or field, may be "" */
} alert_t;

typedef struct {
    alert_t item[ALERT_LIST_CAP];   /* pending alerts, unordered */
    uint32_t cap;                   /* in [ALERT_LIST_MIN, ALERT_LIST_CAP] */
    uint32_t npending;
    bool has_displayed;
    alert_t displayed;
    uint32_t next_seq;
    uint64_t raised;                /* alerts offered */
    uint64_t dropped;               /* refused: full of higher priorities */
} alert_list_t;

const char *alert_text(alert_id_t id);
/* Lookup by exact text; returns the id or -1. */
int alert_lookup(const char *text);

/* cap counts the displayed alert too; clamped to [50, 64]. */
void alert_list_init(alert_list_t *l, uint32_t cap);

#define ALERT_ADDED     0   /* displayed at once, or pending */
#define ALERT_REPLACED  1   /* added; *removed is the lowest priority it replaced */
#define ALERT_DROPPED   2   /* not added: the list is full of higher priorities */

/* Add a (time-stamped) alert; a->seq is assigned here. */
int alert_list_add(alert_list_t *l, const alert_t *a, alert_t *removed);
/* The alert displayed, or NULL. */
const alert_t *alert_list_displayed(const alert_list_t *l);
uint32_t alert_list_pending(const alert_list_t *l);
/* ESC: remove the displayed alert (copied to *removed when not NULL) and
 * display the highest-priority pending one. Returns 1 if one was removed. */
int alert_list_next(alert_list_t *l, alert_t *removed);
/* The k-th pending alert in display order (0 = shown next); NULL past end. */
const alert_t *alert_list_peek(const alert_list_t *l, uint32_t k);

#endif
