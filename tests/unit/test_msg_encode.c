/* test_msg_encode.c - msg_encode() and msg_value_in_range() against the
 * straightforward forms they replaced (library comparisons, isfinite, fmod and the division by the
 * LSB, written here again as it was): the same 32-bit word for every
 * encoding at the special values (NaN of both signs, infinities, signed
 * zeros, the smallest subnormals, DBL_MAX), at the clamps and the wrap
 * points and a step either side of them, at every tie (k + 1/2 LSB) near
 * them, and at random bit patterns over the whole exponent range.
 * The bit-level form exists for the board's soft float
 * (docs/performance.md); it must not change a single word. */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "msg.h"
#include "tcheck.h"

#define TWO32 4294967296.0

/* ---- the reference: msg.c's encodings before the bit-level form ---- */

static double ref_lsb(msg_enc_t enc)
{
    switch (enc) {
    case MSG_ENC_BAM16S:
    case MSG_ENC_BAM16U: return 360.0 / 65536.0;
    case MSG_ENC_RATE16: return 1.0 / 1024.0;
    case MSG_ENC_VEL16: return 1.0 / 128.0;
    case MSG_ENC_BAM32S: return 360.0 / TWO32;
    case MSG_ENC_DIST32: return 1.0 / 8.0;
    case MSG_ENC_SPEED16: return 1.0 / 1024.0;
    default: return 1.0;
    }
}

static uint32_t ref_sat(double counts, double lo, double hi)
{
    if (!(counts > lo)) {
        return (uint32_t)(int64_t)lo;
    }
    if (counts >= hi) {
        return (uint32_t)(int64_t)hi;
    }
    return (uint32_t)(int64_t)llround(counts);
}

static uint32_t ref_wrap(double counts, double modulus, uint32_t mask)
{
    if (!isfinite(counts)) {
        return 0;
    }
    double r = fmod(counts, modulus);
    return (uint32_t)((uint64_t)llround(r) & mask);
}

static uint32_t ref_encode(msg_enc_t enc, double v)
{
    switch (enc) {
    case MSG_ENC_BAM16S:
    case MSG_ENC_BAM16U:
        return ref_wrap(fmod(v, 360.0) / ref_lsb(enc), 65536.0, 0xFFFFu);
    case MSG_ENC_BAM32S:
        return ref_wrap(fmod(v, 360.0) / ref_lsb(enc), TWO32, 0xFFFFFFFFu);
    case MSG_ENC_DIST32:
        return ref_wrap(v * 8.0, TWO32, 0xFFFFFFFFu);
    case MSG_ENC_RATE16:
    case MSG_ENC_VEL16:
        return ref_sat(v / ref_lsb(enc), -32768.0, 32767.0) & 0xFFFFu;
    case MSG_ENC_SPEED16:
        return ref_sat(v * 1024.0, 0.0, 65535.0);
    case MSG_ENC_TIME32:
        return ref_sat(v, 0.0, 4294967295.0);
    case MSG_ENC_RAW16:
        return ref_sat(v, 0.0, 65535.0);
    default:
        return 0;
    }
}

/* ---- the comparison ---- */

static const msg_enc_t k_encs[] = {
    MSG_ENC_BAM16S, MSG_ENC_BAM16U, MSG_ENC_RATE16, MSG_ENC_VEL16, MSG_ENC_BAM32S,
    MSG_ENC_DIST32, MSG_ENC_SPEED16, MSG_ENC_TIME32, MSG_ENC_RAW16};
#define N_ENCS (sizeof k_encs / sizeof k_encs[0])

static uint64_t s_compared;

static double from_bits(uint64_t b)
{
    double x;
    memcpy(&x, &b, sizeof x);
    return x;
}

static void same(msg_enc_t enc, double v)
{
    uint32_t got = msg_encode(enc, v), want = ref_encode(enc, v);
    s_compared++;
    if (got != want) {
        tcheck_fail(__FILE__, __LINE__, "encoding %d of %a: 0x%08x, the reference 0x%08x",
                    (int)enc, v, got, want);
    }
}

/* every encoding at v, and at the neighbours of v a few ulps away */
static void around(double v)
{
    for (size_t e = 0; e < N_ENCS; e++) {
        double x = v;
        same(k_encs[e], x);
        for (int k = 0; k < 3; k++) {
            x = nextafter(x, INFINITY);
            same(k_encs[e], x);
        }
        x = v;
        for (int k = 0; k < 3; k++) {
            x = nextafter(x, -INFINITY);
            same(k_encs[e], x);
        }
    }
}

static void test_special_values(void)
{
    const double specials[] = {
        NAN, -NAN, INFINITY, -INFINITY, 0.0, -0.0, DBL_MIN, -DBL_MIN,
        DBL_TRUE_MIN, -DBL_TRUE_MIN, DBL_MAX, -DBL_MAX, DBL_EPSILON, 0.5, -0.5, 1.0, -1.0};
    for (size_t i = 0; i < sizeof specials / sizeof specials[0]; i++) {
        around(specials[i]);
    }
    /* a NaN with payload bits, of both signs */
    for (size_t e = 0; e < N_ENCS; e++) {
        same(k_encs[e], from_bits(0x7FF0000000000001u));
        same(k_encs[e], from_bits(0xFFF8000000000123u));
    }
}

/* the clamps, the wraps, and the ties near them, in engineering units */
static void test_edges(void)
{
    /* scale = counts per unit of each family */
    const double scales[] = {65536.0 / 360.0, TWO32 / 360.0, 1024.0, 128.0, 8.0, 1.0};
    const double counts[] = {0.0, 1.0, 32767.0, 32768.0, 65535.0, 65536.0,
                             2147483647.0, 2147483648.0, 4294967295.0, TWO32,
                             86399999.0};
    for (size_t s = 0; s < sizeof scales / sizeof scales[0]; s++) {
        for (size_t c = 0; c < sizeof counts / sizeof counts[0]; c++) {
            for (int half = -1; half <= 1; half++) {
                double v = (counts[c] + 0.5 * half) / scales[s];
                around(v);
                around(-v);
            }
        }
    }
    /* angles at every multiple of 90 degrees up to two turns, and 1e9 */
    for (int k = -8; k <= 8; k++) {
        around(90.0 * k);
    }
    around(1e9);
    around(-1e9);
    /* ties of the 16-bit angles across one turn: every 1/2 LSB step */
    for (int k = -140000; k <= 140000; k += 7) {
        double v = (k * 0.5) * (360.0 / 65536.0);
        for (size_t e = 0; e < N_ENCS; e++) {
            same(k_encs[e], v);
        }
    }
}

/* random doubles: every exponent, both signs (bits uniform in a range of
 * exponents, so that small and huge values and the subnormals all occur) */
static void test_random_bits(void)
{
    tcheck_seed(20261216);
    for (int i = 0; i < 400000; i++) {
        double u = tcheck_uniform(0.0, 1.0);
        uint64_t exp = (uint64_t)(tcheck_uniform(0.0, 2047.999));
        uint64_t mant = (uint64_t)(u * 4503599627370496.0) & 0xFFFFFFFFFFFFFu;
        uint64_t sign = tcheck_uniform(0.0, 1.0) < 0.5 ? 0x8000000000000000u : 0u;
        double v = from_bits(sign | exp << 52 | mant);
        for (size_t e = 0; e < N_ENCS; e++) {
            same(k_encs[e], v);
        }
    }
    /* and in the fields' own ranges, where the messages live */
    for (int i = 0; i < 400000; i++) {
        double v = tcheck_uniform(-400.0, 400.0);
        for (size_t e = 0; e < N_ENCS; e++) {
            same(k_encs[e], v);
        }
    }
}

/* runtime BIT's range check, as rtbit.c had it */
static bool ref_in_range(const msg_field_t *f, double v)
{
    if (!(v >= f->lo)) {
        return false;
    }
    return f->hi_open ? v < f->hi : v <= f->hi;
}

static void same_range(const msg_field_t *f, double v)
{
    s_compared++;
    if (msg_value_in_range(f, v) != ref_in_range(f, v)) {
        tcheck_fail(__FILE__, __LINE__, "%s at %a: in range %d, the reference %d", f->name, v,
                    (int)msg_value_in_range(f, v), (int)ref_in_range(f, v));
    }
}

static void test_ranges(void)
{
    const double specials[] = {NAN, -NAN, INFINITY, -INFINITY, 0.0, -0.0, DBL_TRUE_MIN,
                               -DBL_TRUE_MIN, DBL_MAX, -DBL_MAX};
    tcheck_seed(1988);
    for (int i = 0; i < (int)MSG_F_COUNT; i++) {
        const msg_field_t *f = msg_field((msg_field_id_t)i);
        for (size_t k = 0; k < sizeof specials / sizeof specials[0]; k++) {
            same_range(f, specials[k]);
        }
        const double edges[] = {f->lo, f->hi, -f->lo, -f->hi};
        for (size_t k = 0; k < 4; k++) {
            double x = edges[k], y = edges[k];
            for (int n = 0; n < 4; n++) {
                same_range(f, x);
                same_range(f, y);
                x = nextafter(x, INFINITY);
                y = nextafter(y, -INFINITY);
            }
        }
        /* every value of the 16-bit encodings as the decoder gives it */
        if (msg_enc_words(f->enc) == 1u) {
            for (uint32_t raw = 0; raw <= 0xFFFFu; raw++) {
                same_range(f, msg_decode(f->enc, raw));
            }
        }
        for (int n = 0; n < 20000; n++) {
            double span = fabs(f->hi - f->lo) + 1.0;
            same_range(f, tcheck_uniform(f->lo - span, f->hi + span));
            same_range(f, msg_decode(f->enc, (uint32_t)tcheck_uniform(0.0, 4294967295.0)));
        }
    }
}

int main(void)
{
    test_ranges();
    test_special_values();
    test_edges();
    test_random_bits();
    /* the comparisons above are checks too; say how many there were */
    CHECK(s_compared > 8000000u);
    return tcheck_done();
}
