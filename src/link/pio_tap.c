/* pio_tap.c - the word driver's capture queue (see pio_tap.h). */
#include "pio_tap.h"

#include <errno.h>
#include <stdatomic.h>
#include <stddef.h>
#include <string.h>

#include "ring.h"

static ring_t s_ring;
static atomic_bool s_on;
static uint32_t s_pushed;       /* producers only (serialised) */

int pio_tap_init(pio_tap_rec_t *storage, uint32_t cap)
{
    int rc = ring_init(&s_ring, storage, sizeof *storage, cap);
    if (rc != 0) {
        return rc;
    }
    s_pushed = 0;
    atomic_store_explicit(&s_on, true, memory_order_release);
    return 0;
}

bool pio_tap_on(void)
{
    return atomic_load_explicit(&s_on, memory_order_acquire);
}

void pio_tap_push(uint8_t dir, uint64_t t_ns, const uint8_t *bytes, unsigned n)
{
    if (!pio_tap_on() || n == 0u || n > PIO_TAP_MAX_BYTES) {
        return;
    }
    pio_tap_rec_t r;
    (void)memset(&r, 0, sizeof r);
    r.t_ns = t_ns;
    r.dir = dir;
    r.n = (uint8_t)n;
    (void)memcpy(r.bytes, bytes, n);
    if (ring_push(&s_ring, &r)) {
        s_pushed++;
    }
}

bool pio_tap_pop(pio_tap_rec_t *out)
{
    return pio_tap_on() && ring_pop(&s_ring, out);
}

uint32_t pio_tap_dropped(void)
{
    return pio_tap_on() ? ring_dropped(&s_ring) : 0u;
}

uint32_t pio_tap_pushed(void)
{
    return s_pushed;
}
