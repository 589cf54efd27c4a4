/* test_bit_faults.c - initial BIT (bit.h) with faults injected by a test
 * hook at each of its points, the cases the four BIT tests leave out:
 *  - the register walk of every width (8, 16, 32, 64): a walking one read
 *    back wrong, a walking zero read back wrong, and a fault that only the
 *    right shift shows (the top bit stuck: the left shift loses it); the
 *    first failure is the one reported, and no report is needed;
 *  - the arithmetic test: one result and two results wrong (the first
 *    reported), NaN inputs;
 *  - the checksum test against a record written here: a good record over
 *    read-only data of this program (OK), a wrong CRC (MISMATCH), a bad
 *    magic, a bad check, no ranges, too many, a range beyond the read-only
 *    image (BAD_RECORD); every status's text;
 *  - the regions' names and an unknown region, the sequence without a
 *    report. */
#include <math.h>
#include <string.h>

#include "bit.h"
#include "msg.h"
#include "tcheck.h"

extern const char __executable_start[];

/* ---- the hook ---- */
enum { F_NONE, F_ONE, F_ZERO };
static volatile int s_fault = F_NONE;
static volatile uint32_t s_width, s_index;
static volatile uint64_t s_flip;
static volatile int s_stores;       /* register stores seen at (width, index) */
static volatile int s_arith;        /* 0 none, 1 one input NaN, 2 two inputs wrong */

void bit_test_hook(const bit_hook_info_t *h)
{
    if (h->point == BIT_HOOK_MARCH) {
        return;                      /* our globals may be under the march */
    }
    if (h->point == BIT_HOOK_ARITH) {
        volatile double *in = (volatile double *)h->addr;
        if (s_arith >= 1) {
            in[0] = NAN;
        }
        if (s_arith >= 2) {
            in[2] = 0.3;             /* sqrt(0.3) != 0.5 */
        }
        return;
    }
    if (s_fault == F_NONE || h->a != s_width || h->b != s_index) {
        return;
    }
    int k = s_stores++;             /* 0: the walking one, 1: the walking zero */
    if ((s_fault == F_ONE && k != 0) || (s_fault == F_ZERO && k != 1)) {
        return;
    }
    switch (h->size) {
    case 1: *(volatile uint8_t *)h->addr ^= (uint8_t)s_flip; break;
    case 2: *(volatile uint16_t *)h->addr ^= (uint16_t)s_flip; break;
    case 4: *(volatile uint32_t *)h->addr ^= (uint32_t)s_flip; break;
    default: *(volatile uint64_t *)h->addr ^= s_flip; break;
    }
}

static void inject(int fault, uint32_t width, uint32_t index, uint64_t flip)
{
    s_fault = fault;
    s_width = width;
    s_index = index;
    s_flip = flip;
    s_stores = 0;
}

static void test_register(void)
{
    static const uint32_t k_widths[] = {8, 16, 32, 64};
    bit_report_t rep;
    for (size_t w = 0; w < 4; w++) {
        uint32_t W = k_widths[w];
        uint64_t top = (uint64_t)1 << (W - 1);
        uint64_t mask = W == 64 ? ~(uint64_t)0 : ((uint64_t)1 << W) - 1;

        /* the walking one at 3 reads back with bit 5 set too */
        inject(F_ONE, W, 3, 1u << 5);
        memset(&rep, 0, sizeof rep);
        CHECK_EQ(bit_register_test(&rep), MSG_BW_REGISTER);
        CHECK_EQ(s_stores, 2);
        CHECK_EQ(rep.reg_width, W);
        CHECK_EQ(rep.reg_index, 3);
        CHECK_EQ(rep.reg_expected, 1u << 3);
        CHECK_EQ(rep.reg_read, (1u << 3) | (1u << 5));

        /* the walking zero at 2 reads back with bit 2 set */
        inject(F_ZERO, W, 2, 1u << 2);
        memset(&rep, 0, sizeof rep);
        CHECK_EQ(bit_register_test(&rep), MSG_BW_REGISTER);
        CHECK_EQ(rep.reg_width, W);
        CHECK_EQ(rep.reg_index, 2);
        CHECK_EQ(rep.reg_expected, ~(uint64_t)(1u << 2) & mask);
        CHECK_EQ(rep.reg_read, mask);

        /* the walking one at 0 with the top bit stuck: the left shift
         * drops it (reads right), the right shift does not */
        inject(F_ONE, W, 0, top);
        memset(&rep, 0, sizeof rep);
        CHECK_EQ(bit_register_test(&rep), MSG_BW_REGISTER);
        CHECK_EQ(rep.reg_index, 0);
        CHECK_EQ(rep.reg_expected, 1u);               /* the load itself first */
        CHECK_EQ(rep.reg_read, 1u | top);
        /* without a report: the same answer */
        inject(F_ONE, W, 0, top);
        CHECK_EQ(bit_register_test(NULL), MSG_BW_REGISTER);
    }
    inject(F_NONE, 0, 0, 0);
    memset(&rep, 0, sizeof rep);
    CHECK_EQ(bit_register_test(&rep), 0);
    CHECK_EQ(rep.reg_width, 0);
}

static void test_arith(void)
{
    bit_report_t rep;
    memset(&rep, 0, sizeof rep);
    CHECK_EQ(bit_arith_test(&rep), 0);
    s_arith = 1;
    CHECK_EQ(bit_arith_test(&rep), MSG_BW_ARITHMETIC);
    CHECK_EQ(rep.arith_which, 0);
    CHECK(isnan(rep.arith_value));
    s_arith = 2;
    memset(&rep, 0, sizeof rep);
    CHECK_EQ(bit_arith_test(&rep), MSG_BW_ARITHMETIC);
    CHECK_EQ(rep.arith_which, 0);                     /* the first failure kept */
    CHECK_EQ(bit_arith_test(NULL), MSG_BW_ARITHMETIC);
    s_arith = 0;
}

/* read-only data the checksum can cover */
static const uint8_t k_ro[256] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 200, 100};

static int checksum_with(const bit_crc_record_t *r, bit_report_t *rep)
{
    bit_crc_record_t saved = bit_crc_record;
    bit_crc_record = *r;
    memset(rep, 0, sizeof *rep);
    int w = bit_checksum_test(rep);
    bit_crc_record = saved;
    return w;
}

static bit_crc_record_t good_record(void)
{
    bit_crc_record_t r;
    memset(&r, 0, sizeof r);
    r.magic = BIT_CRC_MAGIC_STAMPED;
    r.nranges = 2;
    r.range[0].off = (uint32_t)((uintptr_t)k_ro - (uintptr_t)__executable_start);
    r.range[0].len = 128;
    r.range[1].off = r.range[0].off + 128;
    r.range[1].len = 128;
    r.crc = bit_crc32(0, k_ro, sizeof k_ro);
    r.check = bit_crc_record_check(&r);
    return r;
}

static void test_checksum(void)
{
    bit_report_t rep;
    bit_crc_record_t r = good_record();
    CHECK_EQ(checksum_with(&r, &rep), 0);
    CHECK_EQ(rep.crc_status, BIT_CRC_OK);
    CHECK_EQ(rep.crc_bytes, 256u);
    CHECK_EQ(rep.crc_computed, r.crc);

    r.crc ^= 1u;
    r.check = bit_crc_record_check(&r);
    CHECK_EQ(checksum_with(&r, &rep), MSG_BW_CHECKSUM);
    CHECK_EQ(rep.crc_status, BIT_CRC_MISMATCH);
    CHECK_EQ(rep.crc_stored, r.crc);
    CHECK_EQ(rep.crc_computed, r.crc ^ 1u);

    r = good_record();
    r.magic ^= 0x100u;
    CHECK_EQ(checksum_with(&r, &rep), MSG_BW_CHECKSUM);
    CHECK_EQ(rep.crc_status, BIT_CRC_BAD_RECORD);
    r = good_record();
    r.check ^= 1u;                                    /* a damaged record */
    CHECK_EQ(checksum_with(&r, &rep), MSG_BW_CHECKSUM);
    CHECK_EQ(rep.crc_status, BIT_CRC_BAD_RECORD);
    r = good_record();
    r.nranges = 0;
    r.check = bit_crc_record_check(&r);
    CHECK_EQ(checksum_with(&r, &rep), MSG_BW_CHECKSUM);
    CHECK_EQ(rep.crc_status, BIT_CRC_BAD_RECORD);
    r.nranges = BIT_CRC_MAX_RANGES + 1;
    r.check = bit_crc_record_check(&r);
    CHECK_EQ(checksum_with(&r, &rep), MSG_BW_CHECKSUM);
    CHECK_EQ(rep.crc_status, BIT_CRC_BAD_RECORD);
    /* a range that reaches into the writable data: refused before reading */
    r = good_record();
    r.range[1].len = 0xFFFFFF00u;
    r.check = bit_crc_record_check(&r);
    CHECK_EQ(checksum_with(&r, &rep), MSG_BW_CHECKSUM);
    CHECK_EQ(rep.crc_status, BIT_CRC_BAD_RECORD);
    CHECK_EQ(rep.crc_bytes, 128u);                    /* the first range only */
    /* without a report */
    r = good_record();
    bit_crc_record_t saved = bit_crc_record;
    bit_crc_record = r;
    CHECK_EQ(bit_checksum_test(NULL), 0);
    bit_crc_record = saved;

    CHECK_STR(bit_crc_strerror(BIT_CRC_OK), "ok");
    CHECK_STR(bit_crc_strerror(BIT_CRC_UNSTAMPED),
              "no reference value: the image was not stamped by elfcrc");
    CHECK_STR(bit_crc_strerror(BIT_CRC_BAD_RECORD), "the reference record is damaged");
    CHECK_STR(bit_crc_strerror(BIT_CRC_MISMATCH),
              "code or read-only data differ from the image as linked");
    CHECK_STR(bit_crc_strerror(-99), "?");
}

static void test_regions_and_sequence(void)
{
    CHECK_STR(bit_region_name(BIT_REGION_DATA), ".data");
    CHECK_STR(bit_region_name(BIT_REGION_BSS), ".bss");
    CHECK_STR(bit_region_name(BIT_REGION_TEST_AREA), "test area");
    CHECK_STR(bit_region_name(BIT_REGION_COUNT), "?");
    uintptr_t b = 1, e = 1;
    bit_region_bounds(BIT_REGION_COUNT, &b, &e);
    CHECK(b == 0 && e == 0);
    /* the whole sequence without a report: this program is not stamped */
    CHECK_EQ(bit_run(NULL), MSG_BW_IBIT_RUN | MSG_BW_CHECKSUM);
    CHECK_EQ(bit_address_test(NULL), 0);
}

int main(void)
{
    test_register();
    test_arith();
    test_checksum();
    test_regions_and_sequence();
    return tcheck_done();
}
