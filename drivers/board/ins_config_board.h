/* ins_config_board.h - the board's sizes (the overlay of ins_config.h,
 * named by INS_CONFIG_OVERLAY in cmake/board.cmake): 24 KiB of RAM for
 * .data, .bss, heap and stack, the BIT test area apart. Queue lengths are
 * powers of two (ring.h); ins_config.h checks every rule. */
#ifndef INS_CONFIG_BOARD_H
#define INS_CONFIG_BOARD_H

/* events: an ENTER of every parameter posts 25 at once */
#define INS_EVT_QUEUE_LEN 32u
/* trace rows: the background empties the queue every pass it gets (2
 * rows: 82 ms at boot_motion's row every 16 frames; QEMU's UART takes a
 * row at once, hardware at 115200 baud would not keep up at that rate in
 * any case, docs/board.md). 2, not 8: a row grew by the error model's
 * true_ twins (88 B) and the RAM had 8 bytes left (docs/board.md, "Not
 * done / limits", the error model) */
#define INS_TRACE_QUEUE_LEN 2u
/* command lines from the UART console: QEMU hands a pasted burst over at
 * once (board.console types 7 lines), the frame takes 4 a frame */
#define INS_CMD_QUEUE_LEN 8u
/* transmit: 128 words, where the protocol has one message in flight at a
 * time (at most 15 words and its EOM) besides its replies */
#define PIO_TX_QUEUE_BYTES 512u
/* the RAM march's area (linker/mps2_an385.ld places it apart) */
#define BIT_TEST_AREA_BYTES 8192u
/* the console: no scripts (no --script on the board; 2 is the least the
 * table's code compiles warning-free with), a DX buffer of 384 bytes (a
 * record is at most 320; written out every background pass), no line
 * history (line mode has no Up / Down keys), the alert list at the 50
 * entries the console uses */
#define CMD_SCRIPT_MAX_LINES 2u
#define DX_BUF_LEN 384u
#define CON_HISTORY 1u
#define ALERT_LIST_CAP 50u
/* a listed alert keeps 47 characters of its detail, as before: the whole
 * 87 would cost 50 x 40 = 2000 bytes more of RAM, and about 240 are left;
 * DX records the whole detail (con.c formats it from the event) */
#define ALERT_DETAIL_LEN 48u
/* soft double precision on a 25 MHz M3: task budgets ten times the host's */
#define INS_BUDGET_SCALE 10
/* the acceptance run of the EC is not in the image: its protocol event
 * log is one entry, never recorded into */
#define PROTO_TEST_EVENTS 1u

#endif
