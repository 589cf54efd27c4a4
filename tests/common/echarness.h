/* echarness.h - a scripted external computer for in-process tests: the INS
 * runs in virtual time over the loopback link of the test port; the test
 * steps frames, injects EC words between frames (as the link handler would
 * deliver them during the last frame run) and reads the INS's words. */
#ifndef ECHARNESS_H
#define ECHARNESS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "alert.h"
#include "msg.h"
#include "pio_frame.h"

typedef struct {
    pio_kind_t kind;
    uint16_t word;
    uint64_t frame;      /* the frame after which the test read it */
} h_word_t;

/* Fresh INS: sea state 3, GMT 12:00:00 at frame 0, loopback link; frame 0
 * is run. */
void h_init(void);
/* Run n more frames. */
void h_frames(uint64_t n);
/* Skip n frame numbers without running them, as the host's timer does
 * after a hold-up longer than its catch-up (port_timer.h): the next frame
 * run is n later. */
void h_skip(uint64_t n);
/* Number of the last frame run. */
uint64_t h_now(void);
/* EC -> INS */
void h_send_ef(uint16_t ef);
void h_send_data(uint16_t w);
void h_send_words(const uint16_t *w, unsigned n);
void h_send_bytes(const uint8_t *b, size_t n);
/* INS -> EC: decode everything the INS wrote since the last call into the
 * receive queue; then h_next() takes the oldest word (false if none). */
bool h_next(h_word_t *w);
size_t h_queued(void);
/* Discard everything received so far. */
void h_flush(void);
/* Take the next word and check it is this EF / this data word; the check is
 * counted in tcheck and prints what came instead. */
bool h_expect_ef(uint16_t ef, const char *file, int line);
bool h_expect_data(uint16_t w, const char *file, int line);
bool h_expect_nothing(const char *file, int line);
#define EXPECT_EF(ef) h_expect_ef((ef), __FILE__, __LINE__)
#define EXPECT_DATA(w) h_expect_data((w), __FILE__, __LINE__)
#define EXPECT_NOTHING() h_expect_nothing(__FILE__, __LINE__)
/* Read a whole message the INS sends after we answered its SOM with RTR:
 * its words up to EOM (checked). Returns the word count, or -1. */
int h_read_message(msg_buf_t *out, const char *file, int line);
#define READ_MESSAGE(m) h_read_message((m), __FILE__, __LINE__)

/* Alerts raised since the last h_alerts_clear() (events drained here). */
void h_events(void);
int h_alert_count(alert_id_t id);
/* Detail (name) of the last alert of this id, "" if none. */
const char *h_alert_name(alert_id_t id);
int h_alert_total(void);
void h_alerts_clear(void);
/* DX COMMS records seen, in order, as a string "DOWN UP ENABLED ..." */
const char *h_comms_history(void);
void h_comms_clear(void);

/* The whole enabling sequence of interface.md 4.4, checked; then select
 * data (sel != 0). Leaves the INS ENABLED with the selection accepted and
 * the received queue empty. */
void h_enable(uint16_t sel, const char *file, int line);
#define ENABLE(sel) h_enable((sel), __FILE__, __LINE__)
/* Send a select-data input transfer (SOM, RTR expected, words, EOM) and
 * return the INS's answer (ACK or NAK EF code, or 0 if none). */
uint16_t h_select(uint16_t data_id);

#endif
