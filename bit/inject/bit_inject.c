/* bit_inject.c - TEST ONLY: a hardware fault for one initial BIT test.
 *
 * Linked into the test variants of the program (host: ins_bitfault_<test>,
 * board: ins_bit_<test>.elf; cmake/ins_postlink.cmake, cmake/board.cmake),
 * never into ins or ins.elf. Its strong bit_test_hook() replaces the weak
 * no-op of bit/bit_hooks.c and corrupts the datum under test at the moment
 * the BIT would next read it back, as a stuck bit would; the BIT test then
 * sees the fault itself and fails for real. BIT_INJECT selects the test:
 *   1 register    bit 12 of the 32-bit working variable flips after the
 *                 walking one at position 7 is stored
 *   2 address     one bit of the 4th word of block 1 of the test area flips
 *                 after a march element wrote it
 *   3 arithmetic  the sine's input reads 31 degrees instead of 30
 * (The checksum test fails for real by corrupting the image on disk:
 * elfcrc --flip.) The hook keeps no state of its own: its globals could be
 * under the march when it is called. */
#include "bit.h"

#ifndef BIT_INJECT
#error "BIT_INJECT must be 1 (register), 2 (address) or 3 (arithmetic)"
#endif

void bit_test_hook(const bit_hook_info_t *h)
{
#if BIT_INJECT == 1
    if (h->point == BIT_HOOK_REGISTER && h->a == 32u && h->b == 7u) {
        *(volatile uint32_t *)h->addr ^= 1u << 12;
    }
#elif BIT_INJECT == 2
    if (h->point == BIT_HOOK_MARCH && h->a == BIT_REGION_TEST_AREA && h->b == 1u &&
        h->size >= 16u) {
        ((volatile uint32_t *)h->addr)[3] ^= 1u << 20;
    }
#elif BIT_INJECT == 3
    if (h->point == BIT_HOOK_ARITH) {
        ((volatile double *)h->addr)[0] = 31.0;
    }
#else
#error "BIT_INJECT must be 1, 2 or 3"
#endif
}
