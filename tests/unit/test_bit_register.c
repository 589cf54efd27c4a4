/* test_bit_register.c - initial BIT register test with a stuck bit: the
 * test-only injector of the BIT variants (bit/inject/bit_inject.c, fault 1:
 * bit 12 of the 32-bit working variable flips after the walking one at
 * position 7 is stored) makes the register test - and only it - fail, with
 * the failing pattern reported, and ins_init raises its alert and refuses
 * to start unless told to ignore BIT. */
#define BIT_INJECT 1
#include "../../bit/inject/bit_inject.c"

#include <string.h>

#include "alert.h"
#include "evt.h"
#include "ins.h"
#include "msg.h"
#include "tcheck.h"

int main(void)
{
    bit_report_t rep;
    uint16_t w = bit_run(&rep);
    CHECK((w & MSG_BW_REGISTER) != 0);
    CHECK_EQ(w & (MSG_BW_ADDRESS | MSG_BW_ARITHMETIC), 0);
    CHECK_EQ(rep.reg_width, 32);
    CHECK_EQ(rep.reg_index, 7);
    CHECK_EQ(rep.reg_expected, 1u << 7);
    CHECK_EQ(rep.reg_read, (1u << 7) | (1u << 12));
    CHECK_EQ(bit_register_test(NULL), MSG_BW_REGISTER);

    ins_config_t cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.sea_state = 3;
    CHECK_EQ(ins_init(&cfg, (uint16_t)(w & ~MSG_BW_CHECKSUM), NULL), INS_E_BIT);
    evt_t e;
    CHECK(evt_pop(&e) && e.kind == EVT_ALERT && e.code == ALERT_IBIT_REGISTER);
    CHECK(!evt_pop(&e));
    return tcheck_done();
}
