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

#include "demo.h"
#include "toollib.h"

#define MAX_ARGS 64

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
                               demo_dir, "--trace", d->v_trace, "--trace-every", "16", "--pcap",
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
    return demo_spawn(iargv, NULL, false);
}

/* Until the INS ends (told to on a stop signal), with ecsim's progress
 * every 5 s if asked. Its wait status. */
static int watch(const demo_t *d, pid_t ins_pid)
{
    demo_progress_t pr;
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
            demo_scan_log(&pr, d->ec_log);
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
    printf("  full summary and logs in %s\n", demo_dir);
}

int main(int argc, char **argv)
{
    static demo_t demo;
    demo_t *d = &demo;
    int rc = demo_parse_args(argc, argv, d);
    if (rc >= 0) {
        return rc;
    }
    if (demo_find_programs(d) != 0 || demo_make_files(d) != 0) {
        return 1;
    }
    announce(d, argc, argv);
    pid_t ins_pid = start_ins(d, argc, argv);
    if (ins_pid < 0 || !demo_wait_path(d->ins_path, ins_pid, 10)) {
        fprintf(stderr, "ins-demo: the INS did not start (link %s)\n", d->link_spec);
        demo_stop(ins_pid);
        return 1;
    }
    pid_t mon_pid = -1;
    if (d->monitor) {
        char *margv[] = {d->insmon, "--ins", d->ins_path, "--ec", d->ec_path, "--log",
                         d->mon_log, NULL};
        mon_pid = demo_spawn(margv, d->mon_err, true);
        if (mon_pid < 0 || !demo_wait_path(d->ec_path, mon_pid, 10)) {
            fprintf(stderr, "ins-demo: insmon did not start (see %s)\n", d->mon_err);
            demo_stop(mon_pid);
            demo_stop(ins_pid);
            return 1;
        }
    }
    char *eargv[] = {d->ecsim, "--link", d->ec_spec, "--select", (char *)d->select,
                     "--summary", d->ec_sum, NULL};
    pid_t ec_pid = demo_spawn(eargv, d->ec_log, true);
    int status = watch(d, ins_pid);
    /* the INS ended: ecsim sees its link go; stop it for its summary */
    demo_stop(ec_pid);
    demo_stop(mon_pid);
    print_summary(d);
    if (d->voyage && d->report) {
        demo_make_report(demo_dir, d->v_script);
    }
    if (WIFEXITED(status)) {
        return WEXITSTATUS(status);
    }
    return 1;
}
