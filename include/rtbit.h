/* rtbit.h - runtime BIT (spec 3.14, interface.md 6): decode the attitude and
 * navigation output buffers and check the header, both test words and every
 * field against its valid range. A failing field raises "Runtime Bit Failure"
 * once until it passes again; STATUS bit 2 and BIT_WORD bit 4 latch until
 * the operator's next ENTER. Frame context. */
#ifndef RTBIT_H
#define RTBIT_H

#include <stdbool.h>
#include <stdint.h>

#include "msg.h"

/* pseudo-fields for the frame checks, after the message fields */
#define RTBIT_ITEM_ATT_FRAME  MSG_F_COUNT          /* header / test words */
#define RTBIT_ITEM_NAV_FRAME  (MSG_F_COUNT + 1)
#define RTBIT_ITEM_COUNT      (MSG_F_COUNT + 2)

void rtbit_init(void);
/* One pass over both buffers. Returns the number of failing items. */
int rtbit_run(void);
/* Check one buffer of its type; sets bit i of *failing (64-bit mask over
 * RTBIT items) for every failing item. Pure. */
int rtbit_check(const msg_buf_t *m, uint8_t type, uint64_t *failing);
uint64_t rtbit_failing(void);
uint32_t rtbit_runs(void);
/* ENTER: clear the latch (failures still present latch again next pass). */
void rtbit_clear_latch(void);

#endif
