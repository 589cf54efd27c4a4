/* bit_crc.c - CRC-32 and the reference record (see bit.h). Pure code with
 * no dependencies: tools/elfcrc links it too, so the value stamped after
 * linking and the value the BIT computes come from one implementation. */
#include "bit.h"

/* Nibble table: 64 bytes of read-only data instead of 1 KiB, about twice
 * the speed of the bitwise loop. */
static const uint32_t k_crc_nibble[16] = {
    0x00000000u, 0x1db71064u, 0x3b6e20c8u, 0x26d930acu,
    0x76dc4190u, 0x6b6b51f4u, 0x4db26158u, 0x5005713cu,
    0xedb88320u, 0xf00f9344u, 0xd6d6a3e8u, 0xcb61b38cu,
    0x9b64c2b0u, 0x86d3d2d4u, 0xa00ae278u, 0xbdbdf21cu,
};

/* Not instrumented by AddressSanitizer: the BIT reads the whole read-only
 * image, the redzones between its constants included. */
__attribute__((no_sanitize_address)) uint32_t bit_crc32(uint32_t crc, const void *data,
                                                        size_t len)
{
    const volatile uint8_t *p = data;   /* volatile: read the memory, every byte */
    crc = ~crc;
    for (size_t i = 0; i < len; i++) {
        crc ^= p[i];
        crc = (crc >> 4) ^ k_crc_nibble[crc & 0x0fu];
        crc = (crc >> 4) ^ k_crc_nibble[crc & 0x0fu];
    }
    return ~crc;
}

uint32_t bit_crc_record_check(const bit_crc_record_t *r)
{
    return bit_crc32(0, r, offsetof(bit_crc_record_t, check));
}

const char *bit_crc_strerror(int status)
{
    switch (status) {
    case BIT_CRC_OK: return "ok";
    case BIT_CRC_UNSTAMPED: return "no reference value: the image was not stamped by elfcrc";
    case BIT_CRC_BAD_RECORD: return "the reference record is damaged";
    case BIT_CRC_MISMATCH: return "code or read-only data differ from the image as linked";
    default: return "?";
    }
}
