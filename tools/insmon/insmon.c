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
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ins_version.h"
#include "msg.h"
#include "pcap_posix.h"
#include "pio_frame.h"
#include "port_clock.h"
#include "pty_posix.h"
#include "insmon.h"
#include "toollib.h"

#define EXIT_USAGE 2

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

/* getopt's loop and the checks: -1 to go on, else the exit status */
static int parse_opts(int argc, char **argv, insmon_opts_t *o)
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
static int open_outputs(const insmon_opts_t *o, FILE **log)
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
        insmon_pcap = &pcap;
        if (prc != 0) {
            insmon_pcap_err = prc;
            fprintf(stderr, "insmon: --pcap %s: %s (no capture, the relay goes on)\n",
                    o->pcap_path, strerror(-prc));
        }
    }
    return -1;
}

int main(int argc, char **argv)
{
    static insmon_opts_t o = {.connect_s = 10};
    static insmon_relay_t r;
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
    r.ins_fd = insmon_connect_ins(&o, t0);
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

    r.ie = (insmon_dir_t){.name = "I>E", .pcap_dir = PCAPNG_DIR_OUTBOUND};
    r.ei = (insmon_dir_t){.name = "E>I", .pcap_dir = PCAPNG_DIR_INBOUND};
    pio_dec_init(&r.ie.dec);
    pio_dec_init(&r.ei.dec);
    uint64_t end_ns = o.duration_s > 0 ? t0 + (uint64_t)(o.duration_s * 1e9) : 0;
    uint64_t last_flush = port_clock_ns();
    while (!tl_stopped()) {
        uint64_t now = port_clock_ns();
        if (end_ns != 0 && now >= end_ns) {
            break;
        }
        if (!insmon_relay_step(&r, now)) {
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
    insmon_wind_up(&r);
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
