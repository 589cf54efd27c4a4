/* con_edit.c - the console's line editor (see con_edit.h). */
#include "con_edit.h"

#include <string.h>

#include "txt.h"

int con_edit_byte_key(bool *last_cr, uint8_t c)
{
    bool was_cr = *last_cr;
    *last_cr = c == (uint8_t)'\r';
    if (c == (uint8_t)'\n' && was_cr) {
        return CON_KEY_NONE;   /* CR LF from a terminal is one end of line */
    }
    if (c == (uint8_t)'\n' || c == (uint8_t)'\r') {
        return CON_KEY_ENTER;
    }
    if (c == 0x1bu) {
        return CON_KEY_ESC;
    }
    if (c == 0x7fu || c == 0x08u) {
        return CON_KEY_BACKSPACE;
    }
    if (c == (uint8_t)'\t' || (c >= 0x20u && c <= 0x7eu)) {
        return c;
    }
    return CON_KEY_NONE;
}

void con_edit_init(con_edit_t *e)
{
    (void)memset(e, 0, sizeof *e);
}

static void set_line(con_edit_t *e, const char *s)
{
    e->len = (uint32_t)txt_copy(e->line, sizeof e->line, s);
    e->cur = e->len;
}

static void remember(con_edit_t *e)
{
    if (e->len == 0u) {
        return;
    }
    if (e->nhist > 0u && strcmp(e->hist[e->nhist - 1u], e->line) == 0) {
        return;   /* no duplicates in a row */
    }
    if (e->nhist == CON_HISTORY) {
        (void)memmove(e->hist[0], e->hist[1], sizeof e->hist[0] * (CON_HISTORY - 1u));
        e->nhist--;
    }
    (void)txt_copy(e->hist[e->nhist++], sizeof e->hist[0], e->line);
}

/* A printable character at the cursor. */
static int insert_key(con_edit_t *e, int key)
{
    if (e->len >= CON_EDIT_MAX) {
        e->overflow = true;
        return CON_EDIT_REFUSED;
    }
    (void)memmove(e->line + e->cur + 1u, e->line + e->cur, e->len - e->cur + 1u);
    e->line[e->cur++] = (char)key;
    e->len++;
    e->hpos = e->nhist;
    return CON_EDIT_NONE;
}

/* Up / Down: the history. */
static int history_key(con_edit_t *e, int key)
{
    if (key == CON_KEY_UP) {
        if (e->hpos == 0u || e->nhist == 0u) {
            return CON_EDIT_REFUSED;
        }
        if (e->hpos > e->nhist) {
            e->hpos = e->nhist;
        }
        e->hpos--;
        set_line(e, e->hist[e->hpos]);
        return CON_EDIT_NONE;
    }
    if (e->hpos >= e->nhist) {
        return CON_EDIT_REFUSED;
    }
    e->hpos++;
    set_line(e, e->hpos < e->nhist ? e->hist[e->hpos] : "");
    return CON_EDIT_NONE;
}

/* Enter: the line out, into the history, a fresh line. */
static int submit_key(con_edit_t *e, char *out, size_t cap, bool *overflowed)
{
    (void)txt_copy(out, cap, e->line);
    if (overflowed != NULL) {
        *overflowed = e->overflow;
    }
    remember(e);
    e->len = e->cur = 0;
    e->line[0] = '\0';
    e->overflow = false;
    e->hpos = e->nhist;
    return CON_EDIT_SUBMIT;
}

int con_edit_key(con_edit_t *e, int key, char *out, size_t cap, bool *overflowed)
{
    if (key == (int)'\t') {
        key = (int)' ';   /* blanks and tabs are the same to the language */
    }
    if (key >= 0x20 && key <= 0x7e) {
        return insert_key(e, key);
    }
    switch (key) {
    case CON_KEY_ENTER:
        return submit_key(e, out, cap, overflowed);
    case CON_KEY_BACKSPACE:
        if (e->cur == 0u) {
            return CON_EDIT_REFUSED;
        }
        (void)memmove(e->line + e->cur - 1u, e->line + e->cur, e->len - e->cur + 1u);
        e->cur--;
        e->len--;
        return CON_EDIT_NONE;
    case CON_KEY_DELETE:
        if (e->cur == e->len) {
            return CON_EDIT_REFUSED;
        }
        (void)memmove(e->line + e->cur, e->line + e->cur + 1u, e->len - e->cur);
        e->len--;
        return CON_EDIT_NONE;
    case CON_KEY_LEFT:
        if (e->cur > 0u) {
            e->cur--;
        }
        return CON_EDIT_NONE;
    case CON_KEY_RIGHT:
        if (e->cur < e->len) {
            e->cur++;
        }
        return CON_EDIT_NONE;
    case CON_KEY_HOME:
        e->cur = 0;
        return CON_EDIT_NONE;
    case CON_KEY_END:
        e->cur = e->len;
        return CON_EDIT_NONE;
    case CON_KEY_KILL:
        e->len = e->cur = 0;
        e->line[0] = '\0';
        e->overflow = false;
        return CON_EDIT_NONE;
    case CON_KEY_UP:
    case CON_KEY_DOWN:
        return history_key(e, key);
    default:
        return CON_EDIT_OTHER;
    }
}

const char *con_edit_line(const con_edit_t *e)
{
    return e->line;
}

uint32_t con_edit_cursor(const con_edit_t *e)
{
    return e->cur;
}
