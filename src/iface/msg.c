/* msg.c - message encodings, field table, build and decode (see msg.h). */
#include "msg.h"

#include <errno.h>
#include <math.h>
#include <string.h>

#define TWO32 4294967296.0

static const msg_field_t k_fields[MSG_F_COUNT] = {
    /* name, type, word, encoding, checked, valid lo, hi, hi open */
    [MSG_F_ATT_TIME_TAG] = {"TIME_TAG", MSG_TYPE_ATTITUDE, 3, MSG_ENC_TIME32, true, 0, 86399999, false},
    [MSG_F_ROLL] = {"ROLL", MSG_TYPE_ATTITUDE, 5, MSG_ENC_BAM16S, true, -31, 31, false},
    [MSG_F_PITCH] = {"PITCH", MSG_TYPE_ATTITUDE, 6, MSG_ENC_BAM16S, true, -6, 6, false},
    [MSG_F_HEADING] = {"HEADING", MSG_TYPE_ATTITUDE, 7, MSG_ENC_BAM16U, true, 0, 360, true},
    [MSG_F_ROLL_RATE] = {"ROLL_RATE", MSG_TYPE_ATTITUDE, 8, MSG_ENC_RATE16, true, -12, 12, false},
    [MSG_F_PITCH_RATE] = {"PITCH_RATE", MSG_TYPE_ATTITUDE, 9, MSG_ENC_RATE16, true, -2, 2, false},
    [MSG_F_HEADING_RATE] = {"HEADING_RATE", MSG_TYPE_ATTITUDE, 10, MSG_ENC_RATE16, true, -5, 5, false},
    [MSG_F_VEL_NORTH] = {"VEL_NORTH", MSG_TYPE_ATTITUDE, 11, MSG_ENC_VEL16, true, -128, 128, false},
    [MSG_F_VEL_EAST] = {"VEL_EAST", MSG_TYPE_ATTITUDE, 12, MSG_ENC_VEL16, true, -128, 128, false},
    [MSG_F_VEL_VERTICAL] = {"VEL_VERTICAL", MSG_TYPE_ATTITUDE, 13, MSG_ENC_VEL16, true, -64, 64, false},
    [MSG_F_NAV_TIME_TAG] = {"TIME_TAG", MSG_TYPE_NAV, 3, MSG_ENC_TIME32, true, 0, 86399999, false},
    [MSG_F_LATITUDE] = {"LATITUDE", MSG_TYPE_NAV, 5, MSG_ENC_BAM32S, true, -90, 90, false},
    [MSG_F_LONGITUDE] = {"LONGITUDE", MSG_TYPE_NAV, 7, MSG_ENC_BAM32S, true, -180, 180, true},
    [MSG_F_VEL_INT_NORTH] = {"VEL_INT_NORTH", MSG_TYPE_NAV, 9, MSG_ENC_DIST32, false, 0, 0, false},
    [MSG_F_VEL_INT_EAST] = {"VEL_INT_EAST", MSG_TYPE_NAV, 11, MSG_ENC_DIST32, false, 0, 0, false},
    [MSG_F_SPEED] = {"SPEED", MSG_TYPE_NAV, 13, MSG_ENC_SPEED16, true, 0, 40, false},
    /* STATUS: runtime BIT checks its reserved bits (MSG_ST_RESERVED_MASK) */
    [MSG_F_NAV_STATUS] = {"STATUS", MSG_TYPE_NAV, 14, MSG_ENC_RAW16, false, 0, 0, false},
    [MSG_F_GMT] = {"GMT", MSG_TYPE_TIME_STATUS, 3, MSG_ENC_TIME32, false, 0, 0, false},
    [MSG_F_TGR] = {"TGR", MSG_TYPE_TIME_STATUS, 5, MSG_ENC_TIME32, false, 0, 0, false},
    [MSG_F_TS_STATUS] = {"STATUS", MSG_TYPE_TIME_STATUS, 7, MSG_ENC_RAW16, false, 0, 0, false},
    [MSG_F_BIT_WORD] = {"BIT_WORD", MSG_TYPE_TIME_STATUS, 8, MSG_ENC_RAW16, false, 0, 0, false},
    [MSG_F_DATA_ID] = {"DATA_ID", MSG_TYPE_TIME_STATUS, 9, MSG_ENC_RAW16, false, 0, 0, false},
};

static const uint16_t k_test[MSG_N_TEST] = {
    0x040B, 0xAAAA, 0x0000, 0xFFFF, 0x00FF, 0xFF00,
    0x0F0F, 0xF0F0, 0x3333, 0xCCCC, 0x5555};

/* Scale of one LSB, engineering units per count. */
static double lsb(msg_enc_t enc)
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

/* The encodings test and compare doubles on their bits: on the board (soft
 * float) a library comparison costs 20-40 instructions and isfinite() two
 * of them, and they were half of an attitude message's build
 * (docs/performance.md). The results are those of the comparisons they
 * replace, NaN and signed zeros included (tests/unit/test_msg_encode.c
 * checks them against the straightforward form). */
#define D_SIGN 0x8000000000000000u
#define D_EXP 0x7FF0000000000000u

static uint64_t dbits(double x)
{
    uint64_t b;
    (void)memcpy(&b, &x, sizeof b);
    return b;
}

static bool is_nan(uint64_t b)
{
    return (b & ~D_SIGN) > D_EXP;   /* above infinity, the sign aside */
}

/* NaN or infinity */
static bool not_finite(uint64_t b)
{
    return (b & D_EXP) == D_EXP;
}

/* A key in which the order of non-NaN doubles is the order of the
 * integers (-0 just below +0, which no comparison below can tell). */
static uint64_t order_key(uint64_t b)
{
    return (b & D_SIGN) != 0u ? ~b : (b | D_SIGN);
}

/* |x| < m, for m > 0 finite; false for NaN */
static bool abs_below(uint64_t b, double m)
{
    return (b & ~D_SIGN) < dbits(m);
}

/* fmod(x, m) for m > 0 finite: x itself when |x| < m (what fmod returns
 * there, -0 included), without the call */
static double fmod_pos(double x, double m)
{
    return abs_below(dbits(x), m) ? x : fmod(x, m);
}

/* Round to nearest, ties away from zero, then clamp to [lo, hi] counts
 * (lo < hi, hi > 0). NaN goes to lo. Written without llround on
 * out-of-range input. */
static uint32_t sat(double counts, double lo, double hi)
{
    uint64_t b = dbits(counts);
    /* !(counts > lo): NaN or <= lo */
    if (is_nan(b) || order_key(b) <= order_key(dbits(lo))) {
        return (uint32_t)(int64_t)lo;
    }
    if (order_key(b) >= order_key(dbits(hi))) {
        return (uint32_t)(int64_t)hi;
    }
    return (uint32_t)(int64_t)llround(counts);
}

/* Angles and distances wrap: reduce exactly with fmod first, so that llround
 * never sees a huge value, then round the signed count and keep the low bits. */
static uint32_t wrap(double counts, double modulus, uint32_t mask)
{
    if (not_finite(dbits(counts))) {
        return 0;
    }
    double r = fmod_pos(counts, modulus);
    return (uint32_t)((uint64_t)llround(r) & mask);
}

uint32_t msg_encode(msg_enc_t enc, double v)
{
    switch (enc) {
    case MSG_ENC_BAM16S:
    case MSG_ENC_BAM16U:
        return wrap(fmod_pos(v, 360.0) / (360.0 / 65536.0), 65536.0, 0xFFFFu);
    case MSG_ENC_BAM32S:
        return wrap(fmod_pos(v, 360.0) / (360.0 / TWO32), TWO32, 0xFFFFFFFFu);
    case MSG_ENC_DIST32:
        return wrap(v * 8.0, TWO32, 0xFFFFFFFFu);
    /* the LSBs 2^-10 and 2^-7: multiplying by 2^10 or 2^7 is dividing by
     * the LSB, to the bit, and cheaper */
    case MSG_ENC_RATE16:
        return sat(v * 1024.0, -32768.0, 32767.0) & 0xFFFFu;
    case MSG_ENC_VEL16:
        return sat(v * 128.0, -32768.0, 32767.0) & 0xFFFFu;
    case MSG_ENC_SPEED16:
        return sat(v * 1024.0, 0.0, 65535.0);
    case MSG_ENC_TIME32:
        return sat(v, 0.0, 4294967295.0);
    case MSG_ENC_RAW16:
        return sat(v, 0.0, 65535.0);
    default:
        return 0;
    }
}

double msg_decode(msg_enc_t enc, uint32_t raw)
{
    switch (enc) {
    case MSG_ENC_BAM16S:
    case MSG_ENC_RATE16:
    case MSG_ENC_VEL16:
        return (double)(int16_t)(uint16_t)raw * lsb(enc);
    case MSG_ENC_BAM16U:
    case MSG_ENC_SPEED16:
        return (double)(uint16_t)raw * lsb(enc);
    case MSG_ENC_BAM32S:
    case MSG_ENC_DIST32:
        return (double)(int32_t)raw * lsb(enc);
    case MSG_ENC_TIME32:
        return (double)raw;
    case MSG_ENC_RAW16:
        return (double)(uint16_t)raw;
    default:
        return 0.0;
    }
}

unsigned msg_enc_words(msg_enc_t enc)
{
    switch (enc) {
    case MSG_ENC_BAM32S:
    case MSG_ENC_DIST32:
    case MSG_ENC_TIME32: return 2;
    default: return 1;
    }
}

void msg_enc_range(msg_enc_t enc, double *lo, double *hi, bool *hi_open)
{
    *hi_open = true;
    switch (enc) {
    case MSG_ENC_BAM16S:
    case MSG_ENC_BAM32S: *lo = -180.0; *hi = 180.0; break;
    case MSG_ENC_BAM16U: *lo = 0.0; *hi = 360.0; break;
    case MSG_ENC_RATE16: *lo = -32.0; *hi = 32.0; break;
    case MSG_ENC_VEL16: *lo = -256.0; *hi = 256.0; break;
    case MSG_ENC_DIST32: *lo = -268435456.0; *hi = 268435456.0; break;
    case MSG_ENC_SPEED16: *lo = 0.0; *hi = 64.0; break;
    case MSG_ENC_TIME32: *lo = 0.0; *hi = 86399999.0; *hi_open = false; break;
    case MSG_ENC_RAW16: *lo = 0.0; *hi = 65535.0; *hi_open = false; break;
    default: *lo = 0.0; *hi = 0.0; break;
    }
}

bool msg_enc_representable(msg_enc_t enc, double v)
{
    double lo, hi;
    bool open;
    msg_enc_range(enc, &lo, &hi, &open);
    if (!(v >= lo) || (open ? !(v < hi) : !(v <= hi))) {
        return false;
    }
    /* counts: TIME32 and RAW16 hold whole numbers only */
    if ((enc == MSG_ENC_TIME32 || enc == MSG_ENC_RAW16) && v != floor(v)) {
        return false;
    }
    return true;
}

bool msg_value_in_range(const msg_field_t *f, double v)
{
    uint64_t b = dbits(v);
    if (is_nan(b)) {
        return false;                   /* no comparison holds */
    }
    if ((b & ~D_SIGN) == 0u) {
        b = 0u;                         /* -0 compares as +0 */
    }
    const uint64_t k = order_key(b);
    if (k < order_key(dbits(f->lo))) {
        return false;
    }
    return f->hi_open ? k < order_key(dbits(f->hi)) : k <= order_key(dbits(f->hi));
}

const msg_field_t *msg_field(msg_field_id_t id)
{
    if ((unsigned)id >= (unsigned)MSG_F_COUNT) {
        return NULL;
    }
    return &k_fields[id];
}

int msg_field_lookup(const char *name, msg_field_id_t *out, int max)
{
    int n = 0;
    for (int i = 0; i < (int)MSG_F_COUNT; i++) {
        if (strcmp(k_fields[i].name, name) == 0) {
            if (n < max) {
                out[n] = (msg_field_id_t)i;
            }
            n++;
        }
    }
    return n;
}

unsigned msg_type_words(uint8_t type)
{
    switch (type) {
    case MSG_TYPE_ATTITUDE: return MSG_N_ATTITUDE;
    case MSG_TYPE_NAV: return MSG_N_NAV;
    case MSG_TYPE_TIME_STATUS: return MSG_N_TIME_STATUS;
    case MSG_TYPE_TEST: return MSG_N_TEST;
    case MSG_TYPE_SELECT: return MSG_N_SELECT;
    default: return 0;
    }
}

static void frame_words(msg_buf_t *out, uint8_t type)
{
    unsigned n = msg_type_words(type);
    (void)memset(out, 0, sizeof *out);
    out->n = (uint8_t)n;
    out->w[0] = (uint16_t)((unsigned)type << 8 | n);
    out->w[1] = MSG_TEST_WORD_FIRST;
    out->w[n - 1u] = MSG_TEST_WORD_LAST;
}

int msg_build(msg_buf_t *out, uint8_t type, const double values[MSG_F_COUNT],
              const msg_faults_t *faults)
{
    if (type != MSG_TYPE_ATTITUDE && type != MSG_TYPE_NAV &&
        type != MSG_TYPE_TIME_STATUS) {
        return -EINVAL;
    }
    frame_words(out, type);
    for (int i = 0; i < (int)MSG_F_COUNT; i++) {
        const msg_field_t *f = &k_fields[i];
        if (f->type != type) {
            continue;
        }
        double v = values[i];
        if (faults != NULL && ((faults->active & (1u << (unsigned)i)) != 0u)) {
            v = faults->value[i];
        }
        uint32_t raw = msg_encode(f->enc, v);
        if (msg_enc_words(f->enc) == 2u) {
            out->w[f->word - 1u] = (uint16_t)(raw >> 16);
            out->w[f->word] = (uint16_t)raw;
        } else {
            out->w[f->word - 1u] = (uint16_t)raw;
        }
    }
    return 0;
}

void msg_apply_faults(double values[MSG_F_COUNT], uint8_t type, const msg_faults_t *faults)
{
    for (int i = 0; i < (int)MSG_F_COUNT; i++) {
        if (k_fields[i].type == type && (faults->active & (1u << (unsigned)i)) != 0u) {
            values[i] = faults->value[i];
        }
    }
}

void msg_build_test(msg_buf_t *out)
{
    (void)memset(out, 0, sizeof *out);
    (void)memcpy(out->w, k_test, sizeof k_test);
    out->n = MSG_N_TEST;
}

uint16_t msg_test_word(unsigned i)
{
    return i < MSG_N_TEST ? k_test[i] : 0u;
}

void msg_build_select(msg_buf_t *out, uint16_t data_id)
{
    frame_words(out, MSG_TYPE_SELECT);
    out->w[2] = data_id;
}

int msg_get_field(const msg_buf_t *m, msg_field_id_t id, double *out)
{
    const msg_field_t *f = msg_field(id);
    if (f == NULL || m->n != msg_type_words(f->type) || (m->w[0] >> 8) != f->type) {
        return -EINVAL;
    }
    uint32_t raw = m->w[f->word - 1u];
    if (msg_enc_words(f->enc) == 2u) {
        raw = raw << 16 | m->w[f->word];
    }
    *out = msg_decode(f->enc, raw);
    return 0;
}

int msg_check_frame(const msg_buf_t *m, uint8_t type)
{
    unsigned n = msg_type_words(type);
    if (n == 0u || m->n != n || m->w[0] != (uint16_t)((unsigned)type << 8 | n) ||
        m->w[1] != MSG_TEST_WORD_FIRST || m->w[n - 1u] != MSG_TEST_WORD_LAST) {
        return -EINVAL;
    }
    return 0;
}
