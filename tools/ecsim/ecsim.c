/* ecsim.c - the external-computer simulator: the event loop, the summary.
 * See docs/ecsim.md; the options are in ecsim_opts.c, the EC's machines in
 * ecsim_ec*.c. */
#include <errno.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "ecsim.h"
#include "port_clock.h"

#define EXIT_USAGE 2
#define RECONNECT_NS 50000000ull       /* try to (re)open the link every 50 ms */

/* the main loop's state */
typedef struct {
    ecsim_t *ec;
    ecsim_link_t *link;
    const ecsim_opts_t *o;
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
    ecsim_opts_t o;
    setvbuf(stdout, NULL, _IOLBF, 0);
    if (ecsim_parse_opts(argc, argv, &o, &ec) != 0) {      /* said in one line */
        return EXIT_USAGE;
    }
    if (ecsim_link_from_spec(o.link, &link) != 0) {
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
