/* ring.c - SPSC queue (see ring.h). */
#include "ring.h"

#include <errno.h>
#include <string.h>

int ring_init(ring_t *r, void *storage, uint32_t elem_size, uint32_t cap)
{
    if (storage == NULL || elem_size == 0u || cap == 0u || (cap & (cap - 1u)) != 0u) {
        return -EINVAL;
    }
    r->buf = storage;
    r->elem_size = elem_size;
    r->cap = cap;
    atomic_init(&r->head, 0);
    atomic_init(&r->tail, 0);
    atomic_init(&r->dropped, 0);
    return 0;
}

bool ring_push(ring_t *r, const void *elem)
{
    uint32_t head = atomic_load_explicit(&r->head, memory_order_relaxed);
    uint32_t tail = atomic_load_explicit(&r->tail, memory_order_acquire);
    if (head - tail >= r->cap) {
        atomic_fetch_add_explicit(&r->dropped, 1, memory_order_relaxed);
        return false;
    }
    (void)memcpy(r->buf + (size_t)(head & (r->cap - 1u)) * r->elem_size, elem, r->elem_size);
    atomic_store_explicit(&r->head, head + 1u, memory_order_release);
    return true;
}

bool ring_pop(ring_t *r, void *elem)
{
    uint32_t tail = atomic_load_explicit(&r->tail, memory_order_relaxed);
    uint32_t head = atomic_load_explicit(&r->head, memory_order_acquire);
    if (head == tail) {
        return false;
    }
    (void)memcpy(elem, r->buf + (size_t)(tail & (r->cap - 1u)) * r->elem_size, r->elem_size);
    atomic_store_explicit(&r->tail, tail + 1u, memory_order_release);
    return true;
}

uint32_t ring_count(const ring_t *r)
{
    return atomic_load_explicit(&r->head, memory_order_acquire) -
           atomic_load_explicit(&r->tail, memory_order_acquire);
}

bool ring_has_room(const ring_t *r)
{
    uint32_t head = atomic_load_explicit(&r->head, memory_order_relaxed);
    uint32_t tail = atomic_load_explicit(&r->tail, memory_order_acquire);
    return head - tail < r->cap;
}

uint32_t ring_dropped(const ring_t *r)
{
    return atomic_load_explicit(&r->dropped, memory_order_relaxed);
}
