/* tl_ec.h - the EC core of the instruments: what ecsim and soak, the two
 * ECs of the host, both do with the INS's transfers - collect the words of
 * one (SOM/SOTM, data, EOM), validate it as interface.md 4.3 says the EC
 * does, check its fields against the ranges of interface.md 6 and the
 * reserved bits of 3.6, and tell a retransmission from a new message.
 *
 * Host code of the tools only (tools/CMakeLists.txt: tl_ec). The INS never
 * links it: an oracle does not share the code it judges. It uses the
 * interface code (msg.h: the message layouts and field encodings, pinned
 * by their own vectors) as the INS does. */
#ifndef TL_EC_H
#define TL_EC_H

#include <stdbool.h>
#include <stdint.h>

#include "msg.h"

#define TL_EC_TYPES 8u      /* message types are 3 bits (interface.md 3.6) */

/* The verdict of 4.3 on a transfer the INS ended with EOM. */
typedef enum {
    TL_EC_VALID = 0,
    TL_EC_BAD_TYPE,         /* no type, or one that does not fit SOM/SOTM */
    TL_EC_BAD_COUNT,        /* header count or words received != the type's */
    TL_EC_BAD_PATTERN       /* test words, or the test message's pattern */
} tl_ec_verdict_t;

/* The transfer of the INS being received, and the last valid message of
 * each type (for retransmissions). Zero-initialized: nothing open, nothing
 * seen. */
typedef struct {
    bool open;              /* a SOM/SOTM answered with RTR, no EOM yet */
    uint16_t ef;            /* the SOM or SOTM that opened it */
    uint16_t w[MSG_MAX_WORDS];  /* its first words */
    uint32_t n;             /* words received (saturates) */
    uint64_t t_start_ns;    /* when the SOM/SOTM came */
    msg_buf_t last[TL_EC_TYPES];
    bool have_last[TL_EC_TYPES];
} tl_ec_in_t;

/* A transfer opened by ef (SOM or SOTM) at now_ns: open, no words yet. */
void tl_ec_in_start(tl_ec_in_t *in, uint16_t ef, uint64_t now_ns);
/* The transfer is abandoned (or never answered): closed. */
void tl_ec_in_abort(tl_ec_in_t *in);
/* A data word: kept if a transfer is open. Returns whether it was. */
bool tl_ec_in_word(tl_ec_in_t *in, uint16_t w);
/* EOM of the open transfer (the caller checked in->open): closes it and
 * validates it (tl_ec_validate). */
tl_ec_verdict_t tl_ec_in_end(tl_ec_in_t *in, msg_buf_t *m);
/* True if m (valid, not the test message) repeats the last one of its
 * type word for word: a retransmission. Records m as the last one. The
 * test message is the same every time: never a retransmission. */
bool tl_ec_in_repeat(tl_ec_in_t *in, const msg_buf_t *m);
/* Forget the last messages (a new session). */
void tl_ec_in_forget(tl_ec_in_t *in);

/* 4.3 mirrored for INS -> EC: n words w[] (the first MSG_MAX_WORDS kept)
 * of a transfer opened by ef. On TL_EC_VALID, *m holds the message (the
 * rest of it zero). */
tl_ec_verdict_t tl_ec_validate(uint16_t ef, const uint16_t *w, uint32_t n, msg_buf_t *m);
/* The verdict in 4.3's words ("Invalid Number of Words", ...). */
const char *tl_ec_verdict_name(tl_ec_verdict_t v);
/* True if field id of value v is outside its valid range (interface.md
 * 6, for the fields BIT checks) or sets a reserved bit (3.6: status words,
 * the BIT word). */
bool tl_ec_field_bad(msg_field_id_t id, double v);

#endif
