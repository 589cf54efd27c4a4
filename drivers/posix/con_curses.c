/* con_curses.c - the full-screen console back end on a terminal
 * (port_console.h), with ncurses. The screen model (con_screen.h) says what
 * each of the 24 rows holds; this draws the rows that changed, places the
 * cursor, reads keys without waiting, and rings the bell.
 *
 * Signals: the program takes SIGINT, SIGTERM and SIGWINCH synchronously in
 * the background thread (main_posix.c), so the ncurses handlers never run
 * in the frame thread; a resize arrives as CON_KEY_RESIZE and size() then
 * adopts the new size. SIGTSTP is ignored: a suspended simulator would
 * silently stop answering the link. */
#include <errno.h>

#include "port_console.h"

#ifdef INS_HAVE_CURSES

#include <curses.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/ioctl.h>
#include <unistd.h>

static SCREEN *s_scr;

static int cu_open(void)
{
    if (!isatty(STDIN_FILENO) || !isatty(STDOUT_FILENO)) {
        return -ENOTTY;
    }
    const char *term = getenv("TERM");
    if (term == NULL || term[0] == '\0' || getenv("INS_NO_CURSES") != NULL) {
        return -ENOTTY;
    }
    signal(SIGTSTP, SIG_IGN);
    s_scr = newterm(NULL, stdout, stdin);
    if (s_scr == NULL) {
        return -ENOTTY;
    }
    set_term(s_scr);
    cbreak();              /* keys at once; ^C still raises SIGINT */
    noecho();
    nonl();
    keypad(stdscr, TRUE);
    nodelay(stdscr, TRUE);
    intrflush(stdscr, FALSE);
    set_escdelay(25);      /* ESC alone is a key here: do not wait a second */
    curs_set(1);
    clear();
    refresh();
    return 0;
}

static void cu_close(void)
{
    if (s_scr != NULL) {
        endwin();
        delscreen(s_scr);
        s_scr = NULL;
    }
}

static int cu_getkey(void)
{
    int ch = getch();
    switch (ch) {
    case ERR: return CON_KEY_NONE;
    case KEY_ENTER:
    case '\n':
    case '\r': return CON_KEY_ENTER;
    case KEY_BACKSPACE:
    case 127:
    case 8: return CON_KEY_BACKSPACE;
    case KEY_DC: return CON_KEY_DELETE;
    case KEY_LEFT: return CON_KEY_LEFT;
    case KEY_RIGHT: return CON_KEY_RIGHT;
    case KEY_HOME:
    case 1: return CON_KEY_HOME;           /* ^A */
    case KEY_END:
    case 5: return CON_KEY_END;            /* ^E */
    case KEY_UP: return CON_KEY_UP;
    case KEY_DOWN: return CON_KEY_DOWN;
    case 21: return CON_KEY_KILL;          /* ^U */
    case 27: return CON_KEY_ESC;
    case 12: return CON_KEY_REDRAW;        /* ^L */
    case KEY_RESIZE: return CON_KEY_RESIZE;
    default:
        if (ch == '\t' || (ch >= 0x20 && ch <= 0x7e)) {
            return ch;
        }
        return 0;          /* a key the console does not use */
    }
}

static int cu_size(int *rows, int *cols)
{
    struct winsize ws;
    if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_row > 0 && ws.ws_col > 0 &&
        (ws.ws_row != LINES || ws.ws_col != COLS)) {
        resizeterm(ws.ws_row, ws.ws_col);
        clear();
    }
    *rows = LINES;
    *cols = COLS;
    return 0;
}

static int cu_draw(const con_screen_t *scr)
{
    int rows = LINES, cols = COLS;
    for (int r = 0; r < CON_ROWS && r < rows; r++) {
        if (!(scr->dirty & (1u << r)) && !scr->small) {
            continue;
        }
        int w = cols < CON_COLS ? cols : CON_COLS;
        /* the bottom-right cell would scroll some terminals */
        if (r == rows - 1 && w == cols) {
            w--;
        }
        /* rows are blank padded to 80 columns: no clrtoeol, which after a
         * full-width row would clear the next one (the cursor wrapped) */
        mvaddnstr(r, 0, scr->row[r], w);
    }
    if (scr->small) {
        move(0, 0);
    } else {
        move(scr->cur_row, scr->cur_col);
    }
    refresh();
    return 0;
}

static void cu_bell(void)
{
    beep();
}

static con_screen_t s_screen;     /* the model the console fills for us */

static const port_con_t k_curses = {
    .name = "curses",
    .screen = &s_screen,
    .open = cu_open,
    .close = cu_close,
    .getkey = cu_getkey,
    .write_line = NULL,
    .size = cu_size,
    .draw = cu_draw,
    .bell = cu_bell,
};

const port_con_t *port_con_screen(void)
{
    return &k_curses;
}

#else

/* built without ncurses: no full-screen console, the headless one serves */
const port_con_t *port_con_screen(void)
{
    return NULL;
}

#endif
