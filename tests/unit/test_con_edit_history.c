/* test_con_edit_history.c - the line editor's history and cursor edges
 * (con_edit.h) beside test_con_edit: an empty line is not remembered, the
 * same line twice in a row is remembered once, the history keeps the last
 * CON_HISTORY lines, Up and Down walk it and stop at its ends (refused),
 * Right moves only inside the line, ENTER without the overflow flag. */
#include <stdio.h>
#include <string.h>

#include "con_edit.h"
#include "tcheck.h"

static con_edit_t e;
static char out[CON_EDIT_MAX + 1];

static int key(int k)
{
    bool ovf = true;
    int r = con_edit_key(&e, k, out, sizeof out, &ovf);
    if (r == CON_EDIT_SUBMIT) {
        CHECK(!ovf);
    }
    return r;
}

static void line(const char *s)
{
    for (; *s != '\0'; s++) {
        CHECK_EQ(key((unsigned char)*s), CON_EDIT_NONE);
    }
    CHECK_EQ(key(CON_KEY_ENTER), CON_EDIT_SUBMIT);
}

int main(void)
{
    con_edit_init(&e);
    CHECK_EQ(key(CON_KEY_UP), CON_EDIT_REFUSED);       /* no history yet */
    CHECK_EQ(key(CON_KEY_DOWN), CON_EDIT_REFUSED);
    CHECK_EQ(key(CON_KEY_ENTER), CON_EDIT_SUBMIT);     /* an empty line ... */
    CHECK_STR(out, "");
    CHECK_EQ(key(CON_KEY_UP), CON_EDIT_REFUSED);       /* ... is not remembered */
    CHECK_EQ(e.nhist, 0u);

    line("SHOW ALL");
    line("SHOW ALL");                                 /* twice in a row: once */
    CHECK_EQ(e.nhist, 1u);
    line("RESUME");
    line("SHOW ALL");                                 /* not in a row: again */
    CHECK_EQ(e.nhist, 3u);

    /* Up walks back, stops at the oldest; Down walks forward to an empty line */
    CHECK_EQ(key(CON_KEY_UP), CON_EDIT_NONE);
    CHECK_STR(con_edit_line(&e), "SHOW ALL");
    CHECK_EQ(key(CON_KEY_UP), CON_EDIT_NONE);
    CHECK_STR(con_edit_line(&e), "RESUME");
    CHECK_EQ(key(CON_KEY_UP), CON_EDIT_NONE);
    CHECK_STR(con_edit_line(&e), "SHOW ALL");
    CHECK_EQ(key(CON_KEY_UP), CON_EDIT_REFUSED);
    CHECK_EQ(key(CON_KEY_DOWN), CON_EDIT_NONE);
    CHECK_STR(con_edit_line(&e), "RESUME");
    CHECK_EQ(key(CON_KEY_DOWN), CON_EDIT_NONE);
    CHECK_EQ(key(CON_KEY_DOWN), CON_EDIT_NONE);
    CHECK_STR(con_edit_line(&e), "");
    CHECK_EQ(key(CON_KEY_DOWN), CON_EDIT_REFUSED);

    /* Right: only up to the end of the line */
    CHECK_EQ(key('A'), CON_EDIT_NONE);
    CHECK_EQ(key('B'), CON_EDIT_NONE);
    CHECK_EQ(key(CON_KEY_HOME), CON_EDIT_NONE);
    CHECK_EQ(con_edit_cursor(&e), 0u);
    CHECK_EQ(key(CON_KEY_RIGHT), CON_EDIT_NONE);
    CHECK_EQ(con_edit_cursor(&e), 1u);
    CHECK_EQ(key(CON_KEY_RIGHT), CON_EDIT_NONE);
    CHECK_EQ(key(CON_KEY_RIGHT), CON_EDIT_NONE);       /* at the end: stays */
    CHECK_EQ(con_edit_cursor(&e), 2u);
    CHECK_EQ(key('C'), CON_EDIT_NONE);
    CHECK_STR(con_edit_line(&e), "ABC");
    CHECK_EQ(key(CON_KEY_LEFT), CON_EDIT_NONE);
    CHECK_EQ(key(CON_KEY_LEFT), CON_EDIT_NONE);
    CHECK_EQ(key(CON_KEY_LEFT), CON_EDIT_NONE);
    CHECK_EQ(key(CON_KEY_LEFT), CON_EDIT_NONE);        /* at the start: stays */
    CHECK_EQ(con_edit_cursor(&e), 0u);
    CHECK_EQ(key(CON_KEY_END), CON_EDIT_NONE);
    CHECK_EQ(con_edit_cursor(&e), 3u);
    CHECK_EQ(key(CON_KEY_KILL), CON_EDIT_NONE);

    /* the history keeps the last CON_HISTORY lines */
    char l[16];
    for (unsigned i = 0; i < CON_HISTORY + 5; i++) {
        snprintf(l, sizeof l, "L%u", i);
        line(l);
    }
    CHECK_EQ(e.nhist, CON_HISTORY);
    unsigned ups = 0;
    while (key(CON_KEY_UP) == CON_EDIT_NONE) {
        ups++;
    }
    CHECK_EQ(ups, CON_HISTORY);
    snprintf(l, sizeof l, "L%u", 5u);                  /* the oldest kept */
    CHECK_STR(con_edit_line(&e), l);
    /* ENTER without asking about an overflow */
    CHECK_EQ(con_edit_key(&e, CON_KEY_ENTER, out, sizeof out, NULL), CON_EDIT_SUBMIT);
    CHECK_STR(out, l);
    CHECK_STR(con_edit_line(&e), "");
    CHECK_EQ(key(CON_KEY_UP), CON_EDIT_NONE);
    /* a key the editor does not know */
    CHECK_EQ(key(CON_KEY_ESC), CON_EDIT_OTHER);
    CHECK_STR(con_edit_line(&e), l);
    return tcheck_done();
}
