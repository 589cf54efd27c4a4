/* ins-demo.c - one command that shows the link working: starts the INS in
 * the foreground with a pty link and tools/ecsim attached to it (optionally
 * through tools/insmon), prints where ecsim's log is, a progress line every
 * few seconds, and ecsim's summary at the end.
 *
 * The ship is under way from the start: off Cape Henry (Virginia) at sea
 * state 5, course 080 at 16 kt (a parameter file), and a short script turns
 * it and changes its speed so that every part of the console moves; the run
 * is traced, its DX file and link capture kept, and at the end
 * tools/ins-report makes a page of plots of it (docs/report.md) and the
 * path is printed. --stopped starts as the INS does by itself (lat 0, lon 0,
 * stopped, no script, no report).
 *
 *   ins-demo [--fifo] [--monitor] [--duration S] [--select SEL]
 *            [--no-progress] [--stopped] [--no-report] [-- INS_OPTIONS...]
 *
 * The programs are found next to this one in the build tree (build/host/ins,
 * build/host/tools/ecsim, build/host/tools/insmon); INS_BIN overrides the INS.
 * The INS keeps the terminal (its console, when it has one); ecsim and
 * insmon run in their own process groups with their output in log files, so
 * Ctrl-C stops the INS and ins-demo then stops them; so do SIGTERM and
 * SIGHUP to ins-demo (a closed terminal leaves no ecsim running). */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "toollib.h"

#define MAX_ARGS 64
#define DIR_MAX 2048        /* directories; file paths in them get PATH_MAX */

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

#ifndef INS_REPORT_PATH
#define INS_REPORT_PATH "tools/ins-report"
#endif

/* The voyage: where the ship is at the start (parameter file, operator.md
 * 4) and what the operator does (script, console.md 8; sim seconds). */
static const char s_voyage_params[] =
    "# ins-demo: under way off Cape Henry, Virginia, outbound\n"
    "SEA_STATE = 5\n"
    "LATITUDE = 36.93\n"
    "LONGITUDE = -75.95\n"
    "SPEED = 16\n"
    "SHIP_COURSE = 80\n";
static const char s_voyage_script[] =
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

static char s_dir[DIR_MAX];
static char s_self_dir[DIR_MAX];

static void self_dir(void)
{
    char exe[PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n <= 0) {
        snprintf(s_self_dir, sizeof s_self_dir, ".");
        return;
    }
    exe[n] = '\0';
    char *slash = strrchr(exe, '/');
    if (slash != NULL) {
        *slash = '\0';
    }
    if (strlen(exe) >= sizeof s_self_dir) {
        snprintf(s_self_dir, sizeof s_self_dir, ".");
        return;
    }
    memcpy(s_self_dir, exe, strlen(exe) + 1);
}

static bool executable(const char *p)
{
    return access(p, X_OK) == 0;
}

/* fork + exec; out: file for stdout and stderr (NULL: inherit); own_group:
 * its own process group (the terminal's Ctrl-C does not reach it). */
static pid_t spawn(char *const argv[], const char *out, bool own_group)
{
    pid_t p = fork();
    if (p < 0) {
        return -1;
    }
    if (p == 0) {
        if (own_group) {
            setpgid(0, 0);
            int nul = open("/dev/null", O_RDONLY);
            if (nul >= 0) {
                dup2(nul, 0);
                close(nul);
            }
        }
        if (out != NULL) {
            int fd = open(out, O_WRONLY | O_CREAT | O_TRUNC, 0644);
            if (fd < 0) {
                _exit(127);
            }
            dup2(fd, 1);
            dup2(fd, 2);
            close(fd);
        }
        signal(SIGINT, SIG_DFL);
        signal(SIGTERM, SIG_DFL);
        signal(SIGHUP, SIG_DFL);
        signal(SIGPIPE, SIG_DFL);
        execv(argv[0], argv);
        fprintf(stderr, "ins-demo: %s: %s\n", argv[0], strerror(errno));
        _exit(127);
    }
    return p;
}

static bool wait_path(const char *path, pid_t alive, double seconds)
{
    for (int i = 0; i < (int)(seconds * 50); i++) {
        if (access(path, F_OK) == 0) {
            return true;
        }
        if (alive > 0 && waitpid(alive, NULL, WNOHANG) == alive) {
            return false;
        }
        struct timespec ts = {0, 20000000};
        nanosleep(&ts, NULL);
    }
    return false;
}

static void stop(pid_t p)
{
    if (p <= 0) {
        return;
    }
    kill(p, SIGTERM);
    for (int i = 0; i < 150; i++) {
        if (waitpid(p, NULL, WNOHANG) == p) {
            return;
        }
        struct timespec ts = {0, 20000000};
        nanosleep(&ts, NULL);
    }
    kill(p, SIGKILL);
    waitpid(p, NULL, 0);
}

/* Progress from ecsim's log: counts of its message lines and warnings. */
typedef struct {
    long off;
    unsigned att, nav, warnings;
    char state[16];
    char partial[1024];
    size_t plen;
} progress_t;

static void scan_line(progress_t *p, const char *l)
{
    if (strstr(l, " ATT ") != NULL && strchr(l, '#') != NULL) {
        p->att++;
    } else if (strstr(l, " NAV ") != NULL && strchr(l, '#') != NULL) {
        p->nav++;
    } else if (strncmp(l, "ecsim: ", 7) == 0) {
        p->warnings++;
    }
    const char *s = strstr(l, " link ");
    if (s != NULL && strchr(l, '#') == NULL) {
        snprintf(p->state, sizeof p->state, "%s", s + 6);
        p->state[strcspn(p->state, " \n")] = '\0';
    }
}

static void scan_log(progress_t *p, const char *path)
{
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        return;
    }
    if (fseek(f, p->off, SEEK_SET) == 0) {
        int c;
        while ((c = fgetc(f)) != EOF) {
            p->off++;
            if (c == '\n') {
                p->partial[p->plen] = '\0';
                scan_line(p, p->partial);
                p->plen = 0;
            } else if (p->plen + 1 < sizeof p->partial) {
                p->partial[p->plen++] = (char)c;
            }
        }
    }
    fclose(f);
}

static bool write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        return false;
    }
    bool ok = fputs(text, f) >= 0;
    return (fclose(f) == 0) && ok;
}

/* tools/ins-report over what the run left; prints where the page is. */
static void make_report(const char *dir, const char *script)
{
    const char *tool = getenv("INS_REPORT");
    if (tool == NULL || tool[0] == '\0') {
        tool = INS_REPORT_PATH;
    }
    if (!executable(tool)) {
        printf("ins-demo: no report: %s is not there\n", tool);
        return;
    }
    char trace[PATH_MAX], dx[PATH_MAX], pcap[PATH_MAX], out[PATH_MAX], log[PATH_MAX];
    snprintf(trace, sizeof trace, "%s/trace.csv", dir);
    snprintf(dx, sizeof dx, "%s/demo.csv", dir);
    snprintf(pcap, sizeof pcap, "%s/link.pcapng", dir);
    snprintf(out, sizeof out, "%s/report", dir);
    snprintf(log, sizeof log, "%s/report.log", dir);
    char *argv[20];
    int a = 0;
    argv[a++] = (char *)tool;
    argv[a++] = "--title";
    argv[a++] = "ins-demo: under way off Cape Henry";
    argv[a++] = "--trace";
    argv[a++] = trace;
    if (access(dx, R_OK) == 0) {
        argv[a++] = "--dx";
        argv[a++] = dx;
    }
    if (access(pcap, R_OK) == 0) {
        argv[a++] = "--pcap";
        argv[a++] = pcap;
    }
    argv[a++] = "--script";
    argv[a++] = (char *)script;
    argv[a++] = "-o";
    argv[a++] = out;
    argv[a] = NULL;
    printf("ins-demo: making the report (tools/ins-report) ...\n");
    fflush(stdout);
    pid_t p = spawn(argv, log, true);
    int st = 0;
    if (p < 0 || waitpid(p, &st, 0) != p || !WIFEXITED(st) || WEXITSTATUS(st) != 0) {
        printf("ins-demo: no report: ins-report failed (matplotlib missing? see %s)\n", log);
        return;
    }
    printf("ins-demo: report: %s/index.html\n", out);
}

static int ins_has_console(const char *ins)
{
    /* an INS with the curses console takes --headless (console issue) */
    char cmd[PATH_MAX + 64];
    snprintf(cmd, sizeof cmd, "'%s' --help 2>/dev/null | grep -q -- --headless", ins);
    return system(cmd) == 0;
}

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

/* -1 to go on, else the exit status */
static int parse_args(int argc, char **argv, demo_t *d)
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
static int find_programs(demo_t *d)
{
    self_dir();
    const char *env_ins = getenv("INS_BIN");
    if (env_ins != NULL && env_ins[0] != '\0') {
        snprintf(d->ins, sizeof d->ins, "%s", env_ins);
    } else {
        snprintf(d->ins, sizeof d->ins, "%s/../ins", s_self_dir);
    }
    snprintf(d->ecsim, sizeof d->ecsim, "%s/ecsim", s_self_dir);
    snprintf(d->insmon, sizeof d->insmon, "%s/insmon", s_self_dir);
    if (!executable(d->ins) || !executable(d->ecsim) || (d->monitor && !executable(d->insmon))) {
        fprintf(stderr, "ins-demo: cannot find %s, %s%s%s (build the host preset first)\n",
                d->ins, d->ecsim, d->monitor ? " or " : "", d->monitor ? d->insmon : "");
        return 1;
    }
    if (d->progress < 0) {
        d->progress = !(isatty(1) && isatty(0) && ins_has_console(d->ins));
    }
    return 0;
}

/* The demo's directory, the paths in it, the voyage's files: 0 or 1. */
static int make_files(demo_t *d)
{
    const char *tmp = getenv("TMPDIR");
    if (tmp == NULL || tmp[0] == '\0' || strlen(tmp) > 1024) {
        tmp = "/tmp";
    }
    snprintf(s_dir, sizeof s_dir, "%s/ins-demo.XXXXXX", tmp);
    if (mkdtemp(s_dir) == NULL) {
        fprintf(stderr, "ins-demo: mkdtemp: %s\n", strerror(errno));
        return 1;
    }
    if (d->fifo) {
        snprintf(d->ins_path, sizeof d->ins_path, "%s/fifo/ins2ec", s_dir);
        snprintf(d->link_spec, sizeof d->link_spec, "fifo:%s/fifo", s_dir);
        snprintf(d->ec_spec, sizeof d->ec_spec, "%s", d->link_spec);
    } else {
        snprintf(d->ins_path, sizeof d->ins_path, "%s/ins.pty", s_dir);
        snprintf(d->link_spec, sizeof d->link_spec, "pty:%s", d->ins_path);
        snprintf(d->ec_path, sizeof d->ec_path, "%s/ec.pty", s_dir);
        snprintf(d->ec_spec, sizeof d->ec_spec, "pty:%s", d->monitor ? d->ec_path : d->ins_path);
    }
    snprintf(d->ec_log, sizeof d->ec_log, "%s/ecsim.log", s_dir);
    snprintf(d->ec_sum, sizeof d->ec_sum, "%s/ecsim.summary", s_dir);
    snprintf(d->mon_log, sizeof d->mon_log, "%s/insmon.log", s_dir);
    snprintf(d->mon_err, sizeof d->mon_err, "%s/insmon.err", s_dir);
    snprintf(d->v_params, sizeof d->v_params, "%s/voyage.params", s_dir);
    snprintf(d->v_script, sizeof d->v_script, "%s/voyage.script", s_dir);
    snprintf(d->v_trace, sizeof d->v_trace, "%s/trace.csv", s_dir);
    snprintf(d->v_pcap, sizeof d->v_pcap, "%s/link.pcapng", s_dir);
    if (d->voyage && (!write_file(d->v_params, s_voyage_params) ||
                      !write_file(d->v_script, s_voyage_script))) {
        fprintf(stderr, "ins-demo: cannot write the voyage into %s: %s\n", s_dir,
                strerror(errno));
        return 1;
    }
    return 0;
}

/* What the demo runs and where its logs are. */
static void announce(demo_t *d, int argc, char **argv)
{
    printf("ins-demo: the INS with tools/ecsim (the external computer) attached over %s%s.\n"
           "ins-demo: ecsim's log, one line per message: %s   (tail -f it)\n",
           d->fifo ? "a FIFO pair" : "a pty", d->monitor ? ", through tools/insmon" : "",
           d->ec_log);
    if (d->monitor) {
        printf("ins-demo: insmon's word log: %s\n", d->mon_log);
    }
    /* the user's own --params or --sea-state (after --) replaces the
     * voyage's start; the script, trace and capture stay */
    for (int i = d->ins_extra; i < argc; i++) {
        if (strcmp(argv[i], "--params") == 0 || strcmp(argv[i], "--sea-state") == 0) {
            d->own_start = true;
        }
    }
    if (d->voyage && d->own_start) {
        printf("ins-demo: your start (--params / --sea-state); the script (%s) turns and "
               "changes speed\n", d->v_script);
    } else if (d->voyage) {
        printf("ins-demo: under way off Cape Henry, 36.93 N 75.95 W, course 080, 16 kt, sea "
               "state 5; the script (%s) turns and changes speed\n", d->v_script);
    }
    printf("ins-demo: stop with QUIT or Ctrl-C%s.\n\n", d->duration ? " or wait" : "");
    fflush(stdout);
}

/* The INS: foreground, the terminal is its own. Its pid, or -1. */
static pid_t start_ins(demo_t *d, int argc, char **argv)
{
    char *iargv[MAX_ARGS];
    int ia = 0;
    iargv[ia++] = d->ins;
    iargv[ia++] = "--link";
    iargv[ia++] = d->link_spec;
    if (d->duration != NULL) {
        iargv[ia++] = "--duration";
        iargv[ia++] = (char *)d->duration;
    }
    if (d->voyage) {
        char *const vargs[] = {"--params", d->v_params, "--script", d->v_script, "--dx-dir",
                               s_dir, "--trace", d->v_trace, "--trace-every", "16", "--pcap",
                               d->v_pcap};
        for (size_t k = d->own_start ? 2u : 0u; k < sizeof vargs / sizeof vargs[0]; k++) {
            iargv[ia++] = vargs[k];
        }
    }
    for (int i = d->ins_extra; i < argc && ia < MAX_ARGS - 1; i++) {
        iargv[ia++] = argv[i];
    }
    iargv[ia] = NULL;
    /* SIGTERM or SIGHUP (the terminal closed): stop the INS, then the others
     * as at its normal end, so that no ecsim or insmon is left running */
    tl_catch_stop_signals();
    signal(SIGINT, SIG_IGN);    /* Ctrl-C is for the INS; we clean up after */
    signal(SIGQUIT, SIG_IGN);
    return spawn(iargv, NULL, false);
}

/* Until the INS ends (told to on a stop signal), with ecsim's progress
 * every 5 s if asked. Its wait status. */
static int watch(const demo_t *d, pid_t ins_pid)
{
    progress_t pr;
    memset(&pr, 0, sizeof pr);
    snprintf(pr.state, sizeof pr.state, "DOWN");
    int status = 0;
    time_t next = time(NULL) + 5;
    bool ins_told = false;
    for (;;) {
        pid_t w = waitpid(ins_pid, &status, WNOHANG);
        if (w == ins_pid) {
            return status;
        }
        if (tl_stopped() && !ins_told) {
            kill(ins_pid, SIGTERM);     /* it prints its statistics and ends */
            ins_told = true;
        }
        if (d->progress && time(NULL) >= next) {
            scan_log(&pr, d->ec_log);
            printf("ins-demo: ecsim: link %s, %u attitude + %u navigation messages received, "
                   "%u anomalies\n", pr.state, pr.att, pr.nav, pr.warnings);
            fflush(stdout);
            next += 5;
        }
        struct timespec ts = {0, 50000000};
        nanosleep(&ts, NULL);
    }
}

/* ecsim's summary, the keys that tell the run. */
static void print_summary(const demo_t *d)
{
    printf("\nins-demo: ecsim's summary (%s):\n", d->ec_sum);
    FILE *f = fopen(d->ec_sum, "r");
    if (f == NULL) {
        printf("  none: ecsim did not write one; see %s\n", d->ec_log);
        return;
    }
    char line[256];
    bool disc = false;
    static const char *const show[] = {
        "enabled=", "enable_time_s=", "att_msgs=", "nav_msgs=", "att_period_mean_ms=",
        "att_period_max_dev_ms=", "nav_period_mean_ms=", "nav_period_max_dev_ms=",
        "naks_sent=", "naks_received=", "timeouts=", "link_errors=", "protocol_errors=",
        "invalid_msgs=", "disconnects=", NULL};
    while (fgets(line, sizeof line, f) != NULL) {
        for (int i = 0; show[i] != NULL; i++) {
            if (strncmp(line, show[i], strlen(show[i])) == 0) {
                printf("  %s", line);
                if (strncmp(line, "disconnects=", 12) == 0 && atoi(line + 12) != 0) {
                    disc = true;
                }
            }
        }
    }
    fclose(f);
    if (disc) {
        printf("  (a disconnect at the end is the INS stopping before ecsim)\n");
    }
    printf("  full summary and logs in %s\n", s_dir);
}

int main(int argc, char **argv)
{
    static demo_t demo;
    demo_t *d = &demo;
    int rc = parse_args(argc, argv, d);
    if (rc >= 0) {
        return rc;
    }
    if (find_programs(d) != 0 || make_files(d) != 0) {
        return 1;
    }
    announce(d, argc, argv);
    pid_t ins_pid = start_ins(d, argc, argv);
    if (ins_pid < 0 || !wait_path(d->ins_path, ins_pid, 10)) {
        fprintf(stderr, "ins-demo: the INS did not start (link %s)\n", d->link_spec);
        stop(ins_pid);
        return 1;
    }
    pid_t mon_pid = -1;
    if (d->monitor) {
        char *margv[] = {d->insmon, "--ins", d->ins_path, "--ec", d->ec_path, "--log",
                         d->mon_log, NULL};
        mon_pid = spawn(margv, d->mon_err, true);
        if (mon_pid < 0 || !wait_path(d->ec_path, mon_pid, 10)) {
            fprintf(stderr, "ins-demo: insmon did not start (see %s)\n", d->mon_err);
            stop(mon_pid);
            stop(ins_pid);
            return 1;
        }
    }
    char *eargv[] = {d->ecsim, "--link", d->ec_spec, "--select", (char *)d->select,
                     "--summary", d->ec_sum, NULL};
    pid_t ec_pid = spawn(eargv, d->ec_log, true);
    int status = watch(d, ins_pid);
    /* the INS ended: ecsim sees its link go; stop it for its summary */
    stop(ec_pid);
    stop(mon_pid);
    print_summary(d);
    if (d->voyage && d->report) {
        make_report(s_dir, d->v_script);
    }
    if (WIFEXITED(status)) {
        return WEXITSTATUS(status);
    }
    return 1;
}
