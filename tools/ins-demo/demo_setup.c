/* demo_setup.c - ins-demo's start (demo.h): the options, the programs it
 * runs, its directory and the voyage written into it. */
#include <errno.h>
#include <limits.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "demo.h"

static void usage(FILE *f)
{
    fprintf(f,
        "usage: ins-demo [options] [-- INS_OPTIONS...]\n"
        "  --fifo           a FIFO pair instead of a pty\n"
        "  --monitor        put tools/insmon between the INS and ecsim (word log)\n"
        "  --duration S     stop the INS after S seconds (default: until Ctrl-C / QUIT)\n"
        "  --select SEL     what ecsim selects: att, nav, both (default), none, 0xNNNN\n"
        "  --no-progress    no progress line every 5 s\n"
        "  --stopped        no voyage: the INS's own start (lat 0, lon 0, stopped),\n"
        "                   no script, no trace, no report\n"
        "  --no-report      the voyage, but no report at the end\n"
        "  --progress       a progress line every 5 s (the default unless the INS\n"
        "                   has a terminal console)\n"
        "Everything after -- goes to the INS (e.g. -- --sea-state 5).\n");
}


/* The voyage: where the ship is at the start (parameter file, operator.md
 * 4) and what the operator does (script, console.md 8; sim seconds). */
static const char k_voyage_params[] =
    "# ins-demo: under way off Cape Henry, Virginia, outbound\n"
    "SEA_STATE = 5\n"
    "LATITUDE = 36.93\n"
    "LONGITUDE = -75.95\n"
    "SPEED = 16\n"
    "SHIP_COURSE = 80\n";
static const char k_voyage_script[] =
    "@0    DX ON demo.csv\n"
    "@6    TURN TO STARBOARD AT 2 UNTIL COURSE 135\n"
    "@30   INCREASE SPEED TO 24 IN 1\n"
    "@75   SET ROLL_AMP = 20\n"
    "@75   ENTER\n"
    "@100  TURN TO PORT AT 1.5 UNTIL COURSE 45\n"
    "@160  DECREASE SPEED TO 12 IN 1\n"
    "@220  TURN TO STARBOARD AT 2 UNTIL COURSE 100\n"
    "@240  SET ROLL_AMP = 13.4\n"
    "@240  ENTER\n";

char demo_dir[DIR_MAX];
static char demo_self_dir[DIR_MAX];

static void self_dir(void)
{
    char exe[PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n <= 0) {
        snprintf(demo_self_dir, sizeof demo_self_dir, ".");
        return;
    }
    exe[n] = '\0';
    char *slash = strrchr(exe, '/');
    if (slash != NULL) {
        *slash = '\0';
    }
    if (strlen(exe) >= sizeof demo_self_dir) {
        snprintf(demo_self_dir, sizeof demo_self_dir, ".");
        return;
    }
    memcpy(demo_self_dir, exe, strlen(exe) + 1);
}

/* -1 to go on, else the exit status */
int demo_parse_args(int argc, char **argv, demo_t *d)
{
    d->voyage = d->report = true;
    d->progress = -1;
    d->select = "both";
    d->ins_extra = argc;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--") == 0) {
            d->ins_extra = i + 1;
            break;
        } else if (strcmp(argv[i], "--fifo") == 0) {
            d->fifo = true;
        } else if (strcmp(argv[i], "--monitor") == 0) {
            d->monitor = true;
        } else if (strcmp(argv[i], "--progress") == 0) {
            d->progress = 1;
        } else if (strcmp(argv[i], "--no-progress") == 0) {
            d->progress = 0;
        } else if (strcmp(argv[i], "--stopped") == 0) {
            d->voyage = false;
        } else if (strcmp(argv[i], "--no-report") == 0) {
            d->report = false;
        } else if (strcmp(argv[i], "--duration") == 0 && i + 1 < argc) {
            d->duration = argv[++i];
        } else if (strcmp(argv[i], "--select") == 0 && i + 1 < argc) {
            d->select = argv[++i];
        } else if (strcmp(argv[i], "--help") == 0) {
            usage(stdout);
            return 0;
        } else {
            fprintf(stderr, "ins-demo: unknown option '%s'\n", argv[i]);
            usage(stderr);
            return 2;
        }
    }
    if (d->fifo && d->monitor) {
        fprintf(stderr, "ins-demo: --monitor works over a pty only\n");
        return 2;
    }
    return -1;
}

/* ins (INS_BIN or beside the tools), ecsim, insmon: 0, or 1 if missing */
int demo_find_programs(demo_t *d)
{
    self_dir();
    const char *env_ins = getenv("INS_BIN");
    if (env_ins != NULL && env_ins[0] != '\0') {
        snprintf(d->ins, sizeof d->ins, "%s", env_ins);
    } else {
        snprintf(d->ins, sizeof d->ins, "%s/../ins", demo_self_dir);
    }
    snprintf(d->ecsim, sizeof d->ecsim, "%s/ecsim", demo_self_dir);
    snprintf(d->insmon, sizeof d->insmon, "%s/insmon", demo_self_dir);
    if (!demo_executable(d->ins) || !demo_executable(d->ecsim) || (d->monitor && !demo_executable(d->insmon))) {
        fprintf(stderr, "ins-demo: cannot find %s, %s%s%s (build the host preset first)\n",
                d->ins, d->ecsim, d->monitor ? " or " : "", d->monitor ? d->insmon : "");
        return 1;
    }
    if (d->progress < 0) {
        d->progress = !(isatty(1) && isatty(0) && demo_has_console(d->ins));
    }
    return 0;
}

/* The demo's directory, the paths in it, the voyage's files: 0 or 1. */
int demo_make_files(demo_t *d)
{
    const char *tmp = getenv("TMPDIR");
    if (tmp == NULL || tmp[0] == '\0' || strlen(tmp) > 1024) {
        tmp = "/tmp";
    }
    snprintf(demo_dir, sizeof demo_dir, "%s/ins-demo.XXXXXX", tmp);
    if (mkdtemp(demo_dir) == NULL) {
        fprintf(stderr, "ins-demo: mkdtemp: %s\n", strerror(errno));
        return 1;
    }
    if (d->fifo) {
        snprintf(d->ins_path, sizeof d->ins_path, "%s/fifo/ins2ec", demo_dir);
        snprintf(d->link_spec, sizeof d->link_spec, "fifo:%s/fifo", demo_dir);
        snprintf(d->ec_spec, sizeof d->ec_spec, "%s", d->link_spec);
    } else {
        snprintf(d->ins_path, sizeof d->ins_path, "%s/ins.pty", demo_dir);
        snprintf(d->link_spec, sizeof d->link_spec, "pty:%s", d->ins_path);
        snprintf(d->ec_path, sizeof d->ec_path, "%s/ec.pty", demo_dir);
        snprintf(d->ec_spec, sizeof d->ec_spec, "pty:%s", d->monitor ? d->ec_path : d->ins_path);
    }
    snprintf(d->ec_log, sizeof d->ec_log, "%s/ecsim.log", demo_dir);
    snprintf(d->ec_sum, sizeof d->ec_sum, "%s/ecsim.summary", demo_dir);
    snprintf(d->mon_log, sizeof d->mon_log, "%s/insmon.log", demo_dir);
    snprintf(d->mon_err, sizeof d->mon_err, "%s/insmon.err", demo_dir);
    snprintf(d->v_params, sizeof d->v_params, "%s/voyage.params", demo_dir);
    snprintf(d->v_script, sizeof d->v_script, "%s/voyage.script", demo_dir);
    snprintf(d->v_trace, sizeof d->v_trace, "%s/trace.csv", demo_dir);
    snprintf(d->v_pcap, sizeof d->v_pcap, "%s/link.pcapng", demo_dir);
    if (d->voyage && (!demo_write_file(d->v_params, k_voyage_params) ||
                      !demo_write_file(d->v_script, k_voyage_script))) {
        fprintf(stderr, "ins-demo: cannot write the voyage into %s: %s\n", demo_dir,
                strerror(errno));
        return 1;
    }
    return 0;
}
