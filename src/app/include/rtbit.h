/* rtbit.h - runtime BIT (spec 3.14, interface.md 6): decode the attitude and
 * navigation output buffers that are being sent and check the header, both
 * test words and every field against its valid range. A failing field
 * raises "Runtime Bit Failure" once until it passes again; the latch (STATUS
 * bit 2 and BIT_WORD bit 4) holds until the operator's next ENTER. This
 * module owns the failing set and the latch. Frame context. */
#ifndef RTBIT_H
#define RTBIT_H

#include <stdbool.h>
#include <stdint.h>

#include "msg.h"

/* pseudo-fields for the frame checks, after the message fields */
#define RTBIT_ITEM_ATT_FRAME  ((int)MSG_F_COUNT)          /* header / test words */
#define RTBIT_ITEM_NAV_FRAME  ((int)MSG_F_COUNT + 1)
#define RTBIT_ITEM_COUNT      ((int)MSG_F_COUNT + 2)

void rtbit_init(void);
/* One pass over the buffers being sent: att / nav is NULL when that
 * message is not (deselected, or none built since it was selected): a
 * buffer the EC no longer receives is not checked. Posts RTBIT_ENTRY and
 * RTBIT_EXIT (the failing items or PASS, and the pass's duration in us).
 * Returns the number of failing items. */
int rtbit_pass(const msg_buf_t *att, const msg_buf_t *nav);
/* Check one buffer of its type; sets bit i of *failing (64-bit mask over
 * RTBIT items) for every failing item. Pure. */
int rtbit_check(const msg_buf_t *m, uint8_t type, uint64_t *failing);
uint64_t rtbit_failing(void);
uint32_t rtbit_runs(void);
/* The latch: set by a pass with a failure, cleared by ENTER (failures
 * still present latch again at the next pass). */
bool rtbit_latched(void);
void rtbit_clear_latch(void);

#endif
