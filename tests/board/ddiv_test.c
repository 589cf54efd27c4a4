/* ddiv_test.c - a test image for the board (cmake/board.cmake:
 * ins_ddiv_test.elf, run by tests/board/ddiv.sh): the firmware's double
 * division (drivers/board/ddiv_board.c, __wrap___aeabi_ddiv) against
 * libgcc's (__real___aeabi_ddiv) on the board itself, bit for bit, over
 * classes of operands that reach every path: random bit patterns (every
 * exponent, zeros, subnormals, infinities, NaNs), random normal numbers of
 * moderate range, significands of few or many set bits, exact quotients,
 * quotients at the edges of overflow and underflow, and the firmware's own
 * divisions (message encodings, frame times). Prints the count of
 * differences (the first ones in full) and the instructions per division
 * of both; exit status 0 when none differ. */
#include <stdint.h>
#include <string.h>

#include "board.h"

double __wrap___aeabi_ddiv(double a, double b);
double __real___aeabi_ddiv(double a, double b);

static uint64_t s_x = 0x9E3779B97F4A7C15ull;

static uint64_t rnd(void)
{
    s_x ^= s_x >> 12;
    s_x ^= s_x << 25;
    s_x ^= s_x >> 27;
    return s_x * 2685821657736338717ull;
}

static double from_bits(uint64_t b)
{
    double d;
    memcpy(&d, &b, sizeof d);
    return d;
}

static uint64_t to_bits(double d)
{
    uint64_t b;
    memcpy(&b, &d, sizeof b);
    return b;
}

/* a normal double of exponent in [e0, e1] (unbiased), random significand */
static double normal(int e0, int e1)
{
    uint64_t e = (uint64_t)(e0 + (int)(rnd() % (uint64_t)(e1 - e0 + 1)) + 1023);
    return from_bits((rnd() & 0x800fffffffffffffull) | e << 52);
}

/* significand with few (or, inverted, many) bits set */
static double sparse(int e0, int e1)
{
    uint64_t m = 0;
    int n = 1 + (int)(rnd() % 4);
    for (int i = 0; i < n; i++) {
        m |= 1ull << (rnd() % 52);
    }
    if (rnd() & 1) {
        m = ~m & 0x000fffffffffffffull;
    }
    uint64_t e = (uint64_t)(e0 + (int)(rnd() % (uint64_t)(e1 - e0 + 1)) + 1023);
    return from_bits((rnd() & 0x8000000000000000ull) | e << 52 | m);
}

static unsigned long s_tests, s_differ;

static void one(double a, double b)
{
    uint64_t q = to_bits(__wrap___aeabi_ddiv(a, b));
    uint64_t r = to_bits(__real___aeabi_ddiv(a, b));
    s_tests++;
    if (q != r) {
        if (s_differ < 10) {
            uint64_t ba = to_bits(a), bb = to_bits(b);
            board_con_printf("ddiv: %08lx%08lx / %08lx%08lx: %08lx%08lx, libgcc %08lx%08lx\n",
                             (unsigned long)(ba >> 32), (unsigned long)ba,
                             (unsigned long)(bb >> 32), (unsigned long)bb,
                             (unsigned long)(q >> 32), (unsigned long)q,
                             (unsigned long)(r >> 32), (unsigned long)r);
        }
        s_differ++;
    }
}

int main(void)
{
    board_console_init();
    for (int i = 0; i < 200000; i++) {
        one(from_bits(rnd()), from_bits(rnd()));                /* anything */
    }
    for (int i = 0; i < 400000; i++) {
        one(normal(-60, 60), normal(-60, 60));
    }
    for (int i = 0; i < 100000; i++) {
        one(sparse(-60, 60), sparse(-60, 60));
        one(sparse(-60, 60), normal(-60, 60));
        one(normal(-60, 60), sparse(-60, 60));
    }
    for (int i = 0; i < 100000; i++) {
        /* exact quotients: b times a small integer, by b */
        double b = normal(-30, 30), k = (double)(1 + rnd() % 100000);
        one(b * k, b);
        one(b * k, k);
    }
    for (int i = 0; i < 100000; i++) {
        /* results near the largest and the smallest normal number */
        one(normal(1000, 1023), normal(-24, 0));
        one(normal(-1022, -1000), normal(0, 24));
        one(normal(-1022, -1010), normal(-1022, -1010));
    }
    for (int i = 0; i < 100000; i++) {
        /* the firmware's: angles / LSBs, frame times */
        one(normal(-20, 9), 360.0 / 65536.0);
        one(normal(-20, 9), 360.0 / 4294967296.0);
        one((double)(rnd() % 100000000000ull * 2560u), 1e6);
        one(normal(-10, 10), normal(-10, 10) + 2.0);
    }
    /* special operands and results, each a few ways */
    static const double k_special[] = {0.0, -0.0, 1.0, -1.0, 3.0, 0.1, 1e308, 1.7976931348623157e308,
                                       2.2250738585072014e-308, 4.9e-324, 1e-310};
    for (size_t i = 0; i < sizeof k_special / sizeof k_special[0]; i++) {
        for (size_t j = 0; j < sizeof k_special / sizeof k_special[0]; j++) {
            one(k_special[i], k_special[j]);
        }
        one(k_special[i], from_bits(0x7ff0000000000000ull));
        one(from_bits(0x7ff0000000000000ull), k_special[i]);
        one(k_special[i], from_bits(0x7ff8000000000000ull));
    }
    /* instructions per division (the stopwatch counts cycles: under QEMU's
     * -icount, 1.6 cycles an instruction at shift=6) */
    static double da[256], db[256];
    for (int i = 0; i < 256; i++) {
        da[i] = normal(-20, 20);
        db[i] = normal(-20, 20);
    }
    volatile double sink = 0.0;
    board_stopwatch_start();
    for (int r = 0; r < 16; r++) {
        for (int i = 0; i < 256; i++) {
            sink = __wrap___aeabi_ddiv(da[i], db[i]);
        }
    }
    uint32_t c_wrap = board_stopwatch_cycles();
    board_stopwatch_start();
    for (int r = 0; r < 16; r++) {
        for (int i = 0; i < 256; i++) {
            sink = __real___aeabi_ddiv(da[i], db[i]);
        }
    }
    uint32_t c_real = board_stopwatch_cycles();
    (void)sink;
    board_con_printf("ddiv: %lu divisions, %lu differ from libgcc's\n", s_tests, s_differ);
    board_con_printf("ddiv: cycles per division (with the loop): this %lu, libgcc %lu\n",
                     (unsigned long)(c_wrap / 4096u), (unsigned long)(c_real / 4096u));
    return s_differ == 0 ? 0 : 1;
}
