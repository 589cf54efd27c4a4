/* txt.h - the lexical rules shared by the command language and the parameter
 * file (operator.md 2, 4): case folded, blanks and tabs ignored everywhere,
 * decimal numbers with optional sign and fraction. No stdio, no allocation:
 * usable in frame context. */
#ifndef TXT_H
#define TXT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* Copy src[0..n) into dst (capacity cap, NUL terminated), dropping blanks,
 * tabs, CR and LF and folding letters to upper case.
 * Returns the length written, or -ENOSPC if it does not fit. */
int txt_normalize(const char *src, size_t n, char *dst, size_t cap);
/* Parse a whole decimal number: [+|-] digits [. digits] | [+|-] . digits,
 * optionally followed by an exponent e|E [+|-] digits (a number the
 * operator writes as 1e3 is a number). No hex, no inf/nan. Returns 0,
 * -EINVAL (not a number) or -ERANGE (a number no double holds: beyond
 * 1.8e308, or a non-zero value below 2.2e-308). */
int txt_parse_number(const char *s, size_t n, double *out);
/* True if s begins with the given (upper case) prefix. */
bool txt_starts(const char *s, const char *prefix);
/* The line of text[0..len) that starts at *pos (its '\n' not included):
 * sets *line and *n and moves *pos past the '\n'. False once *pos >= len.
 * A script and the parameter file walk their lines with it. */
bool txt_next_line(const char *text, size_t len, size_t *pos, const char **line, size_t *n);
/* The one bounded text writer of the firmware (cmd replies, NMEA
 * sentences, the acceptance run's evidence): appends to p[0..cap), keeps
 * p NUL terminated and len below cap. What does not fit is dropped and
 * `cut` set: a caller that may not send a truncated text (NMEA) checks it,
 * the others keep what fits. No stdio: usable in frame context. */
typedef struct {
    char *p;
    size_t cap;     /* bytes of p, the NUL included */
    size_t len;     /* characters held: below cap (0 if cap is 0) */
    bool cut;       /* something did not fit */
} txt_buf_t;

/* An empty writer over p: p[0] = '\0' (nothing is written if cap is 0:
 * the writer is then full from the start). */
void txt_buf_init(txt_buf_t *b, char *p, size_t cap);
/* A writer that goes on after the text p already holds (its NUL within
 * cap; if there is none, p[cap - 1] becomes the NUL). */
void txt_buf_append(txt_buf_t *b, char *p, size_t cap);
void txt_put_c(txt_buf_t *b, char c);
/* s up to its NUL (NULL: nothing). */
void txt_put_s(txt_buf_t *b, const char *s);
/* v in decimal, at least min_digits digits (zero padded, at most 20). */
void txt_put_u(txt_buf_t *b, uint64_t v, unsigned min_digits);

/* Bounded copy, always NUL terminated (cap > 0). Returns the length. */
size_t txt_copy(char *dst, size_t cap, const char *src);
/* v in decimal, NUL terminated (cap > 0; truncated to what fits, most
 * significant digits first). Returns the length written. */
size_t txt_fmt_uint(char *dst, size_t cap, uint64_t v);

#endif
