/* ecsim.c - the external-computer simulator: options, the event loop, the
 * summary. See docs/ecsim.md; the EC's machines are in ecsim_ec*.c. */
#include <errno.h>
#include <getopt.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "ins_version.h"
#include "ecsim.h"
#include "port_clock.h"

#define EXIT_USAGE 2
#define RECONNECT_NS 50000000ull       /* try to (re)open the link every 50 ms */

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

typedef struct {
    const char *link;
    double duration_s;
    double connect_timeout_s;
    const char *summary;
    bool stay;          /* --stay: the INS may go away and come back */
} opts_t;

/* An option with a value (c: getopt's letter): 0, or -1 after saying what
 * it wants. */
static int value_opt(int c, const char *arg, opts_t *o, ecsim_t *ec)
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

static int parse_opts(int argc, char **argv, opts_t *o, ecsim_t *ec)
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

static int link_from_spec(const char *spec, ecsim_link_t *l)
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

/* the main loop's state */
typedef struct {
    ecsim_t *ec;
    ecsim_link_t *link;
    const opts_t *o;
    uint64_t end_ns;            /* 0: no --duration */
    uint64_t connect_deadline, next_open_ns;
    bool ever_connected;
    bool ins_gone;              /* the INS ended its run */
    int rc;
    const char *rc_why;         /* why rc is 1 */
} run_t;

/* rc 1 and why: the loop stops */
static bool stop_with(run_t *r, const char *why)
{
    r->rc = 1;
    r->rc_why = why;
    return false;
}

/* The link closed: open it (again) when it is time. False: stop. */
static bool try_connect(run_t *r, uint64_t now)
{
    if (now >= r->next_open_ns) {
        char err[700];
        int k = ecsim_link_try_open(r->link, err, sizeof err);
        if (k == 0) {
            r->ever_connected = true;
            ecsim_ec_connected(r->ec, port_clock_ns());
            return true;
        }
        if (k != -EAGAIN) {
            fprintf(stderr, "ecsim: %s\n", err);
            return stop_with(r, "the link could not be opened");
        }
        if (!r->ever_connected && now >= r->connect_deadline) {
            fprintf(stderr, "ecsim: %s did not appear within %.1f s\n", r->o->link,
                    r->o->connect_timeout_s);
            return stop_with(r, "the link never appeared");
        }
        r->next_open_ns = now + RECONNECT_NS;
    }
    struct timespec ts = {0, 10000000};
    nanosleep(&ts, NULL);
    return true;
}

/* What the INS sent, to the EC. True if the link is gone. */
static bool read_link(run_t *r)
{
    uint8_t buf[8192];
    for (;;) {
        int n = ecsim_link_read(r->link, buf, sizeof buf);
        if (n > 0) {
            ecsim_ec_rx(r->ec, buf, (size_t)n, port_clock_ns());
            continue;
        }
        return n < 0;
    }
}

/* One round on an open link: the EC's timers, the output, a poll until
 * the next event, the input. False: stop. */
static bool serve(run_t *r, uint64_t now)
{
    ecsim_link_t *link = r->link;
    ecsim_ec_tick(r->ec, now);
    if (ecsim_link_flush(link) != 0) {
        ecsim_link_close(link);
        ecsim_ec_disconnected(r->ec, now);
        return true;
    }
    uint64_t wake = ecsim_ec_next_event(r->ec, now);
    if (r->end_ns != 0 && r->end_ns < wake) {
        wake = r->end_ns;
    }
    struct pollfd pf[2];
    int npf = 0;
    pf[npf].fd = link->rx_fd;
    pf[npf].events = POLLIN;
    npf++;
    if (ecsim_link_pending(link) > 0) {
        if (link->tx_fd == link->rx_fd) {
            pf[0].events |= POLLOUT;
        } else {
            pf[npf].fd = link->tx_fd;
            pf[npf].events = POLLOUT;
            npf++;
        }
    }
    uint64_t wait_ns = wake > now ? wake - now : 0;
    struct timespec tmo = {(time_t)(wait_ns / 1000000000u), (long)(wait_ns % 1000000000u)};
    int pr = ppoll(pf, (nfds_t)npf, &tmo, NULL);
    if (pr < 0) {
        if (errno == EINTR) {
            return true;
        }
        fprintf(stderr, "ecsim: poll: %s\n", strerror(errno));
        return stop_with(r, "poll failed");
    }
    bool gone = false;
    if (pf[0].revents & (POLLIN | POLLHUP | POLLERR)) {
        gone = read_link(r);
    }
    if (npf > 1 && (pf[1].revents & (POLLERR | POLLHUP))) {
        gone = true;
    }
    if (gone && !r->o->stay && r->ec->enabled_count > 0) {
        /* the INS ended its run: the session is over, not broken */
        ecsim_link_close(link);
        r->ins_gone = true;
        return false;
    }
    if (gone) {
        ecsim_link_close(link);
        ecsim_ec_disconnected(r->ec, port_clock_ns());
    }
    return true;
}

/* The end: the last words out, the summary (stdout, --summary). */
static void wind_up(run_t *r, uint64_t now)
{
    ecsim_link_t *link = r->link;
    if (ecsim_link_is_open(link)) {
        ecsim_ec_shutdown(r->ec, now);
        /* let the last words go out, briefly */
        uint64_t until = now + 200000000u;
        while (ecsim_link_pending(link) > 0 && port_clock_ns() < until) {
            if (ecsim_link_flush(link) != 0) {
                break;
            }
            struct pollfd pf = {link->tx_fd, POLLOUT, 0};
            poll(&pf, 1, 10);
        }
    }
    printf("--- ecsim summary (%s, %.3f s) ---\n", link->desc[0] ? link->desc : r->o->link,
           (double)(now - r->ec->t_start_ns) / 1e9);
    ecsim_ec_summary(r->ec, stdout, now);
    fflush(stdout);
    const char *path = r->o->summary;
    if (path != NULL) {
        FILE *f = fopen(path, "w");
        if (f == NULL) {
            fprintf(stderr, "ecsim: --summary %s: %s\n", path, strerror(errno));
            (void)stop_with(r, "the summary file could not be written");
        } else {
            ecsim_ec_summary(r->ec, f, now);
            if (fclose(f) != 0) {
                fprintf(stderr, "ecsim: --summary %s: write error\n", path);
                (void)stop_with(r, "the summary file could not be written");
            }
        }
    }
}

/* The exit status, and the verdict as the last line (scripts read it). */
static int verdict(const run_t *r)
{
    char why[80];
    int status = ecsim_ec_verdict(r->ec, why, sizeof why);
    if (r->rc != 0) {
        status = 1;
        snprintf(why, sizeof why, "%s", r->rc_why);
    }
    if (r->ins_gone) {
        printf("ecsim: the INS went away: the session ended\n");
    }
    if (status == 0) {
        printf("ecsim: ok\n");
    } else {
        printf("ecsim: FAILED: %s\n", why);
    }
    return status;
}

int main(int argc, char **argv)
{
    static ecsim_t ec;
    static ecsim_link_t link;
    opts_t o;
    setvbuf(stdout, NULL, _IOLBF, 0);
    if (parse_opts(argc, argv, &o, &ec) != 0) {      /* said in one line */
        return EXIT_USAGE;
    }
    if (link_from_spec(o.link, &link) != 0) {
        fprintf(stderr, "ecsim: --link %s: wants pty:PATH or fifo:DIR\n", o.link);
        return EXIT_USAGE;
    }
    ec.link = &link;

    tl_catch_stop_signals();

    ec.t_start_ns = port_clock_ns();
    ecsim_ec_init(&ec);
    run_t r = {&ec, &link, &o, 0, 0, 0, false, false, 0, ""};
    r.end_ns = o.duration_s > 0 ? ec.t_start_ns + (uint64_t)(o.duration_s * 1e9) : 0;
    r.connect_deadline = ec.t_start_ns + (uint64_t)(o.connect_timeout_s * 1e9);
    bool go_on = true;
    while (go_on && !tl_stopped()) {
        uint64_t now = port_clock_ns();
        if (r.end_ns != 0 && now >= r.end_ns) {
            break;
        }
        go_on = ecsim_link_is_open(&link) ? serve(&r, now) : try_connect(&r, now);
    }
    wind_up(&r, port_clock_ns());
    int status = verdict(&r);
    ecsim_link_close(&link);
    tl_bq_free(&link.q);
    ecsim_ec_free(&ec);
    return status;
}
