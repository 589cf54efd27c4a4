/* test_tl_ec.c - the EC core of the instruments (tools/lib/ec, used by
 * ecsim and soak): 4.3's validation on each of its grounds, a transfer
 * collected word by word, retransmissions, the field checks. The messages
 * are the interface code's (msg_build), the bad ones altered by hand. */
#include <string.h>

#include "msg.h"
#include "pio_frame.h"
#include "tcheck.h"
#include "tl_ec.h"

static msg_buf_t attitude(double roll_deg)
{
    double v[MSG_F_COUNT] = {0};
    v[MSG_F_ROLL] = roll_deg;
    msg_buf_t m;
    CHECK_EQ(msg_build(&m, MSG_TYPE_ATTITUDE, v, NULL), 0);
    return m;
}

static tl_ec_verdict_t check(uint16_t ef, const msg_buf_t *m, uint32_t n)
{
    msg_buf_t out;
    return tl_ec_validate(ef, m->w, n, &out);
}

static void test_validate(void)
{
    msg_buf_t a = attitude(1.0), t, out;
    msg_build_test(&t);
    CHECK_EQ(tl_ec_validate(PIO_EF_SOM, a.w, a.n, &out), TL_EC_VALID);
    CHECK(out.n == a.n && memcmp(out.w, a.w, a.n * sizeof a.w[0]) == 0);
    CHECK_EQ(check(PIO_EF_SOTM, &t, t.n), TL_EC_VALID);
    /* (1) the type must fit the transfer */
    CHECK_EQ(check(PIO_EF_SOTM, &a, a.n), TL_EC_BAD_TYPE);
    CHECK_EQ(check(PIO_EF_SOM, &t, t.n), TL_EC_BAD_TYPE);
    CHECK_EQ(check(PIO_EF_SOM, &a, 0), TL_EC_BAD_TYPE);
    msg_buf_t s;
    msg_build_select(&s, 1);        /* the EC's own type: never from the INS */
    CHECK_EQ(check(PIO_EF_SOM, &s, s.n), TL_EC_BAD_TYPE);
    /* (2) the header's count and the words received */
    CHECK_EQ(check(PIO_EF_SOM, &a, a.n - 1u), TL_EC_BAD_COUNT);
    CHECK_EQ(check(PIO_EF_SOM, &a, a.n + 1u), TL_EC_BAD_COUNT);
    msg_buf_t b = a;
    b.w[0] = (uint16_t)(b.w[0] + 1u);
    CHECK_EQ(check(PIO_EF_SOM, &b, b.n), TL_EC_BAD_COUNT);
    /* (3) the test words, and every word of the test message */
    b = a;
    b.w[1] ^= 1u;
    CHECK_EQ(check(PIO_EF_SOM, &b, b.n), TL_EC_BAD_PATTERN);
    b = a;
    b.w[b.n - 1u] ^= 0x8000u;
    CHECK_EQ(check(PIO_EF_SOM, &b, b.n), TL_EC_BAD_PATTERN);
    b = t;
    b.w[5] ^= 4u;
    CHECK_EQ(check(PIO_EF_SOTM, &b, b.n), TL_EC_BAD_PATTERN);
    CHECK_STR(tl_ec_verdict_name(TL_EC_VALID), "valid");
    CHECK_STR(tl_ec_verdict_name(TL_EC_BAD_TYPE), "Invalid Message Type");
    CHECK_STR(tl_ec_verdict_name(TL_EC_BAD_COUNT), "Invalid Number of Words");
    CHECK_STR(tl_ec_verdict_name(TL_EC_BAD_PATTERN), "Invalid Test Pattern");
    CHECK_STR(tl_ec_verdict_name((tl_ec_verdict_t)9), "?");
}

static void test_transfer(void)
{
    tl_ec_in_t in;
    memset(&in, 0, sizeof in);
    msg_buf_t a = attitude(2.0), m;
    CHECK(!tl_ec_in_word(&in, 0x1234u));        /* nothing open: a stray word */
    tl_ec_in_start(&in, PIO_EF_SOM, 77u);
    CHECK(in.open && in.ef == PIO_EF_SOM && in.n == 0u && in.t_start_ns == 77u);
    for (unsigned i = 0; i < a.n; i++) {
        CHECK(tl_ec_in_word(&in, a.w[i]));
    }
    CHECK_EQ(tl_ec_in_end(&in, &m), TL_EC_VALID);
    CHECK(!in.open);
    CHECK(!tl_ec_in_repeat(&in, &m));           /* the first */
    CHECK(tl_ec_in_repeat(&in, &m));            /* the same again */
    msg_buf_t other = attitude(3.0);
    CHECK(!tl_ec_in_repeat(&in, &other));
    CHECK(tl_ec_in_repeat(&in, &other));
    tl_ec_in_forget(&in);
    CHECK(!tl_ec_in_repeat(&in, &other));
    msg_buf_t t;
    msg_build_test(&t);
    CHECK(!tl_ec_in_repeat(&in, &t));
    CHECK(!tl_ec_in_repeat(&in, &t));           /* the test message: never again */
    /* more words than a message has: the first kept, all counted */
    tl_ec_in_start(&in, PIO_EF_SOM, 0u);
    for (unsigned i = 0; i < MSG_MAX_WORDS + 5u; i++) {
        CHECK(tl_ec_in_word(&in, a.w[i % a.n]));
    }
    CHECK(in.n == MSG_MAX_WORDS + 5u && in.w[0] == a.w[0]);
    CHECK_EQ(tl_ec_in_end(&in, &m), TL_EC_BAD_COUNT);
    tl_ec_in_start(&in, PIO_EF_SOM, 0u);
    tl_ec_in_abort(&in);
    CHECK(!in.open && !tl_ec_in_word(&in, 1u));
}

static void test_fields(void)
{
    const msg_field_t *roll = msg_field(MSG_F_ROLL);
    CHECK(!tl_ec_field_bad(MSG_F_ROLL, 0.0));
    CHECK(tl_ec_field_bad(MSG_F_ROLL, roll->hi + 1.0));
    CHECK(tl_ec_field_bad(MSG_F_ROLL, roll->lo - 1.0));
    CHECK(!tl_ec_field_bad(MSG_F_NAV_STATUS, 0.0));
    CHECK(tl_ec_field_bad(MSG_F_NAV_STATUS, (double)MSG_ST_RESERVED_MASK));
    CHECK(tl_ec_field_bad(MSG_F_TS_STATUS, (double)MSG_ST_RESERVED_MASK));
    CHECK(!tl_ec_field_bad(MSG_F_BIT_WORD, 0.0));
    CHECK(tl_ec_field_bad(MSG_F_BIT_WORD, (double)0x0020u));
}

int main(void)
{
    test_validate();
    test_transfer();
    test_fields();
    return tcheck_done();
}
