/* port_test.c - port headers for the tests (see test_port.h). */
#include <errno.h>
#include <string.h>
#include <time.h>

#include "port_clock.h"
#include "port_crit.h"
#include "port_link.h"
#include "test_port.h"

/* ---- crit ---- */
static int s_depth;

port_crit_t port_crit_enter(void)
{
    s_depth++;
    return 0;
}

void port_crit_exit(port_crit_t saved)
{
    (void)saved;
    s_depth--;
}

int test_crit_depth(void)
{
    return s_depth;
}

/* ---- clock ---- */
static uint32_t s_gmt;

uint64_t port_clock_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

uint64_t port_cycles(void)
{
    return port_clock_ns();
}

double port_cycles_per_us(void)
{
    return 1000.0;
}

int port_gmt_ms_now(uint32_t *ms)
{
    *ms = s_gmt;
    return 0;
}

void test_clock_set_gmt(uint32_t ms)
{
    s_gmt = ms;
}

static void (*s_yield_hook)(void);

void port_yield(void)
{
    if (s_yield_hook != NULL) {
        s_yield_hook();
    }
}

void test_set_yield_hook(void (*fn)(void))
{
    s_yield_hook = fn;
}

/* ---- link: loopback ---- */
#define CAP (1u << 20)
static uint8_t s_out[CAP];
static size_t s_out_n;
static size_t s_room = (size_t)-1;
static bool s_absent;
static int s_write_err;
static char s_spec[64] = "loop";

int port_link_open(const char *spec)
{
    if (spec == NULL || (strcmp(spec, "loop") != 0 && strcmp(spec, "none") != 0)) {
        return -EINVAL;
    }
    strncpy(s_spec, spec, sizeof s_spec - 1);
    s_out_n = 0;
    s_room = (size_t)-1;
    s_absent = false;
    s_write_err = 0;
    return 0;
}

void port_link_close(void)
{
}

int port_link_write(const uint8_t *buf, size_t len)
{
    if (s_absent) {
        return -ENOTCONN;
    }
    if (s_write_err != 0) {
        return s_write_err;
    }
    size_t n = len;
    if (n > s_room) {
        n = s_room;
    }
    if (n > CAP - s_out_n) {
        n = CAP - s_out_n;
    }
    memcpy(s_out + s_out_n, buf, n);
    s_out_n += n;
    if (s_room != (size_t)-1) {
        s_room -= n;
    }
    return (int)n;
}

void port_link_service(void)
{
    pio_tx_kick();      /* as the host and board ports: queued words go out */
}

void port_link_poll(void)
{
}

const char *port_link_describe(void)
{
    return s_spec;
}

size_t test_link_take(uint8_t *out, size_t max)
{
    size_t n = s_out_n < max ? s_out_n : max;
    memcpy(out, s_out, n);
    memmove(s_out, s_out + n, s_out_n - n);
    s_out_n -= n;
    return n;
}

size_t test_link_pending(void)
{
    return s_out_n;
}

void test_link_inject(const uint8_t *bytes, size_t n)
{
    port_crit_t c = port_crit_enter();
    pio_rx_isr(bytes, n);
    port_crit_exit(c);
}

void test_link_set_capacity(size_t n)
{
    s_room = n;
}

void test_link_set_absent(bool absent)
{
    s_absent = absent;
}

void test_link_set_write_error(int err)
{
    s_write_err = err;
}
