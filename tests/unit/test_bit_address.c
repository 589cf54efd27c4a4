/* test_bit_address.c - initial BIT address test with a cell that does not
 * hold what was written: the test-only injector (bit/inject/bit_inject.c,
 * fault 2) flips bit 20 of the 4th word of the test area's block 1 after a
 * march element wrote it. The march itself sees it, reports the word, and
 * still restores every word it touched; no other test fails. */
#define BIT_INJECT 2
#include "../../bit/inject/bit_inject.c"

#include <string.h>

#include "alert.h"
#include "evt.h"
#include "ins.h"
#include "msg.h"
#include "tcheck.h"

static uint32_t s_bss_canary[100];

int main(void)
{
    for (unsigned i = 0; i < 100; i++) {
        s_bss_canary[i] = 0xa5a5a5a5u ^ i;
    }
    uintptr_t tb, te;
    bit_region_bounds(BIT_REGION_TEST_AREA, &tb, &te);
    volatile uint32_t *ta = (volatile uint32_t *)tb;
    for (uintptr_t i = 0; i < (te - tb) / 4u; i++) {
        ta[i] = 0x10000000u + (uint32_t)i;
    }

    bit_report_t rep;
    uint16_t w = bit_run(&rep);
    CHECK((w & MSG_BW_ADDRESS) != 0);
    CHECK_EQ(w & (MSG_BW_REGISTER | MSG_BW_ARITHMETIC), 0);
    CHECK_EQ(rep.mem_region, BIT_REGION_TEST_AREA);
    /* block 1 of the test area starts 32 words in; its 4th word */
    CHECK_EQ(rep.mem_addr, tb + (32u + 3u) * 4u);
    CHECK_EQ(rep.mem_expected, 0x00000000u);
    CHECK_EQ(rep.mem_read, 1u << 20);
    /* read once per background */
    CHECK_EQ(rep.mem_failures, 2);

    int same = 1;
    for (uintptr_t i = 0; i < (te - tb) / 4u; i++) {
        same &= ta[i] == 0x10000000u + (uint32_t)i;
    }
    CHECK(same);
    int canary = 1;
    for (unsigned i = 0; i < 100; i++) {
        canary &= s_bss_canary[i] == (0xa5a5a5a5u ^ i);
    }
    CHECK(canary);

    ins_config_t cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.sea_state = 3;
    cfg.ignore_bit = true;
    CHECK_EQ(ins_init(&cfg, (uint16_t)(w & ~MSG_BW_CHECKSUM), NULL), 0);
    evt_t e;
    CHECK(evt_pop(&e) && e.kind == EVT_ALERT && e.code == ALERT_IBIT_ADDRESS);
    CHECK(evt_pop(&e) && e.kind == EVT_ALERT && e.code == ALERT_PARAM_INIT_COMPLETE);
    CHECK_EQ(ins_status_word() & MSG_ST_IBIT_PASSED, 0);
    return tcheck_done();
}
