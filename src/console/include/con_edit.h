/* con_edit.h - the input line of the operator console (operator.md 1, 2):
 * a bounded line editor (the key codes are port_console.h's)
 * with a small history. Pure: no I/O, usable on any platform. */
#ifndef CON_EDIT_H
#define CON_EDIT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "cmd.h"
#include "port_console.h"   /* CON_KEY_*: the keys the back ends deliver */

#define CON_EDIT_MAX CMD_LINE_MAX     /* characters of a line */

typedef struct {
    char line[CON_EDIT_MAX + 1u];
    uint32_t len, cur;                /* length, cursor (0..len) */
    bool overflow;                    /* characters were refused */
    char hist[CON_HISTORY][CON_EDIT_MAX + 1u];
    uint32_t nhist, hpos;             /* entries; browsing position (nhist = none) */
} con_edit_t;

#define CON_EDIT_NONE 0               /* key consumed, line changed or not */
#define CON_EDIT_SUBMIT 1             /* ENTER: *out holds the line */
#define CON_EDIT_REFUSED 2            /* key refused (line full): ring the bell */
#define CON_EDIT_OTHER 3              /* not an editing key (ESC, REDRAW, ...) */

/* con_edit_byte_key(): line mode's key of a byte, declared in
 * port_console.h (the line back ends call it; con_edit.c implements it). */

void con_edit_init(con_edit_t *e);
/* Feed one key. On CON_EDIT_SUBMIT the line is copied to out (cap bytes),
 * entered into the history and cleared; *overflowed tells whether
 * characters were refused while it was typed. */
int con_edit_key(con_edit_t *e, int key, char *out, size_t cap, bool *overflowed);
const char *con_edit_line(const con_edit_t *e);
uint32_t con_edit_cursor(const con_edit_t *e);

#endif
