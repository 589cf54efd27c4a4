/* test_pio_frame.c - the word frames of interface.md 1.1 and the decoder's
 * sliding resynchronisation, byte by byte: a bad line code discards one
 * byte, a bad check slides the window by one byte and looks again (so a
 * good frame that starts inside a bad one is found), a frame may arrive
 * split over any number of pushes, and every discarded byte is counted. */
#include <string.h>

#include "pio_frame.h"
#include "tcheck.h"

typedef struct {
    pio_kind_t kind;
    uint16_t word;
} got_t;

/* Push n bytes; collect the words decoded. Returns how many. */
static int feed(pio_dec_t *d, const uint8_t *b, size_t n, got_t *out, int max)
{
    int k = 0;
    for (size_t i = 0; i < n; i++) {
        pio_kind_t kind = PIO_DATA;
        uint16_t w = 0;
        if (pio_dec_push(d, b[i], &kind, &w)) {
            if (k < max) {
                out[k].kind = kind;
                out[k].word = w;
            }
            k++;
        }
    }
    return k;
}

static void test_encode(void)
{
    uint8_t f[4];
    pio_frame_encode(f, PIO_DATA, 0x1234);
    CHECK_EQ(f[0], PIO_LINE_DATA);
    CHECK_EQ(f[1], 0x12);
    CHECK_EQ(f[2], 0x34);
    CHECK_EQ(f[3], (uint8_t)~(0xD5 ^ 0x12 ^ 0x34));
    pio_frame_encode(f, PIO_EF, PIO_EF_ATTN4);
    CHECK_EQ(f[0], PIO_LINE_EF);
    CHECK_EQ(f[1], 0x01);
    CHECK_EQ(f[2], 0x04);
    CHECK_EQ(f[3], pio_frame_check(0xE5, 0x01, 0x04));
    CHECK_EQ(pio_frame_check(0, 0, 0), 0xFF);
    CHECK_EQ(pio_frame_check(0xFF, 0, 0), 0x00);
}

static void test_clean_stream(void)
{
    pio_dec_t d;
    pio_dec_init(&d);
    uint8_t b[16];
    pio_frame_encode(b, PIO_EF, PIO_EF_SOM);
    pio_frame_encode(b + 4, PIO_DATA, 0xFFFF);
    pio_frame_encode(b + 8, PIO_DATA, 0x0000);
    pio_frame_encode(b + 12, PIO_EF, 0xD5E5);   /* line codes as payload */
    got_t g[8];
    CHECK_EQ(feed(&d, b, sizeof b, g, 8), 4);
    CHECK(g[0].kind == PIO_EF && g[0].word == PIO_EF_SOM);
    CHECK(g[1].kind == PIO_DATA && g[1].word == 0xFFFF);
    CHECK(g[2].kind == PIO_DATA && g[2].word == 0x0000);
    CHECK(g[3].kind == PIO_EF && g[3].word == 0xD5E5);
    CHECK_EQ(d.discarded, 0u);
    CHECK_EQ(d.words, 4u);
    CHECK_EQ(d.n, 0u);
}

/* Bytes that cannot start a frame are dropped one at a time, before and
 * between frames, whatever their value. */
static void test_bad_line_codes(void)
{
    pio_dec_t d;
    pio_dec_init(&d);
    uint8_t b[32];
    size_t n = 0;
    b[n++] = 0x00;
    b[n++] = 0xFF;
    b[n++] = 0xD4;      /* next to the line codes */
    b[n++] = 0xE4;
    pio_frame_encode(b + n, PIO_DATA, 0x0102);
    n += 4;
    b[n++] = 0x55;
    pio_frame_encode(b + n, PIO_EF, PIO_EF_EOM);
    n += 4;
    got_t g[4];
    CHECK_EQ(feed(&d, b, n, g, 4), 2);
    CHECK(g[0].kind == PIO_DATA && g[0].word == 0x0102);
    CHECK(g[1].kind == PIO_EF && g[1].word == PIO_EF_EOM);
    CHECK_EQ(d.discarded, 5u);
    CHECK_EQ(d.words, 2u);
}

/* A frame with a bad check: the window slides one byte at a time; the
 * bytes of the bad frame that are not line codes go at once. */
static void test_bad_check(void)
{
    pio_dec_t d;
    pio_dec_init(&d);
    uint8_t b[8];
    pio_frame_encode(b, PIO_DATA, 0x1234);
    b[3] ^= 0x01;                               /* check wrong */
    pio_frame_encode(b + 4, PIO_DATA, 0x5678);
    got_t g[4];
    CHECK_EQ(feed(&d, b, 8, g, 4), 1);
    CHECK(g[0].kind == PIO_DATA && g[0].word == 0x5678);
    CHECK_EQ(d.discarded, 4u);                  /* D5 12 34 and the bad check */

    /* every single-bit error of a frame is caught (the check is the XOR
     * of the others, complemented) */
    for (unsigned byte = 0; byte < 4; byte++) {
        for (unsigned bit = 0; bit < 8; bit++) {
            pio_dec_init(&d);
            pio_frame_encode(b, PIO_EF, PIO_EF_RTR);
            b[byte] ^= (uint8_t)(1u << bit);
            int k = feed(&d, b, 4, g, 4);
            /* the next good frame still comes through */
            pio_frame_encode(b, PIO_EF, PIO_EF_ACK);
            int k2 = feed(&d, b, 4, g, 4);
            CHECK(k == 0 && k2 == 1 && g[0].word == PIO_EF_ACK && d.words == 1u);
        }
    }
}

/* A good frame that starts inside a bad one (its line code is byte 1, 2 or
 * 3 of the bad frame) is found by the slide, whatever follows. */
static void test_frame_inside_bad_frame(void)
{
    for (unsigned at = 1; at < 4; at++) {
        pio_dec_t d;
        pio_dec_init(&d);
        uint8_t b[12];
        memset(b, 0, sizeof b);
        b[0] = PIO_LINE_DATA;                   /* a frame start ... */
        for (unsigned i = 1; i < at; i++) {
            b[i] = PIO_LINE_EF;                 /* ... and more line codes */
        }
        pio_frame_encode(b + at, PIO_EF, PIO_EF_ATTN2);
        got_t g[4];
        int k = feed(&d, b, at + 4u, g, 4);
        CHECK_EQ(k, 1);
        CHECK(g[0].kind == PIO_EF && g[0].word == PIO_EF_ATTN2);
        CHECK_EQ(d.discarded, at);
        CHECK_EQ(d.n, 0u);
    }
}

/* A frame split over pushes: nothing until its fourth byte, and a partial
 * frame keeps its bytes across pushes of garbage-free input. */
static void test_partial_frames(void)
{
    pio_dec_t d;
    pio_dec_init(&d);
    uint8_t f[4];
    pio_frame_encode(f, PIO_DATA, 0xBEEF);
    pio_kind_t kind = PIO_EF;
    uint16_t w = 0;
    CHECK(!pio_dec_push(&d, f[0], &kind, &w));
    CHECK_EQ(d.n, 1u);
    CHECK(!pio_dec_push(&d, f[1], &kind, &w));
    CHECK(!pio_dec_push(&d, f[2], &kind, &w));
    CHECK_EQ(d.n, 3u);
    CHECK(pio_dec_push(&d, f[3], &kind, &w));
    CHECK(kind == PIO_DATA && w == 0xBEEF);
    CHECK_EQ(d.n, 0u);

    /* a partial frame cut off by a new frame start: the bad 4-byte window
     * slides to the new start, which then completes */
    pio_dec_init(&d);
    uint8_t b[7] = {PIO_LINE_EF, 0x00, 0x01};
    pio_frame_encode(b + 3, PIO_EF, PIO_EF_NAK);
    got_t g[2];
    CHECK_EQ(feed(&d, b, 2, g, 2), 0);
    CHECK_EQ(feed(&d, b + 2, 3, g, 2), 0);      /* E5 00 01 E5: check bad */
    CHECK_EQ(d.discarded, 3u);                  /* E5, 00, 01 */
    CHECK_EQ(d.n, 2u);                          /* E5 00 of the new frame */
    CHECK_EQ(feed(&d, b + 5, 2, g, 2), 1);
    CHECK(g[0].kind == PIO_EF && g[0].word == PIO_EF_NAK);
    CHECK_EQ(d.discarded, 3u);
}

/* A long run of garbage, then words: nothing is held back, nothing lost. */
static void test_long_garbage(void)
{
    pio_dec_t d;
    pio_dec_init(&d);
    uint8_t b[1000 + 40];
    size_t n = 0;
    tcheck_seed(7);
    for (int i = 0; i < 1000; i++) {
        uint8_t x = (uint8_t)tcheck_uniform(0, 256);
        b[n++] = (x == PIO_LINE_DATA || x == PIO_LINE_EF) ? 0x00 : x;
    }
    for (uint16_t i = 0; i < 10; i++) {
        pio_frame_encode(b + n, (i & 1u) ? PIO_EF : PIO_DATA, (uint16_t)(0x1000u + i));
        n += 4;
    }
    got_t g[16];
    CHECK_EQ(feed(&d, b, n, g, 16), 10);
    CHECK_EQ(d.discarded, 1000u);
    int ok = 1;
    for (uint16_t i = 0; i < 10; i++) {
        ok &= g[i].word == 0x1000u + i && g[i].kind == ((i & 1u) ? PIO_EF : PIO_DATA);
    }
    CHECK(ok);
}

static void test_ef_names(void)
{
    static const struct {
        uint16_t code;
        const char *name;
    } k[] = {
        {PIO_EF_SOM, "SOM"}, {PIO_EF_SOTM, "SOTM"}, {PIO_EF_RTR, "RTR"},
        {PIO_EF_EOM, "EOM"}, {PIO_EF_ACK, "ACK"}, {PIO_EF_NAK, "NAK"},
        {PIO_EF_ATTN1, "ATTN1"}, {PIO_EF_ATTN2, "ATTN2"}, {PIO_EF_ATTN4, "ATTN4"},
    };
    for (size_t i = 0; i < sizeof k / sizeof k[0]; i++) {
        CHECK_STR(pio_ef_name(k[i].code), k[i].name);
    }
    CHECK(pio_ef_name(0) == NULL);
    CHECK(pio_ef_name(0x0007) == NULL);
    CHECK(pio_ef_name(0x0103) == NULL);
    CHECK(pio_ef_name(0xFFFF) == NULL);
}

int main(void)
{
    test_encode();
    test_clean_stream();
    test_bad_line_codes();
    test_bad_check();
    test_frame_inside_bad_frame();
    test_partial_frames();
    test_long_garbage();
    test_ef_names();
    return tcheck_done();
}
