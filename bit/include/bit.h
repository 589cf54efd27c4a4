/* bit.h - initial BIT (operator.md 6, functional spec 3.13): run once at
 * program start, before parameter initialization and before any timer or
 * interrupt runs. Four tests, each with its BIT_WORD bit (interface.md 3.6,
 * MSG_BW_* in msg.h):
 *   register    walking one / walking zero patterns stored, loaded and
 *               shifted through working variables of 8, 16, 32, 64 bits
 *   address     non-destructive march over .data and .bss (linker symbols
 *               __data_start/_edata, __bss_start/_end on every target) and
 *               over a dedicated test area; every word is restored; the
 *               BIT's own state is excluded
 *   arithmetic  sin(30 deg), cos(60 deg), sqrt(0.25) each 0.5 within 1e-12,
 *               inputs read from volatiles so that nothing is folded
 *   checksum    CRC-32 of the code and read-only data (the non-writable
 *               loadable segments), compared with the record tools/elfcrc
 *               stamped into the image after linking
 * Single threaded, interrupts off (it writes patterns into live globals).
 * No stdio, no allocation. */
#ifndef BIT_H
#define BIT_H

#include <stddef.h>
#include <stdint.h>

/* ---- running it ---- */

/* Why a test failed (first failure of each test). Addresses are the
 * running image's; values are what was expected and what was read. */
typedef struct {
    uint16_t bit_word;          /* the return value of bit_run */
    /* register */
    uint8_t reg_width;          /* 8, 16, 32 or 64 */
    uint8_t reg_index;          /* walking bit position */
    uint64_t reg_expected, reg_read;
    /* address */
    uint8_t mem_region;         /* bit_region_t */
    uintptr_t mem_addr;
    uint32_t mem_expected, mem_read;
    uint32_t mem_words;         /* words tested (all regions) */
    uint32_t mem_failures;      /* mismatches seen (all regions) */
    /* arithmetic */
    uint8_t arith_which;        /* 0 sin, 1 cos, 2 sqrt */
    double arith_value;
    /* checksum */
    int crc_status;             /* BIT_CRC_* */
    uint32_t crc_stored, crc_computed;
    uint32_t crc_bytes;         /* bytes covered */
} bit_report_t;

/* Run the four tests. Returns MSG_BW_IBIT_RUN | the MSG_BW_* bits of the
 * tests that failed; fills *rep when not NULL. */
uint16_t bit_run(bit_report_t *rep);

/* The individual tests (bit_run calls them in this order). Each returns 0
 * or its MSG_BW_* bit; rep may be NULL. */
uint16_t bit_register_test(bit_report_t *rep);
uint16_t bit_address_test(bit_report_t *rep);
uint16_t bit_arith_test(bit_report_t *rep);
uint16_t bit_checksum_test(bit_report_t *rep);

/* What the BIT is, for banners: a read-only string (also the byte the
 * tests corrupt on disk to make the checksum fail: elfcrc --flip bit_banner). */
extern const char bit_banner[];

/* ---- the memory the address test walks ---- */

typedef enum {
    BIT_REGION_DATA = 0,        /* [__data_start, _edata) */
    BIT_REGION_BSS = 1,         /* [__bss_start, _end) */
    BIT_REGION_TEST_AREA = 2,   /* the dedicated test area */
    BIT_REGION_COUNT
} bit_region_t;

/* Bytes of the dedicated test area (a static array of the BIT; the board's
 * linker script places it outside .bss, in its own RAM region). */
#include "ins_config.h"      /* BIT_TEST_AREA_BYTES */

/* Word-aligned bounds of a region as the march sees them. */
void bit_region_bounds(bit_region_t r, uintptr_t *begin, uintptr_t *end);
const char *bit_region_name(bit_region_t r);

/* ---- the checksum ---- */

/* CRC-32 (IEEE 802.3, reflected 0xEDB88320, init and final xor
 * 0xFFFFFFFF; "123456789" -> 0xCBF43926). Continue with crc = a previous
 * result; start with 0. */
uint32_t bit_crc32(uint32_t crc, const void *data, size_t len);

#define BIT_CRC_MAX_RANGES 4u
#define BIT_CRC_MAGIC_STAMPED 0x43524331u     /* "1CRC" */
#define BIT_CRC_MAGIC_UNSTAMPED 0x554e5354u   /* "TSNU": elfcrc has not run */

/* The reference record, a writable (so not checksummed) global named
 * bit_crc_record; tools/elfcrc writes it into the ELF file after linking.
 * All fields little-endian 32-bit words, no padding: the same bytes on
 * every target. Ranges are offsets from __executable_start. */
typedef struct {
    uint32_t magic;             /* BIT_CRC_MAGIC_STAMPED once stamped */
    uint32_t nranges;           /* 1..BIT_CRC_MAX_RANGES */
    struct {
        uint32_t off, len;
    } range[BIT_CRC_MAX_RANGES];
    uint32_t crc;               /* CRC-32 of the ranges, in order */
    uint32_t check;             /* CRC-32 of the words above */
} bit_crc_record_t;

extern bit_crc_record_t bit_crc_record;

/* Check value of a record (CRC-32 of everything before .check). */
uint32_t bit_crc_record_check(const bit_crc_record_t *r);

#define BIT_CRC_OK 0
#define BIT_CRC_UNSTAMPED (-1)  /* the image was never stamped */
#define BIT_CRC_BAD_RECORD (-2) /* the record is damaged or out of bounds */
#define BIT_CRC_MISMATCH (-3)   /* code or read-only data changed */
const char *bit_crc_strerror(int status);

/* ---- test hooks (fault injection for the tests only) ---- */

typedef enum {
    BIT_HOOK_REGISTER = 0,      /* a pattern was stored in a working variable */
    BIT_HOOK_MARCH = 1,         /* a march element wrote a block of words */
    BIT_HOOK_ARITH = 2,         /* before the arithmetic inputs are read */
} bit_hook_point_t;

typedef struct {
    bit_hook_point_t point;
    uint32_t a;                 /* register: width; march: region */
    uint32_t b;                 /* register: bit index; march: block index */
    volatile void *addr;        /* the variable, block or input array */
    size_t size;                /* its bytes */
} bit_hook_info_t;

/* Called at each point above. The default (bit/bit_hooks.c) is a weak
 * no-op; a test build links a strong definition that corrupts the datum,
 * so that the test itself sees the fault and fails for real
 * (bit/inject/bit_inject.c, tests/unit/test_bit_*.c). A hook must not rely
 * on its own globals: they may be under the march at the time. */
void bit_test_hook(const bit_hook_info_t *h);

#endif
