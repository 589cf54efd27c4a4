/* con_testkit.h - shared pieces of the console tests (header only, static):
 * a fake terminal back end that records what it is given, a DX sink in
 * memory with failure injection, and stepping of the INS with the
 * background interleaved, all in one thread and deterministic. */
#ifndef CON_TESTKIT_H
#define CON_TESTKIT_H

#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "con.h"
#include "dx.h"
#include "evt.h"
#include "ins.h"
#include "port_console.h"
#include "tcheck.h"

/* not every test uses every piece */
#define KIT __attribute__((unused)) static

/* ---- fake terminal ---- */
#define KIT_LINES 4096
#define KIT_LINE_LEN 200
KIT char kit_lines[KIT_LINES][KIT_LINE_LEN];
KIT int kit_nlines;
KIT con_screen_t kit_drawn;      /* what the screen shows */
KIT con_screen_t kit_screen_buf; /* the screen ports' model (port_con_t.screen) */
KIT int kit_draws, kit_bells;
KIT int kit_keys[256];
KIT int kit_nkeys, kit_keypos;
KIT int kit_rows = 24, kit_cols = 80;

KIT int kit_open(void)
{
    return 0;
}

KIT void kit_close(void)
{
}

KIT int kit_getkey(void)
{
    return kit_keypos < kit_nkeys ? kit_keys[kit_keypos++] : CON_KEY_NONE;
}

KIT int kit_write_line(const char *line)
{
    if (kit_nlines < KIT_LINES) {
        snprintf(kit_lines[kit_nlines++], KIT_LINE_LEN, "%s", line);
    }
    return 0;
}

KIT int kit_size(int *rows, int *cols)
{
    *rows = kit_rows;
    *cols = kit_cols;
    return 0;
}

KIT int kit_draw(const con_screen_t *s)
{
    for (int r = 0; r < CON_ROWS; r++) {
        if (s->dirty & (1u << r)) {
            memcpy(kit_drawn.row[r], s->row[r], sizeof s->row[r]);
        }
    }
    kit_drawn.cur_row = s->cur_row;
    kit_drawn.cur_col = s->cur_col;
    kit_drawn.small = s->small;
    kit_draws++;
    return 0;
}

KIT void kit_bell(void)
{
    kit_bells++;
}

KIT const port_con_t kit_lines_port = {
    .name = "kit-lines", .screen = NULL, .open = kit_open, .close = kit_close,
    .getkey = kit_getkey, .write_line = kit_write_line,
};

KIT const port_con_t kit_screen_port = {
    .name = "kit-screen", .screen = &kit_screen_buf, .open = kit_open, .close = kit_close,
    .getkey = kit_getkey, .write_line = NULL, .size = kit_size, .draw = kit_draw,
    .bell = kit_bell,
};

KIT void kit_type(const char *s)
{
    for (; *s != '\0' && kit_nkeys < 256; s++) {
        int k = (unsigned char)*s;
        kit_keys[kit_nkeys++] = k == '\n' ? CON_KEY_ENTER : k == 0x1b ? CON_KEY_ESC : k;
    }
}

KIT void kit_key(int k)
{
    if (kit_nkeys < 256) {
        kit_keys[kit_nkeys++] = k;
    }
}

KIT void kit_reset_term(void)
{
    kit_nlines = 0;
    kit_draws = kit_bells = 0;
    kit_nkeys = kit_keypos = 0;
    kit_rows = 24;
    kit_cols = 80;
    memset(&kit_drawn, 0, sizeof kit_drawn);
}

/* a line printed so far that contains every one of the given pieces */
KIT int kit_find_line(const char *a, const char *b)
{
    for (int i = 0; i < kit_nlines; i++) {
        if (strstr(kit_lines[i], a) != NULL && (b == NULL || strstr(kit_lines[i], b) != NULL)) {
            return i;
        }
    }
    return -1;
}

/* ---- DX sink in memory ---- */
#define KIT_FILE_CAP (1u << 20)
KIT char kit_file[KIT_FILE_CAP];
KIT size_t kit_file_len;
KIT char kit_file_name[64];
KIT int kit_open_err;          /* next open fails with this (negative) */
KIT long kit_write_room = -1;  /* bytes writes may still take (-1: any) */
KIT int kit_write_err = -ENOSPC;
KIT int kit_opens, kit_closes;
KIT bool kit_is_open;

KIT int kit_sink_open(void *ctx, const char *name)
{
    (void)ctx;
    if (kit_open_err != 0) {
        int e = kit_open_err;
        kit_open_err = 0;
        return e;
    }
    snprintf(kit_file_name, sizeof kit_file_name, "%s", name);
    kit_file_len = 0;
    kit_file[0] = '\0';
    kit_opens++;
    kit_is_open = true;
    return 0;
}

KIT int kit_sink_write(void *ctx, const char *buf, size_t len)
{
    (void)ctx;
    if (!kit_is_open) {
        return -EBADF;
    }
    if (kit_write_room >= 0 && (long)len > kit_write_room) {
        return kit_write_err;
    }
    if (kit_write_room >= 0) {
        kit_write_room -= (long)len;
    }
    if (kit_file_len + len < KIT_FILE_CAP) {
        memcpy(kit_file + kit_file_len, buf, len);
        kit_file_len += len;
        kit_file[kit_file_len] = '\0';
    }
    return 0;
}

KIT int kit_sink_close(void *ctx)
{
    (void)ctx;
    kit_closes++;
    kit_is_open = false;
    return 0;
}

KIT const dx_sink_t kit_sink = {
    .open = kit_sink_open, .write = kit_sink_write, .close = kit_sink_close, .ctx = NULL,
};

KIT void kit_reset_sink(void)
{
    kit_file_len = 0;
    kit_file[0] = '\0';
    kit_file_name[0] = '\0';
    kit_open_err = 0;
    kit_write_room = -1;
    kit_write_err = -ENOSPC;
    kit_opens = kit_closes = 0;
    kit_is_open = false;
}

/* ---- the INS and the background, stepped together ---- */
KIT con_t kit_con;
KIT uint64_t kit_frame;          /* next frame to run */
KIT uint64_t kit_now_ns;         /* the background's clock (fake) */

KIT void kit_boot(const port_con_t *port, uint32_t gmt0_ms)
{
    ins_config_t cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.sea_state = 3;
    cfg.gmt0_ms = gmt0_ms;
    CHECK_EQ(ins_init(&cfg, 0, NULL), 0);
    kit_frame = 0;
    kit_now_ns = 1000000000ull;
    kit_reset_term();
    kit_reset_sink();
    con_cfg_t cc = {
        .port = port, .dx_sink = &kit_sink, .dataset_name = NULL,
        .link_desc = "loop", .status_lines = false,
    };
    CHECK_EQ(con_init(&kit_con, &cc), 0);
}

/* n frames, the background after each (as often as it could ever run),
 * its clock advancing 2.56 ms a frame */
KIT void kit_run(uint64_t n)
{
    for (uint64_t i = 0; i < n; i++) {
        ins_frame(NULL, kit_frame++);
        kit_now_ns += 2560000u;
        con_drain(&kit_con, kit_now_ns);
        con_poll_input(&kit_con, kit_now_ns);
        con_step(&kit_con, kit_now_ns);
    }
}

/* the DX file's lines: count of lines with this event (and name) */
KIT int kit_dx_count(const char *event, const char *name)
{
    int n = 0;
    const char *p = kit_file;
    while (*p != '\0') {
        const char *e = strchr(p, '\n');
        size_t len = e != NULL ? (size_t)(e - p) : strlen(p);
        char line[400];
        size_t k = len < sizeof line - 1 ? len : sizeof line - 1;
        memcpy(line, p, k);
        line[k] = '\0';
        char *c1 = strchr(line, ',');
        char *c2 = c1 != NULL ? strchr(c1 + 1, ',') : NULL;
        if (c2 != NULL) {
            char *c3 = strchr(c2 + 1, ',');
            size_t el = c3 != NULL ? (size_t)(c3 - c2 - 1) : strlen(c2 + 1);
            if (strlen(event) == el && strncmp(c2 + 1, event, el) == 0 &&
                (name == NULL || (c3 != NULL && strncmp(c3 + 1, name, strlen(name)) == 0))) {
                n++;
            }
        }
        p += len;
        if (*p == '\n') {
            p++;
        }
    }
    return n;
}

#endif
