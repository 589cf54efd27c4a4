/* ecsim_opts.c - ecsim's command line: the options, their checks, the
 * usage text (ecsim.h). */
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ins_version.h"
#include "ecsim.h"

static void usage(FILE *f)
{
    fprintf(f,
        "usage: ecsim --link pty:PATH|fifo:DIR [options]   (ecsim %s)\n"
        "  --link pty:PATH          the INS's pty slave (or the symlink to it), raw mode\n"
        "  --link fifo:DIR          DIR/ec2ins (ecsim writes) and DIR/ins2ec (reads)\n"
        "  --select att|nav|both|none|0xNNNN  selection to send once enabled (default both)\n"
        "  --duration SECONDS       stop after this long (default: when the INS goes\n"
        "                           away after the link was up, or at SIGINT)\n"
        "  --stay                   when the INS goes away, wait for it to come back\n"
        "  --connect-timeout SECONDS  wait this long for PATH/DIR to appear (default 10)\n"
        "  --quiet                  no line per message, only the summary\n"
        "  --summary FILE           also write the summary as key=value lines\n"
        "  --fault SPEC             scripted fault (repeatable), see docs/ecsim.md\n"
        "  --t-resp MS              the EC's response timeout T_RESP (default 10.24)\n"
        "  -h, --help               this text\n"
        "  --version                the version (git describe of the build)\n"
        "exit status: 0 the link was enabled and everything ecsim saw was clean,\n"
        "1 otherwise, 2 usage; the last line says it: 'ecsim: ok' or\n"
        "'ecsim: FAILED: <why>'\n", INS_VERSION);
}

static int parse_seconds(const char *s, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end != '\0' || errno != 0 || !(v >= 0.0) || v > 1e9) {
        return -1;
    }
    *out = v;
    return 0;
}


/* An option with a value (c: getopt's letter): 0, or -1 after saying what
 * it wants. */
static int value_opt(int c, const char *arg, ecsim_opts_t *o, ecsim_t *ec)
{
    switch (c) {
    case 'l':
        if (!((strncmp(arg, "pty:", 4) == 0 && arg[4] != '\0') ||
              (strncmp(arg, "fifo:", 5) == 0 && arg[5] != '\0'))) {
            fprintf(stderr, "ecsim: --link %s: wants pty:PATH or fifo:DIR\n", arg);
            return -1;
        }
        o->link = arg;
        break;
    case 's': {
        int v = ecsim_parse_select(arg);
        if (v == -2) {
            fprintf(stderr, "ecsim: --select wants att, nav, both, none or 0xNNNN\n");
            return -1;
        }
        ec->select = v;
        break;
    }
    case 'd':
        if (parse_seconds(arg, &o->duration_s) != 0 || o->duration_s <= 0.0) {
            fprintf(stderr, "ecsim: --duration wants a positive number of seconds\n");
            return -1;
        }
        break;
    case 'c':
        if (parse_seconds(arg, &o->connect_timeout_s) != 0) {
            fprintf(stderr, "ecsim: --connect-timeout wants a number of seconds\n");
            return -1;
        }
        break;
    case 'f': {
        char err[256];
        if (ec->nfaults == ECSIM_MAX_FAULTS) {
            fprintf(stderr, "ecsim: at most %d --fault options\n", ECSIM_MAX_FAULTS);
            return -1;
        }
        if (ecsim_fault_parse(arg, &ec->fault[ec->nfaults], err, sizeof err) != 0) {
            fprintf(stderr, "ecsim: --fault %s\n", err);
            return -1;
        }
        ec->nfaults++;
        break;
    }
    case 't': {
        double ms;
        if (parse_seconds(arg, &ms) != 0 || ms < 0.1 || ms > 10000.0) {
            fprintf(stderr, "ecsim: --t-resp wants milliseconds, 0.1 to 10000\n");
            return -1;
        }
        ec->t_resp_ns = (uint64_t)(ms * 1e6);
        break;
    }
    default: break;
    }
    return 0;
}

int ecsim_parse_opts(int argc, char **argv, ecsim_opts_t *o, ecsim_t *ec)
{
    static const struct option lo[] = {
        {"link", required_argument, NULL, 'l'},
        {"select", required_argument, NULL, 's'},
        {"duration", required_argument, NULL, 'd'},
        {"connect-timeout", required_argument, NULL, 'c'},
        {"quiet", no_argument, NULL, 'q'},
        {"summary", required_argument, NULL, 'S'},
        {"fault", required_argument, NULL, 'f'},
        {"t-resp", required_argument, NULL, 't'},
        {"help", no_argument, NULL, 'h'},
        {"version", no_argument, NULL, 'V'},
        {"stay", no_argument, NULL, 'y'},
        {NULL, 0, NULL, 0},
    };
    memset(o, 0, sizeof *o);
    o->connect_timeout_s = 10.0;
    ec->select = MSG_SEL_ATTITUDE | MSG_SEL_NAV;
    ec->t_resp_ns = 10240000u;
    int c;
    opterr = 0;         /* one line of our own, not getopt's and the usage */
    while ((c = getopt_long(argc, argv, ":h", lo, NULL)) != -1) {
        switch (c) {
        case 'l':
        case 's':
        case 'd':
        case 'c':
        case 'f':
        case 't':
            if (value_opt(c, optarg, o, ec) != 0) {
                return -1;
            }
            break;
        case 'q': ec->quiet = true; break;
        case 'S': o->summary = optarg; break;
        case 'h': usage(stdout); exit(0);
        case 'V': printf("ecsim %s\n", INS_VERSION); exit(0);
        case 'y': o->stay = true; break;
        default:
            fprintf(stderr, "ecsim: %s '%s'; try --help\n",
                    c == ':' ? "a value is missing after" : "unknown option", argv[optind - 1]);
            return -1;
        }
    }
    if (optind != argc) {
        fprintf(stderr, "ecsim: unexpected argument '%s'; try --help\n", argv[optind]);
        return -1;
    }
    if (o->link == NULL) {
        fprintf(stderr, "ecsim: --link pty:PATH or --link fifo:DIR is required; try --help\n");
        return -1;
    }
    return 0;
}

int ecsim_link_from_spec(const char *spec, ecsim_link_t *l)
{
    if (strncmp(spec, "pty:", 4) == 0 && spec[4] != '\0') {
        ecsim_link_init(l, ECL_PTY, spec + 4);
        return 0;
    }
    if (strncmp(spec, "fifo:", 5) == 0 && spec[5] != '\0') {
        ecsim_link_init(l, ECL_FIFO, spec + 5);
        return 0;
    }
    return -1;
}
