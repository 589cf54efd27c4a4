/* evt.c - the frame/handler -> background event queue (see evt.h). */
#include "evt.h"

#include <string.h>

#include "ins_config.h"

#include "port_clock.h"
#include "port_crit.h"
#include "ring.h"
#include "simtime.h"
#include "txt.h"

static evt_t s_store[INS_EVT_QUEUE_LEN];
static ring_t s_ring;
static bool s_block;
static bool s_ready;

void evt_init(bool block_when_full)
{
    (void)ring_init(&s_ring, s_store, sizeof s_store[0], INS_EVT_QUEUE_LEN);
    s_block = block_when_full;
    s_ready = true;
}

bool evt_post(evt_t *e)
{
    if (!s_ready) {
        evt_init(false);
    }
    simtime_now(&e->frame, &e->gmt_ms);
    for (;;) {
        port_crit_t c = port_crit_enter();
        /* virtual time waits for room: a full queue is then not a drop */
        bool wait = s_block && !ring_has_room(&s_ring);
        bool ok = !wait && ring_push(&s_ring, e);
        port_crit_exit(c);
        if (!wait) {
            return ok;
        }
        port_yield();   /* virtual time: the background drains */
    }
}

bool evt_pop(evt_t *e)
{
    if (!s_ready) {
        return false;
    }
    return ring_pop(&s_ring, e);
}

uint32_t evt_dropped(void)
{
    return s_ready ? ring_dropped(&s_ring) : 0u;
}

uint32_t evt_pending(void)
{
    return s_ready ? ring_count(&s_ring) : 0u;
}

static bool post(evt_kind_t kind, uint16_t code, const char *name,
                 const char *text, bool has_value, double value)
{
    evt_t e;
    (void)memset(&e, 0, sizeof e);
    e.kind = (uint8_t)kind;
    e.code = code;
    e.has_value = has_value ? 1 : 0;
    e.value = value;
    (void)txt_copy(e.name, sizeof e.name, name);
    (void)txt_copy(e.text, sizeof e.text, text);
    return evt_post(&e);
}

bool evt_alert(alert_id_t id, const char *name, const char *text)
{
    return post(EVT_ALERT, (uint16_t)id, name, text, false, 0.0);
}

bool evt_alert_value(alert_id_t id, const char *name, double value)
{
    return post(EVT_ALERT, (uint16_t)id, name, NULL, true, value);
}

bool evt_dx(dx_kind_t kind, const char *name, const char *text)
{
    return post(EVT_DX, (uint16_t)kind, name, text, false, 0.0);
}

bool evt_dx_value(dx_kind_t kind, const char *name, double value)
{
    return post(EVT_DX, (uint16_t)kind, name, NULL, true, value);
}

bool evt_reply(const char *name, const char *text, bool has_value, double value)
{
    return post(EVT_REPLY, 0, name, text, has_value, value);
}

bool evt_simple(evt_kind_t kind, uint16_t code, const char *text)
{
    return post(kind, code, NULL, text, false, 0.0);
}
