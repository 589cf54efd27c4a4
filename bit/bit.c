/* bit.c - initial BIT: the register, arithmetic and checksum tests and the
 * sequence (see bit.h); the address test is in bit_march.c. */
#include "bit.h"

#include <math.h>
#include <string.h>

#include "bit_priv.h"
#include "msg.h"

const char bit_banner[] =
    "initial BIT: register walk 8/16/32/64, March C- over .data/.bss/test area, "
    "sin/cos/sqrt, CRC-32 of code and read-only data";

bit_state_t bit_state;
uint32_t bit_test_area[BIT_TEST_AREA_BYTES / 4u];

/* Written by tools/elfcrc into the ELF file after linking. Initialized, so
 * that it has bytes in the file (.data); writable, so that it is outside
 * the checksummed segments and stamping it does not change the CRC. */
bit_crc_record_t bit_crc_record = {.magic = BIT_CRC_MAGIC_UNSTAMPED};

/* Linker symbols: GNU ld's default script on the host, linker/ on the board. */
extern const char __executable_start[];
extern const char __data_start[];

static void hook(bit_hook_point_t point, uint32_t a, uint32_t b, volatile void *addr,
                 size_t size)
{
    bit_hook_info_t h = {.point = point, .a = a, .b = b, .addr = addr, .size = size};
    bit_test_hook(&h);
}

/* ---- register test ---- */

static void reg_fail(bit_report_t *rep, unsigned width, unsigned index, uint64_t expected,
                     uint64_t got)
{
    if (rep != NULL && rep->reg_width == 0u) {
        rep->reg_width = (uint8_t)width;
        rep->reg_index = (uint8_t)index;
        rep->reg_expected = expected;
        rep->reg_read = got;
    }
}

/* One width: for each bit position, a walking one and a walking zero are
 * stored in the working variable and loaded back, and what was loaded is
 * shifted left and right (through the variable again) and compared with
 * the expected pattern. Four loaded values are live at once, so they sit
 * in different registers. C cannot name registers: the registers tested are
 * the ones the compiler allocates to these values. */
#define BIT_DEFINE_WALK(NAME, T, W, VAR)                                               \
    static uint16_t NAME(bit_report_t *rep)                                           \
    {                                                                                 \
        uint16_t fail = 0;                                                            \
        for (unsigned i = 0; i < (W); i++) {                                          \
            const T one = (T)((T)1u << i);                                            \
            const T zero = (T)~one;                                                   \
            const unsigned up = i + 1u;  /* the neighbours' bits (dn unused at 0) */  \
            const unsigned dn = i - 1u;                                               \
            const T one_l = (T)(up < (W) ? (T)((T)1u << up) : (T)0u);                 \
            const T one_r = (T)(i > 0u ? (T)((T)1u << dn) : (T)0u);                   \
            const T zero_l = (T)~one_l;                                               \
            (VAR) = one;                                                              \
            hook(BIT_HOOK_REGISTER, (W), i, &(VAR), sizeof (VAR));                  \
            T r1 = (VAR);                                                             \
            (VAR) = zero;                                                             \
            hook(BIT_HOOK_REGISTER, (W), i, &(VAR), sizeof (VAR));                  \
            T r0 = (VAR);                                                             \
            (VAR) = (T)(r1 << 1);                                                     \
            T s1 = (VAR);                                                             \
            (VAR) = (T)(r1 >> 1);                                                     \
            T s2 = (VAR);                                                             \
            (VAR) = (T)~(T)((T)~r0 << 1);                                             \
            T z1 = (VAR);                                                             \
            if (r1 != one) {                                                          \
                reg_fail(rep, (W), i, one, r1);                                       \
                fail = MSG_BW_REGISTER;                                               \
            }                                                                         \
            if (r0 != zero) {                                                         \
                reg_fail(rep, (W), i, zero, r0);                                      \
                fail = MSG_BW_REGISTER;                                               \
            }                                                                         \
            if (s1 != one_l || s2 != one_r) {                                         \
                reg_fail(rep, (W), i, s1 != one_l ? one_l : one_r,                    \
                         s1 != one_l ? s1 : s2);                                      \
                fail = MSG_BW_REGISTER;                                               \
            }                                                                         \
            if (z1 != zero_l) {                                                       \
                reg_fail(rep, (W), i, zero_l, z1);                                    \
                fail = MSG_BW_REGISTER;                                               \
            }                                                                         \
        }                                                                             \
        return fail;                                                                  \
    }

BIT_DEFINE_WALK(walk8, uint8_t, 8u, bit_state.v8)
BIT_DEFINE_WALK(walk16, uint16_t, 16u, bit_state.v16)
BIT_DEFINE_WALK(walk32, uint32_t, 32u, bit_state.v32)
BIT_DEFINE_WALK(walk64, uint64_t, 64u, bit_state.v64)

/* Eight 32-bit values live at once (most of the general registers of a
 * Cortex-M3), each a walking one rotated differently, loaded together and
 * written back crosswise. */
static uint16_t live_test(bit_report_t *rep)
{
    uint16_t fail = 0;
    for (unsigned i = 0; i < 32u; i++) {
        for (unsigned k = 0; k < 8u; k++) {
            unsigned s = (i + 4u * k) & 31u;
            bit_state.live[k] = (k & 1u) ? ~(1u << s) : (1u << s);
        }
        uint32_t a = bit_state.live[0], b = bit_state.live[1], c = bit_state.live[2],
                 d = bit_state.live[3], e = bit_state.live[4], f = bit_state.live[5],
                 g = bit_state.live[6], h = bit_state.live[7];
        bit_state.live[0] = h;
        bit_state.live[1] = g;
        bit_state.live[2] = f;
        bit_state.live[3] = e;
        bit_state.live[4] = d;
        bit_state.live[5] = c;
        bit_state.live[6] = b;
        bit_state.live[7] = a;
        for (unsigned k = 0; k < 8u; k++) {
            unsigned s = (i + 4u * (7u - k)) & 31u;
            uint32_t want = ((7u - k) & 1u) ? ~(1u << s) : (1u << s);
            uint32_t got = bit_state.live[k];
            if (got != want) {
                reg_fail(rep, 32u, i, want, got);
                fail = MSG_BW_REGISTER;
            }
        }
    }
    return fail;
}

uint16_t bit_register_test(bit_report_t *rep)
{
    uint16_t fail = 0;
    fail |= walk8(rep);
    fail |= walk16(rep);
    fail |= walk32(rep);
    fail |= walk64(rep);
    fail |= live_test(rep);
    return fail;
}

/* ---- arithmetic test ---- */

uint16_t bit_arith_test(bit_report_t *rep)
{
    static const double k_expected = 0.5;   /* computed independently */
    static const double k_tol = 1e-12;
    static const double k_deg = 3.14159265358979323846 / 180.0;
    bit_state.arith_in[0] = 30.0;
    bit_state.arith_in[1] = 60.0;
    bit_state.arith_in[2] = 0.25;
    hook(BIT_HOOK_ARITH, 0, 0, bit_state.arith_in, sizeof bit_state.arith_in);
    /* volatile loads: the compiler cannot fold the functions into constants */
    double r[3];
    r[0] = sin(bit_state.arith_in[0] * k_deg);
    r[1] = cos(bit_state.arith_in[1] * k_deg);
    r[2] = sqrt(bit_state.arith_in[2]);
    uint16_t fail = 0;
    for (unsigned i = 0; i < 3u; i++) {
        if (!(fabs(r[i] - k_expected) <= k_tol)) {     /* NaN fails too */
            if (rep != NULL && fail == 0u) {
                rep->arith_which = (uint8_t)i;
                rep->arith_value = r[i];
            }
            fail = MSG_BW_ARITHMETIC;
        }
    }
    return fail;
}

/* ---- checksum test ---- */

uint16_t bit_checksum_test(bit_report_t *rep)
{
    bit_crc_record_t r;
    const volatile uint8_t *src = (const volatile uint8_t *)&bit_crc_record;
    uint8_t *dst = (uint8_t *)&r;
    for (size_t i = 0; i < sizeof r; i++) {
        dst[i] = src[i];
    }
    int status = BIT_CRC_OK;
    uint32_t crc = 0, bytes = 0;
    uintptr_t base = (uintptr_t)__executable_start;
    /* the covered ranges lie between the image start and the writable data */
    uintptr_t limit = (uintptr_t)__data_start;
    if (r.magic == BIT_CRC_MAGIC_UNSTAMPED) {
        status = BIT_CRC_UNSTAMPED;
    } else if (r.magic != BIT_CRC_MAGIC_STAMPED || r.check != bit_crc_record_check(&r) ||
               r.nranges == 0u || r.nranges > BIT_CRC_MAX_RANGES) {
        status = BIT_CRC_BAD_RECORD;
    } else {
        for (uint32_t i = 0; i < r.nranges; i++) {
            uintptr_t lo = base + r.range[i].off;
            uintptr_t hi = lo + r.range[i].len;
            if (lo < base || hi < lo || hi > limit) {
                status = BIT_CRC_BAD_RECORD;
                break;
            }
            crc = bit_crc32(crc, (const void *)lo, r.range[i].len);
            bytes += r.range[i].len;
        }
        if (status == BIT_CRC_OK && crc != r.crc) {
            status = BIT_CRC_MISMATCH;
        }
    }
    if (rep != NULL) {
        rep->crc_status = status;
        rep->crc_stored = r.crc;
        rep->crc_computed = crc;
        rep->crc_bytes = bytes;
    }
    return status == BIT_CRC_OK ? 0u : MSG_BW_CHECKSUM;
}

/* ---- the sequence ---- */

uint16_t bit_run(bit_report_t *rep)
{
    if (rep != NULL) {
        (void)memset(rep, 0, sizeof *rep);
    }
    uint16_t w = MSG_BW_IBIT_RUN;
    w |= bit_register_test(rep);
    w |= bit_address_test(rep);
    w |= bit_arith_test(rep);
    w |= bit_checksum_test(rep);
    if (rep != NULL) {
        rep->bit_word = w;
    }
    return w;
}
