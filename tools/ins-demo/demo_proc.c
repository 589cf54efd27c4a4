/* demo_proc.c - ins-demo's helpers (demo.h): the programs started, waited
 * for and stopped, ecsim's log scanned for progress, the voyage's files,
 * the report at the end. */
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

#ifndef INS_REPORT_PATH
#define INS_REPORT_PATH "tools/ins-report"
#endif

bool demo_executable(const char *p)
{
    return access(p, X_OK) == 0;
}

/* fork + exec; out: file for stdout and stderr (NULL: inherit); own_group:
 * its own process group (the terminal's Ctrl-C does not reach it). */
pid_t demo_spawn(char *const argv[], const char *out, bool own_group)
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

bool demo_wait_path(const char *path, pid_t alive, double seconds)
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

void demo_stop(pid_t p)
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

static void scan_line(demo_progress_t *p, const char *l)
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

void demo_scan_log(demo_progress_t *p, const char *path)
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

bool demo_write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (f == NULL) {
        return false;
    }
    bool ok = fputs(text, f) >= 0;
    return (fclose(f) == 0) && ok;
}

/* tools/ins-report over what the run left; prints where the page is. */
void demo_make_report(const char *dir, const char *script)
{
    const char *tool = getenv("INS_REPORT");
    if (tool == NULL || tool[0] == '\0') {
        tool = INS_REPORT_PATH;
    }
    if (!demo_executable(tool)) {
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
    pid_t p = demo_spawn(argv, log, true);
    int st = 0;
    if (p < 0 || waitpid(p, &st, 0) != p || !WIFEXITED(st) || WEXITSTATUS(st) != 0) {
        printf("ins-demo: no report: ins-report failed (matplotlib missing? see %s)\n", log);
        return;
    }
    printf("ins-demo: report: %s/index.html\n", out);
}

int demo_has_console(const char *ins)
{
    /* an INS with the curses console takes --headless (console issue) */
    char cmd[PATH_MAX + 64];
    snprintf(cmd, sizeof cmd, "'%s' --help 2>/dev/null | grep -q -- --headless", ins);
    return system(cmd) == 0;
}
