/* alert.c - alert texts and the prioritized alert list (see alert.h). */
#include "alert.h"

#include <string.h>

static const char *const k_text[ALERT_COUNT] = {
    [ALERT_RUNTIME_BIT_FAILURE] = "Runtime Bit Failure",
    [ALERT_IBIT_REGISTER] = "Initial Bit Register Test Failure",
    [ALERT_IBIT_ADDRESS] = "Initial Bit Address Read/Write Failure",
    [ALERT_IBIT_ARITHMETIC] = "Initial Bit Arithmetic Test Failure",
    [ALERT_IBIT_CHECKSUM] = "Initial Bit Memory Checksum Failure",
    [ALERT_IBIT_OK] = "Initial Bit Test Successful",
    [ALERT_FAULT_CHANGES_COMPLETED] = "Fault Changes Completed",
    [ALERT_INVALID_MSG_TYPE] = "Invalid Message Type in Message",
    [ALERT_INVALID_WORD_COUNT] = "Invalid Number of Words in Message",
    [ALERT_INVALID_TEST_PATTERN] = "Invalid Test Pattern Received",
    [ALERT_EC_RESPONSE_TIMEOUT] = "EC Response Timeout",
    [ALERT_ATTN1_RECEIVED] = "ATTN1 Received from EC",
    [ALERT_NAK_RECEIVED] = "NAK Received from EC",
    [ALERT_RETRANSMISSION_FAILED] = "Message Retransmission Failed",
    [ALERT_EC_COMMS_UP] = "EC Communications Up",
    [ALERT_EC_COMMS_DOWN] = "EC Communications Down",
    [ALERT_EC_COMMS_ENABLED] = "EC Communications Enabled",
    [ALERT_SELECT_RECEIVED] = "Select Message Received from EC",
    [ALERT_INVALID_COURSE_CHANGE] = "Invalid Course Change",
    [ALERT_INVALID_SPEED_CHANGE] = "Invalid Speed Change",
    [ALERT_INVALID_TURN_COMMAND] = "Invalid Turn Command",
    [ALERT_INVALID_DX_FILE] = "Invalid DX File Specified",
    [ALERT_UNABLE_TO_OPEN_DX] = "Unable To Open DX File",
    [ALERT_DX_WRITE_ERROR] = "DX Disk File Write Error",
    [ALERT_PARAM_INIT_COMPLETE] = "Parameter Initialization Complete",
    [ALERT_PARAM_CHANGES_COMPLETED] = "Parameter Changes Completed",
    [ALERT_INVALID_SET] = "Invalid Set Parameter Change Request",
    [ALERT_INVALID_SHOW] = "Invalid Show Parameter Request",
    [ALERT_INVALID_FAULT] = "Invalid Fault Request",
    [ALERT_INVALID_DX_REQUEST] = "Invalid Data Extract Request",
    [ALERT_INVALID_ENTER] = "Invalid Enter Command",
    [ALERT_INVALID_ENTRY] = "Invalid Entry",
};

const char *alert_text(alert_id_t id)
{
    if ((unsigned)id >= (unsigned)ALERT_COUNT) {
        return "?";
    }
    return k_text[id];
}

int alert_lookup(const char *text)
{
    for (int i = 0; i < (int)ALERT_COUNT; i++) {
        if (strcmp(k_text[i], text) == 0) {
            return i;
        }
    }
    return -1;
}

void alert_list_init(alert_list_t *l, uint32_t cap)
{
    (void)memset(l, 0, sizeof *l);
    if (cap < ALERT_LIST_MIN) {
        cap = ALERT_LIST_MIN;
    }
    if (cap > ALERT_LIST_CAP) {
        cap = ALERT_LIST_CAP;
    }
    l->cap = cap;
}

/* a is shown before b: higher priority (lower id), then earlier arrival */
static bool before(const alert_t *a, const alert_t *b)
{
    if (a->id != b->id) {
        return a->id < b->id;
    }
    return a->seq < b->seq;
}

static int best_index(const alert_list_t *l)
{
    int best = -1;
    for (uint32_t i = 0; i < l->npending; i++) {
        if (best < 0 || before(&l->item[i], &l->item[best])) {
            best = (int)i;
        }
    }
    return best;
}

static int worst_index(const alert_list_t *l)
{
    int worst = -1;
    for (uint32_t i = 0; i < l->npending; i++) {
        if (worst < 0 || before(&l->item[worst], &l->item[i])) {
            worst = (int)i;
        }
    }
    return worst;
}

int alert_list_add(alert_list_t *l, const alert_t *a, alert_t *removed)
{
    alert_t n = *a;
    n.seq = l->next_seq++;
    l->raised++;
    if (!l->has_displayed) {
        l->displayed = n;
        l->has_displayed = true;
        return ALERT_ADDED;
    }
    if (l->npending + 1u < l->cap) {
        l->item[l->npending++] = n;
        return ALERT_ADDED;
    }
    int w = worst_index(l);
    if (w < 0 || !(n.id < l->item[w].id)) {
        l->dropped++;
        return ALERT_DROPPED;
    }
    if (removed != NULL) {
        *removed = l->item[w];
    }
    l->item[w] = n;
    return ALERT_REPLACED;
}

const alert_t *alert_list_displayed(const alert_list_t *l)
{
    return l->has_displayed ? &l->displayed : NULL;
}

uint32_t alert_list_pending(const alert_list_t *l)
{
    return l->npending;
}

int alert_list_next(alert_list_t *l, alert_t *removed)
{
    if (!l->has_displayed) {
        return 0;
    }
    if (removed != NULL) {
        *removed = l->displayed;
    }
    int b = best_index(l);
    if (b < 0) {
        l->has_displayed = false;
    } else {
        l->displayed = l->item[b];
        l->item[b] = l->item[--l->npending];
    }
    return 1;
}

const alert_t *alert_list_peek(const alert_list_t *l, uint32_t k)
{
    /* selection by rank; the list is small (<= 64) and this is background */
    const alert_t *prev = NULL;
    for (uint32_t r = 0; r <= k; r++) {
        const alert_t *best = NULL;
        for (uint32_t i = 0; i < l->npending; i++) {
            const alert_t *c = &l->item[i];
            if (prev != NULL && !before(prev, c)) {
                continue;
            }
            if (best == NULL || before(c, best)) {
                best = c;
            }
        }
        if (best == NULL) {
            return NULL;
        }
        prev = best;
    }
    return prev;
}
