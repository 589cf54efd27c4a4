/* toollib.h - what the host tools (tools/) and the benchmarks (bench/)
 * share: a growable byte queue toward a non-blocking fd, raw mode of a
 * tty, the stop signals, nearest-rank percentiles, the benchmarks'
 * options, and message type tags and field values as text.
 *
 * Host code only: it allocates and uses stdio. Nothing of it belongs in the
 * firmware (src/, bit/, drivers/), which never links it. */
#ifndef TOOLLIB_H
#define TOOLLIB_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "msg.h"

/* ---- byte queue (tl_queue.c) ---- */

typedef struct {
    uint8_t *b;
    size_t off, len, cap;   /* the bytes waiting are b[off .. off + len) */
} tl_bq_t;                  /* zero-initialized: empty */

/* Queue n bytes: always accepted, the queue grows. 0 or -ENOMEM. */
int tl_bq_put(tl_bq_t *q, const uint8_t *p, size_t n);
/* Write what the (non-blocking) fd takes. Returns 0 (all written, or the
 * fd is full) or a negative errno when the peer is gone. */
int tl_bq_flush(tl_bq_t *q, int fd);
/* Forget what waits (nothing of a lost session is sent). */
void tl_bq_clear(tl_bq_t *q);
void tl_bq_free(tl_bq_t *q);

/* ---- terminals and signals (tl_sys.c) ---- */

/* Raw mode (cfmakeraw; reads return at 1 byte, no timer). Returns 0 or a
 * negative errno; *failed (unless failed is NULL) names the call that
 * failed ("tcgetattr", "tcsetattr"). errno is left as that call set it. */
int tl_tty_raw(int fd, const char **failed);
/* SIGINT, SIGTERM and SIGHUP set the stop flag that tl_stopped() reads;
 * SIGPIPE is ignored (a gone peer shows as EPIPE). */
void tl_catch_stop_signals(void);
bool tl_stopped(void);

/* ---- figures and text (tl_text.c) ---- */

/* The p-th percentile (0 < p <= 100) of v[0..n) by nearest rank; sorts v
 * in place. NAN when n is 0. */
double tl_pct(double *v, size_t n, double p);
/* The benchmarks' options: --seconds N (*secs keeps its default when not
 * given), --rt, --kv. Returns 0, or 2 (the exit status) after printing
 * "usage: PROG [--seconds N] [--rt] [--kv]" on stderr. */
int tl_bench_opts(int argc, char **argv, const char *prog, double *secs, bool *rt, bool *kv);
/* A message type as the tools print it: ATT, NAV, TS, TEST, SELECT,
 * NAVSAT, else "type?". */
const char *tl_msg_tag(uint8_t type);
/* A field value as the tools print it: TIME32 hh:mm:ss.mmm, RAW16 0xNNNN,
 * BAM32s 7 decimals, DIST32 3, the others 4. Returns what snprintf does. */
int tl_fmt_field(char *out, size_t len, msg_enc_t enc, double v);

#endif
