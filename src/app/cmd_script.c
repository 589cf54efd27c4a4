/* cmd_script.c - timed command scripts (ins --script, see cmd.h).
 *
 * The script is loaded before the frames start into a bounded table sorted
 * by frame (stable: lines of one time keep their order) and executed by the
 * frame context at the first frame starting at or after each line's time.
 * So a run in virtual time is repeatable to the frame: nothing depends on
 * when the background happens to run. */
#include "cmd.h"

#include <string.h>

#include "evt.h"
#include "exec.h"
#include "txt.h"

typedef struct {
    uint64_t frame;
    char text[CMD_LINE_MAX + 1u];
} script_line_t;

static script_line_t s_lines[CMD_SCRIPT_MAX_LINES];
static uint32_t s_n;
static uint32_t s_next;
static uint32_t s_refused;     /* lines the INS refused as they ran */
static uint32_t s_first_refused;   /* index of the first of them */

static bool is_blank(char c)
{
    return c == ' ' || c == '\t' || c == '\r';
}

/* First frame starting at or after t_s: frame n starts at n x 2.56 ms. */
static uint64_t frame_at(double t_s)
{
    double us = t_s * 1e6;
    uint64_t whole = (uint64_t)(us + 0.5);      /* microsecond resolution */
    return (whole + EXEC_FRAME_US - 1u) / EXEC_FRAME_US;
}

static int parse_line(const char *p, size_t n, script_line_t *out)
{
    size_t i = 0;
    while (i < n && is_blank(p[i])) {
        i++;
    }
    if (i == n || p[i] == '#') {
        return 1;   /* blank or comment */
    }
    if (p[i] != '@') {
        return CMD_E_SCRIPT_SYNTAX;
    }
    i++;
    size_t t0 = i;
    while (i < n && !is_blank(p[i])) {
        i++;
    }
    double t;
    /* 1e9 s (31 years) keeps the frame arithmetic exact */
    if (i == t0 || txt_parse_number(p + t0, i - t0, &t) != 0 || !(t >= 0.0) || t > 1e9) {
        return CMD_E_SCRIPT_TIME;
    }
    while (i < n && is_blank(p[i])) {
        i++;
    }
    size_t end = n;
    while (end > i && is_blank(p[end - 1u])) {
        end--;
    }
    if (end == i) {
        return CMD_E_SCRIPT_SYNTAX;
    }
    if (end - i > CMD_LINE_MAX) {
        return CMD_E_SCRIPT_LONG;
    }
    for (size_t k = i; k < end; k++) {
        if (p[k] == '\0') {
            return CMD_E_SCRIPT_SYNTAX;
        }
    }
    (void)memcpy(out->text, p + i, end - i);
    out->text[end - i] = '\0';
    out->frame = frame_at(t);
    return 0;
}

int cmd_script_load(const char *text, size_t len, cmd_script_error_t *err)
{
    cmd_script_error_t local;
    if (err == NULL) {
        err = &local;
    }
    (void)memset(err, 0, sizeof *err);
    s_n = 0;
    s_next = 0;
    s_refused = 0;
    s_first_refused = 0;
    size_t pos = 0, n;
    const char *line;
    int lineno = 0;
    while (txt_next_line(text, len, &pos, &line, &n)) {
        lineno++;
        script_line_t l;
        int rc = parse_line(line, n, &l);
        if (rc == 0 && s_n >= CMD_SCRIPT_MAX_LINES) {
            rc = CMD_E_SCRIPT_FULL;
        }
        if (rc < 0) {
            err->line = lineno;
            err->code = rc;
            s_n = 0;
            return rc;
        }
        if (rc == 0) {
            /* insertion keeps equal times in file order */
            uint32_t k = s_n;
            while (k > 0u && s_lines[k - 1u].frame > l.frame) {
                s_lines[k] = s_lines[k - 1u];
                k--;
            }
            s_lines[k] = l;
            s_n++;
        }
    }
    return 0;
}

int cmd_script_check(const char *text, size_t len, cmd_script_error_t *err,
                     char *reason, size_t cap)
{
    cmd_script_error_t local;
    if (err == NULL) {
        err = &local;
    }
    (void)memset(err, 0, sizeof *err);
    if (reason != NULL && cap > 0u) {
        reason[0] = '\0';
    }
    size_t pos = 0, n;
    const char *line;
    int lineno = 0;
    uint32_t lines = 0;
    int rc = 0;
    while (rc == 0 && txt_next_line(text, len, &pos, &line, &n)) {
        lineno++;
        script_line_t l;
        rc = parse_line(line, n, &l);
        if (rc == 0 && lines >= CMD_SCRIPT_MAX_LINES) {
            rc = CMD_E_SCRIPT_FULL;
        }
        if (rc == 0) {
            lines++;
            if (cmd_check(l.text, reason, cap) != 0) {
                rc = CMD_E_SCRIPT_COMMAND;
            }
        }
        if (rc < 0) {
            err->line = lineno;
            err->code = rc;
        } else {
            rc = 0;     /* a blank or comment line */
        }
    }
    if (rc < 0 && rc != CMD_E_SCRIPT_COMMAND && reason != NULL && cap > 0u) {
        (void)txt_copy(reason, cap, cmd_script_strerror(rc));
    }
    return rc;
}

const char *cmd_script_strerror(int code)
{
    switch (code) {
    case 0: return "ok";
    case CMD_E_SCRIPT_SYNTAX: return "expected @<simulation seconds> <command>";
    case CMD_E_SCRIPT_TIME: return "time must be a number of seconds >= 0";
    case CMD_E_SCRIPT_LONG: return "command longer than 127 characters";
    case CMD_E_SCRIPT_FULL: return "more than 256 command lines";
    case CMD_E_SCRIPT_COMMAND: return "the INS would refuse the command";
    default: return "script error";
    }
}

/* The line as it runs, for the console's log (name then text: 62 chars). */
static void post_echo(const char *line)
{
    evt_t e;
    (void)memset(&e, 0, sizeof e);
    e.kind = EVT_REPLY;
    e.code = CMD_REPLY_ECHO;
    size_t n = strlen(line);
    size_t a = n < (size_t)EVT_NAME_LEN - 1u ? n : (size_t)EVT_NAME_LEN - 1u;
    (void)memcpy(e.name, line, a);
    e.name[a] = '\0';
    (void)txt_copy(e.text, sizeof e.text, line + a);
    e.has_value = n > a + ((size_t)EVT_TEXT_LEN - 1u) ? 1 : 0;   /* 1: cut short */
    (void)evt_post(&e);
}

void cmd_script_run(uint64_t frame)
{
    for (uint32_t k = 0; k < CMD_SCRIPT_PER_FRAME && s_next < s_n &&
                         s_lines[s_next].frame <= frame; k++) {
        post_echo(s_lines[s_next].text);
        if (cmd_execute(s_lines[s_next].text, frame, NULL) != 0) {
            if (s_refused == 0u) {
                s_first_refused = s_next;
            }
            s_refused++;
        }
        s_next++;
    }
}

uint32_t cmd_script_lines(void)
{
    return s_n;
}

uint32_t cmd_script_done(void)
{
    return s_next;
}

uint32_t cmd_script_refused(void)
{
    return s_refused;
}

const char *cmd_script_first_refused(void)
{
    return s_refused != 0u ? s_lines[s_first_refused].text : "";
}

uint64_t cmd_script_frame(uint32_t i)
{
    return i < s_n ? s_lines[i].frame : 0u;
}
