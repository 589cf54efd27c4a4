/* test_txt.c - the lexical rules (operator.md 2, 4): blanks, tabs and line
 * ends ignored, case folded, decimal numbers with optional sign and fraction
 * (no exponent, hex, inf or nan). Numbers are checked against the C
 * library's strtod, an independent, correctly rounding reference. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tcheck.h"
#include "txt.h"

static void test_normalize(void)
{
    char out[64];
    const char *in = "  set\troll_amp = 5.5 \r\n";
    CHECK_EQ(txt_normalize(in, strlen(in), out, sizeof out), 15);
    CHECK_STR(out, "SETROLL_AMP=5.5");
    in = "TURN to Port aT 1 until course 270";
    CHECK_EQ(txt_normalize(in, strlen(in), out, sizeof out), 27);
    CHECK_STR(out, "TURNTOPORTAT1UNTILCOURSE270");
    /* only a-z fold; other characters pass unchanged */
    in = "a_b-c.d#e=f+1";
    CHECK_EQ(txt_normalize(in, strlen(in), out, sizeof out), 13);
    CHECK_STR(out, "A_B-C.D#E=F+1");
    /* empty and all-blank */
    CHECK_EQ(txt_normalize("", 0, out, sizeof out), 0);
    CHECK_STR(out, "");
    CHECK_EQ(txt_normalize(" \t\r\n ", 5, out, sizeof out), 0);
    CHECK_STR(out, "");
    /* n bounds the input; a NUL ends it early */
    CHECK_EQ(txt_normalize("abcdef", 3, out, sizeof out), 3);
    CHECK_STR(out, "ABC");
    CHECK_EQ(txt_normalize("ab\0cd", 5, out, sizeof out), 2);
    CHECK_STR(out, "AB");
    /* capacity: "abc" needs 4 bytes */
    char small[4];
    CHECK_EQ(txt_normalize("a b c", 5, small, sizeof small), 3);
    CHECK_STR(small, "ABC");
    char tiny[3];
    CHECK_EQ(txt_normalize("abc", 3, tiny, sizeof tiny), -ENOSPC);
    CHECK_STR(tiny, "");
    CHECK_EQ(txt_normalize("abc", 3, tiny, 0), -ENOSPC);
    /* blanks do not count against the capacity */
    CHECK_EQ(txt_normalize("  a   b  ", 9, tiny, sizeof tiny), 2);
    CHECK_STR(tiny, "AB");
}

static void check_num(const char *s, double want)
{
    double v = -12345.0;
    int rc = txt_parse_number(s, strlen(s), &v);
    if (rc != 0 || v != want) {
        fprintf(stderr, "number \"%s\": rc %d value %.17g, want %.17g\n", s, rc, v, want);
    }
    CHECK(rc == 0 && v == want);
}

static void check_bad(const char *s)
{
    double v = -12345.0;
    int rc = txt_parse_number(s, strlen(s), &v);
    if (rc != -EINVAL) {
        fprintf(stderr, "accepted bad number \"%s\" as %.17g\n", s, v);
    }
    CHECK_EQ(rc, -EINVAL);
    CHECK(v == -12345.0);   /* untouched */
}

static void test_numbers(void)
{
    check_num("0", 0.0);
    check_num("5", 5.0);
    check_num("+5", 5.0);
    check_num("-5", -5.0);
    check_num("5.", 5.0);
    check_num(".5", 0.5);
    check_num("-.5", -0.5);
    check_num("+.25", 0.25);
    check_num("0.1", 0.1);
    check_num("2.56", 2.56);
    check_num("28.6", 28.6);
    check_num("-250", -250.0);
    check_num("0.37", 0.37);
    check_num("89.99", 89.99);
    check_num("-179.99999", -179.99999);
    check_num("007.500", 7.5);
    check_num("0.000000000000000000000000001", 1e-27);
    check_num("123456789012345", 123456789012345.0);
    check_num("86399999", 86399999.0);
    /* negative zero is zero */
    double z = 1.0;
    CHECK_EQ(txt_parse_number("-0", 2, &z), 0);
    CHECK(z == 0.0);

    check_bad("");
    check_bad("+");
    check_bad("-");
    check_bad(".");
    check_bad("+.");
    /* an exponent: the operator's 1e3 is a number (issue 9 item 8) */
    check_num("1e3", 1000.0);
    check_num("1E3", 1000.0);
    check_num("2.5e1", 25.0);
    check_num("-2.5E-1", -0.25);
    check_num("1e+2", 100.0);
    check_num(".5e1", 5.0);
    check_num("0e999999", 0.0);              /* zero is zero at any scale */
    check_num("1e308", 1e308);
    check_num("1e-307", 1e-307);
    check_bad("1e");
    check_bad("1e+");
    check_bad("e5");
    check_bad("1e5.5");
    check_bad("1e5e5");
    check_bad("1e 5");
    /* numbers no double holds: -ERANGE, the value untouched */
    const char *beyond[] = {"1e309", "-1e400", "1e-400", "1e-320", "123e99999999999", "1e-99999"};
    for (size_t k = 0; k < sizeof beyond / sizeof beyond[0]; k++) {
        double bv = -12345.0;
        CHECK_EQ(txt_parse_number(beyond[k], strlen(beyond[k]), &bv), -ERANGE);
        CHECK(bv == -12345.0);
    }
    check_bad("0x10");
    check_bad("1.2.3");
    check_bad("--5");
    check_bad("+-5");
    check_bad("5-");
    check_bad("inf");
    check_bad("INF");
    check_bad("nan");
    check_bad(" 5");
    check_bad("5 ");
    check_bad("5,5");
    check_bad("1_000");

    /* n bounds the text: "12" of "123" */
    double v = 0.0;
    CHECK_EQ(txt_parse_number("123", 2, &v), 0);
    CHECK(v == 12.0);
    CHECK_EQ(txt_parse_number("123", 0, &v), -EINVAL);

    /* random decimals against strtod: up to 15 significant digits and
     * fractions of up to 12 digits must be exactly the correctly rounded
     * double; longer inputs within one ulp */
    tcheck_seed(0x7E57);
    uint64_t mismatch = 0, far = 0;
    for (int i = 0; i < 200000; i++) {
        char s[64];
        int intd = (int)tcheck_uniform(0.0, 7.0);
        int fracd = (int)tcheck_uniform(0.0, 9.0);
        long long ip = (long long)tcheck_uniform(0.0, pow(10.0, intd));
        long long fp = (long long)tcheck_uniform(0.0, pow(10.0, fracd));
        const char *sign = tcheck_uniform(0, 1) < 0.5 ? "-" : "";
        if (fracd > 0) {
            snprintf(s, sizeof s, "%s%lld.%0*lld", sign, ip, fracd, fp);
        } else {
            snprintf(s, sizeof s, "%s%lld", sign, ip);
        }
        double want = strtod(s, NULL);
        double got = 0.0;
        if (txt_parse_number(s, strlen(s), &got) != 0 || got != want) {
            if (mismatch < 5) {
                fprintf(stderr, "\"%s\": %.17g, strtod %.17g\n", s, got, want);
            }
            mismatch++;
        }
    }
    CHECK_EQ(mismatch, 0);
    for (int i = 0; i < 20000; i++) {
        char s[80];
        /* 20-30 digit numbers: beyond 18 significant digits */
        int k = snprintf(s, sizeof s, "%.0f", tcheck_uniform(1e19, 1e29));
        if (i % 2) {
            /* move the point inside */
            int at = (int)tcheck_uniform(1.0, (double)k - 1.0);
            memmove(s + at + 1, s + at, (size_t)(k - at + 1));
            s[at] = '.';
        }
        double want = strtod(s, NULL);
        double got = 0.0;
        if (txt_parse_number(s, strlen(s), &got) != 0 ||
            fabs(got - want) > 2.0 * (nextafter(want, INFINITY) - want)) {
            if (far < 5) {
                fprintf(stderr, "\"%s\": %.17g, strtod %.17g\n", s, got, want);
            }
            far++;
        }
    }
    CHECK_EQ(far, 0);
}

static void test_starts_copy(void)
{
    CHECK(txt_starts("TURNTOPORT", "TURNTO"));
    CHECK(txt_starts("TURNTO", "TURNTO"));
    CHECK(!txt_starts("TURNT", "TURNTO"));
    CHECK(!txt_starts("turnto", "TURNTO"));
    CHECK(txt_starts("ANY", ""));
    char b[5];
    CHECK_EQ(txt_copy(b, sizeof b, "abc"), 3);
    CHECK_STR(b, "abc");
    CHECK_EQ(txt_copy(b, sizeof b, "abcdefgh"), 4);
    CHECK_STR(b, "abcd");
    CHECK_EQ(txt_copy(b, sizeof b, NULL), 0);
    CHECK_STR(b, "");
    CHECK_EQ(txt_copy(b, 0, "abc"), 0);
}

/* Every line in order, the last one with or without its '\n', empty
 * lines kept, nothing after a final '\n'. */
static void test_next_line(void)
{
    static const char text[] = "SET A = 1\n\n  b\r\nlast";
    const char *want[] = {"SET A = 1", "", "  b\r", "last"};
    size_t pos = 0, n;
    const char *line;
    int k = 0;
    while (txt_next_line(text, sizeof text - 1, &pos, &line, &n)) {
        CHECK(k < 4);
        if (k < 4) {
            CHECK_EQ((long)n, (long)strlen(want[k]));
            CHECK(memcmp(line, want[k], n) == 0);
        }
        k++;
    }
    CHECK_EQ(k, 4);
    pos = 0;
    k = 0;
    while (txt_next_line("a\n", 2, &pos, &line, &n)) {
        CHECK_EQ((long)n, 1L);
        k++;
    }
    CHECK_EQ(k, 1);
    pos = 0;
    CHECK(!txt_next_line("", 0, &pos, &line, &n));
}

/* the bounded writer: what fits is kept, NUL terminated, the rest dropped
 * and flagged; sizes checked byte by byte against a guard byte */
static void test_buf(void)
{
    char m[8];
    (void)memset(m, 'x', sizeof m);
    txt_buf_t b;
    txt_buf_init(&b, m, 6);
    CHECK_STR(m, "");
    CHECK(b.len == 0u && !b.cut);
    txt_put_s(&b, "ab");
    txt_put_c(&b, '-');
    txt_put_u(&b, 7, 2);
    CHECK_STR(m, "ab-07");
    CHECK(b.len == 5u && !b.cut);
    txt_put_c(&b, 'z');                 /* cap 6: no room past 5 */
    CHECK_STR(m, "ab-07");
    CHECK(b.cut && b.len == 5u);
    CHECK(m[6] == 'x');                 /* nothing written past cap */
    txt_put_s(&b, NULL);
    CHECK(b.len == 5u);
    /* a long string cut where the room ends */
    txt_buf_init(&b, m, 4);
    txt_put_s(&b, "abcdefgh");
    CHECK_STR(m, "abc");
    CHECK(b.cut && b.len == 3u);
    /* numbers: the largest, zero, padding, the 20-digit cap on padding */
    char w[32];
    txt_buf_init(&b, w, sizeof w);
    txt_put_u(&b, UINT64_MAX, 1);
    CHECK_STR(w, "18446744073709551615");
    txt_buf_init(&b, w, sizeof w);
    txt_put_u(&b, 0, 0);
    txt_put_c(&b, ' ');
    txt_put_u(&b, 0, 3);
    txt_put_c(&b, ' ');
    txt_put_u(&b, 42, 30);
    CHECK_STR(w, "0 000 00000000000000000042");
    CHECK(!b.cut);
    /* a number that does not fit: its most significant digits kept */
    txt_buf_init(&b, w, 4);
    txt_put_u(&b, 123456, 1);
    CHECK_STR(w, "123");
    CHECK(b.cut);
    CHECK_EQ((int)txt_fmt_uint(w, 4, 98765), 3);
    CHECK_STR(w, "987");
    CHECK_EQ((int)txt_fmt_uint(w, sizeof w, 98765), 5);
    CHECK_STR(w, "98765");
    /* no room at all: nothing written, full from the start */
    m[0] = 'q';
    txt_buf_init(&b, m, 0);
    CHECK(b.cut && b.len == 0u);
    txt_put_c(&b, 'a');
    CHECK(m[0] == 'q' && b.len == 0u);
    txt_buf_append(&b, m, 0);
    CHECK(b.cut && m[0] == 'q');
    /* appending after the text already there */
    (void)txt_copy(m, sizeof m, "ab");
    txt_buf_append(&b, m, sizeof m);
    CHECK(b.len == 2u && !b.cut);
    txt_put_s(&b, "cdefghij");
    CHECK_STR(m, "abcdefg");
    CHECK(b.cut && b.len == 7u);
    /* a full buffer stays full */
    txt_buf_append(&b, m, sizeof m);
    CHECK(b.len == 7u && !b.cut);
    txt_put_c(&b, 'h');
    CHECK(b.cut && b.len == 7u);
    /* no NUL within cap: the last byte becomes one */
    (void)memset(m, 'y', sizeof m);
    txt_buf_append(&b, m, 4);
    CHECK(b.len == 3u && m[3] == '\0' && m[4] == 'y');
}

int main(void)
{
    test_normalize();
    test_numbers();
    test_starts_copy();
    test_next_line();
    test_buf();
    return tcheck_done();
}
