/* soak_opts.c - soak's command line: the options, the scenarios chosen,
 * the seed, the work directory and the log (soak.h). */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "soak.h"

/* ---- options ---- */

void soak_usage(FILE *f)
{
    fprintf(f,
        "usage: soak --ins PATH [options]\n"
        "The adversarial soak of the real INS (docs/reliability.md): starts\n"
        "`ins --link pty:DIR/ins.pty --headless --quiet` in real time and attacks\n"
        "the link as an external computer, scenario after scenario (seeded PRNG);\n"
        "after every scenario a well-behaved EC must enable the link and receive\n"
        "attitude (61.44 ms) and navigation (983.04 ms) messages on time; at the\n"
        "end the INS's exit counters must equal the reference model's exactly.\n"
        "  --ins PATH               the ins program (e.g. build/debug/ins)\n"
        "  --seconds S | --minutes M  time budget for scenarios (default 60 s); the\n"
        "                           first round runs every selected kind once, even\n"
        "                           if it takes longer\n"
        "  --seed N                 PRNG seed (default: from the clock; printed)\n"
        "  --scenarios LIST         comma-separated kinds (default all; 'list' prints them)\n"
        "  --log FILE               every scenario and check, with parameters and figures\n"
        "  --check-seconds S        the well-behaved EC's window (default 4)\n"
        "  --scenario-seconds S     a scenario's longest duration (default 3)\n"
        "  --workdir DIR            where the pty and the INS's output go (default: a\n"
        "                           new directory in $TMPDIR, removed after a pass)\n"
        "  --ins-arg ARG            one more argument for ins (repeatable), e.g.\n"
        "                           --ins-arg --rt-priority --ins-arg 30\n"
        "  --dx                     DX ON for the whole run (DIR/soak.dx): more work for\n"
        "                           the INS's background beside the link\n"
        "  --keep-going             after a failed check, go on with the next scenario\n"
        "                           (while the INS lives); the exit status still fails\n"
        "  --verbose                the log on stderr too\n"
        "  --help                   this text\n"
        "exit status: 0 pass, 1 a check failed (the line starting FAIL says which\n"
        "scenario and what), 2 usage, 3 only the periods failed, in windows where\n"
        "the host visibly held an end up (all else passed: worth a second run)\n");
}

static int pick_scenarios(const char *list, bool *on)
{
    for (unsigned i = 0; i < soak_nscenarios; i++) {
        on[i] = list == NULL && strcmp(soak_scenarios[i].name, "idle") != 0;
    }
    if (list == NULL) {
        return 0;
    }
    char buf[1024];
    snprintf(buf, sizeof buf, "%s", list);
    for (char *save = NULL, *t = strtok_r(buf, ",", &save); t != NULL;
         t = strtok_r(NULL, ",", &save)) {
        unsigned i;
        for (i = 0; i < soak_nscenarios && strcmp(t, soak_scenarios[i].name) != 0; i++) {
        }
        if (i == soak_nscenarios) {
            fprintf(stderr, "soak: no scenario '%s' (--scenarios list)\n", t);
            return -1;
        }
        on[i] = true;
    }
    return 0;
}

/* A number option: 0, or EXIT_USAGE after saying what it wants. */
static int num_opt(const char *arg, double *v, double min, const char *what)
{
    char *end;
    *v = strtod(arg, &end);
    if (*end != '\0' || !(*v >= min)) {
        fprintf(stderr, "soak: %s\n", what);
        return EXIT_USAGE;
    }
    return 0;
}

/* getopt's loop: -1 to go on, else the exit status. */
int soak_parse_opts(int argc, char **argv, soak_ctx_t *c, soak_opts_t *op)
{
    static const struct option lo[] = {
        {"ins", required_argument, NULL, 'i'},
        {"seconds", required_argument, NULL, 's'},
        {"minutes", required_argument, NULL, 'm'},
        {"seed", required_argument, NULL, 'S'},
        {"scenarios", required_argument, NULL, 'c'},
        {"log", required_argument, NULL, 'l'},
        {"check-seconds", required_argument, NULL, 'k'},
        {"scenario-seconds", required_argument, NULL, 'x'},
        {"workdir", required_argument, NULL, 'w'},
        {"ins-arg", required_argument, NULL, 'a'},
        {"verbose", no_argument, NULL, 'v'},
        {"dx", no_argument, NULL, 'd'},
        {"keep-going", no_argument, NULL, 'K'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    int o, rc = 0;
    char *end;
    while (rc == 0 && (o = getopt_long(argc, argv, "", lo, NULL)) != -1) {
        switch (o) {
        case 'i': op->ins_bin = optarg; break;
        case 's': rc = num_opt(optarg, &op->budget_s, 0.0, "--seconds wants a number"); break;
        case 'm':
            rc = num_opt(optarg, &op->budget_s, 0.0, "--minutes wants a number");
            op->budget_s *= 60.0;
            break;
        case 'S':
            op->seed = strtoull(optarg, &end, 0);
            if (*end != '\0') {
                fprintf(stderr, "soak: --seed wants a number\n");
                return EXIT_USAGE;
            }
            op->have_seed = true;
            break;
        case 'c':
            if (strcmp(optarg, "list") == 0) {
                for (unsigned i = 0; i < soak_nscenarios; i++) {
                    printf("%-14s %s\n", soak_scenarios[i].name, soak_scenarios[i].what);
                }
                return 0;
            }
            op->list = optarg;
            break;
        case 'l': op->log_path = optarg; break;
        case 'k':
            rc = num_opt(optarg, &c->check_s, 2.5,
                         "--check-seconds wants >= 2.5 (3 navigation messages)");
            break;
        case 'x':
            rc = num_opt(optarg, &c->scen_max_s, 0.2, "--scenario-seconds wants >= 0.2");
            break;
        case 'w': op->workdir = optarg; break;
        case 'a':
            if (op->nextra == MAX_EXTRA) {
                fprintf(stderr, "soak: too many --ins-arg\n");
                return EXIT_USAGE;
            }
            op->extra[op->nextra++] = optarg;
            break;
        case 'v': c->verbose = true; break;
        case 'd': c->dx_always = true; break;
        case 'K': c->keep_going = true; break;
        case 'h': soak_usage(stdout); return 0;
        default: soak_usage(stderr); return EXIT_USAGE;
        }
    }
    return rc != 0 ? rc : -1;
}

/* The checks of the options, the seed, the work directory and the log:
 * -1 to go on, else the exit status. */
int soak_prepare(int argc, soak_ctx_t *c, soak_opts_t *op, bool on[64])
{
    if (optind != argc || op->ins_bin == NULL) {
        soak_usage(stderr);
        return EXIT_USAGE;
    }
    if (pick_scenarios(op->list, on) != 0) {
        return EXIT_USAGE;
    }
    if (access(op->ins_bin, X_OK) != 0) {
        fprintf(stderr, "soak: %s: %s\n", op->ins_bin, strerror(errno));
        return EXIT_USAGE;
    }
    if (!op->have_seed) {
        op->seed = soak_now_ns() ^ ((uint64_t)getpid() << 32);
    }
    c->rng.s = op->seed;
    c->ins_bin = op->ins_bin;
    if (op->workdir != NULL) {
        snprintf(c->dir, sizeof c->dir, "%s", op->workdir);
        mkdir(c->dir, 0700);
    } else {
        const char *tmp = getenv("TMPDIR");
        snprintf(c->dir, sizeof c->dir, "%s/soak.XXXXXX", tmp && *tmp ? tmp : "/tmp");
        if (mkdtemp(c->dir) == NULL) {
            fprintf(stderr, "soak: mkdtemp %s: %s\n", c->dir, strerror(errno));
            return 1;
        }
    }
    if (op->log_path != NULL) {
        c->log = fopen(op->log_path, "w");
        if (c->log == NULL) {
            fprintf(stderr, "soak: --log %s: %s\n", op->log_path, strerror(errno));
            return EXIT_USAGE;
        }
    }
    return -1;
}
