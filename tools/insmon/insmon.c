/* insmon.c - the external monitoring system of spec 2.3: a relay between the
 * INS and the EC that passes every byte both ways unchanged and writes a
 * log of every word it passes, time-tagged in microseconds of
 * CLOCK_MONOTONIC (the spec asks for 1 ms or better).
 *
 * Topology (works with `ins --link pty:PATH`):
 *
 *     ins --link pty:INS_PATH          insmon --ins INS_PATH --ec EC_PATH
 *       [pty master]==[slave INS_PATH]<->insmon<->[master]==[slave EC_PATH]
 *                                                        ecsim --link pty:EC_PATH
 *
 * insmon opens the INS's pty slave as its INS-side port, and creates a new
 * pty for the EC side, keeping its slave open itself (so the EC may close
 * and reopen it) and making EC_PATH a symbolic link to it.
 *
 * Log: one word a line,
 *     <t_us> <dir> <line> 0x<value> <decode>
 * dir I>E (INS to EC) or E>I (EC to INS); line EF or D (data); decode the EF
 * name, or the word's place in the message being transferred and the field
 * it carries (msg.h), decoded on its last word. Bytes the resynchronisation
 * discards are logged as "<t_us> <dir> BAD <n>". Lines starting '#' are
 * comments. Timestamps are taken when the read that completed the word
 * returned.
 *
 * --pcap FILE writes the same words as pcapng (pcapng.h): one packet per
 * word frame, inbound = E>I, the bytes the resynchronisation discards as
 * packets of their own; tools/wireshark/inslink.lua dissects it. */
#include <errno.h>
#include <fcntl.h>
#include <getopt.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include "ins_version.h"
#include "msg.h"
#include "pcap_posix.h"
#include "pio_frame.h"
#include "port_clock.h"
#include "pty_posix.h"
#include "toollib.h"

#define EXIT_USAGE 2
#define EC_QUEUE_CAP (1u << 20)     /* bytes waiting for an absent EC */

/* ---- one direction's decoder and message tracker ---- */

typedef struct {
    const char *name;        /* "I>E" or "E>I" */
    uint32_t pcap_dir;       /* PCAPNG_DIR_OUTBOUND (from the INS) or _INBOUND */
    pio_dec_t dec;
    uint8_t junk[8];         /* discarded bytes not yet in the capture */
    unsigned njunk;
    bool open;               /* between SOM/SOTM and EOM */
    unsigned idx;            /* words of the open transfer so far */
    uint8_t type;
    msg_buf_t m;
    uint64_t words, bad_bytes;
} dir_t;

/* The decode column of a data word: word i (1-based) of the open transfer. */
static void decode_data(dir_t *d, uint16_t w, char *out, size_t len)
{
    if (!d->open) {
        snprintf(out, len, "stray (no transfer open)");
        return;
    }
    unsigned i = ++d->idx;
    if (i <= MSG_MAX_WORDS) {
        d->m.w[i - 1] = w;
        d->m.n = (uint8_t)i;
    }
    if (i == 1) {
        d->type = (uint8_t)(w >> 8);
        unsigned n = msg_type_words(d->type);
        snprintf(out, len, "w1 header %s n=%u%s", tl_msg_tag(d->type), w & 0xFFu,
                 n != 0 && (w & 0xFFu) == n ? "" : " (bad)");
        return;
    }
    unsigned N = msg_type_words(d->type);
    if (i == 2) {
        snprintf(out, len, "w2 test%s", w == MSG_TEST_WORD_FIRST ? "" : " (bad)");
        return;
    }
    if (N != 0 && i == N) {
        snprintf(out, len, "w%u test%s", i, w == MSG_TEST_WORD_LAST ? "" : " (bad)");
        return;
    }
    if (N == 0 || i > N) {
        snprintf(out, len, "w%u (beyond the message)", i);
        return;
    }
    if (d->type == MSG_TYPE_TEST) {
        snprintf(out, len, "w%u pattern%s", i, w == msg_test_word(i - 1) ? "" : " (bad)");
        return;
    }
    if (d->type == MSG_TYPE_SELECT) {
        snprintf(out, len, "w%u DATA_ID=0x%04X", i, w);
        return;
    }
    for (int f = 0; f < MSG_F_COUNT; f++) {
        const msg_field_t *fd = msg_field((msg_field_id_t)f);
        if (fd->type != d->type) {
            continue;
        }
        unsigned nw = msg_enc_words(fd->enc);
        if (i == fd->word && nw == 2) {
            snprintf(out, len, "w%u %s (msw)", i, fd->name);
            return;
        }
        if (i == fd->word + nw - 1) {
            /* the field is complete: decode it from the words so far */
            msg_buf_t full = d->m;
            full.n = (uint8_t)N;
            double v;
            char vb[40] = "?";
            if (msg_get_field(&full, (msg_field_id_t)f, &v) == 0) {
                tl_fmt_field(vb, sizeof vb, fd->enc, v);
            }
            snprintf(out, len, "w%u %s=%s", i, fd->name, vb);
            return;
        }
    }
    snprintf(out, len, "w%u", i);
}

static void decode_ef(dir_t *d, uint16_t w, char *out, size_t len)
{
    const char *name = pio_ef_name(w);
    if (w == PIO_EF_SOM || w == PIO_EF_SOTM) {
        d->open = true;
        d->idx = 0;
        d->type = 0;
        memset(&d->m, 0, sizeof d->m);
        snprintf(out, len, "%s", name);
    } else if (w == PIO_EF_EOM) {
        if (d->open) {
            snprintf(out, len, "EOM (%s, %u words)", tl_msg_tag(d->type), d->idx);
        } else {
            snprintf(out, len, "EOM (no transfer open)");
        }
        d->open = false;
    } else if (w == PIO_EF_ATTN1 || w == PIO_EF_ATTN2 || w == PIO_EF_ATTN4) {
        d->open = false;
        snprintf(out, len, "%s", name);
    } else if (name != NULL) {
        snprintf(out, len, "%s", name);
    } else {
        snprintf(out, len, "unknown EF");
    }
}

/* the capture (NULL: none) and its first write error, reported once */
static pcap_posix_t *s_pcap;
static int s_pcap_err;

static void cap(const dir_t *d, uint64_t t_ns, const uint8_t *b, unsigned n)
{
    if (s_pcap != NULL) {
        int rc = pcap_posix_packet(s_pcap, t_ns, d->pcap_dir, b, n);
        if (rc != 0 && s_pcap_err == 0) {
            s_pcap_err = rc;
            fprintf(stderr, "insmon: --pcap %s: %s (the capture stops, the relay goes on)\n",
                    s_pcap->path, strerror(-rc));
        }
    }
}

static void cap_junk_flush(dir_t *d, uint64_t t_ns)
{
    if (d->njunk > 0) {
        cap(d, t_ns, d->junk, d->njunk);
        d->njunk = 0;
    }
}

/* The decoder discards from the front of what it holds: the k bytes it
 * dropped on one push are the first k of its buffer before the push and
 * the byte pushed. */
static void cap_discarded(dir_t *d, const uint8_t *held, unsigned nheld, uint8_t byte,
                          unsigned k, uint64_t t_ns)
{
    for (unsigned i = 0; i < k; i++) {
        d->junk[d->njunk++] = i < nheld ? held[i] : byte;
        if (d->njunk == sizeof d->junk) {
            cap_junk_flush(d, t_ns);
        }
    }
}

/* Bytes passed in one direction at time t: log every completed word. */
static void log_bytes(FILE *log, dir_t *d, const uint8_t *b, size_t n, uint64_t t_ns)
{
    uint64_t us = t_ns / 1000u;
    uint32_t before = d->dec.discarded;
    for (size_t i = 0; i < n; i++) {
        pio_kind_t kind;
        uint16_t w;
        uint32_t disc = d->dec.discarded;
        uint8_t held[PIO_FRAME_BYTES];
        unsigned nheld = d->dec.n;
        memcpy(held, d->dec.buf, nheld);
        bool done = pio_dec_push(&d->dec, b[i], &kind, &w);
        cap_discarded(d, held, nheld, b[i], d->dec.discarded - disc, t_ns);
        if (!done) {
            continue;
        }
        cap_junk_flush(d, t_ns);
        uint8_t fr[PIO_FRAME_BYTES];
        pio_frame_encode(fr, kind, w);
        cap(d, t_ns, fr, PIO_FRAME_BYTES);
        if (d->dec.discarded != disc && log != NULL) {
            /* garbage right before this word: keep the order in the log */
            fprintf(log, "%llu %s BAD %u\n", (unsigned long long)us, d->name,
                    d->dec.discarded - before);
            before = d->dec.discarded;
        }
        d->words++;
        char dec[160];
        if (kind == PIO_EF) {
            decode_ef(d, w, dec, sizeof dec);
        } else {
            decode_data(d, w, dec, sizeof dec);
        }
        if (log != NULL) {
            fprintf(log, "%llu %s %s 0x%04X %s\n", (unsigned long long)us, d->name,
                    kind == PIO_EF ? "EF" : "D", w, dec);
        }
    }
    if (d->dec.discarded != before && log != NULL) {
        fprintf(log, "%llu %s BAD %u\n", (unsigned long long)us, d->name,
                d->dec.discarded - before);
    }
    cap_junk_flush(d, t_ns);
    d->bad_bytes = d->dec.discarded;
}

/* ---- ports ---- */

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
static int failed(const char *why)
{
    fprintf(stderr, "insmon: FAILED: %s\n", why);
    return 1;
}

static void usage(FILE *f)
{
    fprintf(f,
        "usage: insmon --ins PATH --ec PATH [options]   (insmon %s)\n"
        "  --ins PATH              the INS's pty (the symlink of ins --link pty:PATH)\n"
        "  --ec PATH               create a pty for the EC; PATH becomes a symlink to it\n"
        "  --log FILE              the word log (default: standard output)\n"
        "  --pcap FILE             also a pcapng capture of every word (Wireshark:\n"
        "                          tools/wireshark/inslink.lua)\n"
        "  --duration SECONDS      stop after this long (default: when the INS goes\n"
        "                          away, or at SIGINT)\n"
        "  --stay                  when the INS goes away, wait for it on the same path\n"
        "  --connect-timeout SECONDS  wait this long for the INS's pty (default 10)\n"
        "  -h, --help              this text\n"
        "  --version               the version (git describe of the build)\n"
        "log: <t_us CLOCK_MONOTONIC> <I>E|E>I> <EF|D> 0x<word> <decode>;\n"
        "     <t_us> <dir> BAD <n> for bytes the resynchronisation discarded\n"
        "exit status: 0 ok, 1 an error, 2 usage; the last line on stderr says it:\n"
        "'insmon: ok' or 'insmon: FAILED: <why>'\n", INS_VERSION);
}

/* the options */
typedef struct {
    bool stay;
    const char *ins_path, *ec_path, *log_path, *pcap_path;
    double duration_s, connect_s;
} opts_t;

/* the relay's state */
typedef struct {
    const opts_t *o;
    FILE *log;
    int ins_fd;             /* -1: the INS side is closed */
    pty_posix_t ec;
    dir_t ie, ei;
    tl_bq_t to_ec, to_ins;
    uint64_t bytes_ie, bytes_ei, ins_reopens, ec_dropped;
    int exit_code;
    const char *why;        /* why exit_code is 1 */
} relay_t;

/* getopt's loop and the checks: -1 to go on, else the exit status */
static int parse_opts(int argc, char **argv, opts_t *o)
{
    static const struct option lo[] = {
        {"ins", required_argument, NULL, 'i'},
        {"ec", required_argument, NULL, 'e'},
        {"log", required_argument, NULL, 'l'},
        {"pcap", required_argument, NULL, 'p'},
        {"duration", required_argument, NULL, 'd'},
        {"connect-timeout", required_argument, NULL, 'c'},
        {"help", no_argument, NULL, 'h'},
        {"version", no_argument, NULL, 'V'},
        {"stay", no_argument, NULL, 'y'},
        {NULL, 0, NULL, 0},
    };
    int c;
    char *end;
    opterr = 0;         /* one line of our own, not getopt's and the usage */
    while ((c = getopt_long(argc, argv, ":h", lo, NULL)) != -1) {
        switch (c) {
        case 'i': o->ins_path = optarg; break;
        case 'e': o->ec_path = optarg; break;
        case 'l': o->log_path = optarg; break;
        case 'p': o->pcap_path = optarg; break;
        case 'd':
            o->duration_s = strtod(optarg, &end);
            if (*end != '\0' || !(o->duration_s > 0)) {
                fprintf(stderr, "insmon: --duration wants a positive number of seconds\n");
                return EXIT_USAGE;
            }
            break;
        case 'c':
            o->connect_s = strtod(optarg, &end);
            if (*end != '\0' || !(o->connect_s >= 0)) {
                fprintf(stderr, "insmon: --connect-timeout wants a number of seconds\n");
                return EXIT_USAGE;
            }
            break;
        case 'h': usage(stdout); return 0;
        case 'V': printf("insmon %s\n", INS_VERSION); return 0;
        case 'y': o->stay = true; break;
        default:
            fprintf(stderr, "insmon: %s '%s'; try --help\n",
                    c == ':' ? "a value is missing after" : "unknown option", argv[optind - 1]);
            return EXIT_USAGE;
        }
    }
    if (o->ins_path == NULL || o->ec_path == NULL || optind != argc) {
        fprintf(stderr, "insmon: %s; try --help\n", optind != argc ? "unexpected argument"
                                                     : "--ins PATH and --ec PATH are required");
        return EXIT_USAGE;
    }
    return -1;
}

/* The log (stdout by default) and the capture: -1 to go on, else the
 * exit status. */
static int open_outputs(const opts_t *o, FILE **log)
{
    *log = stdout;
    if (o->log_path != NULL) {
        *log = fopen(o->log_path, "w");
        if (*log == NULL) {
            fprintf(stderr, "insmon: %s: %s\n", o->log_path, strerror(errno));
            return failed("the log could not be opened");
        }
    }
    static char logbuf[1 << 16];
    setvbuf(*log, logbuf, _IOFBF, sizeof logbuf);
    static pcap_posix_t pcap;
    if (o->pcap_path != NULL) {
        int prc = pcap_posix_open(&pcap, o->pcap_path, "insmon (INS simulator's monitor)");
        if (prc != 0 && pcap.fd < 0) {
            fprintf(stderr, "insmon: --pcap %s: %s\n", o->pcap_path, strerror(-prc));
            return failed("the capture could not be opened");
        }
        s_pcap = &pcap;
        if (prc != 0) {
            s_pcap_err = prc;
            fprintf(stderr, "insmon: --pcap %s: %s (no capture, the relay goes on)\n",
                    o->pcap_path, strerror(-prc));
        }
    }
    return -1;
}

/* The INS's pty, waited for up to --connect-timeout from t0: the fd, or a
 * negative errno (-EAGAIN: it did not appear). */
static int connect_ins(const opts_t *o, uint64_t t0)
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
static int from_ins(relay_t *r)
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
                log_bytes(r->log, &r->ie, buf, (size_t)n, t);
                continue;
            }
            if (tl_bq_put(&r->to_ec, buf, (size_t)n) != 0) {
                return -1;
            }
            /* relay first, log after: the log never delays a word */
            tl_bq_flush(&r->to_ec, r->ec.master);
            log_bytes(r->log, &r->ie, buf, (size_t)n, t);
            continue;
        }
        if (n < 0 && (errno == EAGAIN || errno == EINTR)) {
            return 0;
        }
        return 1;
    }
}

/* What the EC sent, relayed to the INS and logged: as from_ins. */
static int from_ec(relay_t *r)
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
        log_bytes(r->log, &r->ei, buf, (size_t)n, t);
    }
}

/* The INS side closed: the session ends (false), or with --stay the relay
 * waits for it to come back (true). */
static bool ins_closed(relay_t *r)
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
static bool relay_step(relay_t *r, uint64_t now)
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
static void wind_up(relay_t *r)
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
    if (s_pcap != NULL) {
        fprintf(stderr, "insmon: pcap %s: %llu packets, %llu lost\n", s_pcap->path,
                (unsigned long long)s_pcap->w.packets, (unsigned long long)s_pcap->w.lost);
        if (pcap_posix_close(s_pcap) != 0) {
            fprintf(stderr, "insmon: pcap file incomplete\n");
            r->exit_code = 1;
            r->why = "pcap file incomplete";
        }
    }
}

int main(int argc, char **argv)
{
    static opts_t o = {.connect_s = 10};
    static relay_t r;
    int rc = parse_opts(argc, argv, &o);
    if (rc >= 0) {
        return rc;
    }
    tl_catch_stop_signals();
    r.o = &o;
    r.why = "";
    rc = open_outputs(&o, &r.log);
    if (rc >= 0) {
        return rc;
    }
    uint64_t t0 = port_clock_ns();
    r.ins_fd = connect_ins(&o, t0);
    if (r.ins_fd < 0) {
        fprintf(stderr, "insmon: %s: %s\n", o.ins_path,
                r.ins_fd == -EAGAIN ? "did not appear" : strerror(-r.ins_fd));
        return failed("the INS's pty could not be opened");
    }
    /* "" would mean no link at all: there is no such path */
    rc = o.ec_path[0] != '\0' ? pty_posix_open(&r.ec, o.ec_path) : -ENOENT;
    if (rc != 0) {
        fprintf(stderr, "insmon: --ec %s: %s\n", o.ec_path, strerror(-rc));
        close(r.ins_fd);
        return failed("the EC's pty could not be made");
    }
    fprintf(stderr, "insmon: INS side %s, EC side pty %s <- %s\n", o.ins_path, r.ec.slave_name,
            o.ec_path);
    fprintf(r.log, "# insmon: INS side %s, EC side %s <- %s\n", o.ins_path, r.ec.slave_name,
            o.ec_path);
    fprintf(r.log, "# t_us(CLOCK_MONOTONIC) dir(I>E: INS to EC, E>I: EC to INS) line value decode\n");
    fflush(r.log);

    r.ie = (dir_t){.name = "I>E", .pcap_dir = PCAPNG_DIR_OUTBOUND};
    r.ei = (dir_t){.name = "E>I", .pcap_dir = PCAPNG_DIR_INBOUND};
    pio_dec_init(&r.ie.dec);
    pio_dec_init(&r.ei.dec);
    uint64_t end_ns = o.duration_s > 0 ? t0 + (uint64_t)(o.duration_s * 1e9) : 0;
    uint64_t last_flush = port_clock_ns();
    while (!tl_stopped()) {
        uint64_t now = port_clock_ns();
        if (end_ns != 0 && now >= end_ns) {
            break;
        }
        if (!relay_step(&r, now)) {
            break;
        }
        if (port_clock_ns() - last_flush > 100000000u) {
            fflush(r.log);
            last_flush = port_clock_ns();
        }
    }
    if (r.exit_code < 0) {
        return failed("out of memory");
    }
    wind_up(&r);
    if (r.ins_fd >= 0) {
        close(r.ins_fd);
    }
    unlink(o.ec_path);
    close(r.ec.slave);
    close(r.ec.master);
    tl_bq_free(&r.to_ec);
    tl_bq_free(&r.to_ins);
    /* the last line: the verdict scripts read */
    if (r.exit_code == 0) {
        fprintf(stderr, "insmon: ok\n");
    } else {
        fprintf(stderr, "insmon: FAILED: %s\n", r.why);
    }
    return r.exit_code;
}
