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
            if (!((strncmp(optarg, "pty:", 4) == 0 && optarg[4] != '\0') ||
                  (strncmp(optarg, "fifo:", 5) == 0 && optarg[5] != '\0'))) {
                fprintf(stderr, "ecsim: --link %s: wants pty:PATH or fifo:DIR\n", optarg);
                return -1;
            }
            o->link = optarg;
            break;
        case 's': {
            int v = ecsim_parse_select(optarg);
            if (v == -2) {
                fprintf(stderr, "ecsim: --select wants att, nav, both, none or 0xNNNN\n");
                return -1;
            }
            ec->select = v;
            break;
        }
        case 'd':
            if (parse_seconds(optarg, &o->duration_s) != 0 || o->duration_s <= 0.0) {
                fprintf(stderr, "ecsim: --duration wants a positive number of seconds\n");
                return -1;
            }
            break;
        case 'c':
            if (parse_seconds(optarg, &o->connect_timeout_s) != 0) {
                fprintf(stderr, "ecsim: --connect-timeout wants a number of seconds\n");
                return -1;
            }
            break;
        case 'q': ec->quiet = true; break;
        case 'S': o->summary = optarg; break;
        case 'f': {
            char err[256];
            if (ec->nfaults == ECSIM_MAX_FAULTS) {
                fprintf(stderr, "ecsim: at most %d --fault options\n", ECSIM_MAX_FAULTS);
                return -1;
            }
            if (ecsim_fault_parse(optarg, &ec->fault[ec->nfaults], err, sizeof err) != 0) {
                fprintf(stderr, "ecsim: --fault %s\n", err);
                return -1;
            }
            ec->nfaults++;
            break;
        }
        case 't': {
            double ms;
            if (parse_seconds(optarg, &ms) != 0 || ms < 0.1 || ms > 10000.0) {
                fprintf(stderr, "ecsim: --t-resp wants milliseconds, 0.1 to 10000\n");
                return -1;
            }
            ec->t_resp_ns = (uint64_t)(ms * 1e6);
            break;
        }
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
    uint64_t end_ns = o.duration_s > 0 ? ec.t_start_ns + (uint64_t)(o.duration_s * 1e9) : 0;
    uint64_t connect_deadline = ec.t_start_ns + (uint64_t)(o.connect_timeout_s * 1e9);
    bool ever_connected = false;
    uint64_t next_open_ns = 0;
    int rc = 0;
    const char *rc_why = "";    /* why rc is 1 */
    bool ins_gone = false;

    while (!tl_stopped()) {
        uint64_t now = port_clock_ns();
        if (end_ns != 0 && now >= end_ns) {
            break;
        }
        if (!ecsim_link_is_open(&link)) {
            if (now >= next_open_ns) {
                char err[700];
                int r = ecsim_link_try_open(&link, err, sizeof err);
                if (r == 0) {
                    ever_connected = true;
                    ecsim_ec_connected(&ec, port_clock_ns());
                    continue;
                }
                if (r != -EAGAIN) {
                    fprintf(stderr, "ecsim: %s\n", err);
                    rc = 1;
                    rc_why = "the link could not be opened";
                    break;
                }
                if (!ever_connected && now >= connect_deadline) {
                    fprintf(stderr, "ecsim: %s did not appear within %.1f s\n", o.link,
                            o.connect_timeout_s);
                    rc = 1;
                    rc_why = "the link never appeared";
                    break;
                }
                next_open_ns = now + RECONNECT_NS;
            }
            struct timespec ts = {0, 10000000};
            nanosleep(&ts, NULL);
            continue;
        }

        ecsim_ec_tick(&ec, now);
        if (ecsim_link_flush(&link) != 0) {
            ecsim_link_close(&link);
            ecsim_ec_disconnected(&ec, now);
            continue;
        }
        uint64_t wake = ecsim_ec_next_event(&ec, now);
        if (end_ns != 0 && end_ns < wake) {
            wake = end_ns;
        }
        struct pollfd pf[2];
        int npf = 0;
        pf[npf].fd = link.rx_fd;
        pf[npf].events = POLLIN;
        npf++;
        if (ecsim_link_pending(&link) > 0) {
            if (link.tx_fd == link.rx_fd) {
                pf[0].events |= POLLOUT;
            } else {
                pf[npf].fd = link.tx_fd;
                pf[npf].events = POLLOUT;
                npf++;
            }
        }
        uint64_t wait_ns = wake > now ? wake - now : 0;
        struct timespec tmo = {(time_t)(wait_ns / 1000000000u), (long)(wait_ns % 1000000000u)};
        int pr = ppoll(pf, (nfds_t)npf, &tmo, NULL);
        if (pr < 0) {
            if (errno == EINTR) {
                continue;
            }
            fprintf(stderr, "ecsim: poll: %s\n", strerror(errno));
            rc = 1;
            rc_why = "poll failed";
            break;
        }
        bool gone = false;
        if (pf[0].revents & (POLLIN | POLLHUP | POLLERR)) {
            uint8_t buf[8192];
            for (;;) {
                int n = ecsim_link_read(&link, buf, sizeof buf);
                if (n > 0) {
                    ecsim_ec_rx(&ec, buf, (size_t)n, port_clock_ns());
                    continue;
                }
                if (n < 0) {
                    gone = true;
                }
                break;
            }
        }
        if (npf > 1 && (pf[1].revents & (POLLERR | POLLHUP))) {
            gone = true;
        }
        if (gone && !o.stay && ec.enabled_count > 0) {
            /* the INS ended its run: the session is over, not broken */
            ecsim_link_close(&link);
            ins_gone = true;
            break;
        }
        if (gone) {
            ecsim_link_close(&link);
            ecsim_ec_disconnected(&ec, port_clock_ns());
        }
    }

    uint64_t now = port_clock_ns();
    if (ecsim_link_is_open(&link)) {
        ecsim_ec_shutdown(&ec, now);
        /* let the last words go out, briefly */
        uint64_t until = now + 200000000u;
        while (ecsim_link_pending(&link) > 0 && port_clock_ns() < until) {
            if (ecsim_link_flush(&link) != 0) {
                break;
            }
            struct pollfd pf = {link.tx_fd, POLLOUT, 0};
            poll(&pf, 1, 10);
        }
    }
    printf("--- ecsim summary (%s, %.3f s) ---\n", link.desc[0] ? link.desc : o.link,
           (double)(now - ec.t_start_ns) / 1e9);
    ecsim_ec_summary(&ec, stdout, now);
    fflush(stdout);
    if (o.summary != NULL) {
        FILE *f = fopen(o.summary, "w");
        if (f == NULL) {
            fprintf(stderr, "ecsim: --summary %s: %s\n", o.summary, strerror(errno));
            rc = 1;
            rc_why = "the summary file could not be written";
        } else {
            ecsim_ec_summary(&ec, f, now);
            if (fclose(f) != 0) {
                fprintf(stderr, "ecsim: --summary %s: write error\n", o.summary);
                rc = 1;
                rc_why = "the summary file could not be written";
            }
        }
    }
    char why[80];
    int status = ecsim_ec_verdict(&ec, why, sizeof why);
    if (rc != 0) {
        status = 1;
        snprintf(why, sizeof why, "%s", rc_why);
    }
    if (ins_gone) {
        printf("ecsim: the INS went away: the session ended\n");
    }
    /* the last line: the verdict scripts read */
    if (status == 0) {
        printf("ecsim: ok\n");
    } else {
        printf("ecsim: FAILED: %s\n", why);
    }
    ecsim_link_close(&link);
    tl_bq_free(&link.q);
    ecsim_ec_free(&ec);
    return status;
}
