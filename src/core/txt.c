/* txt.c - lexical rules (see txt.h). */
#include "txt.h"

#include <errno.h>
#include <float.h>
#include <stdint.h>

int txt_normalize(const char *src, size_t n, char *dst, size_t cap)
{
    size_t k = 0;
    if (cap == 0u) {
        return -ENOSPC;
    }
    for (size_t i = 0; i < n && src[i] != '\0'; i++) {
        char c = src[i];
        if (c == ' ' || c == '\t' || c == '\r' || c == '\n') {
            continue;
        }
        if (c >= 'a' && c <= 'z') {
            c += 'A' - 'a';
        }
        if (k + 1u >= cap) {
            dst[0] = '\0';
            return -ENOSPC;
        }
        dst[k++] = c;
    }
    dst[k] = '\0';
    return (int)k;
}

/* 10^(2^k), k = 0..8: exact up to 1e16, correctly rounded beyond */
static const double k_p10_bin[] = {1e1, 1e2, 1e4, 1e8, 1e16, 1e32, 1e64, 1e128, 1e256};

static const double k_p10[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8,
                               1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                               1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

/* v * 10^scale: one exact power (one rounding: correctly rounded for an
 * exact v) up to 10^22, else by binary powers, one rounding a factor. */
static double scale10(double v, int scale)
{
    if (scale >= -22 && scale <= 22) {
        return scale < 0 ? v / k_p10[-scale] : v * k_p10[scale];
    }
    bool down = scale < 0;
    unsigned e = (unsigned)(down ? -scale : scale);
    unsigned k = 0;
    while (e != 0u && k < sizeof k_p10_bin / sizeof k_p10_bin[0]) {
        if ((e & 1u) != 0u) {
            v = down ? v / k_p10_bin[k] : v * k_p10_bin[k];
        }
        k++;
        e >>= 1;
    }
    return v;
}

/* The exponent of s[i..n) after 'e' or 'E': an optional sign, at least one
 * digit; added to *scale. Returns 0, -EINVAL or -ERANGE (a non-zero value
 * certainly beyond a double). */
static int parse_exponent(const char *s, size_t i, size_t n, bool nonzero, int *scale)
{
    bool eneg = false;
    if (i < n && (s[i] == '+' || s[i] == '-')) {
        eneg = s[i] == '-';
        i++;
    }
    if (i == n) {
        return -EINVAL;
    }
    long ex = 0;
    for (; i < n; i++) {
        if (s[i] < '0' || s[i] > '9') {
            return -EINVAL;
        }
        if (ex < 100000) {
            ex = ex * 10 + (s[i] - '0');
        }
    }
    long total = (long)*scale + (eneg ? -ex : ex);
    if (nonzero && (total > 400 || total < -400)) {
        return -ERANGE;      /* certainly beyond a double, either way */
    }
    *scale = (int)total;
    return 0;
}

int txt_parse_number(const char *s, size_t n, double *out)
{
    size_t i = 0;
    bool neg = false;
    if (n == 0u) {
        return -EINVAL;
    }
    if (s[0] == '+' || s[0] == '-') {
        neg = s[0] == '-';
        i++;
    }
    /* Accumulate up to 18 significant digits in an integer, then scale
     * once: exact for every input the command language needs. */
    uint64_t mant = 0;
    int sig = 0, scale = 0, digits = 0;
    bool dot = false;
    for (; i < n; i++) {
        char c = s[i];
        if (c == '.') {
            if (dot) {
                return -EINVAL;
            }
            dot = true;
            continue;
        }
        if (c == 'e' || c == 'E') {
            break;
        }
        if (c < '0' || c > '9') {
            return -EINVAL;
        }
        digits++;
        if (sig < 18) {
            if (mant != 0u || c != '0') {
                sig++;
            }
            mant = mant * 10u + ((uint64_t)c - (uint64_t)'0');   /* c is '0'..'9' */
            if (dot) {
                scale--;
            }
        } else if (!dot) {
            scale++;
        } else { /* otherwise nothing to do */ }
    }
    if (digits == 0) {
        return -EINVAL;
    }
    if (i < n) {
        int rc = parse_exponent(s, i + 1u, n, mant != 0u, &scale);
        if (rc != 0) {
            return rc;
        }
    }
    double v = scale10((double)mant, scale);
    /* a number, but one no double holds: too large, or a non-zero value
     * that underflows (below the smallest normal double) */
    if (mant != 0u && (v > DBL_MAX || v < DBL_MIN)) {
        return -ERANGE;
    }
    *out = neg ? -v : v;
    return 0;
}

bool txt_starts(const char *s, const char *prefix)
{
    while (*prefix != '\0') {
        if (*s++ != *prefix++) {
            return false;
        }
    }
    return true;
}

size_t txt_copy(char *dst, size_t cap, const char *src)
{
    txt_buf_t b;
    txt_buf_init(&b, dst, cap);
    txt_put_s(&b, src);
    return b.len;
}

bool txt_next_line(const char *text, size_t len, size_t *pos, const char **line, size_t *n)
{
    if (*pos >= len) {
        return false;
    }
    size_t end = *pos;
    while (end < len && text[end] != '\n') {
        end++;
    }
    *line = text + *pos;
    *n = end - *pos;
    *pos = end + 1u;
    return true;
}

size_t txt_fmt_uint(char *dst, size_t cap, uint64_t v)
{
    txt_buf_t b;
    txt_buf_init(&b, dst, cap);
    txt_put_u(&b, v, 1u);
    return b.len;
}

/* ---- the bounded writer ---- */

void txt_buf_init(txt_buf_t *b, char *p, size_t cap)
{
    b->p = p;
    b->cap = cap;
    b->len = 0;
    b->cut = (cap == 0u);
    if (cap > 0u) {
        p[0] = '\0';
    }
}

void txt_buf_append(txt_buf_t *b, char *p, size_t cap)
{
    b->p = p;
    b->cap = cap;
    b->len = 0;
    b->cut = (cap == 0u);
    if (cap > 0u) {
        while (b->len + 1u < cap && p[b->len] != '\0') {
            b->len++;
        }
        p[b->len] = '\0';
    }
}

void txt_put_c(txt_buf_t *b, char c)
{
    if (b->len + 1u < b->cap) {
        b->p[b->len] = c;
        b->len++;
        b->p[b->len] = '\0';
    } else {
        b->cut = true;
    }
}

void txt_put_s(txt_buf_t *b, const char *s)
{
    if (s != NULL) {
        for (size_t i = 0; s[i] != '\0' && !b->cut; i++) {
            txt_put_c(b, s[i]);
        }
    }
}

void txt_put_u(txt_buf_t *b, uint64_t v, unsigned min_digits)
{
    char rev[20];
    size_t n = 0;
    do {
        const uint64_t digit = v % 10u;
        rev[n] = (char)('0' + (int)digit);
        n++;
        v /= 10u;
    } while (v != 0u && n < sizeof rev);
    while (n < (size_t)min_digits && n < sizeof rev) {
        rev[n] = '0';
        n++;
    }
    while (n > 0u) {
        n--;
        txt_put_c(b, rev[n]);
    }
}
