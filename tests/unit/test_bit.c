/* test_bit.c - initial BIT without faults: every test passes in a healthy
 * process, the march leaves every global as it was, the CRC-32 and the
 * reference record behave as bit.h says, and ins_init turns BIT_WORD into
 * the alerts of operator.md 6. (This test program is not stamped by
 * elfcrc: its checksum test must say so. The stamped pass is checked on
 * the real program by tests/e2e/bit_checksum.sh.) */
#include <string.h>

#include "alert.h"
#include "bit.h"
#include "evt.h"
#include "ins.h"
#include "msg.h"
#include "tcheck.h"

extern const char __executable_start[];

/* globals of every kind the march walks over */
static uint32_t s_bss_canary[300];
static uint32_t s_data_canary[5] = {0xdeadbeefu, 0x01234567u, 0x89abcdefu, 0u, 0xffffffffu};
static const uint8_t k_covered[64] = {1, 2, 3, 4, 5, 6, 7, 8, 9};

static void fill_canary(void)
{
    for (unsigned i = 0; i < 300; i++) {
        s_bss_canary[i] = 0x9e3779b9u * (i + 1u);
    }
}

static int canary_ok(void)
{
    for (unsigned i = 0; i < 300; i++) {
        if (s_bss_canary[i] != 0x9e3779b9u * (i + 1u)) {
            return 0;
        }
    }
    return s_data_canary[0] == 0xdeadbeefu && s_data_canary[2] == 0x89abcdefu &&
           s_data_canary[4] == 0xffffffffu;
}

static void test_crc32(void)
{
    CHECK_EQ(bit_crc32(0, "123456789", 9), 0xcbf43926u);
    CHECK_EQ(bit_crc32(0, "", 0), 0u);
    /* incremental == one shot */
    uint32_t c = bit_crc32(0, "1234", 4);
    CHECK_EQ(bit_crc32(c, "56789", 5), 0xcbf43926u);
    static const uint8_t zeros[32];
    CHECK_EQ(bit_crc32(0, zeros, 32), 0x190a55adu);
}

static void test_regions(void)
{
    uintptr_t b, e;
    bit_region_bounds(BIT_REGION_BSS, &b, &e);
    CHECK(b <= (uintptr_t)s_bss_canary && (uintptr_t)(s_bss_canary + 300) <= e);
    bit_region_bounds(BIT_REGION_DATA, &b, &e);
    CHECK(b <= (uintptr_t)s_data_canary && (uintptr_t)(s_data_canary + 5) <= e);
    bit_region_bounds(BIT_REGION_TEST_AREA, &b, &e);
    CHECK_EQ(e - b, BIT_TEST_AREA_BYTES);
    CHECK((b & 3u) == 0);
    CHECK_STR(bit_region_name(BIT_REGION_TEST_AREA), "test area");
}

static void test_run_healthy(void)
{
    fill_canary();
    uintptr_t tb, te;
    bit_region_bounds(BIT_REGION_TEST_AREA, &tb, &te);
    volatile uint32_t *ta = (volatile uint32_t *)tb;
    for (uintptr_t i = 0; i < (te - tb) / 4u; i++) {
        ta[i] = (uint32_t)i * 2654435761u;
    }
    bit_report_t rep;
    uint16_t w = bit_run(&rep);
    CHECK_EQ(rep.bit_word, w);
    CHECK((w & MSG_BW_IBIT_RUN) != 0);
    CHECK_EQ(w & MSG_BW_REGISTER, 0);
    CHECK_EQ(w & MSG_BW_ADDRESS, 0);
    CHECK_EQ(w & MSG_BW_ARITHMETIC, 0);
    CHECK_EQ(rep.mem_failures, 0);
    CHECK(rep.mem_words > 300u + BIT_TEST_AREA_BYTES / 4u);
    CHECK_EQ(rep.reg_width, 0);
    /* not stamped: the checksum test fails and says why */
    CHECK((w & MSG_BW_CHECKSUM) != 0);
    CHECK_EQ(rep.crc_status, BIT_CRC_UNSTAMPED);
    /* the march restored every word */
    CHECK(canary_ok());
    int same = 1;
    for (uintptr_t i = 0; i < (te - tb) / 4u; i++) {
        same &= ta[i] == (uint32_t)i * 2654435761u;
    }
    CHECK(same);
}

static bit_crc_record_t record_for(const void *p, size_t n)
{
    bit_crc_record_t r;
    memset(&r, 0, sizeof r);
    r.magic = BIT_CRC_MAGIC_STAMPED;
    r.nranges = 1;
    r.range[0].off = (uint32_t)((uintptr_t)p - (uintptr_t)__executable_start);
    r.range[0].len = (uint32_t)n;
    r.crc = bit_crc32(0, p, n);
    r.check = bit_crc_record_check(&r);
    return r;
}

static void test_checksum(void)
{
    bit_crc_record_t saved = bit_crc_record;
    bit_report_t rep;
    memset(&rep, 0, sizeof rep);

    /* a record covering a read-only array of this program */
    bit_crc_record = record_for(k_covered, sizeof k_covered);
    CHECK_EQ(bit_checksum_test(&rep), 0);
    CHECK_EQ(rep.crc_status, BIT_CRC_OK);
    CHECK_EQ(rep.crc_bytes, sizeof k_covered);
    CHECK_EQ(rep.crc_computed, rep.crc_stored);

    /* two ranges, CRC over both in order */
    bit_crc_record_t r = record_for(k_covered, 16);
    r.nranges = 2;
    r.range[1].off = r.range[0].off + 32u;
    r.range[1].len = 32u;
    r.crc = bit_crc32(bit_crc32(0, k_covered, 16), k_covered + 32, 32);
    r.check = bit_crc_record_check(&r);
    bit_crc_record = r;
    CHECK_EQ(bit_checksum_test(&rep), 0);
    CHECK_EQ(rep.crc_bytes, 48u);

    /* the content differs from the reference */
    r = record_for(k_covered, sizeof k_covered);
    r.crc ^= 1u;
    r.check = bit_crc_record_check(&r);
    bit_crc_record = r;
    CHECK_EQ(bit_checksum_test(&rep), MSG_BW_CHECKSUM);
    CHECK_EQ(rep.crc_status, BIT_CRC_MISMATCH);

    /* a damaged record: its check, its magic, its range count */
    r = record_for(k_covered, sizeof k_covered);
    r.range[0].len--;
    bit_crc_record = r;
    CHECK_EQ(bit_checksum_test(&rep), MSG_BW_CHECKSUM);
    CHECK_EQ(rep.crc_status, BIT_CRC_BAD_RECORD);
    r = record_for(k_covered, sizeof k_covered);
    r.magic = 0x12345678u;
    r.check = bit_crc_record_check(&r);
    bit_crc_record = r;
    bit_checksum_test(&rep);
    CHECK_EQ(rep.crc_status, BIT_CRC_BAD_RECORD);
    r = record_for(k_covered, sizeof k_covered);
    r.nranges = BIT_CRC_MAX_RANGES + 1u;
    r.check = bit_crc_record_check(&r);
    bit_crc_record = r;
    bit_checksum_test(&rep);
    CHECK_EQ(rep.crc_status, BIT_CRC_BAD_RECORD);
    /* a range reaching into the writable data is refused, not read */
    r = record_for(k_covered, sizeof k_covered);
    r.range[0].len = 0xfffffff0u;
    r.check = bit_crc_record_check(&r);
    bit_crc_record = r;
    bit_checksum_test(&rep);
    CHECK_EQ(rep.crc_status, BIT_CRC_BAD_RECORD);

    bit_crc_record = saved;
    bit_checksum_test(&rep);
    CHECK_EQ(rep.crc_status, BIT_CRC_UNSTAMPED);
    CHECK(strlen(bit_crc_strerror(BIT_CRC_MISMATCH)) > 0);
}

/* ins_init and the alerts: what each BIT_WORD raises (operator.md 6). */
static int alerts_of(uint16_t bit_word, bool ignore, int *rc, int ids[8])
{
    ins_config_t cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.sea_state = 3;
    cfg.ignore_bit = ignore;
    *rc = ins_init(&cfg, bit_word, NULL);
    int n = 0;
    evt_t e;
    while (evt_pop(&e)) {
        if (e.kind == EVT_ALERT && n < 8) {
            ids[n++] = e.code;
        }
    }
    return n;
}

static void test_init_alerts(void)
{
    static const struct {
        uint16_t bit;
        alert_id_t alert;
    } k[] = {
        {MSG_BW_REGISTER, ALERT_IBIT_REGISTER},
        {MSG_BW_ADDRESS, ALERT_IBIT_ADDRESS},
        {MSG_BW_ARITHMETIC, ALERT_IBIT_ARITHMETIC},
        {MSG_BW_CHECKSUM, ALERT_IBIT_CHECKSUM},
    };
    int ids[8], rc;
    int n = alerts_of(MSG_BW_IBIT_RUN, false, &rc, ids);
    CHECK_EQ(rc, 0);
    CHECK(n >= 1 && ids[0] == ALERT_IBIT_OK);
    CHECK((ins_status_word() & MSG_ST_IBIT_PASSED) != 0);
    for (unsigned i = 0; i < sizeof k / sizeof k[0]; i++) {
        n = alerts_of((uint16_t)(MSG_BW_IBIT_RUN | k[i].bit), false, &rc, ids);
        CHECK_EQ(rc, INS_E_BIT);
        CHECK_EQ(n, 1);
        CHECK_EQ(ids[0], k[i].alert);
        n = alerts_of((uint16_t)(MSG_BW_IBIT_RUN | k[i].bit), true, &rc, ids);
        CHECK_EQ(rc, 0);
        CHECK(n >= 2 && ids[0] == (int)k[i].alert && ids[1] == ALERT_PARAM_INIT_COMPLETE);
        CHECK_EQ(ins_status_word() & MSG_ST_IBIT_PASSED, 0);
        CHECK_EQ(ins_state()->bit_word, MSG_BW_IBIT_RUN | k[i].bit);
    }
    /* all four at once: four alerts, in priority order */
    n = alerts_of(MSG_BW_IBIT_RUN | 0x000f, false, &rc, ids);
    CHECK_EQ(n, 4);
    CHECK(ids[0] == ALERT_IBIT_REGISTER && ids[3] == ALERT_IBIT_CHECKSUM);
    CHECK_STR(alert_text(ALERT_IBIT_ADDRESS), "Initial Bit Address Read/Write Failure");
}

int main(void)
{
    test_crc32();
    test_regions();
    test_run_healthy();
    test_checksum();
    test_init_alerts();
    return tcheck_done();
}
