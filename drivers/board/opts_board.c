/* opts_board.c - the firmware's options (see opts_board.h). */
#include "opts_board.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "board.h"
#include "param.h"
#include "simtime.h"
#include "txt.h"

#define CMDLINE_MAX 512u
#define PARAMS_PATH_MAX 128u

/* the one option string the run keeps (the console's dataset name); the
 * command line itself is on the caller's stack */
static char s_params_path[PARAMS_PATH_MAX];

void opts_board_usage(void)
{
    board_con_puts(
        "usage (QEMU -append): [--sea-state N] [--params FILE] [--gmt HH:MM:SS]\n"
        "  [--duration SECONDS] [--trace-every FRAMES] [--trace-exact]\n"
        "  [--ignore-bit] [--quiet] [--dx-dir DIR] [--fault-test]\n");
}

/* Split the command line in place; the first word is the image's name
 * when it is not an option. */
static int split(char *s, char **argv, int max)
{
    int n = 0;
    char *p = s;
    while (*p != '\0' && n < max) {
        while (*p == ' ' || *p == '\t') {
            *p++ = '\0';
        }
        if (*p == '\0') {
            break;
        }
        argv[n++] = p;
        while (*p != '\0' && *p != ' ' && *p != '\t') {
            p++;
        }
    }
    return n;
}

/* An option with a value. Returns 0, or -1 after saying what is wrong.
 * strtol and strtod: errno cleared before, ERANGE refused after (MISRA
 * 22.8, 22.9); the clamped values of an overflow are outside every range
 * here anyway, so only a double's underflow is refused in addition. */
static int value_opt(opts_board_t *o, const char *a, const char *v)
{
    char *end = NULL;
    if (strcmp(a, "--sea-state") == 0) {
        errno = 0;
        long n = strtol(v, &end, 10);
        if (errno == ERANGE || *end != '\0' || n < 1 || n > 7) {
            board_con_puts("ins: --sea-state must be 1 to 7\n");
            return -1;
        }
        o->sea_state = (int)n;
    } else if (strcmp(a, "--params") == 0) {
        if (strlen(v) >= sizeof s_params_path) {
            board_con_puts("ins: --params: at most 127 characters\n");
            return -1;
        }
        (void)txt_copy(s_params_path, sizeof s_params_path, v);   /* fits: checked above */
        o->params = s_params_path;
    } else if (strcmp(a, "--gmt") == 0) {
        if (simtime_parse_gmt(v, &o->gmt0_ms) != 0) {
            board_con_puts("ins: --gmt wants HH:MM:SS\n");
            return -1;
        }
    } else if (strcmp(a, "--duration") == 0) {
        errno = 0;
        o->duration_s = strtod(v, &end);
        if (errno == ERANGE || *end != '\0' || !(o->duration_s > 0.0) || o->duration_s > 1e9) {
            board_con_puts("ins: --duration must be a positive number of seconds\n");
            return -1;
        }
    } else if (strcmp(a, "--dx-dir") == 0) {
        if (board_dx_set_dir(v) != 0) {
            board_con_puts("ins: --dx-dir: at most 95 characters\n");
            return -1;
        }
    } else if (strcmp(a, "--trace-every") == 0) {
        errno = 0;
        long n = strtol(v, &end, 10);
        if (errno == ERANGE || *end != '\0' || n < 1 || n > 100000000) {
            board_con_puts("ins: --trace-every must be a positive number of frames\n");
            return -1;
        }
        o->trace_every = (uint32_t)n;
    } else {
        board_con_printf("ins: unknown option '%s'\n", a);
        return -1;
    }
    return 0;
}

int opts_board_parse(opts_board_t *o)
{
    (void)memset(o, 0, sizeof *o);
    o->sea_state = PARAM_SEA_STATE_DEFAULT;
    char cmdline[CMDLINE_MAX];
    if (board_cmdline(cmdline, sizeof cmdline) != 0) {
        return 0;    /* no command line: the defaults */
    }
    char *argv[32];
    int argc = split(cmdline, argv, 32);
    int i = 0;
    if (argc > 0 && strncmp(argv[0], "--", 2u) != 0) {
        i = 1;    /* the image's name */
    }
    for (; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--ignore-bit") == 0) {
            o->ignore_bit = 1;
        } else if (strcmp(a, "--quiet") == 0) {
            o->quiet = 1;
        } else if (strcmp(a, "--trace-exact") == 0) {
            o->trace_exact = 1;
        } else if (strcmp(a, "--fault-test") == 0) {
            o->fault_test = 1;
        } else if (strcmp(a, "--help") == 0) {
            opts_board_usage();
            board_exit(0);
        } else if (i + 1 >= argc) {
            board_con_printf("ins: %s: missing value\n", a);
            return -1;
        } else if (value_opt(o, a, argv[++i]) != 0) {
            return -1;
        } else { /* otherwise nothing to do */ }
    }
    return 0;
}
