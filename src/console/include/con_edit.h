/* con_edit.h - the input line of the operator console (operator.md 1, 2):
 * key codes shared by every terminal back end, and a bounded line editor
 * with a small history. Pure: no I/O, usable on any platform. */
#ifndef CON_EDIT_H
#define CON_EDIT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "cmd.h"

/* Keys as the back ends deliver them: printable ASCII (0x20-0x7e) is the
 * character itself; everything else is one of these. */
enum {
    CON_KEY_NONE = -1,        /* nothing waiting (non-blocking read) */
    CON_KEY_EOF = -2,         /* the input ended (headless stdin closed) */
    CON_KEY_ENTER = 0x100,
    CON_KEY_BACKSPACE,
    CON_KEY_DELETE,
    CON_KEY_LEFT,
    CON_KEY_RIGHT,
    CON_KEY_HOME,
    CON_KEY_END,
    CON_KEY_UP,               /* history: previous line */
    CON_KEY_DOWN,             /* history: next line */
    CON_KEY_KILL,             /* Ctrl-U: clear the line */
    CON_KEY_ESC,              /* next alert */
    CON_KEY_REDRAW,           /* Ctrl-L */
    CON_KEY_RESIZE,           /* the terminal changed size */
};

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

/* Line mode (a byte stream: the headless console's stdin, the board's
 * UART): the key of byte c, or CON_KEY_NONE for a byte that is none. CR,
 * LF or CR LF end a line (*last_cr, false at the start, remembers a CR so
 * that the LF after it counts once); BS and DEL erase; ESC shows the next
 * alert; a tab and printable ASCII are themselves; other control bytes and
 * 8-bit bytes are not part of the language. */
int con_edit_byte_key(bool *last_cr, uint8_t c);

void con_edit_init(con_edit_t *e);
/* Feed one key. On CON_EDIT_SUBMIT the line is copied to out (cap bytes),
 * entered into the history and cleared; *overflowed tells whether
 * characters were refused while it was typed. */
int con_edit_key(con_edit_t *e, int key, char *out, size_t cap, bool *overflowed);
const char *con_edit_line(const con_edit_t *e);
uint32_t con_edit_cursor(const con_edit_t *e);

#endif
