/* fuzz_cmd - libFuzzer target for the command language (cmd.c), the
 * script parser (cmd_script.c), and the console's handling of what the
 * commands post (con.c, con_screen.c, dx.c). Each input is a list of lines:
 * every line is executed as typed, with frames and the background running
 * in between. Besides the sanitizers, it checks the language's promises:
 * a rejected command changes nothing and raises exactly one alert, an
 * accepted one raises none (ENTER's own "Completed" and database-update
 * alerts aside); the parameters in force stay within their ranges. The
 * dry run (cmd_check, the script check at load) changes nothing and posts
 * nothing, and what it refuses the INS refuses too. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "alert.h"
#include "cmd.h"
#include "con.h"
#include "evt.h"
#include "ins.h"
#include "param.h"

static int nul_write(const char *l)
{
    (void)l;
    return 0;
}

static const port_con_t k_port = {.name = "fuzz", .screen = NULL, .write_line = nul_write};

static char s_file[1 << 16];
static size_t s_len;

static int sk_open(void *c, const char *n)
{
    (void)c;
    (void)n;
    s_len = 0;
    return 0;
}

static int sk_write(void *c, const char *b, size_t n)
{
    (void)c;
    if (s_len + n > sizeof s_file) {
        return -28;   /* ENOSPC: the writer's error path gets fuzzed too */
    }
    memcpy(s_file + s_len, b, n);
    s_len += n;
    return 0;
}

static int sk_close(void *c)
{
    (void)c;
    return 0;
}

static const dx_sink_t k_sink = {.open = sk_open, .write = sk_write, .close = sk_close};
static con_t s_con;

static void check(bool ok)
{
    if (!ok) {
        abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    ins_config_t cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.sea_state = 1 + (size % 7);
    if (ins_init(&cfg, 0, NULL) != 0) {
        abort();
    }
    con_cfg_t cc = {.port = &k_port, .dx_sink = &k_sink, .link_desc = "fuzz"};
    (void)con_init(&s_con, &cc);
    /* the whole input as a script too (its own parser) */
    cmd_script_error_t serr;
    char why[160];
    (void)cmd_script_check((const char *)data, size, &serr, why, sizeof why);
    check(strlen(why) < sizeof why);
    (void)cmd_script_load((const char *)data, size, &serr);
    (void)cmd_script_load("", 0, NULL);

    uint64_t frame = 0;
    size_t pos = 0;
    int lines = 0;
    while (pos < size && lines < 64) {
        size_t end = pos;
        while (end < size && data[end] != '\n') {
            end++;
        }
        char line[256];
        size_t n = end - pos < sizeof line - 1 ? end - pos : sizeof line - 1;
        memcpy(line, data + pos, n);
        line[n] = '\0';
        pos = end + 1;
        lines++;

        ins_t before = *ins_state();
        msg_faults_t faults_before = *cmd_faults();
        cmd_dx_state_t dx_before = cmd_dx_state();
        param_stage_t ps = *cmd_param_stage();
        cmd_fault_stage_t fs = *cmd_fault_stage();
        evt_t e;
        while (evt_pop(&e)) {
            con_event(&s_con, &e, 0);
        }
        /* the dry run first: no effect, no event */
        const bool quit_before = cmd_quit_requested();
        const int crc = cmd_check(line, why, sizeof why);
        check(!evt_pop(&e));
        check(memcmp(&ins_state()->db, &before.db, sizeof before.db) == 0);
        check(memcmp(&ins_state()->motion.s, &before.motion.s, sizeof before.motion.s) == 0);
        check(memcmp(cmd_param_stage(), &ps, sizeof ps) == 0);
        check(memcmp(cmd_fault_stage(), &fs, sizeof fs) == 0);
        check(cmd_dx_state() == dx_before && cmd_quit_requested() == quit_before);
        check((crc == 0) == (why[0] == '\0'));
        alert_id_t rejected = ALERT_COUNT;
        int rc = cmd_execute(line, frame, &rejected);
        check(crc == 0 || rc != 0);       /* refused by the check: refused by the INS */
        int alerts = 0, first = -1;
        while (evt_pop(&e)) {
            if (e.kind == EVT_ALERT) {
                alerts++;
                if (first < 0) {
                    first = e.code;
                }
            }
            con_event(&s_con, &e, 0);
        }
        const ins_t *g = ins_state();
        if (rc != 0) {
            check(rc == CMD_E_REJECTED && rejected < ALERT_COUNT);
            check(alerts == 1 && first == (int)rejected);
            check(memcmp(&g->db, &before.db, sizeof g->db) == 0);
            check(memcmp(&g->motion.s, &before.motion.s, sizeof g->motion.s) == 0);
            check(memcmp(cmd_faults(), &faults_before, sizeof faults_before) == 0);
            check(cmd_dx_state() == dx_before && g->tgr_ms == before.tgr_ms);
            check(memcmp(cmd_param_stage(), &ps, sizeof ps) == 0);
            check(memcmp(cmd_fault_stage(), &fs, sizeof fs) == 0);
        } else {
            for (int i = 0; i < PARAM_TABLE1_COUNT; i++) {
                check(param_check((param_id_t)i, g->db.v[i]) == 0);
            }
        }
        /* a few frames and a background step after each line */
        for (int k = 0; k < 3; k++) {
            ins_frame(NULL, frame++);
        }
        con_drain(&s_con, 0);
        con_step(&s_con, 0);
    }
    con_close(&s_con);
    return 0;
}
