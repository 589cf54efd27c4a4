/* insmon_relay.c - insmon's relay: the INS's pty opened (and reopened),
 * the bytes passed both ways unchanged and logged after, the totals at the
 * end (insmon.h). */
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <stdio.h>
#include <string.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include "insmon.h"
#include "port_clock.h"
#include "toollib.h"

#define EC_QUEUE_CAP (1u << 20)     /* bytes waiting for an absent EC */

/* The INS side: the INS's pty slave. -EAGAIN: not there yet. */
static int open_ins(const char *path)
{
    int fd = open(path, O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (fd < 0) {
        return errno == ENOENT || errno == EIO || errno == ENXIO ? -EAGAIN : -errno;
    }
    if (!isatty(fd) || tl_tty_raw(fd, NULL) != 0) {
        close(fd);
        return -ENOTTY;
    }
    tcflush(fd, TCIOFLUSH);
    return fd;
}

/* The verdict line of a run that ends early (1). */
/* The INS's pty, waited for up to --connect-timeout from t0: the fd, or a
 * negative errno (-EAGAIN: it did not appear). */
int insmon_connect_ins(const insmon_opts_t *o, uint64_t t0)
{
    int ins_fd = -1;
    while (!tl_stopped()) {
        ins_fd = open_ins(o->ins_path);
        if (ins_fd >= 0 || ins_fd != -EAGAIN) {
            break;
        }
        if (port_clock_ns() - t0 > (uint64_t)(o->connect_s * 1e9)) {
            break;
        }
        struct timespec ts = {0, 20000000};
        nanosleep(&ts, NULL);
    }
    return ins_fd;
}

/* What the INS sent, relayed to the EC and logged: 0, 1 the INS side is
 * gone, -1 out of memory. */
static int from_ins(insmon_relay_t *r)
{
    uint8_t buf[8192];
    for (;;) {
        ssize_t n = read(r->ins_fd, buf, sizeof buf);
        if (n > 0) {
            uint64_t t = port_clock_ns();
            r->bytes_ie += (uint64_t)n;
            if (r->to_ec.len > EC_QUEUE_CAP) {
                /* no EC reads its side: what the INS sends is lost
                 * on the wire, as it would be; logged all the same */
                r->ec_dropped += (uint64_t)n;
                insmon_log_bytes(r->log, &r->ie, buf, (size_t)n, t);
                continue;
            }
            if (tl_bq_put(&r->to_ec, buf, (size_t)n) != 0) {
                return -1;
            }
            /* relay first, log after: the log never delays a word */
            tl_bq_flush(&r->to_ec, r->ec.master);
            insmon_log_bytes(r->log, &r->ie, buf, (size_t)n, t);
            continue;
        }
        if (n < 0 && (errno == EAGAIN || errno == EINTR)) {
            return 0;
        }
        return 1;
    }
}

/* What the EC sent, relayed to the INS and logged: as from_ins. */
static int from_ec(insmon_relay_t *r)
{
    uint8_t buf[8192];
    int gone = 0;
    for (;;) {
        ssize_t n = read(r->ec.master, buf, sizeof buf);
        if (n <= 0) {
            return gone;    /* EAGAIN; the master never hangs up: we hold the slave */
        }
        uint64_t t = port_clock_ns();
        r->bytes_ei += (uint64_t)n;
        if (tl_bq_put(&r->to_ins, buf, (size_t)n) != 0) {
            return -1;
        }
        if (r->ins_fd >= 0 && tl_bq_flush(&r->to_ins, r->ins_fd) != 0) {
            gone = 1;
        }
        insmon_log_bytes(r->log, &r->ei, buf, (size_t)n, t);
    }
}

/* The INS side closed: the session ends (false), or with --stay the relay
 * waits for it to come back (true). */
static bool ins_closed(insmon_relay_t *r)
{
    bool stay = r->o->stay;
    fprintf(stderr, stay ? "insmon: the INS side closed; waiting for it to come back\n"
                         : "insmon: the INS side closed: the session ended\n");
    fprintf(r->log, "# %llu INS side closed\n", (unsigned long long)(port_clock_ns() / 1000u));
    close(r->ins_fd);
    r->ins_fd = -1;
    if (stay) {
        tl_bq_clear(&r->to_ins);
    }
    return stay;
}

/* One round of the relay: false to stop (the exit code says why). */
bool insmon_relay_step(insmon_relay_t *r, uint64_t now)
{
    if (r->ins_fd < 0) {
        /* the INS went away: wait for it to come back on the same path */
        r->ins_fd = open_ins(r->o->ins_path);
        if (r->ins_fd < 0) {
            struct timespec ts = {0, 20000000};
            nanosleep(&ts, NULL);
            return true;
        }
        r->ins_reopens++;
        pio_dec_init(&r->ie.dec);
        r->ie.open = false;
        fprintf(r->log, "# %llu INS side reopened\n", (unsigned long long)(now / 1000u));
    }
    struct pollfd pf[2] = {
        {r->ins_fd, (short)(POLLIN | (r->to_ins.len ? POLLOUT : 0)), 0},
        {r->ec.master, (short)(POLLIN | (r->to_ec.len ? POLLOUT : 0)), 0},
    };
    int pr = poll(pf, 2, 20);
    if (pr < 0) {
        if (errno == EINTR) {
            return true;
        }
        fprintf(stderr, "insmon: poll: %s\n", strerror(errno));
        r->exit_code = 1;
        r->why = "poll failed";
        return false;
    }
    int gone = 0, k = 0;
    if (pf[0].revents & (POLLIN | POLLHUP | POLLERR)) {
        gone = from_ins(r);
    }
    if (gone >= 0 && (pf[1].revents & POLLIN)) {
        k = from_ec(r);
        gone = k != 0 ? k : gone;
    }
    if (gone < 0) {
        fprintf(stderr, "insmon: out of memory\n");
        r->exit_code = -1;      /* said already (failed()) */
        return false;
    }
    if (gone == 0 && r->to_ins.len && tl_bq_flush(&r->to_ins, r->ins_fd) != 0) {
        gone = 1;
    }
    if (r->to_ec.len) {
        tl_bq_flush(&r->to_ec, r->ec.master);
    }
    return gone == 0 || ins_closed(r);
}
/* The end: the totals (log, stderr), the capture closed. */
void insmon_wind_up(insmon_relay_t *r)
{
    FILE *log = r->log;
    fprintf(log, "# end: I>E %llu bytes %llu words %llu discarded; E>I %llu bytes %llu words "
            "%llu discarded\n", (unsigned long long)r->bytes_ie, (unsigned long long)r->ie.words,
            (unsigned long long)r->ie.bad_bytes, (unsigned long long)r->bytes_ei,
            (unsigned long long)r->ei.words, (unsigned long long)r->ei.bad_bytes);
    if (fflush(log) != 0 || (log != stdout && fclose(log) != 0)) {
        fprintf(stderr, "insmon: log write error\n");
        r->exit_code = 1;
        r->why = "log write error";
    }
    fprintf(stderr, "insmon: I>E %llu words (%llu bytes discarded), E>I %llu words (%llu "
            "discarded), INS side reopened %llu times, %llu bytes for an absent EC dropped\n",
            (unsigned long long)r->ie.words, (unsigned long long)r->ie.bad_bytes,
            (unsigned long long)r->ei.words, (unsigned long long)r->ei.bad_bytes,
            (unsigned long long)r->ins_reopens, (unsigned long long)r->ec_dropped);
    if (insmon_pcap != NULL) {
        fprintf(stderr, "insmon: pcap %s: %llu packets, %llu lost\n", insmon_pcap->path,
                (unsigned long long)insmon_pcap->w.packets, (unsigned long long)insmon_pcap->w.lost);
        if (pcap_posix_close(insmon_pcap) != 0) {
            fprintf(stderr, "insmon: pcap file incomplete\n");
            r->exit_code = 1;
            r->why = "pcap file incomplete";
        }
    }
}
