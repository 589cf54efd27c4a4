/* test_port.h - the test implementation of the port headers: no real time,
 * no devices. The link is an in-process loopback: what the INS writes is
 * captured for the test to read; what the test injects goes through the
 * receive handler exactly as bytes from a peer would. */
#ifndef TEST_PORT_H
#define TEST_PORT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/* Bytes the INS has written since the last take (up to max). */
size_t test_link_take(uint8_t *out, size_t max);
size_t test_link_pending(void);
/* Deliver bytes to the INS receive handler (pio_rx_isr), as the link
 * interrupt would. */
void test_link_inject(const uint8_t *bytes, size_t n);
/* Make the peer refuse output (full), or accept at most n more bytes. */
void test_link_set_capacity(size_t n_or_max);
/* No peer reads (a FIFO with no reader): writes answer -ENOTCONN. */
void test_link_set_absent(bool absent);
/* Every write fails with this negative errno (0: writes work again). */
void test_link_set_write_error(int err);
/* port_yield() calls fn (NULL: nothing), so that a producer waiting for
 * room in virtual time can be given a background that drains. */
void test_set_yield_hook(void (*fn)(void));
/* Critical-section nesting depth (0 when balanced). */
int test_crit_depth(void);
/* port_gmt_ms_now() answers this. */
void test_clock_set_gmt(uint32_t ms_of_day);

#endif
