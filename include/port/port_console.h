/* port_console.h - the operator's terminal (operator.md 1, 2): the only
 * platform-dependent part of the console. The console logic (con.h) and
 * the screen model (con_screen.h) are portable; a back end only moves keys
 * in and text out:
 *   host  - curses: the full 80 x 24 screen (drivers/posix/con_curses.c);
 *           headless: commands from stdin, plain lines to stdout
 *           (drivers/posix/con_headless.c)
 *   board - UART0 in line mode (what a board needs: open, a non-blocking
 *           key read, write a line; screen operations NULL).
 * Background context only: may block briefly on output, never a frame. */
#ifndef PORT_CONSOLE_H
#define PORT_CONSOLE_H

#include <stdbool.h>

#include "con_edit.h"
#include "con_screen.h"

typedef struct port_con {
    const char *name;
    /* A full-screen back end's own screen model (con_screen.h), which the
     * console fills and draw() shows; NULL for a line back end, which then
     * costs no screen memory (the board's 2 KB). */
    con_screen_t *screen;
    /* Returns 0 or a negative errno (e.g. -ENOTTY: no usable terminal). */
    int (*open)(void);
    void (*close)(void);
    /* Non-blocking: a key (con_edit.h), CON_KEY_NONE or CON_KEY_EOF. */
    int (*getkey)(void);
    /* Lines mode: print one line (no newline in it). 0 or negative errno. */
    int (*write_line)(const char *line);
    /* Screen mode (NULL in lines mode): the terminal's size; draw the
     * dirty rows of the model and place the cursor; the bell. */
    int (*size)(int *rows, int *cols);
    int (*draw)(const con_screen_t *scr);
    void (*bell)(void);
} port_con_t;

/* The back ends of this platform; NULL when it has none of that kind
 * (e.g. the host built without curses has no screen back end). */
const port_con_t *port_con_screen(void);
const port_con_t *port_con_lines(void);

#endif
