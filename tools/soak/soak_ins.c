/* soak_ins.c - the ins process under test: started with its stdout and
 * stderr in files of the work directory and its stdin a pipe (console
 * commands), stopped and continued, terminated with SIGTERM; its stderr is
 * scanned for sanitizer reports and its exit summary parsed
 * (drivers/posix/main_posix.c print_stats). */
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "soak.h"

int soak_ins_start(soak_ins_t *ins, const char *bin, const char *dir, char **extra, int nextra)
{
    memset(ins, 0, sizeof *ins);
    ins->pid = -1;
    ins->stdin_fd = -1;
    snprintf(ins->err_path, sizeof ins->err_path, "%s/ins.err", dir);
    snprintf(ins->out_path, sizeof ins->out_path, "%s/ins.out", dir);
    snprintf(ins->pty_path, sizeof ins->pty_path, "%s/ins.pty", dir);
    int p[2];
    if (pipe(p) != 0) {
        return -errno;
    }
    char link[700];
    snprintf(link, sizeof link, "pty:%s", ins->pty_path);
    char *argv[64];
    int argc = 0;
    argv[argc++] = (char *)bin;
    argv[argc++] = "--link";
    argv[argc++] = link;
    argv[argc++] = "--headless";
    argv[argc++] = "--quiet";
    argv[argc++] = "--gmt";
    argv[argc++] = "06:00:00";      /* no midnight wrap in any run */
    argv[argc++] = "--dx-dir";      /* DX files of the console scenario */
    argv[argc++] = (char *)dir;
    for (int i = 0; i < nextra && argc < 62; i++) {
        argv[argc++] = extra[i];
    }
    argv[argc] = NULL;
    /* the sanitizers' defaults of the debug test preset, unless set */
    setenv("ASAN_OPTIONS", "detect_leaks=1:abort_on_error=1", 0);
    setenv("UBSAN_OPTIONS", "print_stacktrace=1:halt_on_error=1", 0);
    pid_t pid = fork();
    if (pid < 0) {
        int e = errno;
        close(p[0]);
        close(p[1]);
        return -e;
    }
    if (pid == 0) {
        /* the INS never outlives soak */
        prctl(PR_SET_PDEATHSIG, SIGKILL);
        int out = open(ins->out_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        int err = open(ins->err_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (out < 0 || err < 0) {
            _exit(127);
        }
        dup2(p[0], 0);
        dup2(out, 1);
        dup2(err, 2);
        close(p[0]);
        close(p[1]);
        close(out);
        close(err);
        signal(SIGPIPE, SIG_DFL);
        execv(bin, argv);
        fprintf(stderr, "soak: exec %s: %s\n", bin, strerror(errno));
        _exit(127);
    }
    close(p[0]);
    fcntl(p[1], F_SETFL, fcntl(p[1], F_GETFL) | O_NONBLOCK);
    fcntl(p[1], F_SETFD, FD_CLOEXEC);
    ins->stdin_fd = p[1];
    ins->pid = pid;
    return 0;
}

bool soak_ins_dead(soak_ins_t *ins)
{
    if (ins->exited) {
        return true;
    }
    int st;
    pid_t r = waitpid(ins->pid, &st, WNOHANG);
    if (r == ins->pid) {
        ins->exited = true;
        ins->status = st;
        return true;
    }
    return false;
}

static bool fatal_line(const char *l)
{
    static const char *const k_pat[] = {
        "runtime error:", "AddressSanitizer", "LeakSanitizer", "ThreadSanitizer",
        "UndefinedBehaviorSanitizer", "MemorySanitizer", "SUMMARY: ", "==ERROR",
        "Segmentation fault", "Assertion", "assertion",
    };
    for (size_t i = 0; i < sizeof k_pat / sizeof k_pat[0]; i++) {
        if (strstr(l, k_pat[i]) != NULL) {
            return true;
        }
    }
    return false;
}

bool soak_ins_scan_stderr(soak_ins_t *ins, char *line, size_t len)
{
    FILE *f = fopen(ins->err_path, "r");
    if (f == NULL) {
        return false;
    }
    bool found = false;
    if (fseek(f, ins->err_scanned, SEEK_SET) == 0) {
        char buf[2048];
        while (fgets(buf, sizeof buf, f) != NULL) {
            size_t n = strlen(buf);
            if (n == 0 || buf[n - 1] != '\n') {
                break;      /* a line still being written: next time */
            }
            ins->err_scanned += (long)n;
            if (!found && fatal_line(buf)) {
                buf[n - 1] = '\0';
                snprintf(line, len, "%s", buf);
                found = true;
            }
        }
    }
    fclose(f);
    return found;
}

int soak_ins_signal(soak_ins_t *ins, int sig)
{
    if (ins->exited || ins->pid <= 0) {
        return -ESRCH;
    }
    if (kill(ins->pid, sig) != 0) {
        return -errno;
    }
    if (sig == SIGSTOP) {
        ins->stopped = true;
    } else if (sig == SIGCONT) {
        ins->stopped = false;
    }
    return 0;
}

int soak_ins_terminate(soak_ins_t *ins, uint64_t timeout_ns, double *took_s)
{
    *took_s = 0.0;
    if (soak_ins_dead(ins)) {
        return 0;
    }
    if (ins->stopped) {
        soak_ins_signal(ins, SIGCONT);
    }
    uint64_t t0 = soak_now_ns();
    kill(ins->pid, SIGTERM);
    while (!soak_ins_dead(ins)) {
        if (soak_now_ns() - t0 > timeout_ns) {
            *took_s = (double)(soak_now_ns() - t0) / 1e9;
            kill(ins->pid, SIGKILL);
            while (!soak_ins_dead(ins)) {
                soak_sleep_ns(NS_PER_MS);
            }
            return -ETIMEDOUT;
        }
        soak_sleep_ns(NS_PER_MS);
    }
    *took_s = (double)(soak_now_ns() - t0) / 1e9;
    if (ins->stdin_fd >= 0) {
        close(ins->stdin_fd);
        ins->stdin_fd = -1;
    }
    return 0;
}

int soak_ins_console(soak_ins_t *ins, const char *line)
{
    char buf[256];
    int n = snprintf(buf, sizeof buf, "%s\n", line);
    if (ins->stdin_fd < 0 || n <= 0 || (size_t)n >= sizeof buf) {
        return -EINVAL;
    }
    ssize_t k = write(ins->stdin_fd, buf, (size_t)n);
    return k == n ? 0 : -EAGAIN;
}

static bool ul_after(const char *line, const char *label, unsigned long *v)
{
    const char *p = strstr(line, label);
    return p != NULL && sscanf(p + strlen(label), " %lu", v) == 1;
}

int soak_ins_parse_summary(const soak_ins_t *ins, soak_summary_t *s)
{
    memset(s, 0, sizeof *s);
    FILE *f = fopen(ins->err_path, "r");
    if (f == NULL) {
        return -errno;
    }
    char l[4096];
    while (fgets(l, sizeof l, f) != NULL) {
        if (strncmp(l, "link: ", 6) == 0) {
            const char *st = strstr(l, ", state ");
            const char *w = strstr(l, "words rx");
            s->have_link = st != NULL && w != NULL &&
                           sscanf(w, "words rx %lu tx %lu", &s->words_rx, &s->words_tx) == 2 &&
                           ul_after(l, "link errors", &s->link_errors) &&
                           ul_after(l, "protocol errors", &s->protocol_errors) &&
                           ul_after(l, "NAK rx", &s->naks_rx) &&
                           ul_after(l, "timeouts", &s->timeouts) &&
                           ul_after(l, "retransmissions", &s->retransmissions) &&
                           ul_after(l, "drops", &s->drops) &&
                           ul_after(l, "tx overflow", &s->tx_overflow);
            const char *nak = strstr(l, "NAK rx");
            if (nak != NULL) {
                sscanf(nak, "NAK rx %*u tx %lu", &s->naks_tx);
            }
            if (st != NULL) {
                sscanf(st, ", state %15[A-Z]", s->state);
            }
        } else if (strncmp(l, "timer: ", 7) == 0) {
            unsigned long long run;
            s->have_timer = sscanf(l, "timer: released %llu, run %llu, slips %llu, skipped %llu, "
                                   "release latency mean %*f us max %lf us",
                                   &s->released, &run, &s->slips, &s->skipped, &s->lat_max_us) == 5;
        } else if (strncmp(l, "executive: ", 11) == 0) {
            const char *o = strstr(l, "us, ");
            s->have_exec = sscanf(l, "executive: %llu frames", &s->frames) == 1 && o != NULL &&
                           sscanf(o, "us, %llu frames over", &s->frames_over) == 1;
        } else if (strncmp(l, "queues: ", 8) == 0) {
            ul_after(l, "events dropped", &s->events_dropped);
        }
    }
    fclose(f);
    return s->have_link ? 0 : -ENOENT;
}

long soak_ins_out_size(const soak_ins_t *ins)
{
    struct stat st;
    return stat(ins->out_path, &st) == 0 ? (long)st.st_size : 0;
}

unsigned soak_ins_count_out(const soak_ins_t *ins, long from, const char *text)
{
    FILE *f = fopen(ins->out_path, "r");
    if (f == NULL) {
        return 0;
    }
    unsigned n = 0;
    char l[1024];
    if (fseek(f, from, SEEK_SET) == 0) {
        while (fgets(l, sizeof l, f) != NULL) {
            if (strstr(l, text) != NULL) {
                n++;
            }
        }
    }
    fclose(f);
    return n;
}

void soak_describe_status(int status, char *buf, size_t len)
{
    if (WIFEXITED(status)) {
        snprintf(buf, len, "exit status %d", WEXITSTATUS(status));
    } else if (WIFSIGNALED(status)) {
        snprintf(buf, len, "killed by signal %d (%s)%s", WTERMSIG(status),
                 strsignal(WTERMSIG(status)), WCOREDUMP(status) ? ", core dumped" : "");
    } else {
        snprintf(buf, len, "status 0x%x", status);
    }
}
