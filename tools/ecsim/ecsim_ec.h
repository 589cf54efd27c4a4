/* ecsim_ec.h - private to the EC's files (ecsim_ec*.c; the list is at the
 * top of ecsim_ec.c): what one part of the EC calls in another. ecsim.c
 * and the rest of ecsim see only ecsim.h. All of it runs in ecsim's one
 * thread; `now` is port_clock_ns() time. */
#ifndef ECSIM_EC_H
#define ECSIM_EC_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "ecsim.h"

#define NS_PER_S 1000000000ull
#define NS_PER_MS 1000000ull

/* ---- ecsim_ec.c: state and log lines ---- */
const char *ec_state_name(ecsim_state_t s);
/* Routine lines: stdout, unless --quiet. */
void ec_note(const ecsim_t *ec, uint64_t now, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* Anomalies: stderr, always (up to a limit); counted in the summary. */
void ec_warn(ecsim_t *ec, uint64_t now, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* Deterministic garbage, run after run. */
uint32_t ec_rnd(ecsim_t *ec);
void ec_set_state(ecsim_t *ec, ecsim_state_t s, uint64_t now);

/* ---- ecsim_ec_send.c: sending, through the shadow decoder ---- */
void ec_queue_raw(ecsim_t *ec, const uint8_t *b, size_t n);
/* A garbage byte that never completes a frame at the INS. */
void ec_queue_garbage_byte(ecsim_t *ec, uint8_t b);
/* Empty the INS's decoder with bytes that cannot start a frame. */
void ec_shadow_flush(ecsim_t *ec);
void ec_send_word(ecsim_t *ec, pio_kind_t kind, uint16_t word);
void ec_send_ef(ecsim_t *ec, uint16_t ef);

/* ---- ecsim_ec_out.c: the output machine ---- */
void ec_out_next(ecsim_t *ec, uint64_t now);
void ec_out_submit(ecsim_t *ec, const ecsim_xfer_t *x, uint64_t now);
void ec_out_abort(ecsim_t *ec);
/* A NAK or a T_RESP expiry of the transfer open. */
void ec_out_failed(ecsim_t *ec, uint64_t now, const char *why);
/* the INS's answers to our transfers */
void ec_on_rtr(ecsim_t *ec, uint64_t now);
void ec_on_ack(ecsim_t *ec, uint64_t now);
void ec_on_nak(ecsim_t *ec, uint64_t now);
void ec_on_attn1(ecsim_t *ec, uint64_t now);

/* ---- ecsim_ec_enable.c: enabling and the selection ---- */
void ec_submit_select(ecsim_t *ec, uint16_t sel, ecsim_purpose_t purpose, uint64_t now);
void ec_enable_start(ecsim_t *ec, uint64_t now, bool attn2, bool bad_test);
void ec_enable_retry_later(ecsim_t *ec, uint64_t now);
void ec_go_disabled(ecsim_t *ec, uint64_t now);
void ec_became_enabled(ecsim_t *ec, uint64_t now);

/* ---- ecsim_ec_in.c: the input machine ---- */
void ec_in_abort(ecsim_t *ec);

/* ---- ecsim_ec_check.c: the checks of every valid INS message (4.3's
 * validation itself: tools/lib/ec) ---- */
void ec_on_message(ecsim_t *ec, const msg_buf_t *m, bool retrans, uint64_t now);

/* ---- ecsim_ec_stats.c: period statistics ---- */
void ec_period_init(ecsim_period_t *p, double nominal_ms);
void ec_period_add(ecsim_period_t *p, uint64_t t_ns);
void ec_periods_break(ecsim_t *ec);

/* ---- ecsim_ec_inject.c: the scripted faults ---- */
/* The index fault of this kind covering transfer no, if any (counted). */
ecsim_fault_t *ec_index_fault(ecsim_t *ec, ecsim_fault_kind_t kind, uint32_t no);
/* One firing of a fault by time. */
void ec_fire(ecsim_t *ec, ecsim_fault_t *f, uint64_t now);
/* Stray data words due, only between our own transfers. */
void ec_flood(ecsim_t *ec);

#endif
