/* ring.h - bounded single-producer single-consumer queue of fixed-size
 * elements, lock free (C11 atomics), no allocation: the storage is the
 * caller's. The producer side may be an interrupt/signal handler or the frame
 * context; the consumer the background. Several producers on one CPU context
 * must serialise with port_crit. */
#ifndef RING_H
#define RING_H

#include <stdatomic.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

typedef struct {
    uint8_t *buf;
    uint32_t elem_size;
    uint32_t cap;              /* elements, a power of two */
    _Atomic uint32_t head;     /* next write (producer) */
    _Atomic uint32_t tail;     /* next read (consumer) */
    _Atomic uint32_t dropped;  /* pushes refused because full */
} ring_t;

/* cap must be a power of two; storage holds cap * elem_size bytes.
 * Returns 0 or -EINVAL. */
int ring_init(ring_t *r, void *storage, uint32_t elem_size, uint32_t cap);
/* Returns true if queued; false (and counts a drop) when full. */
bool ring_push(ring_t *r, const void *elem);
/* Returns true and copies the oldest element out, false when empty. */
bool ring_pop(ring_t *r, void *elem);
uint32_t ring_count(const ring_t *r);
/* Producer: room for one more (a producer that waits for room checks
 * this instead of retrying ring_push, which counts every refusal). */
bool ring_has_room(const ring_t *r);
uint32_t ring_dropped(const ring_t *r);

#endif
