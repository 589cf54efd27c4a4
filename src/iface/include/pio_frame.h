/* pio_frame.h - the 4-byte word frames of interface.md 1.1, encoder and the
 * sliding-resynchronisation decoder. Pure functions shared by the INS word
 * driver, tools/ecsim, tools/insmon and the tests. */
#ifndef PIO_FRAME_H
#define PIO_FRAME_H

#include <stdbool.h>
#include <stdint.h>

#define PIO_LINE_DATA 0xD5u
#define PIO_LINE_EF   0xE5u
#define PIO_FRAME_BYTES 4u

/* External-function codes (interface.md 2). */
enum {
    PIO_EF_SOM = 0x0001,
    PIO_EF_SOTM = 0x0002,
    PIO_EF_RTR = 0x0003,
    PIO_EF_EOM = 0x0004,
    PIO_EF_ACK = 0x0005,
    PIO_EF_NAK = 0x0006,
    PIO_EF_ATTN1 = 0x0101,
    PIO_EF_ATTN2 = 0x0102,
    PIO_EF_ATTN4 = 0x0104,
};

typedef enum { PIO_DATA = 0, PIO_EF = 1 } pio_kind_t;

typedef struct {
    uint8_t buf[PIO_FRAME_BYTES];
    uint8_t n;
    uint32_t discarded;     /* bytes dropped by resynchronisation (link errors) */
    uint32_t words;         /* good frames decoded */
} pio_dec_t;

/* out[0..3] = line code, bits 15..8, bits 7..0, check. */
void pio_frame_encode(uint8_t out[PIO_FRAME_BYTES], pio_kind_t kind, uint16_t word);
/* Give an encoded frame a wrong check byte such that a receiver whose
 * decoder is empty discards exactly these four bytes and is empty again
 * (the next frame decodes normally): the word alone is lost. Returns 0, or
 * -1 (frame unchanged) when byte 1 or 2 is a line code, which would let the
 * receiver join this frame's bytes to the next one. */
int pio_frame_spoil_check(uint8_t f[PIO_FRAME_BYTES]);
/* Check byte for the first three bytes. */
uint8_t pio_frame_check(uint8_t b0, uint8_t b1, uint8_t b2);
void pio_dec_init(pio_dec_t *d);
/* Feed one byte. Returns true when a frame completed (kind, word set).
 * A bad line code or check discards one byte (counted) and the decoder tries
 * again at the next byte. */
bool pio_dec_push(pio_dec_t *d, uint8_t byte, pio_kind_t *kind, uint16_t *word);
/* EF name ("SOM", ...) or NULL for an unknown code. */
const char *pio_ef_name(uint16_t code);

#endif
