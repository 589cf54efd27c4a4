/* opts_posix.h - the ins program's options on the host (private to
 * drivers/posix): parsing and checking, the usage text, reading a file
 * given by an option. */
#ifndef OPTS_POSIX_H
#define OPTS_POSIX_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "run.h"

#define MAX_PARAM_FILE 65536
#define MAX_SCRIPT_FILE (1 << 20)

typedef struct {
    int sea_state;
    const char *params;
    const char *gmt;
    int virtual_time;
    double duration_s;
    const char *trace;
    long trace_every;
    int trace_exact;
    const char *link;
    int rt_priority;
    int ignore_bit;
    int quiet;
    int headless;
    const char *script;
    int script_lenient;
    const char *dx_dir;
    const char *control;        /* --control unix:PATH | tcp:ADDR:PORT */
    int control_any;            /* --control-any-address */
    int lockstep;               /* --lockstep */
} opts_t;

/* Parse argv into o (defaults first); --help prints the usage and exits.
 * Returns 0, or -1 after saying what is wrong on stderr. */
int opts_posix_parse(int argc, char **argv, opts_t *o);
void opts_posix_usage(FILE *f);
/* The options into the run's configuration (run.h): reads the parameter
 * file into *ptext (the caller frees it) and sets GMT at frame 0 (--gmt,
 * else the host clock). Returns 0 or an exit status (RUN_EXIT_*). */
int opts_posix_configure(const opts_t *o, run_opts_t *r, char **ptext);
/* The curses screen can be had: no --headless, stdin and stdout are a
 * terminal and ins is in its foreground process group. Started in the
 * background (`ins ... &`) or without a controlling terminal it is the line
 * console, said once on stderr. */
bool opts_posix_screen_ok(const opts_t *o);
/* --script: read and check the whole file (cmd_script_check: a bad line
 * is said on stderr as FILE:LINE: reason), then load it. After ins_init.
 * Returns 0 or RUN_EXIT_USAGE. */
int opts_posix_load_script(const opts_t *o);
/* At the end of the run: RUN_EXIT_SCRIPT (said on stderr) when the INS
 * refused a script line as it ran, unless --script-lenient; else 0. */
int opts_posix_script_status(const opts_t *o);
/* A whole file of at most max bytes, NUL terminated, malloc'ed (the
 * caller frees it); NULL after saying why on stderr. */
char *opts_posix_read_file(const char *path, size_t *len, size_t max);

#endif
