/* bit_priv.h - state shared by the files of bit/ (not a public interface). */
#ifndef BIT_PRIV_H
#define BIT_PRIV_H

#include <stdint.h>

#include "bit.h"

#define BIT_BLOCK_WORDS 32u         /* march block: backed up, tested, restored */
#define BIT_ADDR_SLOTS 40u          /* address-line test: offset 0 and 2^k words */

/* Everything the BIT writes while it runs, in one object that the march
 * leaves alone (the BIT's own working state, operator.md 6). */
typedef struct {
    volatile uint8_t v8;
    volatile uint16_t v16;
    volatile uint32_t v32;
    volatile uint32_t live[8];
    volatile uint64_t v64;
    volatile double arith_in[3];
    volatile uint32_t backup[BIT_BLOCK_WORDS];
    volatile uint32_t addr_backup[BIT_ADDR_SLOTS];
    volatile uintptr_t addr_slot[BIT_ADDR_SLOTS];
} bit_state_t;

extern bit_state_t bit_state;
/* The dedicated test area (a global: the board's linker script places its
 * section, .bss.bit_test_area, in a RAM region of its own). */
extern uint32_t bit_test_area[BIT_TEST_AREA_BYTES / 4u];

#endif
