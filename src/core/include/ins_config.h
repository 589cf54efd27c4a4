/* ins_config.h - every size of the firmware that a platform may set, in
 * one place, with the rules they must keep checked at compile time.
 *
 * A platform's overlay is read first: CMake defines INS_CONFIG_OVERLAY as
 * the header's name (the board: drivers/board/ins_config_board.h, which
 * sizes the queues for 24 KiB of RAM); every value it leaves alone keeps
 * the default below. No source file defines its own size any more. */
#ifndef INS_CONFIG_H
#define INS_CONFIG_H

#ifdef INS_CONFIG_OVERLAY
#include INS_CONFIG_OVERLAY
#endif

/* ---- queues between the contexts (ring.h: powers of two) ---- */
#ifndef INS_EVT_QUEUE_LEN
#define INS_EVT_QUEUE_LEN 256u      /* events, frame/handler -> background */
#endif
#ifndef INS_TRACE_QUEUE_LEN
#define INS_TRACE_QUEUE_LEN 4096u   /* trace samples, frame -> background */
#endif
#ifndef INS_CMD_QUEUE_LEN
#define INS_CMD_QUEUE_LEN 16u       /* command lines, background -> frame */
#endif

/* ---- the command language ---- */
#define CMD_LINE_MAX 127u           /* characters of one command line (operator.md 2) */
#define INS_LINE_LEN (CMD_LINE_MAX + 1u)   /* a queued line with its NUL */
#ifndef CMD_SCRIPT_MAX_LINES
#define CMD_SCRIPT_MAX_LINES 256u   /* lines of a --script */
#endif
#define CMD_SCRIPT_PER_FRAME 4u     /* script lines a frame executes at most */
#define CMD_TYPED_PER_FRAME 4u      /* typed lines a frame executes at most */

/* ---- the console ---- */
#define ALERT_LIST_MIN 50u          /* spec 3.4: at least 50 alerts listed */
#ifndef ALERT_LIST_CAP
#define ALERT_LIST_CAP 64u
#endif
/* The longest detail an alert event carries (a name of EVT_NAME_LEN - 1,
 * " = ", a value as %.10g in 17 characters, " (", a reason of EVT_TEXT_LEN
 * - 1, ")"), with its NUL: con.c checks it against evt.h. Each listed
 * alert keeps ALERT_DETAIL_LEN of it (50 to 64 alerts: the list costs
 * ALERT_LIST_CAP x ALERT_DETAIL_LEN bytes); a board short of RAM may keep
 * less, DX always records the whole detail. */
#define ALERT_DETAIL_FULL 88u
#ifndef ALERT_DETAIL_LEN
#define ALERT_DETAIL_LEN ALERT_DETAIL_FULL
#endif
#ifndef CON_HISTORY
#define CON_HISTORY 16u             /* lines kept for Up / Down */
#endif
#ifndef DX_BUF_LEN
#define DX_BUF_LEN 8192u            /* the DX writer's output buffer, bytes */
#endif
#define DX_LINE_MAX 320u            /* one formatted DX record, bytes */

/* ---- the link ---- */
#ifndef PIO_TX_QUEUE_BYTES
#define PIO_TX_QUEUE_BYTES 2048u    /* the word driver's transmit queue: 512 words */
#endif

/* the acceptance test's event log in the protocol (proto.h, proto_test_take):
 * the frame empties it every 2.56 ms */
#ifndef PROTO_TEST_EVENTS
#define PROTO_TEST_EVENTS 512u
#endif

/* ---- the schedule ---- */
#ifndef INS_BUDGET_SCALE
#define INS_BUDGET_SCALE 1          /* task budgets are the host's times this */
#endif

/* ---- initial BIT ---- */
#ifndef BIT_TEST_AREA_BYTES
#define BIT_TEST_AREA_BYTES 4096u   /* the RAM the march tests destructively */
#endif

/* ---- the rules ---- */
#define INS_CONFIG_POW2(x) ((x) > 0u && ((x) & ((x) - 1u)) == 0u)
_Static_assert(INS_CONFIG_POW2(INS_EVT_QUEUE_LEN), "INS_EVT_QUEUE_LEN: a power of two (ring.h)");
_Static_assert(INS_CONFIG_POW2(INS_TRACE_QUEUE_LEN),
               "INS_TRACE_QUEUE_LEN: a power of two (ring.h)");
_Static_assert(INS_CONFIG_POW2(INS_CMD_QUEUE_LEN), "INS_CMD_QUEUE_LEN: a power of two (ring.h)");
_Static_assert(INS_CONFIG_POW2(PIO_TX_QUEUE_BYTES) && PIO_TX_QUEUE_BYTES >= 4u,
               "PIO_TX_QUEUE_BYTES: a power of two, at least one word frame");
_Static_assert(INS_CONFIG_POW2(PROTO_TEST_EVENTS), "PROTO_TEST_EVENTS: a power of two");
_Static_assert(ALERT_DETAIL_LEN >= 48u && ALERT_DETAIL_LEN <= ALERT_DETAIL_FULL,
               "ALERT_DETAIL_LEN: 48 to ALERT_DETAIL_FULL");
_Static_assert(ALERT_LIST_CAP >= ALERT_LIST_MIN, "ALERT_LIST_CAP: spec 3.4 wants 50 at least");
_Static_assert(CON_HISTORY >= 1u, "CON_HISTORY: at least one line");
_Static_assert(DX_BUF_LEN >= DX_LINE_MAX, "DX_BUF_LEN: a DX record must fit the buffer");
_Static_assert(CMD_SCRIPT_MAX_LINES >= 2u, "CMD_SCRIPT_MAX_LINES: at least 2");
_Static_assert(INS_LINE_LEN == CMD_LINE_MAX + 1u, "a queued line holds a whole command");
_Static_assert(CMD_TYPED_PER_FRAME >= 1u && CMD_SCRIPT_PER_FRAME >= 1u,
               "a frame executes at least one line of each kind");
_Static_assert(INS_BUDGET_SCALE >= 1, "INS_BUDGET_SCALE: at least 1");
_Static_assert(BIT_TEST_AREA_BYTES % 4u == 0u && BIT_TEST_AREA_BYTES >= 64u,
               "BIT_TEST_AREA_BYTES: whole words, enough for the address lines");

#endif
