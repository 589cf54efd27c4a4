/* report_board.c - initial BIT's report on the board's console: what a
 * failed test saw (board.h). */
#include <stdint.h>
#include <string.h>

#include "bit.h"
#include "board.h"
#include "msg.h"

void board_print_bit_report(const bit_report_t *r)
{
    if ((r->bit_word & MSG_BW_REGISTER) != 0u) {
        board_con_printf("bit: register test: %u-bit walk, bit %u: wrote 0x%08lx%08lx read "
                         "0x%08lx%08lx\n",
                         r->reg_width, r->reg_index, (unsigned long)(r->reg_expected >> 32),
                         (unsigned long)r->reg_expected, (unsigned long)(r->reg_read >> 32),
                         (unsigned long)r->reg_read);
    }
    if ((r->bit_word & MSG_BW_ADDRESS) != 0u) {
        board_con_printf("bit: address test: %lu mismatches, first in %s at 0x%08lx: wrote "
                         "0x%08lx read 0x%08lx\n",
                         (unsigned long)r->mem_failures,
                         bit_region_name((bit_region_t)r->mem_region),
                         (unsigned long)r->mem_addr, (unsigned long)r->mem_expected,
                         (unsigned long)r->mem_read);
    }
    if ((r->bit_word & MSG_BW_ARITHMETIC) != 0u) {
        const char *what = r->arith_which == 0u ? "sin(30 deg)"
                           : r->arith_which == 1u ? "cos(60 deg)" : "sqrt(0.25)";
        double v = r->arith_value;
        if ((v > 1e-5 && v < 1e10) || (v < -1e-5 && v > -1e10)) {
            board_con_printf("bit: arithmetic test: %s gave %.17g, not 0.5\n", what, v);
        } else {
            /* a broken result may be any double: newlib's conversion of
             * huge or tiny ones takes more heap than the firmware has */
            uint64_t b;
            (void)memcpy(&b, &v, sizeof b);
            board_con_printf("bit: arithmetic test: %s gave IEEE-754 0x%08lx%08lx, not 0.5\n",
                             what, (unsigned long)(b >> 32), (unsigned long)b);
        }
    }
    if ((r->bit_word & MSG_BW_CHECKSUM) != 0u) {
        board_con_printf("bit: checksum test: %s (stored 0x%08lx, computed 0x%08lx)\n",
                         bit_crc_strerror(r->crc_status), (unsigned long)r->crc_stored,
                         (unsigned long)r->crc_computed);
    }
    board_con_printf("bit: %lu words marched, %lu bytes checksummed, BIT_WORD 0x%04x\n",
                     (unsigned long)r->mem_words, (unsigned long)r->crc_bytes, r->bit_word);
}

