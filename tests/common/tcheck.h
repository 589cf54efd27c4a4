/* tcheck.h - the tests' checks: each failure prints file:line and the values;
 * tcheck_done() fails a test that checked nothing. */
#ifndef TCHECK_H
#define TCHECK_H

#include <stdint.h>

void tcheck_fail(const char *file, int line, const char *fmt, ...);
void tcheck_pass(void);
int tcheck_done(void);          /* main's return value */
uint64_t tcheck_count(void);
/* Deterministic pseudo-random numbers for "random times". */
double tcheck_uniform(double lo, double hi);
void tcheck_seed(uint64_t seed);

#define CHECK(c) \
    ((c) ? tcheck_pass() : tcheck_fail(__FILE__, __LINE__, "%s", #c))
#define CHECK_NEAR(a, b, tol)                                                    \
    do {                                                                         \
        double a_ = (a), b_ = (b), t_ = (tol);                                   \
        if (a_ - b_ <= t_ && b_ - a_ <= t_) {                                    \
            tcheck_pass();                                                       \
        } else {                                                                 \
            tcheck_fail(__FILE__, __LINE__, "%s = %.17g, %s = %.17g, |d| > %g", \
                        #a, a_, #b, b_, t_);                                     \
        }                                                                        \
    } while (0)
#define CHECK_EQ(a, b)                                                          \
    do {                                                                        \
        long long a_ = (long long)(a), b_ = (long long)(b);                     \
        if (a_ == b_) {                                                         \
            tcheck_pass();                                                      \
        } else {                                                                \
            tcheck_fail(__FILE__, __LINE__, "%s = %lld (0x%llx), %s = %lld (0x%llx)", \
                        #a, a_, (unsigned long long)a_, #b, b_, (unsigned long long)b_); \
        }                                                                       \
    } while (0)
#define CHECK_STR(a, b)                                                         \
    do {                                                                        \
        const char *a_ = (a), *b_ = (b);                                        \
        if (a_ != 0 && b_ != 0 && strcmp(a_, b_) == 0) {                        \
            tcheck_pass();                                                      \
        } else {                                                                \
            tcheck_fail(__FILE__, __LINE__, "%s = \"%s\", %s = \"%s\"", #a,     \
                        a_ ? a_ : "(null)", #b, b_ ? b_ : "(null)");            \
        }                                                                       \
    } while (0)

#endif
