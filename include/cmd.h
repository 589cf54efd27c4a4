/* cmd.h - the operator command language (operator.md 2), executed in the
 * frame context: lines arrive through ins_submit_line(); results leave as
 * events (alerts, replies, DX records). No stdio, no allocation. */
#ifndef CMD_H
#define CMD_H

#include <stdint.h>

void cmd_init(void);
/* Execute one command line at this frame. Returns 0 if accepted, or the
 * alert_id_t it raised (> 0) when rejected. */
int cmd_execute(const char *line, uint64_t frame);

#endif
