/* test_ring.c - the bounded SPSC queue (ring.h): arguments checked, FIFO
 * order across many wraps of the free-running indices, a full queue refuses
 * and counts each refusal, has_room and count agree with what is queued. */
#include <errno.h>
#include <stdint.h>
#include <string.h>

#include "ring.h"
#include "tcheck.h"

typedef struct {
    uint32_t a;
    uint8_t b[5];
} elem_t;

static void test_init_arguments(void)
{
    ring_t r;
    elem_t st[8];
    CHECK_EQ(ring_init(&r, NULL, sizeof st[0], 8), -EINVAL);
    CHECK_EQ(ring_init(&r, st, 0, 8), -EINVAL);
    CHECK_EQ(ring_init(&r, st, sizeof st[0], 0), -EINVAL);
    CHECK_EQ(ring_init(&r, st, sizeof st[0], 6), -EINVAL);   /* not a power of two */
    CHECK_EQ(ring_init(&r, st, sizeof st[0], 7), -EINVAL);
    CHECK_EQ(ring_init(&r, st, sizeof st[0], 8), 0);
    CHECK_EQ(ring_count(&r), 0u);
    CHECK_EQ(ring_dropped(&r), 0u);
    CHECK(ring_has_room(&r));
    elem_t e;
    CHECK(!ring_pop(&r, &e));
    /* a queue of one */
    CHECK_EQ(ring_init(&r, st, sizeof st[0], 1), 0);
    elem_t x = {.a = 42};
    CHECK(ring_push(&r, &x));
    CHECK(!ring_has_room(&r));
    CHECK(!ring_push(&r, &x));
    CHECK_EQ(ring_dropped(&r), 1u);
    CHECK(ring_pop(&r, &e) && e.a == 42u);
    CHECK(ring_has_room(&r));
}

static void test_full_and_drops(void)
{
    ring_t r;
    elem_t st[4];
    CHECK_EQ(ring_init(&r, st, sizeof st[0], 4), 0);
    for (uint32_t i = 0; i < 4; i++) {
        elem_t e = {.a = i, .b = {(uint8_t)i, 1, 2, 3, 4}};
        CHECK(ring_push(&r, &e));
        CHECK_EQ(ring_count(&r), i + 1u);
    }
    CHECK(!ring_has_room(&r));
    elem_t e = {.a = 99};
    CHECK(!ring_push(&r, &e));
    CHECK(!ring_push(&r, &e));
    CHECK_EQ(ring_dropped(&r), 2u);
    CHECK_EQ(ring_count(&r), 4u);
    /* the refused elements left the queued ones alone */
    for (uint32_t i = 0; i < 4; i++) {
        elem_t o;
        memset(&o, 0xAA, sizeof o);
        CHECK(ring_pop(&r, &o));
        CHECK(o.a == i && o.b[0] == (uint8_t)i && o.b[4] == 4);
    }
    CHECK(!ring_pop(&r, &e));
    CHECK_EQ(ring_count(&r), 0u);
    CHECK_EQ(ring_dropped(&r), 2u);      /* popping does not reset it */
}

/* Pushes and pops interleaved over 100 000 elements: the indices wrap the
 * storage 25 000 times; order and contents hold throughout. */
static void test_wraps(void)
{
    ring_t r;
    elem_t st[4];
    CHECK_EQ(ring_init(&r, st, sizeof st[0], 4), 0);
    uint32_t next_in = 0, next_out = 0, bad = 0;
    tcheck_seed(11);
    while (next_out < 100000u) {
        int burst = (int)tcheck_uniform(0, 5);
        for (int i = 0; i < burst && ring_has_room(&r); i++) {
            elem_t e = {.a = next_in, .b = {(uint8_t)(next_in * 7u)}};
            bad += !ring_push(&r, &e);
            next_in++;
        }
        int take = (int)tcheck_uniform(0, 5);
        for (int i = 0; i < take; i++) {
            elem_t o;
            if (!ring_pop(&r, &o)) {
                break;
            }
            bad += o.a != next_out || o.b[0] != (uint8_t)(next_out * 7u);
            next_out++;
        }
        bad += ring_count(&r) != next_in - next_out;
    }
    CHECK_EQ(bad, 0u);
    CHECK_EQ(ring_dropped(&r), 0u);
}

int main(void)
{
    test_init_arguments();
    test_full_and_drops();
    test_wraps();
    return tcheck_done();
}
