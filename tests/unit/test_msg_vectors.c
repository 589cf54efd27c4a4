/* test_msg_vectors.c - every row of vectors.md: the field encodings, the
 * word frames, the whole select-data transfer as bytes, and the attitude
 * data message. The tables below are transcribed from vectors.md. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "msg.h"
#include "pio_frame.h"
#include "tcheck.h"

typedef struct {
    msg_enc_t enc;
    double value;
    uint32_t raw;      /* one word, or high << 16 | low */
} vec_t;

#define BAM MSG_ENC_BAM16S
static const vec_t k_fields[] = {
    {BAM, 0, 0x0000},
    {BAM, 10, 0x071C},
    {BAM, -10, 0xF8E4},
    {BAM, 0.0027, 0x0000},
    {BAM, 0.00275, 0x0001},
    {BAM, 179.99, 0x7FFE},
    {BAM, -180, 0x8000},
    {BAM, 180, 0x8000},
    {BAM, 359.999, 0x0000},
    {BAM, 90, 0x4000},
    {BAM, -30.6, 0xEA3D},
    {MSG_ENC_RATE16, 0, 0x0000},
    {MSG_ENC_RATE16, 1, 0x0400},
    {MSG_ENC_RATE16, -1, 0xFC00},
    {MSG_ENC_RATE16, 11.44, 0x2DC3},
    {MSG_ENC_RATE16, -11.44, 0xD23D},
    {MSG_ENC_RATE16, 31.999, 0x7FFF},
    {MSG_ENC_RATE16, 32, 0x7FFF},
    {MSG_ENC_RATE16, 40, 0x7FFF},
    {MSG_ENC_RATE16, -40, 0x8000},
    {MSG_ENC_VEL16, 0, 0x0000},
    {MSG_ENC_VEL16, 33.7562, 0x10E1},
    {MSG_ENC_VEL16, -67.51, 0xDE3F},
    {MSG_ENC_VEL16, 255.99, 0x7FFF},
    {MSG_ENC_VEL16, 256, 0x7FFF},
    {MSG_ENC_VEL16, -300, 0x8000},
    {MSG_ENC_SPEED16, 0, 0x0000},
    {MSG_ENC_SPEED16, 20, 0x5000},
    {MSG_ENC_SPEED16, 39.999, 0x9FFF},
    {MSG_ENC_SPEED16, 40, 0xA000},
    {MSG_ENC_SPEED16, 64, 0xFFFF},
    {MSG_ENC_SPEED16, 70, 0xFFFF},
    {MSG_ENC_BAM32S, 0, 0x00000000},
    {MSG_ENC_BAM32S, 40.5, 0x1CCCCCCD},
    {MSG_ENC_BAM32S, -70.25, 0xCE0B60B6},
    {MSG_ENC_BAM32S, 89.99, 0x3FFE2DF7},
    {MSG_ENC_BAM32S, -90, 0xC0000000},
    {MSG_ENC_BAM32S, 179.9999999, 0x7FFFFFFF},
    {MSG_ENC_BAM32S, -180, 0x80000000},
    {MSG_ENC_DIST32, 0, 0x00000000},
    {MSG_ENC_DIST32, 1000.06, 0x00001F40},
    {MSG_ENC_DIST32, -1000.06, 0xFFFFE0C0},
    {MSG_ENC_DIST32, 268435456, 0x80000000},
    {MSG_ENC_TIME32, 0, 0x00000000},
    {MSG_ENC_TIME32, 43200000, 0x02932E00},
    {MSG_ENC_TIME32, 86399999, 0x05265BFF},
};

static void test_field_encodings(void)
{
    size_t n = sizeof k_fields / sizeof k_fields[0];
    CHECK_EQ(n, 46);   /* the rows of vectors.md's first table */
    for (size_t i = 0; i < n; i++) {
        const vec_t *v = &k_fields[i];
        uint32_t got = msg_encode(v->enc, v->value);
        if (got != v->raw) {
            fprintf(stderr, "row %zu: encoding %d of %.10g = 0x%08X, want 0x%08X\n", i,
                    (int)v->enc, v->value, got, v->raw);
        }
        CHECK_EQ(got, v->raw);
        /* the BAM16 rows hold for the unsigned encoding too */
        if (v->enc == BAM) {
            CHECK_EQ(msg_encode(MSG_ENC_BAM16U, v->value), v->raw);
        }
        CHECK_EQ(msg_enc_words(v->enc), v->enc == MSG_ENC_BAM32S ||
                                                v->enc == MSG_ENC_DIST32 ||
                                                v->enc == MSG_ENC_TIME32
                                            ? 2
                                            : 1);
    }
}

/* ---- word frames (interface.md 1.1) ---- */

typedef struct {
    pio_kind_t kind;
    uint16_t word;
    uint8_t bytes[4];
} frame_vec_t;

static const frame_vec_t k_frames[] = {
    {PIO_EF, 0x0001, {0xE5, 0x00, 0x01, 0x1B}},
    {PIO_EF, 0x0003, {0xE5, 0x00, 0x03, 0x19}},
    {PIO_EF, 0x0104, {0xE5, 0x01, 0x04, 0x1F}},
    {PIO_DATA, 0x0504, {0xD5, 0x05, 0x04, 0x2B}},
    {PIO_DATA, 0xAAAA, {0xD5, 0xAA, 0xAA, 0x2A}},
    {PIO_DATA, 0x5555, {0xD5, 0x55, 0x55, 0x2A}},
    {PIO_DATA, 0x0003, {0xD5, 0x00, 0x03, 0x29}},
};

static void test_word_frames(void)
{
    for (size_t i = 0; i < sizeof k_frames / sizeof k_frames[0]; i++) {
        const frame_vec_t *f = &k_frames[i];
        uint8_t out[4];
        pio_frame_encode(out, f->kind, f->word);
        CHECK(memcmp(out, f->bytes, 4) == 0);
        /* and decoded back */
        pio_dec_t d;
        pio_dec_init(&d);
        pio_kind_t kind = (pio_kind_t)-1;
        uint16_t word = 0;
        int done = 0;
        for (int b = 0; b < 4; b++) {
            done += pio_dec_push(&d, f->bytes[b], &kind, &word);
        }
        CHECK_EQ(done, 1);
        CHECK_EQ(kind, f->kind);
        CHECK_EQ(word, f->word);
        CHECK_EQ(d.discarded, 0);
    }
}

/* SOM, the 4 words of a select data message, EOM */
static const uint8_t k_select_bytes[] = {
    0xE5, 0x00, 0x01, 0x1B, 0xD5, 0x05, 0x04, 0x2B, 0xD5, 0xAA, 0xAA, 0x2A,
    0xD5, 0x00, 0x03, 0x29, 0xD5, 0x55, 0x55, 0x2A, 0xE5, 0x00, 0x04, 0x1E,
};

static void test_select_transfer(void)
{
    msg_buf_t sel;
    msg_build_select(&sel, 0x0003);
    CHECK_EQ(sel.n, 4);
    CHECK_EQ(msg_check_frame(&sel, MSG_TYPE_SELECT), 0);
    uint8_t out[sizeof k_select_bytes];
    size_t k = 0;
    pio_frame_encode(out + k, PIO_EF, PIO_EF_SOM);
    k += 4;
    for (unsigned i = 0; i < sel.n; i++) {
        pio_frame_encode(out + k, PIO_DATA, sel.w[i]);
        k += 4;
    }
    pio_frame_encode(out + k, PIO_EF, PIO_EF_EOM);
    k += 4;
    CHECK_EQ(k, sizeof k_select_bytes);
    CHECK(memcmp(out, k_select_bytes, sizeof out) == 0);

    /* decoding the byte stream gives back SOM, the message, EOM; and with
     * garbage in front, the same after resynchronisation */
    for (int garbage = 0; garbage < 2; garbage++) {
        pio_dec_t d;
        pio_dec_init(&d);
        static const uint8_t junk[] = {0x00, 0xE5, 0xD5, 0x13, 0xE5, 0x00};
        pio_kind_t kind;
        uint16_t word;
        if (garbage) {
            for (size_t i = 0; i < sizeof junk; i++) {
                CHECK(!pio_dec_push(&d, junk[i], &kind, &word));
            }
        }
        pio_kind_t kinds[8];
        uint16_t words[8];
        int nw = 0;
        for (size_t i = 0; i < sizeof k_select_bytes; i++) {
            if (pio_dec_push(&d, k_select_bytes[i], &kind, &word) && nw < 8) {
                kinds[nw] = kind;
                words[nw++] = word;
            }
        }
        CHECK_EQ(nw, 6);
        if (nw == 6) {
            CHECK(kinds[0] == PIO_EF && words[0] == PIO_EF_SOM);
            CHECK(kinds[5] == PIO_EF && words[5] == PIO_EF_EOM);
            for (int i = 0; i < 4; i++) {
                CHECK(kinds[1 + i] == PIO_DATA);
                CHECK_EQ(words[1 + i], sel.w[i]);
            }
        }
        if (garbage) {
            CHECK(d.discarded >= 1);
        }
    }
}

/* The attitude data message of vectors.md */
static const uint16_t k_attitude[14] = {0x010E, 0xAAAA, 0x0293, 0x3800, 0x071C,
                                        0xFEEF, 0x2000, 0x0500, 0xFECD, 0x0200,
                                        0x0BF3, 0x0BF3, 0xFFCD, 0x5555};

static void test_attitude_message(void)
{
    double v[MSG_F_COUNT];
    memset(v, 0, sizeof v);
    v[MSG_F_ATT_TIME_TAG] = 43202560.0;   /* 12:00:02.560 */
    v[MSG_F_ROLL] = 10.0;
    v[MSG_F_PITCH] = -1.5;
    v[MSG_F_HEADING] = 45.0;
    v[MSG_F_ROLL_RATE] = 1.25;
    v[MSG_F_PITCH_RATE] = -0.3;
    v[MSG_F_HEADING_RATE] = 0.5;
    v[MSG_F_VEL_NORTH] = 23.9;
    v[MSG_F_VEL_EAST] = 23.9;
    v[MSG_F_VEL_VERTICAL] = -0.4;
    msg_buf_t m;
    CHECK_EQ(msg_build(&m, MSG_TYPE_ATTITUDE, v, NULL), 0);
    CHECK_EQ(m.n, 14);
    for (int i = 0; i < 14; i++) {
        if (m.w[i] != k_attitude[i]) {
            fprintf(stderr, "attitude word %d: 0x%04X, want 0x%04X\n", i + 1, m.w[i],
                    k_attitude[i]);
        }
        CHECK_EQ(m.w[i], k_attitude[i]);
    }
    CHECK_EQ(msg_check_frame(&m, MSG_TYPE_ATTITUDE), 0);
    /* and decoded, each field within half an LSB */
    static const struct {
        msg_field_id_t id;
        double lsb;
    } f[] = {
        {MSG_F_ROLL, 360.0 / 65536}, {MSG_F_PITCH, 360.0 / 65536},
        {MSG_F_HEADING, 360.0 / 65536}, {MSG_F_ROLL_RATE, 1.0 / 1024},
        {MSG_F_PITCH_RATE, 1.0 / 1024}, {MSG_F_HEADING_RATE, 1.0 / 1024},
        {MSG_F_VEL_NORTH, 1.0 / 128}, {MSG_F_VEL_EAST, 1.0 / 128},
        {MSG_F_VEL_VERTICAL, 1.0 / 128}, {MSG_F_ATT_TIME_TAG, 1.0},
    };
    for (size_t i = 0; i < sizeof f / sizeof f[0]; i++) {
        double got = 0;
        CHECK_EQ(msg_get_field(&m, f[i].id, &got), 0);
        CHECK_NEAR(got, v[f[i].id], f[i].lsb / 2);
    }
}

int main(void)
{
    test_field_encodings();
    test_word_frames();
    test_select_transfer();
    test_attitude_message();
    return tcheck_done();
}
