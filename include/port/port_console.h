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
#include <stdint.h>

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

/* The screen model a full-screen back end draws: the console's formatting
 * (con_screen.h) fills it, the back end shows it. Here, with the port, so
 * that a back end needs no header above the port. */
#define CON_ROWS 24
#define CON_COLS 80

typedef struct {
    char row[CON_ROWS][CON_COLS + 1];   /* each exactly CON_COLS wide, blank padded */
    uint32_t dirty;                     /* bit r: row r changed since the last draw */
    int cur_row, cur_col;               /* where the cursor stands */
    bool small;                         /* the terminal is smaller than 80 x 24 */
    char small_msg[CON_COLS + 1];       /* what to show then */
} con_screen_t;

typedef struct port_con {
    const char *name;
    /* A full-screen back end's own screen model (con_screen.h), which the
     * console fills and draw() shows; NULL for a line back end, which then
     * costs no screen memory (the board's 2 KB). */
    con_screen_t *screen;
    /* Returns 0 or a negative errno (e.g. -ENOTTY: no usable terminal). */
    int (*open)(void);
    void (*close)(void);
    /* Non-blocking: a key (CON_KEY_* above), CON_KEY_NONE or CON_KEY_EOF. */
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

/* ---- implemented by the console (src/console/con_edit.c), called by the
 * line back ends: declared here so that a port needs no header above it. */
/* Line mode (a byte stream: the headless console's stdin, the board's
 * UART): the key of byte c, or CON_KEY_NONE for a byte that is none. CR,
 * LF or CR LF end a line (*last_cr, false at the start, remembers a CR so
 * that the LF after it counts once); BS and DEL erase; ESC shows the next
 * alert; a tab and printable ASCII are themselves; other control bytes and
 * 8-bit bytes are not part of the language. */
int con_edit_byte_key(bool *last_cr, uint8_t c);

#endif
