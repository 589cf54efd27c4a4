/* test_bit_arithmetic.c - initial BIT arithmetic test with a wrong input:
 * the test-only injector (bit/inject/bit_inject.c, fault 3) makes the sine's
 * volatile input read 31 degrees; the computed sine is compared with 0.5
 * and fails, and only this test fails. */
#define BIT_INJECT 3
#include "../../bit/inject/bit_inject.c"

#include <math.h>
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
    CHECK((w & MSG_BW_ARITHMETIC) != 0);
    CHECK_EQ(w & (MSG_BW_REGISTER | MSG_BW_ADDRESS), 0);
    CHECK_EQ(rep.arith_which, 0);
    CHECK_NEAR(rep.arith_value, sin(31.0 * 3.14159265358979323846 / 180.0), 1e-15);

    ins_config_t cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.sea_state = 3;
    CHECK_EQ(ins_init(&cfg, (uint16_t)(w & ~MSG_BW_CHECKSUM), NULL), INS_E_BIT);
    evt_t e;
    CHECK(evt_pop(&e) && e.kind == EVT_ALERT && e.code == ALERT_IBIT_ARITHMETIC);
    return tcheck_done();
}
