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

#include "ins_config.h"      /* PROTO_TEST_EVENTS */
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
    /* words the acceptance test kept from the protocol (proto_test_t: a
     * dropped link, a withheld answer); 0 unless an acceptance run armed it */
    uint32_t test_withheld;
} proto_counters_t;

/* What the protocol needs from the rest of the INS. */
typedef struct {
    /* Take the data of the current frame for a message of this type
     * (attitude, navigation, time and status): the frame it falls due;
     * frame context, masked. Returns 0 or a negative errno. */
    int (*sample)(void *ctx, uint8_t type);
    /* Build the message of this type from its latest sample (a later
     * frame's message task, or the same); frame context, masked. Returns 0
     * or a negative errno. */
    int (*build)(void *ctx, uint8_t type, msg_buf_t *out);
    /* Send one word (the word driver, pio.h). Returns 0 or negative. */
    int (*send)(void *ctx, pio_kind_t kind, uint16_t word);
    /* Send one word in a frame with a bad check byte (the acceptance test,
     * PROTO_TF_BAD_CHECK), or NULL. Returns 0, -EINVAL when the word's bytes
     * would let the peer's resynchronisation take more than this frame
     * (pio_frame_spoil_check), or another negative errno. */
    int (*send_bad_check)(void *ctx, pio_kind_t kind, uint16_t word);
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
 * effect, messages falling due (sampled), building one sampled message (at
 * most one a frame, none when !may_build: a frame kept for runtime BIT),
 * starting the next output transfer. */
void proto_frame(uint64_t frame, bool may_build);
/* RESET GYRO: one more time and status message when enabled (frame). */
void proto_request_time_status(void);

proto_link_t proto_link_state(void);
uint16_t proto_data_id(void);
const proto_counters_t *proto_counters(void);
const char *proto_link_name(proto_link_t s);

/* ---- the acceptance test's interface (src/ectest/ectest.c, docs/ec-acceptance.md)
 * Off by default: until the frame arms something, nothing here changes
 * what the protocol does, and the cost is a test of a flag or two per word.
 * The frame arms with proto_test_set() (which masks the handler itself); the
 * handler only reads what the frame set so. Every arm is one-shot: the one
 * transfer it names consumes it, and it clears itself (proto_test_get()
 * shows what is still armed). */

/* A fault carried by the first attempt of the next periodic transfer of
 * type fault_type (0: attitude; its retransmission is the message as
 * built), or by the next INS test message of enabling step 2
 * (PROTO_TF_BAD_TEST). N is the message's word count. */
typedef enum {
    PROTO_TF_NONE = 0,
    PROTO_TF_BAD_TYPE,    /* header type 0x07 (no such type) */
    PROTO_TF_BAD_COUNT,   /* header word count N + 1 with the N words */
    PROTO_TF_BAD_FIRST,   /* word 2 0xAAAB instead of 0xAAAA (its last bit) */
    PROTO_TF_BAD_LAST,    /* word N 0x5554 instead of 0x5555 (its last bit) */
    PROTO_TF_BAD_CHECK,   /* a frame in the middle with a bad check byte: the EC loses that word */
    PROTO_TF_RANGE,       /* ROLL = 90 deg, outside its valid range (3.2); valid as a message */
    PROTO_TF_BAD_TEST,    /* the INS test message with word 6 0xFF01 (3.5) */
    PROTO_TF_TYPE_0,      /* header type 0x00 */
    PROTO_TF_TYPE_5,      /* header type 0x05 (select data: the EC's, never the INS's) */
    PROTO_TF_TYPE_6,      /* header type 0x06 */
    PROTO_TF_OTHER_TYPE,  /* header type of another INS message (attitude <-> navigation)
                           * with this one's count: a defined type, the wrong count */
    PROTO_TF_COUNT_LESS,  /* header word count N - 1 with the N words */
    PROTO_TF_FIRST_HI,    /* word 2 0x2AAA (its first bit) */
    PROTO_TF_LAST_HI,     /* word N 0xD555 (its first bit) */
    PROTO_TF_CHECK_FIRST, /* the first frame (the header) with a bad check byte */
    PROTO_TF_CHECK_LAST,  /* the last data frame (word N) with a bad check byte */
    PROTO_TF_COUNT
} proto_tfault_t;

typedef struct {
    uint8_t fault;      /* proto_tfault_t, for the transfer named above */
    uint8_t fault_type; /* the message type it goes with: 0 attitude, or MSG_TYPE_NAV or
                         * MSG_TYPE_TIME_STATUS (not during enabling) */
    uint16_t deaf;      /* PIO_EF_RTR or PIO_EF_ACK: the EC's next one, answering the
                         * first attempt of a periodic message, is ignored (T_RESP
                         * runs out: the retransmission of 4.2) */
    uint16_t no_rtr;    /* PIO_EF_SOM or PIO_EF_SOTM: the EC's next one is not answered */
    uint16_t no_ack;    /* PIO_EF_SOM or PIO_EF_SOTM: the EOM of the EC's next transfer
                         * so opened is not answered (the transfer is forgotten, no
                         * ATTN1 follows) */
    uint16_t attn1;     /* PIO_EF_SOM or PIO_EF_SOTM: the EOM of the EC's next transfer
                         * so opened is answered with ATTN1 (the transfer abandoned) */
    bool mute;          /* the link dropped: DOWN at once, and every word ignored
                         * (nothing sent) until a SOTM the INS takes, which ends it */
    bool observe;       /* record events for proto_test_take() */
    uint8_t in_fault;   /* proto_tin_t: what the INS does with the EOM of the EC's next
                         * select data (SOM transfer) */
    uint8_t in_fault_n; /* PROTO_TI_NAK: so many of the EC's select data in a row are
                         * NAKed (0 or 1: the next one); in the struct's padding */
} proto_test_t;

/* The INS's refusals of the EC's select data (proto_test_t.in_fault). */
typedef enum {
    PROTO_TI_NONE = 0,
    PROTO_TI_NAK,       /* NAK it as if invalid (no alert; PROTO_IN_TEST_NAK) */
    PROTO_TI_NO_EOM,    /* ignore its EOM (an RX event marked withheld): the INS's T_RESP
                         * runs out and it sends ATTN1, as when the words stop */
    PROTO_TI_COUNT
} proto_tin_t;

/* What the protocol did, time-tagged (the acceptance test's evidence). */
typedef enum {
    PROTO_EV_TX = 1,    /* the INS sent EF `word`; for the SOM/SOTM and EOM of its
                         * output transfer: type, attempt, arg = the fault carried */
    PROTO_EV_RX,        /* EF `word` from the EC (codes of section 2 only); arg = 1:
                         * a test arm withheld it from the protocol */
    PROTO_EV_IN_END,    /* an input transfer ended at its EOM: arg = proto_in_end_t,
                         * alert = the alert of a NAK, type = header type, n = words,
                         * word = word 3 (the select data's identification) */
    PROTO_EV_OUT_END,   /* an output attempt ended: arg = proto_out_end_t; type, attempt */
    PROTO_EV_LINK,      /* the link state changed to `word` (proto_link_t) */
} proto_ev_t;

typedef enum {
    PROTO_IN_ACK = 0, PROTO_IN_NAK, PROTO_IN_WITHHELD, PROTO_IN_ATTN1, PROTO_IN_TEST_NAK
} proto_in_end_t;
typedef enum {
    PROTO_OUT_ACK = 0, PROTO_OUT_NAK, PROTO_OUT_NO_RTR, PROTO_OUT_NO_ACK, PROTO_OUT_ABORTED
} proto_out_end_t;

typedef struct {
    uint64_t t_us;      /* the clock hook (real time), or frame x 2560 without one */
    uint32_t frame;     /* low 32 bits of the frame */
    uint16_t word;
    uint8_t ev;         /* proto_ev_t */
    uint8_t type;
    uint8_t arg;
    uint8_t attempt;
    uint8_t alert;
    uint8_t n;
} proto_event_t;

#define PROTO_FRAME_US 2560u

/* Frame context (both mask the handler themselves). Setting mute while it
 * is off drops the link at once ("EC Communications Down", detail
 * "ectest: link dropped"); observe off -> on empties the log. */
void proto_test_set(const proto_test_t *t);
void proto_test_get(proto_test_t *t);
/* Frame context: take up to max recorded events, oldest first. *lost: the
 * events that did not fit since the last call (the log is full). */
unsigned proto_test_take(proto_event_t *out, unsigned max, uint32_t *lost);

#endif
