/* test_con_edit - the console's line editor: insertion at the cursor,
 * Backspace, Delete, cursor keys, Ctrl-U, history, the 127-character limit
 * (refused keys, the over-long line flagged), tabs as blanks; the keys of
 * line-mode bytes. */
#include <string.h>

#include "con_edit.h"
#include "tcheck.h"

static con_edit_t e;
static char out[CON_EDIT_MAX + 1];
static bool ovf;

static int key(int k)
{
    return con_edit_key(&e, k, out, sizeof out, &ovf);
}

static void type(const char *s)
{
    for (; *s != '\0'; s++) {
        CHECK_EQ(key((unsigned char)*s), CON_EDIT_NONE);
    }
}

int main(void)
{
    con_edit_init(&e);
    type("SET ROLL_AMP = 1");
    CHECK_STR(con_edit_line(&e), "SET ROLL_AMP = 1");
    CHECK_EQ(con_edit_cursor(&e), 16);
    CHECK_EQ(key(CON_KEY_BACKSPACE), CON_EDIT_NONE);
    type("5");
    CHECK_STR(con_edit_line(&e), "SET ROLL_AMP = 5");
    /* into the middle */
    for (int i = 0; i < 4; i++) {
        key(CON_KEY_LEFT);
    }
    CHECK_EQ(con_edit_cursor(&e), 12);
    type("X");
    CHECK_STR(con_edit_line(&e), "SET ROLL_AMPX = 5");
    CHECK_EQ(key(CON_KEY_BACKSPACE), CON_EDIT_NONE);
    key(CON_KEY_HOME);
    CHECK_EQ(con_edit_cursor(&e), 0);
    CHECK_EQ(key(CON_KEY_BACKSPACE), CON_EDIT_REFUSED);   /* nothing before */
    CHECK_EQ(key(CON_KEY_DELETE), CON_EDIT_NONE);
    CHECK_STR(con_edit_line(&e), "ET ROLL_AMP = 5");
    type("S");
    key(CON_KEY_END);
    CHECK_EQ(key(CON_KEY_DELETE), CON_EDIT_REFUSED);      /* nothing after */
    CHECK_EQ(key(CON_KEY_RIGHT), CON_EDIT_NONE);
    CHECK_EQ(con_edit_cursor(&e), 16);
    CHECK_EQ(key(CON_KEY_ENTER), CON_EDIT_SUBMIT);
    CHECK_STR(out, "SET ROLL_AMP = 5");
    CHECK(!ovf);
    CHECK_STR(con_edit_line(&e), "");
    /* a tab is a blank */
    type("A\tB");
    CHECK_STR(con_edit_line(&e), "A B");
    CHECK_EQ(key(CON_KEY_KILL), CON_EDIT_NONE);
    CHECK_STR(con_edit_line(&e), "");
    /* history */
    type("ENTER");
    key(CON_KEY_ENTER);
    type("SHOW ALL");
    key(CON_KEY_ENTER);
    CHECK_EQ(key(CON_KEY_UP), CON_EDIT_NONE);
    CHECK_STR(con_edit_line(&e), "SHOW ALL");
    key(CON_KEY_UP);
    CHECK_STR(con_edit_line(&e), "ENTER");
    key(CON_KEY_UP);
    CHECK_STR(con_edit_line(&e), "SET ROLL_AMP = 5");
    CHECK_EQ(key(CON_KEY_UP), CON_EDIT_REFUSED);
    key(CON_KEY_DOWN);
    CHECK_STR(con_edit_line(&e), "ENTER");
    key(CON_KEY_DOWN);
    key(CON_KEY_DOWN);
    CHECK_STR(con_edit_line(&e), "");
    CHECK_EQ(key(CON_KEY_DOWN), CON_EDIT_REFUSED);
    /* the limit */
    for (unsigned i = 0; i < CON_EDIT_MAX; i++) {
        CHECK_EQ(key('A' + (int)(i % 26)), CON_EDIT_NONE);
    }
    CHECK_EQ(key('Z'), CON_EDIT_REFUSED);
    CHECK_EQ(strlen(con_edit_line(&e)), CON_EDIT_MAX);
    CHECK_EQ(key(CON_KEY_ENTER), CON_EDIT_SUBMIT);
    CHECK(ovf);                                   /* the caller refuses it */
    CHECK_EQ(strlen(out), CON_EDIT_MAX);
    type("OK");
    key(CON_KEY_ENTER);
    CHECK(!ovf);
    /* keys that are not editing keys */
    CHECK_EQ(key(CON_KEY_ESC), CON_EDIT_OTHER);
    CHECK_EQ(key(0x01), CON_EDIT_OTHER);
    /* the history keeps the last CON_HISTORY lines */
    con_edit_init(&e);
    for (int i = 0; i < 40; i++) {
        char l[8] = {'L', (char)('A' + i % 26), (char)('0' + i / 26), 0};
        type(l);
        key(CON_KEY_ENTER);
    }
    int n = 0;
    while (key(CON_KEY_UP) == CON_EDIT_NONE) {
        n++;
    }
    CHECK_EQ(n, CON_HISTORY);
    /* line mode bytes (headless stdin, the board's UART): CR, LF and CR LF
     * end a line once, BS and DEL erase, ESC, tab and printable pass */
    bool cr = false;
    static const uint8_t bytes[] = {'a', '\r', '\n', '\n', '\r', '\r', 0x08, 0x7f,
                                    0x1b, '\t', '~', 0x01, 0x80, 0xff};
    static const int keys[] = {'a', CON_KEY_ENTER, CON_KEY_NONE, CON_KEY_ENTER,
                               CON_KEY_ENTER, CON_KEY_ENTER, CON_KEY_BACKSPACE,
                               CON_KEY_BACKSPACE, CON_KEY_ESC, '\t', '~', CON_KEY_NONE,
                               CON_KEY_NONE, CON_KEY_NONE};
    for (size_t i = 0; i < sizeof bytes; i++) {
        CHECK_EQ(con_edit_byte_key(&cr, bytes[i]), keys[i]);
    }
    return tcheck_done();
}
