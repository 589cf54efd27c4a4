/* test_msg.c - the messages of interface.md 3 beyond the vectors: the field
 * table (words, encodings, valid ranges, typed in again from 3.2-3.4), the
 * encodings at random values against an integer reference (round to
 * nearest, ties away from zero; angles and DIST32 wrap; RATE16, VEL16 and
 * SPEED16 saturate), representable ranges for FAULT, building and decoding
 * every message, fault holds, and the frame check. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "msg.h"
#include "tcheck.h"

typedef struct {
    const char *name;
    uint8_t type, word;
    msg_enc_t enc;
    int checked;
    double lo, hi;
} field_t;

static const field_t k_table[] = {
    {"TIME_TAG", 1, 3, MSG_ENC_TIME32, 1, 0, 86399999},
    {"ROLL", 1, 5, MSG_ENC_BAM16S, 1, -31, 31},
    {"PITCH", 1, 6, MSG_ENC_BAM16S, 1, -6, 6},
    {"HEADING", 1, 7, MSG_ENC_BAM16U, 1, 0, 360},
    {"ROLL_RATE", 1, 8, MSG_ENC_RATE16, 1, -12, 12},
    {"PITCH_RATE", 1, 9, MSG_ENC_RATE16, 1, -2, 2},
    {"HEADING_RATE", 1, 10, MSG_ENC_RATE16, 1, -5, 5},
    {"VEL_NORTH", 1, 11, MSG_ENC_VEL16, 1, -128, 128},
    {"VEL_EAST", 1, 12, MSG_ENC_VEL16, 1, -128, 128},
    {"VEL_VERTICAL", 1, 13, MSG_ENC_VEL16, 1, -64, 64},
    {"TIME_TAG", 2, 3, MSG_ENC_TIME32, 1, 0, 86399999},
    {"LATITUDE", 2, 5, MSG_ENC_BAM32S, 1, -90, 90},
    {"LONGITUDE", 2, 7, MSG_ENC_BAM32S, 1, -180, 180},
    {"VEL_INT_NORTH", 2, 9, MSG_ENC_DIST32, 0, 0, 0},
    {"VEL_INT_EAST", 2, 11, MSG_ENC_DIST32, 0, 0, 0},
    {"SPEED", 2, 13, MSG_ENC_SPEED16, 1, 0, 40},
    {"STATUS", 2, 14, MSG_ENC_RAW16, 0, 0, 0},
    {"GMT", 3, 3, MSG_ENC_TIME32, 0, 0, 0},
    {"TGR", 3, 5, MSG_ENC_TIME32, 0, 0, 0},
    {"STATUS", 3, 7, MSG_ENC_RAW16, 0, 0, 0},
    {"BIT_WORD", 3, 8, MSG_ENC_RAW16, 0, 0, 0},
    {"DATA_ID", 3, 9, MSG_ENC_RAW16, 0, 0, 0},
};

static void test_field_table(void)
{
    CHECK_EQ(sizeof k_table / sizeof k_table[0], MSG_F_COUNT);
    for (int i = 0; i < MSG_F_COUNT; i++) {
        const msg_field_t *f = msg_field((msg_field_id_t)i);
        const field_t *t = &k_table[i];
        CHECK(f != NULL);
        if (f == NULL) {
            continue;
        }
        CHECK_STR(f->name, t->name);
        CHECK_EQ(f->type, t->type);
        CHECK_EQ(f->word, t->word);
        CHECK_EQ(f->enc, t->enc);
        CHECK_EQ(f->bit_checked, t->checked);
        if (t->checked) {
            CHECK(f->lo == t->lo && f->hi == t->hi);
        }
        /* the field fits before the final test word */
        CHECK(f->word + msg_enc_words(f->enc) - 1 < msg_type_words(f->type));
    }
    CHECK(msg_field(MSG_F_HEADING)->hi_open);
    CHECK(msg_field(MSG_F_LONGITUDE)->hi_open);
    CHECK(!msg_field(MSG_F_LATITUDE)->hi_open);
    CHECK(msg_field((msg_field_id_t)MSG_F_COUNT) == NULL);
    CHECK(msg_field((msg_field_id_t)-1) == NULL);

    msg_field_id_t ids[4];
    CHECK_EQ(msg_field_lookup("TIME_TAG", ids, 4), 2);
    CHECK_EQ(ids[0], MSG_F_ATT_TIME_TAG);
    CHECK_EQ(ids[1], MSG_F_NAV_TIME_TAG);
    CHECK_EQ(msg_field_lookup("STATUS", ids, 4), 2);
    CHECK_EQ(msg_field_lookup("ROLL", ids, 4), 1);
    CHECK_EQ(ids[0], MSG_F_ROLL);
    CHECK_EQ(msg_field_lookup("ROLL", ids, 0), 1);   /* counts, writes nothing */
    CHECK_EQ(msg_field_lookup("roll", ids, 4), 0);
    CHECK_EQ(msg_field_lookup("BOGUS", ids, 4), 0);

    CHECK_EQ(msg_type_words(MSG_TYPE_ATTITUDE), 14);
    CHECK_EQ(msg_type_words(MSG_TYPE_NAV), 15);
    CHECK_EQ(msg_type_words(MSG_TYPE_TIME_STATUS), 10);
    CHECK_EQ(msg_type_words(MSG_TYPE_TEST), 11);
    CHECK_EQ(msg_type_words(MSG_TYPE_SELECT), 4);
    CHECK_EQ(msg_type_words(MSG_TYPE_NAVSAT), 0);
    CHECK_EQ(msg_type_words(0), 0);
    CHECK_EQ(msg_type_words(0xFF), 0);

    /* STATUS and BIT_WORD bits of 3.6 */
    CHECK_EQ(MSG_ST_COMMS_ENABLED, 1u << 0);
    CHECK_EQ(MSG_ST_IBIT_PASSED, 1u << 1);
    CHECK_EQ(MSG_ST_RTBIT_FAIL, 1u << 2);
    CHECK_EQ(MSG_ST_TURN, 1u << 3);
    CHECK_EQ(MSG_ST_SPEED_CHANGE, 1u << 4);
    CHECK_EQ(MSG_ST_FAULT_ACTIVE, 1u << 5);
    CHECK_EQ(MSG_ST_DX_ON, 1u << 6);
    CHECK_EQ(MSG_ST_SEA_MASK, 0x0F00u);
    CHECK_EQ(MSG_ST_SEA_SHIFT, 8);
    CHECK_EQ(MSG_ST_RESERVED_MASK, 0xFFFFu & ~0x0F7Fu);
    CHECK_EQ(MSG_BW_REGISTER, 1u << 0);
    CHECK_EQ(MSG_BW_ADDRESS, 1u << 1);
    CHECK_EQ(MSG_BW_ARITHMETIC, 1u << 2);
    CHECK_EQ(MSG_BW_CHECKSUM, 1u << 3);
    CHECK_EQ(MSG_BW_RTBIT, 1u << 4);
    CHECK_EQ(MSG_BW_IBIT_RUN, 1u << 15);
}

/* ---- encodings against an integer reference ---- */

/* round to nearest, ties away from zero, of x (not near a tie) */
static long long rnd(long double x)
{
    return x >= 0 ? (long long)floorl(x + 0.5L) : -(long long)floorl(-x + 0.5L);
}

static int near_tie(long double x)
{
    long double f = fabsl(x) - floorl(fabsl(x));
    return fabsl(f - 0.5L) < 1e-6L;
}

static uint32_t ref_encode(msg_enc_t enc, double v, int *skip)
{
    long double x;
    *skip = 0;
    switch (enc) {
    case MSG_ENC_BAM16S:
    case MSG_ENC_BAM16U:
        x = (long double)v * 65536.0L / 360.0L;
        *skip = near_tie(x);
        return (uint32_t)((unsigned long long)rnd(x) & 0xFFFFu);
    case MSG_ENC_BAM32S:
        x = (long double)v * 4294967296.0L / 360.0L;
        *skip = near_tie(x);
        return (uint32_t)((unsigned long long)rnd(x) & 0xFFFFFFFFu);
    case MSG_ENC_DIST32:
        x = (long double)v * 8.0L;
        *skip = near_tie(x);
        return (uint32_t)((unsigned long long)rnd(x) & 0xFFFFFFFFu);
    case MSG_ENC_RATE16:
    case MSG_ENC_VEL16: {
        x = (long double)v * (enc == MSG_ENC_RATE16 ? 1024.0L : 128.0L);
        *skip = near_tie(x);
        long long c = rnd(x);
        c = c > 32767 ? 32767 : c < -32768 ? -32768 : c;
        return (uint32_t)((unsigned long long)c & 0xFFFFu);
    }
    case MSG_ENC_SPEED16: {
        x = (long double)v * 1024.0L;
        *skip = near_tie(x);
        long long c = rnd(x);
        c = c > 65535 ? 65535 : c < 0 ? 0 : c;
        return (uint32_t)c;
    }
    default:
        *skip = 1;
        return 0;
    }
}

static void test_random_encodings(void)
{
    static const struct {
        msg_enc_t enc;
        double lo, hi;
    } r[] = {
        {MSG_ENC_BAM16S, -1000, 1000}, {MSG_ENC_BAM16U, -1000, 1000},
        {MSG_ENC_BAM32S, -1000, 1000}, {MSG_ENC_DIST32, -1e9, 1e9},
        {MSG_ENC_RATE16, -50, 50},     {MSG_ENC_VEL16, -400, 400},
        {MSG_ENC_SPEED16, -10, 80},
    };
    tcheck_seed(31337);
    for (size_t e = 0; e < sizeof r / sizeof r[0]; e++) {
        uint64_t bad = 0, tried = 0;
        for (int k = 0; k < 200000; k++) {
            double v = tcheck_uniform(r[e].lo, r[e].hi);
            int skip;
            uint32_t want = ref_encode(r[e].enc, v, &skip);
            if (skip) {
                continue;
            }
            tried++;
            uint32_t got = msg_encode(r[e].enc, v);
            if (got != want) {
                if (bad < 3) {
                    fprintf(stderr, "enc %d of %.17g: 0x%X, want 0x%X\n", (int)r[e].enc, v,
                            got, want);
                }
                bad++;
            }
            /* decode(encode(v)) is v within half an LSB where nothing
             * saturates or wraps */
            double lo, hi;
            bool open;
            msg_enc_range(r[e].enc, &lo, &hi, &open);
            if (v > lo + 0.01 && v < hi - 0.01) {
                double back = msg_decode(r[e].enc, got);
                double lsb = r[e].enc == MSG_ENC_BAM16S || r[e].enc == MSG_ENC_BAM16U
                                 ? 360.0 / 65536
                             : r[e].enc == MSG_ENC_BAM32S ? 360.0 / 4294967296.0
                             : r[e].enc == MSG_ENC_DIST32 ? 0.125
                             : r[e].enc == MSG_ENC_RATE16 || r[e].enc == MSG_ENC_SPEED16
                                 ? 1.0 / 1024
                                 : 1.0 / 128;
                if (fabs(back - v) > lsb / 2 * (1 + 1e-9)) {
                    bad++;
                }
            }
        }
        CHECK(tried > 190000);
        CHECK_EQ(bad, 0);
    }
    /* wraps and saturations by hand */
    CHECK_EQ(msg_encode(MSG_ENC_BAM16S, 370.0), 0x071C);
    CHECK_EQ(msg_encode(MSG_ENC_BAM16S, -350.0), 0x071C);
    CHECK_EQ(msg_encode(MSG_ENC_BAM16U, 730.0), 0x071C);
    CHECK_EQ(msg_encode(MSG_ENC_BAM16U, 270.0), 0xC000);
    CHECK_EQ(msg_encode(MSG_ENC_BAM32S, 1e12 * 360.0 + 90.0), 0x40000000u);
    CHECK_EQ(msg_encode(MSG_ENC_DIST32, 536870912.0), 0);              /* 2^29 ft */
    CHECK_EQ(msg_encode(MSG_ENC_DIST32, 268435456.0 + 0.125), 0x80000001u);
    CHECK_EQ(msg_encode(MSG_ENC_DIST32, -268435456.0), 0x80000000u);
    CHECK_EQ(msg_encode(MSG_ENC_DIST32, 1e15), msg_encode(MSG_ENC_DIST32, fmod(1e15, 536870912.0)));
    CHECK_EQ(msg_encode(MSG_ENC_RATE16, 1e300), 0x7FFF);
    CHECK_EQ(msg_encode(MSG_ENC_RATE16, -1e300), 0x8000);
    CHECK_EQ(msg_encode(MSG_ENC_VEL16, INFINITY), 0x7FFF);
    CHECK_EQ(msg_encode(MSG_ENC_SPEED16, -5.0), 0);
    CHECK_EQ(msg_encode(MSG_ENC_TIME32, 86399999.4), 86399999u);
    CHECK_EQ(msg_encode(MSG_ENC_RAW16, 65535.0), 0xFFFF);
    CHECK_EQ(msg_encode(MSG_ENC_RAW16, 70000.0), 0xFFFF);
    CHECK_EQ(msg_encode(MSG_ENC_RAW16, 0x0F23), 0x0F23);
    /* ties away from zero */
    CHECK_EQ(msg_encode(MSG_ENC_VEL16, 0.5 / 128), 1);
    CHECK_EQ(msg_encode(MSG_ENC_VEL16, -0.5 / 128), 0xFFFF);
    CHECK_EQ(msg_encode(MSG_ENC_RATE16, 1.5 / 1024), 2);
    CHECK_EQ(msg_encode(MSG_ENC_DIST32, -0.0625), 0xFFFFFFFFu);
    /* NaN and infinities never crash and give a defined word */
    static const msg_enc_t all[] = {MSG_ENC_BAM16S, MSG_ENC_BAM16U, MSG_ENC_RATE16,
                                    MSG_ENC_VEL16, MSG_ENC_BAM32S, MSG_ENC_DIST32,
                                    MSG_ENC_SPEED16, MSG_ENC_TIME32, MSG_ENC_RAW16};
    for (size_t i = 0; i < sizeof all / sizeof all[0]; i++) {
        CHECK_EQ(msg_encode(all[i], NAN), msg_encode(all[i], NAN));
        (void)msg_encode(all[i], INFINITY);
        (void)msg_encode(all[i], -INFINITY);
    }
    CHECK_EQ(msg_encode(MSG_ENC_BAM16S, NAN), 0);
    CHECK_EQ(msg_encode(MSG_ENC_DIST32, INFINITY), 0);
    /* decoding */
    CHECK(msg_decode(MSG_ENC_BAM16S, 0x8000) == -180.0);
    CHECK(msg_decode(MSG_ENC_BAM16U, 0x8000) == 180.0);
    CHECK(msg_decode(MSG_ENC_BAM32S, 0xC0000000u) == -90.0);
    CHECK(msg_decode(MSG_ENC_DIST32, 0xFFFFFFFFu) == -0.125);
    CHECK(msg_decode(MSG_ENC_SPEED16, 0xFFFF) == 65535.0 / 1024);
    CHECK(msg_decode(MSG_ENC_TIME32, 86399999u) == 86399999.0);
    CHECK(msg_decode(MSG_ENC_RATE16, 0x8000) == -32.0);
    CHECK(msg_decode(MSG_ENC_VEL16, 0x7FFF) == 32767.0 / 128);
}

static void test_representable(void)
{
    /* FAULT values: [lo, hi) for the scaled encodings, whole numbers for
     * TIME32 (one day) and RAW16 */
    CHECK(msg_enc_representable(MSG_ENC_BAM16S, -180.0));
    CHECK(!msg_enc_representable(MSG_ENC_BAM16S, 180.0));
    CHECK(msg_enc_representable(MSG_ENC_BAM16S, 179.999));
    CHECK(msg_enc_representable(MSG_ENC_BAM16U, 0.0));
    CHECK(!msg_enc_representable(MSG_ENC_BAM16U, 360.0));
    CHECK(!msg_enc_representable(MSG_ENC_BAM16U, -0.1));
    CHECK(msg_enc_representable(MSG_ENC_RATE16, -32.0));
    CHECK(!msg_enc_representable(MSG_ENC_RATE16, 32.0));
    CHECK(msg_enc_representable(MSG_ENC_VEL16, 255.99));
    CHECK(!msg_enc_representable(MSG_ENC_VEL16, 256.0));
    CHECK(!msg_enc_representable(MSG_ENC_VEL16, -256.01));
    CHECK(msg_enc_representable(MSG_ENC_BAM32S, -180.0));
    CHECK(!msg_enc_representable(MSG_ENC_BAM32S, 180.0));
    CHECK(msg_enc_representable(MSG_ENC_DIST32, -268435456.0));
    CHECK(!msg_enc_representable(MSG_ENC_DIST32, 268435456.0));
    CHECK(msg_enc_representable(MSG_ENC_SPEED16, 63.99));
    CHECK(!msg_enc_representable(MSG_ENC_SPEED16, 64.0));
    CHECK(!msg_enc_representable(MSG_ENC_SPEED16, -0.001));
    CHECK(msg_enc_representable(MSG_ENC_TIME32, 86399999.0));
    CHECK(!msg_enc_representable(MSG_ENC_TIME32, 86400000.0));
    CHECK(!msg_enc_representable(MSG_ENC_TIME32, 12.5));
    CHECK(msg_enc_representable(MSG_ENC_RAW16, 65535.0));
    CHECK(!msg_enc_representable(MSG_ENC_RAW16, 65536.0));
    CHECK(!msg_enc_representable(MSG_ENC_RAW16, 1.5));
    CHECK(!msg_enc_representable(MSG_ENC_RAW16, -1.0));
    CHECK(!msg_enc_representable(MSG_ENC_VEL16, NAN));
    CHECK(!msg_enc_representable(MSG_ENC_BAM16S, INFINITY));
}

/* ---- whole messages ---- */

static void test_build_decode(void)
{
    double v[MSG_F_COUNT];
    memset(v, 0, sizeof v);
    v[MSG_F_NAV_TIME_TAG] = 86399999;
    v[MSG_F_LATITUDE] = -45.5;
    v[MSG_F_LONGITUDE] = 179.9999999;
    v[MSG_F_VEL_INT_NORTH] = -12345.625;
    v[MSG_F_VEL_INT_EAST] = 1e6;
    v[MSG_F_SPEED] = 39.5;
    v[MSG_F_NAV_STATUS] = 0x0741;
    v[MSG_F_GMT] = 3600000;
    v[MSG_F_TGR] = 1800000;
    v[MSG_F_TS_STATUS] = 0x0303;
    v[MSG_F_BIT_WORD] = 0x8000;
    v[MSG_F_DATA_ID] = 3;
    msg_buf_t m;
    CHECK_EQ(msg_build(&m, MSG_TYPE_NAV, v, NULL), 0);
    static const uint16_t nav[15] = {0x020F, 0xAAAA, 0x0526, 0x5BFF, 0xDFA4, 0xFA50,
                                     0x7FFF, 0xFFFF, 0xFFFE, 0x7E33, 0x007A, 0x1200,
                                     0x9E00, 0x0741, 0x5555};
    /* -45.5 deg = -542 836 053.3 counts -> 0xDFA4FA50; -12345.625 ft =
     * -98 765 eighths = 0xFFFE7E33; 1e6 ft = 8 000 000 = 0x007A1200;
     * 39.5 kt = 40448 = 0x9E00 */
    CHECK_EQ(m.n, 15);
    for (int i = 0; i < 15; i++) {
        if (m.w[i] != nav[i]) {
            fprintf(stderr, "nav word %d: 0x%04X, want 0x%04X\n", i + 1, m.w[i], nav[i]);
        }
        CHECK_EQ(m.w[i], nav[i]);
    }
    CHECK_EQ(msg_check_frame(&m, MSG_TYPE_NAV), 0);
    double got;
    CHECK_EQ(msg_get_field(&m, MSG_F_VEL_INT_NORTH, &got), 0);
    CHECK(got == -12345.625);
    CHECK_EQ(msg_get_field(&m, MSG_F_LATITUDE, &got), 0);
    CHECK_NEAR(got, -45.5, 360.0 / 4294967296.0 / 2);
    CHECK_EQ(msg_get_field(&m, MSG_F_NAV_STATUS, &got), 0);
    CHECK(got == 0x0741);
    /* a field of another type cannot be read from it */
    CHECK_EQ(msg_get_field(&m, MSG_F_ROLL, &got), -EINVAL);
    CHECK_EQ(msg_get_field(&m, MSG_F_GMT, &got), -EINVAL);

    CHECK_EQ(msg_build(&m, MSG_TYPE_TIME_STATUS, v, NULL), 0);
    static const uint16_t ts[10] = {0x030A, 0xAAAA, 0x0036, 0xEE80, 0x001B,
                                    0x7740, 0x0303, 0x8000, 0x0003, 0x5555};
    CHECK_EQ(m.n, 10);
    for (int i = 0; i < 10; i++) {
        CHECK_EQ(m.w[i], ts[i]);
    }
    CHECK_EQ(msg_check_frame(&m, MSG_TYPE_TIME_STATUS), 0);

    /* the test message of 3.5 */
    static const uint16_t test[11] = {0x040B, 0xAAAA, 0x0000, 0xFFFF, 0x00FF, 0xFF00,
                                      0x0F0F, 0xF0F0, 0x3333, 0xCCCC, 0x5555};
    msg_build_test(&m);
    CHECK_EQ(m.n, 11);
    CHECK(memcmp(m.w, test, sizeof test) == 0);
    CHECK_EQ(msg_check_frame(&m, MSG_TYPE_TEST), 0);
    for (unsigned i = 0; i < 11; i++) {
        CHECK_EQ(msg_test_word(i), test[i]);
    }
    CHECK_EQ(msg_test_word(11), 0);

    /* types the INS never builds */
    CHECK_EQ(msg_build(&m, MSG_TYPE_TEST, v, NULL), -EINVAL);
    CHECK_EQ(msg_build(&m, MSG_TYPE_SELECT, v, NULL), -EINVAL);
    CHECK_EQ(msg_build(&m, MSG_TYPE_NAVSAT, v, NULL), -EINVAL);
    CHECK_EQ(msg_build(&m, 0x42, v, NULL), -EINVAL);
}

static void test_faults_and_frames(void)
{
    double v[MSG_F_COUNT];
    memset(v, 0, sizeof v);
    v[MSG_F_ROLL] = 10.0;
    v[MSG_F_HEADING] = 45.0;
    v[MSG_F_SPEED] = 20.0;
    msg_faults_t f;
    memset(&f, 0, sizeof f);
    f.active = 1u << MSG_F_ROLL | 1u << MSG_F_SPEED;
    f.value[MSG_F_ROLL] = -30.6;
    f.value[MSG_F_SPEED] = 63.0;
    msg_buf_t m;
    CHECK_EQ(msg_build(&m, MSG_TYPE_ATTITUDE, v, &f), 0);
    CHECK_EQ(m.w[4], 0xEA3D);       /* the held value, not the live 10 deg */
    CHECK_EQ(m.w[6], 0x2000);       /* HEADING live */
    CHECK_EQ(msg_build(&m, MSG_TYPE_NAV, v, &f), 0);
    CHECK_EQ(m.w[12], 63 * 1024);
    f.active = 0;
    CHECK_EQ(msg_build(&m, MSG_TYPE_ATTITUDE, v, &f), 0);
    CHECK_EQ(m.w[4], 0x071C);

    /* the frame check */
    msg_build_test(&m);
    CHECK_EQ(msg_check_frame(&m, MSG_TYPE_TEST), 0);
    CHECK_EQ(msg_check_frame(&m, MSG_TYPE_ATTITUDE), -EINVAL);
    msg_buf_t bad = m;
    bad.w[1] = 0xAAAB;
    CHECK_EQ(msg_check_frame(&bad, MSG_TYPE_TEST), -EINVAL);
    bad = m;
    bad.w[10] = 0x5554;
    CHECK_EQ(msg_check_frame(&bad, MSG_TYPE_TEST), -EINVAL);
    bad = m;
    bad.w[0] = 0x040A;
    CHECK_EQ(msg_check_frame(&bad, MSG_TYPE_TEST), -EINVAL);
    bad = m;
    bad.n = 10;
    CHECK_EQ(msg_check_frame(&bad, MSG_TYPE_TEST), -EINVAL);
    CHECK_EQ(msg_check_frame(&m, MSG_TYPE_NAVSAT), -EINVAL);
    msg_build_select(&m, 0x0002);
    CHECK_EQ(m.w[0], 0x0504);
    CHECK_EQ(m.w[1], 0xAAAA);
    CHECK_EQ(m.w[2], 0x0002);
    CHECK_EQ(m.w[3], 0x5555);
}

int main(void)
{
    test_field_table();
    test_random_encodings();
    test_representable();
    test_build_decode();
    test_faults_and_frames();
    return tcheck_done();
}
