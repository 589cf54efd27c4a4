/* demo.h - what ins-demo.c takes from demo_proc.c. */
#ifndef DEMO_H
#define DEMO_H

#include <stdbool.h>
#include <stddef.h>
#include <limits.h>
#include <sys/types.h>

/* Progress from ecsim's log: counts of its message lines and warnings. */
typedef struct {
    long off;
    unsigned att, nav, warnings;
    char state[16];
    char partial[1024];
    size_t plen;
} demo_progress_t;

bool demo_executable(const char *p);
/* fork + exec; out: file for stdout and stderr (NULL: inherit); own_group:
 * its own process group (the terminal's Ctrl-C does not reach it). The
 * child's pid, or -1. */
pid_t demo_spawn(char *const argv[], const char *out, bool own_group);
/* True once path exists, false if alive ends first or after seconds. */
bool demo_wait_path(const char *path, pid_t alive, double seconds);
/* SIGTERM, then SIGKILL after 3 s; reaped. Nothing for p <= 0. */
void demo_stop(pid_t p);
/* What ecsim's log at path added since the last call. */
void demo_scan_log(demo_progress_t *p, const char *path);
bool demo_write_file(const char *path, const char *text);
/* The voyage's report (tools/ins-report) over the demo's directory. */
void demo_make_report(const char *dir, const char *script);
/* True if this INS build has the full-screen console. */
int demo_has_console(const char *ins);

/* ---- demo_setup.c ---- */

#define DIR_MAX 2048        /* directories; file paths in them get PATH_MAX */
extern char demo_dir[DIR_MAX];  /* the demo's directory (mkdtemp) */

/* the options, the programs and the files of one demo */
typedef struct {
    bool fifo, monitor, voyage, report;
    bool own_start;         /* --params or --sea-state after -- */
    int progress;           /* -1: decided by the terminal */
    const char *duration, *select;
    int ins_extra;          /* argv[ins_extra..]: the INS's own options */
    char ins[PATH_MAX], ecsim[PATH_MAX], insmon[PATH_MAX];
    char link_spec[PATH_MAX + 8], ins_path[PATH_MAX], ec_path[PATH_MAX], ec_spec[PATH_MAX + 8];
    char ec_log[PATH_MAX], ec_sum[PATH_MAX], mon_log[PATH_MAX], mon_err[PATH_MAX];
    char v_params[PATH_MAX], v_script[PATH_MAX], v_trace[PATH_MAX], v_pcap[PATH_MAX];
} demo_t;

/* The options: -1 to go on, else the exit status. */
int demo_parse_args(int argc, char **argv, demo_t *d);
/* ins (INS_BIN or beside the tools), ecsim, insmon: 0, or 1 if missing. */
int demo_find_programs(demo_t *d);
/* The demo's directory, the paths in it, the voyage's files: 0 or 1. */
int demo_make_files(demo_t *d);

#endif
