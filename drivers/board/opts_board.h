/* opts_board.h - the firmware's options (private to drivers/board): the
 * semihosting command line (QEMU -append "..."), the host program's options
 * where they make sense on the board. */
#ifndef OPTS_BOARD_H
#define OPTS_BOARD_H

#include <stdint.h>

typedef struct {
    int sea_state;
    const char *params;          /* a host file, read by semihosting */
    uint32_t gmt0_ms;            /* default 00:00:00: the board has no clock */
    double duration_s;           /* default: until QUIT */
    uint32_t trace_every;        /* trace rows on the console, "TRACE " + the row */
    int trace_exact;
    int ignore_bit;
    int quiet;
    int fault_test;              /* tests only: read unmapped memory after start-up */
} opts_board_t;

/* Read and check the command line into o (defaults first); --help prints
 * the usage and exits. Returns 0, or -1 after saying what is wrong. */
int opts_board_parse(opts_board_t *o);
void opts_board_usage(void);

#endif
