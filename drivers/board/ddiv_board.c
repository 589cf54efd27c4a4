/* ddiv_board.c - double division for the Cortex-M3 (soft float).
 *
 * libgcc's __aeabi_ddiv (ieee754-df.S) finds the quotient a bit or two per
 * step: about 550 instructions when the divisor is not a power of two, the
 * cost of a third of a message's encoding and of every simtime_s(). The M3
 * divides 32 by 32 bits in hardware (UDIV), so this one finds it 16 bits
 * per step (Knuth's algorithm D, as in Hacker's Delight's divmnu, with
 * 16-bit digits: 4 steps for a 53-bit quotient), about a third of the
 * instructions, and rounds it exactly as IEEE 754 asks (to nearest, ties to
 * even): the same bits as any IEEE-754 division, host or board.
 *
 * Only finite, normal operands with a normal result take this path; zero,
 * subnormal, infinite and NaN operands, and results that overflow or are
 * subnormal, go to libgcc's own (the linker's --wrap=__aeabi_ddiv makes the
 * firmware's and the libraries' calls come here, __real___aeabi_ddiv is
 * libgcc's). tests/board/ddiv.sh checks both against each other on the
 * board. No floating-point operation here: integers and bit patterns. */
#include <stdint.h>
#include <string.h>

double __wrap___aeabi_ddiv(double a, double b);
double __real___aeabi_ddiv(double a, double b);

#define MANT 0x000fffffffffffffull
#define IMPLICIT 0x0010000000000000ull

/* The long division of algorithm D: floor(ma 2^52 / mb) (53 bits) and the
 * remainder R scaled by 2^11, as V = mb 2^11 (see the comment at the call). */
static inline __attribute__((always_inline)) uint64_t div_digits(uint64_t ma, uint64_t mb,
                                                                 uint64_t *rem_out)
{
    uint64_t v64 = mb << 11;
    uint32_t vh = (uint32_t)(v64 >> 32), vl = (uint32_t)v64;
    uint32_t v3 = vh >> 16, v2 = vh & 0xffffu;
    uint64_t rem = ma >> 1;
    uint32_t digit = (uint32_t)(ma & 1u) << 15;
    uint64_t q = 0;
#pragma GCC unroll 4
    for (int j = 0; j < 4; j++) {
        uint32_t num = (uint32_t)(rem >> 32);               /* X's digits 4 and 3 */
        uint32_t next = (uint32_t)(rem >> 16) & 0xffffu;    /* X's digit 2 */
        uint32_t qhat = num / v3;
        uint32_t rhat = num - qhat * v3;
        while (qhat >= 0x10000u || qhat * v2 > (rhat << 16 | next)) {
            qhat--;
            rhat += v3;
            if (rhat >= 0x10000u) {
                break;
            }
        }
        /* X - qhat V, X = R 2^16 + digit < 2^80: low 64 bits and top 16 */
        uint64_t x_lo = rem << 16 | digit;
        uint32_t x_hi = (uint32_t)(rem >> 48);
        uint64_t pl = (uint64_t)qhat * vl, ph = (uint64_t)qhat * vh;
        uint64_t mid = ph + (pl >> 32);
        uint64_t p_lo = mid << 32 | (uint32_t)pl;
        uint32_t p_hi = (uint32_t)(mid >> 32);
        uint64_t d_lo = x_lo - p_lo;
        const uint32_t d_hi_u = x_hi - p_hi - (x_lo < p_lo ? 1u : 0u);   /* the borrow */
        int32_t d_hi = (int32_t)d_hi_u;
        if (d_hi < 0) {
            qhat--;         /* one too big: add V back (rare) */
            d_lo += v64;
        }
        rem = d_lo;
        q = q << 16 | qhat;
        digit = 0;
    }
    *rem_out = rem;
    return q;
}

double __wrap___aeabi_ddiv(double a, double b)
{
    uint64_t ua, ub;
    (void)memcpy(&ua, &a, sizeof ua);
    (void)memcpy(&ub, &b, sizeof ub);
    uint32_t ea = (uint32_t)(ua >> 52) & 0x7ffu, eb = (uint32_t)(ub >> 52) & 0x7ffu;
    if (ea - 1u >= 0x7feu || eb - 1u >= 0x7feu) {
        return __real___aeabi_ddiv(a, b);   /* zero, subnormal, infinite, NaN */
    }
    uint64_t ma = (ua & MANT) | IMPLICIT, mb = (ub & MANT) | IMPLICIT;
    int32_t e = (int32_t)ea - (int32_t)eb + 1023;
    if (ma < mb) {
        ma <<= 1;       /* ma / mb in [1, 2): the quotient has 53 bits */
        e--;
    }
    if (e <= 0 || e >= 0x7fe) {
        return __real___aeabi_ddiv(a, b);   /* subnormal or (near) overflow */
    }
    uint64_t sign = (ua ^ ub) & 0x8000000000000000ull;
    if (mb == IMPLICIT) {
        /* a power of two: the quotient is the dividend's significand */
        uint64_t r = sign | ((uint64_t)e << 52) | (ma & MANT);
        double q;
        (void)memcpy(&q, &r, sizeof q);
        return q;
    }
    /* q = floor(ma 2^52 / mb), both scaled by 2^11 so that the divisor's
     * top 16-bit digit has its top bit set (algorithm D's normalization):
     * V = mb 2^11, U = ma 2^63. The partial remainder R (< V, 64 bits)
     * starts as U's top 64 bits, ma / 2 (< V), and takes U's 4 lower
     * digits, (ma & 1) 2^15 then zeros, one per step: R 2^16 + digit,
     * minus qhat V, qhat estimated from the top two 16-bit digits. */
    uint64_t v64 = mb << 11;
    uint64_t rem;
    uint64_t q = div_digits(ma, mb, &rem);
    /* the remainder R (scaled by 2^11, as V): round to nearest, ties (which
     * division cannot produce, kept for the rule's sake) to even */
    uint64_t half = v64 - rem;
    if (rem > half || (rem == half && (q & 1u))) {
        q++;
        if (q == IMPLICIT << 1) {
            q = IMPLICIT;
            e++;
            if (e >= 0x7ff) {
                return __real___aeabi_ddiv(a, b);
            }
        }
    }
    uint64_t r = sign | ((uint64_t)e << 52) | (q & MANT);
    double d;
    (void)memcpy(&d, &r, sizeof d);
    return d;
}
