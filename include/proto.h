/* proto.h - the EF protocol of interface.md 2 and 4: the INS's input and
 * output transfer machines, link states, T_RESP, retransmission, enabling and
 * disabling, select data, output priority and replacement.
 *
 * Contexts: proto_on_word() runs in the link handler (SIGIO / UART IRQ);
 * proto_frame() in the frame. Both are called with the link interrupt masked
 * (the handler by nature, the frame under port_crit), so the machine is never
 * re-entered. The accessors and proto_request_time_status() take the mask
 * themselves; proto_counters() must be read masked (or after the frames
 * stopped). The build hook is only ever called from proto_frame(): the link
 * handler never reads the application's data. Nothing here blocks,
 * allocates or formats text. */
#ifndef PROTO_H
#define PROTO_H

#include <stdbool.h>
#include <stdint.h>

#include "msg.h"
#include "pio_frame.h"

typedef enum {
    PROTO_DOWN = 0,
    PROTO_UP,
    PROTO_ENABLED,
    PROTO_DISABLED,
} proto_link_t;

#define PROTO_T_RESP_FRAMES 4u      /* 10.24 ms: expiry at the start of frame n + 5 */
#define PROTO_T_RESP_US 10240u      /* and, in real time, never sooner than this */
#define PROTO_MAX_IN_WORDS 32u
#define PROTO_ATT_PERIOD 24u        /* frames, 61.44 ms */
#define PROTO_NAV_PERIOD 384u       /* frames, 983.04 ms */

typedef struct {
    uint32_t link_errors;       /* bytes discarded by resynchronisation */
    uint32_t protocol_errors;   /* unknown or unexpected EFs, open transfer restarted */
    uint32_t unknown_ef;
    uint32_t stray_data;        /* data words with no input transfer receiving */
    uint32_t excess_words;      /* words beyond 32 in one transfer */
    uint32_t ignored;           /* words ignored while DISABLED */
    uint32_t naks_sent, naks_received;
    uint32_t acks_sent, acks_received;
    uint32_t timeouts;          /* T_RESP expiries (input and output) */
    uint32_t retransmissions;
    uint32_t drops;             /* messages dropped after the retransmission failed */
    uint32_t aborted;           /* output transfers abandoned by ATTN1/ATTN2/ATTN4/SOTM */
    uint32_t replaced;          /* waiting messages replaced by a newer one */
    uint32_t attn1_sent, attn1_received, attn2_received, attn4_received;
    uint32_t tx_overflow;       /* words the link could not take */
    uint32_t msgs_sent[8];      /* completed (ACKed) output transfers by type */
    uint32_t msgs_received[8];  /* accepted input messages by type */
    uint32_t words_sent, words_received;
    /* T_RESP expiries of the INS's own SOM (no RTR), measured in real time
     * from the moment the SOM was written to the link to the moment the
     * INS gave up (real-time runs; 0 when nothing was measured) */
    uint32_t tresp_rtr_n;
    uint32_t tresp_rtr_min_us, tresp_rtr_max_us;
    uint64_t tresp_rtr_sum_us;
} proto_counters_t;

/* What the protocol needs from the rest of the INS. */
typedef struct {
    /* Build the message of this type (attitude, navigation, time and
     * status) with the data of the current frame; frame context, masked.
     * Returns 0 or a negative errno. */
    int (*build)(void *ctx, uint8_t type, msg_buf_t *out);
    /* Send one word (the word driver, pio.h). Returns 0 or negative. */
    int (*send)(void *ctx, pio_kind_t kind, uint16_t word);
    /* Real time in microseconds (any context), or NULL: then nothing is
     * measured (virtual time, tests: results stay deterministic). */
    uint64_t (*now_us)(void *ctx);
    void *ctx;
} proto_hooks_t;

void proto_init(const proto_hooks_t *hooks);
/* A word arrived (handler context). frame: the frame current now. */
void proto_on_word(pio_kind_t kind, uint16_t word, uint64_t frame);
/* Frame, first task (masked): T_RESP expiries (ATTN1 for an input
 * transfer, retransmission or drop for an output one). */
void proto_timers(uint64_t frame);
/* Frame, message output (masked): enabling step 3, the selection taking
 * effect, messages falling due, starting the next output transfer. */
void proto_frame(uint64_t frame);
/* RESET GYRO: one more time and status message when enabled (frame). */
void proto_request_time_status(void);

proto_link_t proto_link_state(void);
uint16_t proto_data_id(void);
const proto_counters_t *proto_counters(void);
const char *proto_link_name(proto_link_t s);

#endif
