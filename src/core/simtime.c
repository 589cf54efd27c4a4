/* simtime.c - the frame-counted clock (see simtime.h). */
#include "simtime.h"

#include <errno.h>
#include <stdatomic.h>

#include "exec.h"
#include "port_crit.h"

/* The frame now running, published by the frame context and read by every
 * context without the mask: a sequence lock. The writer (frame, masked, so
 * the link handler never sees it half done) makes the sequence odd, stores,
 * makes it even; a reader retries while it is odd or moved. Only a reader
 * the writer can preempt (the background) ever retries. Every field is an
 * atomic of 32 bits, lock-free on the Cortex-M3 as on the host. */
static atomic_uint s_seq;
static atomic_uint s_frame_lo, s_frame_hi, s_gmt;

void simtime_set_now(uint64_t frame, uint32_t gmt_ms)
{
    port_crit_t c = port_crit_enter();
    unsigned seq = atomic_load_explicit(&s_seq, memory_order_relaxed);
    atomic_store_explicit(&s_seq, seq + 1u, memory_order_relaxed);
    atomic_thread_fence(memory_order_release);
    atomic_store_explicit(&s_frame_lo, (unsigned)(frame & 0xFFFFFFFFu), memory_order_relaxed);
    atomic_store_explicit(&s_frame_hi, (unsigned)(frame >> 32), memory_order_relaxed);
    atomic_store_explicit(&s_gmt, gmt_ms, memory_order_relaxed);
    atomic_store_explicit(&s_seq, seq + 2u, memory_order_release);
    port_crit_exit(c);
}

void simtime_now(uint64_t *frame, uint32_t *gmt_ms)
{
    for (;;) {
        unsigned s1 = atomic_load_explicit(&s_seq, memory_order_acquire);
        unsigned lo = atomic_load_explicit(&s_frame_lo, memory_order_relaxed);
        unsigned hi = atomic_load_explicit(&s_frame_hi, memory_order_relaxed);
        unsigned gmt = atomic_load_explicit(&s_gmt, memory_order_relaxed);
        atomic_thread_fence(memory_order_acquire);
        unsigned s2 = atomic_load_explicit(&s_seq, memory_order_relaxed);
        if ((s1 & 1u) == 0u && s1 == s2) {
            *frame = ((uint64_t)hi << 32) | lo;
            *gmt_ms = gmt;
            return;
        }
    }
}

double simtime_s(uint64_t frame)
{
    /* n * 2560 us is exact in 64 bits; one rounding in the division */
    const uint64_t us = frame * EXEC_FRAME_US;
    return (double)us / 1e6;
}

uint64_t simtime_us(uint64_t frame)
{
    return frame * EXEC_FRAME_US;
}

uint32_t simtime_gmt_ms(uint32_t gmt0_ms, uint64_t frame)
{
    uint64_t t_ms = (frame * EXEC_FRAME_US + 500u) / 1000u;
    return (uint32_t)(((uint64_t)gmt0_ms + t_ms) % SIMTIME_DAY_MS);
}

uint64_t simtime_frames(double seconds)
{
    if (!(seconds > 0.0)) {
        return 0;
    }
    const double frames = seconds * 1e6 / (double)EXEC_FRAME_US + 0.5;
    return (uint64_t)frames;
}

static char *put_num(char *p, uint32_t v, int digits)
{
    for (int i = digits - 1; i >= 0; i--) {
        p[i] = (char)('0' + v % 10u);
        v /= 10u;
    }
    return p + digits;
}

char *simtime_fmt_gmt(uint32_t ms, char *buf, size_t len)
{
    if (len < 13u) {
        if (len > 0u) {
            buf[0] = '\0';
        }
        return buf;
    }
    ms %= SIMTIME_DAY_MS;
    char *p = buf;
    p = put_num(p, ms / 3600000u, 2);
    *p++ = ':';
    p = put_num(p, ms / 60000u % 60u, 2);
    *p++ = ':';
    p = put_num(p, ms / 1000u % 60u, 2);
    *p++ = '.';
    p = put_num(p, ms % 1000u, 3);
    *p = '\0';
    return buf;
}

static int get_num(const char **s, int digits, uint32_t *out)
{
    uint32_t v = 0;
    for (int i = 0; i < digits; i++) {
        char c = (*s)[i];
        if (c < '0' || c > '9') {
            return -EINVAL;
        }
        v = v * 10u + ((uint32_t)c - (uint32_t)'0');   /* c is '0'..'9' */
    }
    *s += digits;
    *out = v;
    return 0;
}

int simtime_parse_gmt(const char *s, uint32_t *ms_of_day)
{
    uint32_t h, m, sec, frac = 0;
    if (s == NULL || get_num(&s, 2, &h) != 0 || *s != ':') {
        return -EINVAL;
    }
    s++;
    if (get_num(&s, 2, &m) != 0 || *s != ':') {
        return -EINVAL;
    }
    s++;
    if (get_num(&s, 2, &sec) != 0) {
        return -EINVAL;
    }
    if (*s == '.') {
        s++;
        if (get_num(&s, 3, &frac) != 0) {
            return -EINVAL;
        }
    }
    if (*s != '\0' || h > 23u || m > 59u || sec > 59u) {
        return -EINVAL;
    }
    *ms_of_day = ((h * 60u + m) * 60u + sec) * 1000u + frac;
    return 0;
}
