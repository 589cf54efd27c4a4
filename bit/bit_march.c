/* bit_march.c - the address read/write test of initial BIT (see bit.h).
 *
 * Each region ([__data_start, _edata), [__bss_start, _end), the test area)
 * is tested in place, non-destructively:
 *  1. address lines: the words at word offsets 0 and 2^k of the region are
 *     saved, each given a different pattern (then its complement), read
 *     back (a stuck or shorted address bit makes two of them one word),
 *     and restored;
 *  2. cells and decoding: blocks of up to 32 words are saved in the BIT's
 *     own state, put through March C- (up w0; up r0 w1; up r1 w0; down r0
 *     w1; down r1 w0; down r0) with the backgrounds 0x00000000 and
 *     0x55555555 and their complements, and restored; the restore is read
 *     back too.
 * The BIT's own state, the reference record and (inside .bss) the test
 * area are skipped. Nothing else may run meanwhile: the words under test
 * hold patterns, not their data. Every access is volatile, so the compiler
 * neither drops one nor turns a loop into a library call; the functions are
 * not instrumented by AddressSanitizer (the regions include the redzones
 * between its globals). */
#include <stdbool.h>

#include "bit.h"
#include "bit_priv.h"
#include "msg.h"

/* Linker symbols: GNU ld's default script on the host, linker/ on the board. */
extern char __data_start[], _edata[], __bss_start[], _end[];

#define NO_ASAN __attribute__((no_sanitize_address))

typedef struct {
    uintptr_t lo, hi;
} span_t;

typedef struct {
    span_t skip[3];
    uint32_t words;
    uint32_t failures;
    bool have;
    uint8_t region;
    uintptr_t addr;
    uint32_t expected, read;
} march_t;

static uintptr_t align_up(uintptr_t a)
{
    return (a + 3u) & ~(uintptr_t)3u;
}

static uintptr_t align_down(uintptr_t a)
{
    return a & ~(uintptr_t)3u;
}

const char *bit_region_name(bit_region_t r)
{
    switch (r) {
    case BIT_REGION_DATA: return ".data";
    case BIT_REGION_BSS: return ".bss";
    case BIT_REGION_TEST_AREA: return "test area";
    default: return "?";
    }
}

void bit_region_bounds(bit_region_t r, uintptr_t *begin, uintptr_t *end)
{
    uintptr_t b = 0, e = 0;
    switch (r) {
    case BIT_REGION_DATA:
        b = (uintptr_t)__data_start;
        e = (uintptr_t)_edata;
        break;
    case BIT_REGION_BSS:
        b = (uintptr_t)__bss_start;
        e = (uintptr_t)_end;
        break;
    case BIT_REGION_TEST_AREA:
        b = (uintptr_t)bit_test_area;
        e = b + sizeof bit_test_area;
        break;
    default:
        break;
    }
    b = align_up(b);
    e = align_down(e);
    *begin = b;
    *end = e < b ? b : e;
}

static bool skipped(const march_t *m, uintptr_t a)
{
    for (unsigned i = 0; i < sizeof m->skip / sizeof m->skip[0]; i++) {
        if (a + 4u > m->skip[i].lo && a < m->skip[i].hi) {
            return true;
        }
    }
    return false;
}

static void fail(march_t *m, bit_region_t r, const volatile uint32_t *p, uint32_t want,
                 uint32_t got)
{
    m->failures++;
    if (!m->have) {
        m->have = true;
        m->region = (uint8_t)r;
        m->addr = (uintptr_t)p;
        m->expected = want;
        m->read = got;
    }
}

NO_ASAN static void check(march_t *m, bit_region_t r, volatile uint32_t *p, uint32_t want)
{
    uint32_t got = *p;
    if (got != want) {
        fail(m, r, p, want, got);
    }
}

/* ---- address lines ---- */

static uint32_t addr_pattern(unsigned k, bool inverted)
{
    uint32_t v = 0xa5000000u | ((uint32_t)k << 16) | (0xffu - (uint32_t)k) | 0x00005a00u;
    return inverted ? ~v : v;
}

NO_ASAN static void address_lines(march_t *m, bit_region_t r, uintptr_t b, uintptr_t e)
{
    uint32_t nwords = (uint32_t)((e - b) / 4u);
    unsigned n = 0;
    /* offsets 0, 1, 2, 4, 8, ... words, the ones not skipped */
    for (uint32_t off = 0; off < nwords && n < BIT_ADDR_SLOTS; off = off == 0u ? 1u : off * 2u) {
        uintptr_t a = b + (uintptr_t)off * 4u;
        if (!skipped(m, a)) {
            bit_state.addr_slot[n++] = a;
        }
    }
    for (unsigned k = 0; k < n; k++) {
        /* a slot is b + 4 * off inside a region (linker symbols or the test
         * area), never 0; the analyser cannot see the regions */
        /* NOLINTNEXTLINE(clang-analyzer-core.NullDereference) */
        bit_state.addr_backup[k] = *(volatile uint32_t *)bit_state.addr_slot[k];
    }
    for (int pass = 0; pass < 2; pass++) {
        for (unsigned k = 0; k < n; k++) {
            *(volatile uint32_t *)bit_state.addr_slot[k] = addr_pattern(k, pass != 0);
        }
        for (unsigned k = 0; k < n; k++) {
            check(m, r, (volatile uint32_t *)bit_state.addr_slot[k], addr_pattern(k, pass != 0));
        }
    }
    for (unsigned k = 0; k < n; k++) {
        volatile uint32_t *p = (volatile uint32_t *)bit_state.addr_slot[k];
        *p = bit_state.addr_backup[k];
        check(m, r, p, bit_state.addr_backup[k]);
    }
}

/* ---- March C- on one block ---- */

NO_ASAN static void march_block(march_t *m, bit_region_t r, uint32_t blk, volatile uint32_t *w,
                                uint32_t n)
{
    static const uint32_t k_background[2] = {0x00000000u, 0x55555555u};
    for (uint32_t i = 0; i < n; i++) {
        bit_state.backup[i] = w[i];
    }
    for (unsigned g = 0; g < 2u; g++) {
        const uint32_t x = k_background[g], y = ~k_background[g];
        for (uint32_t i = 0; i < n; i++) {
            w[i] = x;
        }
        bit_hook_info_t h = {.point = BIT_HOOK_MARCH, .a = (uint32_t)r, .b = blk,
                             .addr = w, .size = (size_t)n * 4u};
        bit_test_hook(&h);
        for (uint32_t i = 0; i < n; i++) {
            check(m, r, &w[i], x);
            w[i] = y;
        }
        for (uint32_t i = 0; i < n; i++) {
            check(m, r, &w[i], y);
            w[i] = x;
        }
        for (uint32_t i = n; i-- > 0;) {
            check(m, r, &w[i], x);
            w[i] = y;
        }
        for (uint32_t i = n; i-- > 0;) {
            check(m, r, &w[i], y);
            w[i] = x;
        }
        for (uint32_t i = n; i-- > 0;) {
            check(m, r, &w[i], x);
        }
    }
    for (uint32_t i = 0; i < n; i++) {
        w[i] = bit_state.backup[i];
    }
    for (uint32_t i = 0; i < n; i++) {
        check(m, r, &w[i], bit_state.backup[i]);
    }
    m->words += n;
}

NO_ASAN static void march_region(march_t *m, bit_region_t r)
{
    uintptr_t b, e;
    bit_region_bounds(r, &b, &e);
    if (e <= b) {
        return;
    }
    address_lines(m, r, b, e);
    uint32_t blk = 0;
    uintptr_t p = b;
    while (p < e) {
        if (skipped(m, p)) {
            p += 4u;
            continue;
        }
        uintptr_t q = p;
        uint32_t n = 0;
        while (q < e && n < BIT_BLOCK_WORDS && !skipped(m, q)) {
            q += 4u;
            n++;
        }
        march_block(m, r, blk++, (volatile uint32_t *)p, n);
        p = q;
    }
}

uint16_t bit_address_test(bit_report_t *rep)
{
    /* results stay on the stack until the end: rep itself may be a global
     * under the march */
    march_t m = {
        .skip = {
            {(uintptr_t)&bit_state, (uintptr_t)&bit_state + sizeof bit_state},
            {(uintptr_t)&bit_crc_record, (uintptr_t)&bit_crc_record + sizeof bit_crc_record},
            {(uintptr_t)bit_test_area, (uintptr_t)bit_test_area + sizeof bit_test_area},
        },
    };
    march_region(&m, BIT_REGION_DATA);
    march_region(&m, BIT_REGION_BSS);
    /* the test area on its own (the skip list keeps it out of .bss) */
    m.skip[2].lo = m.skip[2].hi = 0;
    march_region(&m, BIT_REGION_TEST_AREA);
    if (rep != NULL) {
        rep->mem_words = m.words;
        rep->mem_failures = m.failures;
        if (m.have) {
            rep->mem_region = m.region;
            rep->mem_addr = m.addr;
            rep->mem_expected = m.expected;
            rep->mem_read = m.read;
        }
    }
    return m.failures != 0u ? MSG_BW_ADDRESS : 0u;
}
