/* opts_posix.c - the host's options (see opts_posix.h). */
#include "opts_posix.h"

#include <errno.h>
#include <getopt.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cmd.h"
#include "ctl_posix.h"
#include "ectest_posix.h"
#include "ins_version.h"
#include "out_posix.h"
#include "param.h"
#include "run.h"
#include "simtime.h"


void opts_posix_usage(FILE *f)
{
    fprintf(f,
        "usage: ins [options]   (ins %s)\n"
        "  --sea-state N         sea state 1-7 of the defaults (default 3)\n"
        "  --params FILE         parameter file (operator.md 4)\n"
        "  --gmt [YYYY-MM-DDT]HH:MM:SS  GMT (and date) of frame 0 (default: the host clock)\n"
        "  --virtual-time        release frames back to back, as fast as possible\n"
        "  --duration SECONDS    stop after this much simulation time\n"
        "  --trace FILE          CSV trace of the motion (see --trace-every)\n"
        "  --trace-every FRAMES  frames between trace rows (default 384)\n"
        "  --trace-exact         trace values as IEEE-754 bits, 16 hex digits\n"
        "  --link SPEC           pty:PATH | fifo:DIR | none (default none)\n"
        "  --nmea SPEC           NMEA 0183 out: pty:PATH | udp:HOST:PORT (up to 4)\n"
        "  --pcap FILE           pcapng capture of every link word (Wireshark)\n"
        "  --rt-priority N       run the frame thread SCHED_FIFO at priority N\n"
        "  --ignore-bit          start even if initial BIT failed\n"
        "  --quiet               no status line\n"
        "  --headless            no curses screen: commands from stdin, alerts and\n"
        "                        status as lines on stdout (the default when stdin\n"
        "                        or stdout is not a terminal)\n"
        "  --script FILE         timed commands, one '@<sim seconds> <command>' a line,\n"
        "                        each checked at start (a bad line: exit status 2)\n"
        "  --script-lenient      a script line the INS refuses as it runs is only an\n"
        "                        alert (default: exit status 6 at the end)\n"
        "  --dx-dir DIR          directory of DX files (default: the working directory)\n"
        "  --control SPEC        control port for test harnesses (docs/control.md):\n"
        "                        unix:PATH (mode 0600) | tcp:ADDR:PORT | tcp:[ADDR6]:PORT\n"
        "                        (TCP: loopback only)\n"
        "  --control-any-address let --control tcp: bind a non-loopback address\n"
        "  --lockstep            with --virtual-time --control: start paused at frame 0,\n"
        "                        frames run only on STEP / RUN from the control port\n"
        "  --ec-test list|all|NAME,NAME  acceptance run of the EC (docs/ec-acceptance.md)\n"
        "  --junit FILE          its JUnit XML report\n"
        "  --ec-wait S           wait this long for the EC to enable the link (default 30)\n"
        "  --ec-period S         length of the periods case (default 60)\n"
        "  --ec-repeat K         each probe of the validation cases K times (default 10)\n"
        "  --ec-repeat-nav K     each probe of nak_nav K times (default 3, a second each)\n"
        "  -h, --help            this text\n"
        "  --version             the version (git describe of the build)\n"
        "exit status: 0 ok, 2 usage or bad script, 3 bad parameter file, 4 initial\n"
        "BIT failed, 6 a script line refused, 1 other errors (with --ec-test: 1 a\n"
        "case failed, 7 inconclusive: none failed but one could not judge)\n", INS_VERSION);
}

/* "N" in [lo, hi] for option name. Returns 0 or -1 (said on stderr). */
static int int_opt(const char *name, const char *arg, long lo, long hi, long *out)
{
    char *end;
    long v = strtol(arg, &end, 10);
    if (*end != '\0' || arg[0] == '\0' || v < lo || v > hi) {
        fprintf(stderr, "ins: --%s must be %ld to %ld\n", name, lo, hi);
        return -1;
    }
    *out = v;
    return 0;
}

/* One option (getopt's code c and its argument). Returns 0 or -1. */
static int apply_opt(opts_t *o, int c, const char *arg)
{
    long v = 0;
    char *end;
    switch (c) {
    case 's':
        if (int_opt("sea-state", arg, 1, 7, &v) != 0) {
            return -1;
        }
        o->sea_state = (int)v;
        return 0;
    case 'p': o->params = arg; return 0;
    case 'g': o->gmt = arg; return 0;
    case 'v': o->virtual_time = 1; return 0;
    case 'd':
        o->duration_s = strtod(arg, &end);
        if (*end != '\0' || !(o->duration_s > 0.0) || o->duration_s > 1e9) {
            fprintf(stderr, "ins: --duration must be a positive number of seconds\n");
            return -1;
        }
        return 0;
    case 't': o->trace = arg; return 0;
    case 'e': return int_opt("trace-every", arg, 1, 100000000, &o->trace_every);
    case 'x': o->trace_exact = 1; return 0;
    case 'l':
        if (!((strncmp(arg, "pty:", 4) == 0 && arg[4] != '\0') ||
              (strncmp(arg, "fifo:", 5) == 0 && arg[5] != '\0') || strcmp(arg, "none") == 0)) {
            fprintf(stderr, "ins: --link %s: wants pty:PATH, fifo:DIR or none\n", arg);
            return -1;
        }
        o->link = arg;
        return 0;
    case 'N':
        if (out_posix_add_nmea(arg) != 0) {
            fprintf(stderr, "ins: --nmea wants pty:PATH or udp:HOST:PORT, at most %d\n",
                    OUT_POSIX_MAX_NMEA);
            return -1;
        }
        return 0;
    case 'P': out_posix_set_pcap(arg); return 0;
    case 'r':
        if (int_opt("rt-priority", arg, 1, 99, &v) != 0) {
            return -1;
        }
        o->rt_priority = (int)v;
        return 0;
    case 'i': o->ignore_bit = 1; return 0;
    case 'q': o->quiet = 1; return 0;
    case 'H': o->headless = 1; return 0;
    case 'S': o->script = arg; return 0;
    case 'L': o->script_lenient = 1; return 0;
    case 'D': o->dx_dir = arg; return 0;
    case 'C': o->control = arg; return 0;
    case 'A': o->control_any = 1; return 0;
    case 'K': o->lockstep = 1; return 0;
    case 'h': opts_posix_usage(stdout); exit(0);
    case 'V': printf("ins %s\n", INS_VERSION); exit(0);
    default: return -1;
    }
}

int opts_posix_parse(int argc, char **argv, opts_t *o)
{
    static const struct option lo[] = {
        {"sea-state", required_argument, NULL, 's'},
        {"params", required_argument, NULL, 'p'},
        {"gmt", required_argument, NULL, 'g'},
        {"virtual-time", no_argument, NULL, 'v'},
        {"duration", required_argument, NULL, 'd'},
        {"trace", required_argument, NULL, 't'},
        {"trace-every", required_argument, NULL, 'e'},
        {"trace-exact", no_argument, NULL, 'x'},
        {"link", required_argument, NULL, 'l'},
        {"nmea", required_argument, NULL, 'N'},
        {"pcap", required_argument, NULL, 'P'},
        {"rt-priority", required_argument, NULL, 'r'},
        {"ignore-bit", no_argument, NULL, 'i'},
        {"quiet", no_argument, NULL, 'q'},
        {"headless", no_argument, NULL, 'H'},
        {"script", required_argument, NULL, 'S'},
        {"script-lenient", no_argument, NULL, 'L'},
        {"dx-dir", required_argument, NULL, 'D'},
        {"control", required_argument, NULL, 'C'},
        {"control-any-address", no_argument, NULL, 'A'},
        {"lockstep", no_argument, NULL, 'K'},
        {"ec-test", required_argument, NULL, 'E'},
        {"junit", required_argument, NULL, 'E'},
        {"ec-wait", required_argument, NULL, 'E'},
        {"ec-period", required_argument, NULL, 'E'},
        {"ec-repeat", required_argument, NULL, 'E'},
        {"ec-repeat-nav", required_argument, NULL, 'E'},
        {"help", no_argument, NULL, 'h'},
        {"version", no_argument, NULL, 'V'},
        {NULL, 0, NULL, 0},
    };
    memset(o, 0, sizeof *o);
    o->sea_state = PARAM_SEA_STATE_DEFAULT;
    o->trace_every = 384;
    o->link = "none";
    o->dx_dir = ".";
    int c, li = 0;
    opterr = 0;         /* one line of our own, not getopt's and the usage */
    while ((c = getopt_long(argc, argv, ":h", lo, &li)) != -1) {
        if (c == '?' || c == ':') {
            fprintf(stderr, "ins: %s '%s'; try --help\n",
                    c == ':' ? "a value is missing after" : "unknown option", argv[optind - 1]);
            return -1;
        }
        int rc = c == 'E' ? ectest_posix_option(lo[li].name, optarg) : apply_opt(o, c, optarg);
        if (rc != 0) {
            return -1;
        }
    }
    if (optind != argc) {
        fprintf(stderr, "ins: unexpected argument '%s'\n", argv[optind]);
        return -1;
    }
    if (o->virtual_time && o->duration_s == 0.0 && !o->lockstep) {
        fprintf(stderr, "ins: --virtual-time needs --duration (or --lockstep)\n");
        return -1;
    }
    if (o->lockstep && (!o->virtual_time || o->control == NULL || strcmp(o->link, "none") != 0)) {
        fprintf(stderr, "ins: --lockstep needs --virtual-time and --control, and no --link "
                "(an EC attached keeps real time)\n");
        return -1;
    }
    if (ctl_posix_option(o->control, o->control_any != 0) != 0) {
        return -1;
    }
    if (ectest_posix_listing()) {
        ectest_posix_list(stdout);      /* like --help: the list, and done */
        exit(0);
    }
    return ectest_posix_check(o->link, o->virtual_time != 0);
}

char *opts_posix_read_file(const char *path, size_t *len, size_t max)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        fprintf(stderr, "ins: %s: %s\n", path, strerror(errno));
        return NULL;
    }
    char *buf = malloc(max + 1);
    size_t n = buf != NULL ? fread(buf, 1, max + 1, f) : 0;
    int err = ferror(f);
    fclose(f);
    if (buf == NULL || err) {
        fprintf(stderr, "ins: %s: read error\n", path);
        free(buf);
        return NULL;
    }
    if (n > max) {
        fprintf(stderr, "ins: %s: larger than %zu bytes\n", path, max);
        free(buf);
        return NULL;
    }
    buf[n] = '\0';
    *len = n;
    return buf;
}

/* ---- --gmt ---- */

/* n decimal digits at s into *v. Returns 0 or -1. */
static int gmt_digits(const char *s, int n, unsigned *v)
{
    unsigned x = 0;
    for (int i = 0; i < n; i++) {
        if (s[i] < '0' || s[i] > '9') {
            return -1;
        }
        x = x * 10u + (unsigned)(s[i] - '0');
    }
    *v = x;
    return 0;
}

/* days since 1970-01-01 of a civil date (H. Hinnant's algorithm) */
static int32_t gmt_days(int y, unsigned m, unsigned d)
{
    y -= m <= 2u ? 1 : 0;
    const int era = (y >= 0 ? y : y - 399) / 400;
    const unsigned yoe = (unsigned)(y - era * 400);
    const unsigned doy = (153u * (m > 2u ? m - 3u : m + 9u) + 2u) / 5u + d - 1u;
    const unsigned doe = yoe * 365u + yoe / 4u - yoe / 100u + doy;
    return (int32_t)(era * 146097 + (int)doe - 719468);
}

static unsigned gmt_month_days(unsigned y, unsigned m)
{
    static const unsigned k_days[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
    bool leap = (y % 4u == 0u && y % 100u != 0u) || y % 400u == 0u;
    return m == 2u && leap ? 29u : k_days[m - 1u];
}

/* "YYYY-MM-DDT" at s: the date into *day. Returns 0 or -1 with why set. */
static int gmt_date(const char *s, int32_t *day, const char **why)
{
    unsigned y, m, d;
    if (gmt_digits(s, 4, &y) != 0 || s[4] != '-' || gmt_digits(s + 5, 2, &m) != 0 ||
        s[7] != '-' || gmt_digits(s + 8, 2, &d) != 0 || s[10] != 'T') {
        *why = "not a date";
        return -1;
    }
    if (y < 1970u) {
        *why = "year 1970-9999";
        return -1;
    }
    if (m < 1u || m > 12u) {
        *why = "month 01-12";
        return -1;
    }
    if (d < 1u || d > gmt_month_days(y, m)) {
        *why = "no such day in that month";
        return -1;
    }
    *day = gmt_days((int)y, m, d);
    return 0;
}

/* --gmt HH:MM:SS[.mmm] or YYYY-MM-DDTHH:MM:SS[.mmm]: GMT (and, with a
 * date, the date) of frame 0. Returns 0 or -1 with the reason printed. */
static int gmt_arg(const char *arg, uint32_t *ms, int32_t *day)
{
    const char *why = NULL;
    const char *t = arg;
    const bool dated = strlen(arg) > 10u && arg[10] == 'T';
    if (dated && gmt_date(arg, day, &why) == 0) {
        t = arg + 11;
    }
    unsigned h, m, sec;
    if (why == NULL && (gmt_digits(t, 2, &h) != 0 || t[2] != ':' ||
                        gmt_digits(t + 3, 2, &m) != 0 || t[5] != ':' ||
                        gmt_digits(t + 6, 2, &sec) != 0)) {
        why = "not a time";
    } else if (why == NULL && h > 23u) {
        why = "hours 0-23";
    } else if (why == NULL && m > 59u) {
        why = "minutes 0-59";
    } else if (why == NULL && sec > 59u) {
        why = "seconds 0-59";
    } else if (why == NULL && simtime_parse_gmt(t, ms) != 0) {
        why = "after the seconds only .mmm (milliseconds)";
    } else { /* good */ }
    if (why != NULL) {
        fprintf(stderr, "ins: --gmt %s: %s; want HH:MM:SS or YYYY-MM-DDTHH:MM:SS\n", arg, why);
        return -1;
    }
    return 0;
}

/* GMT and date of frame 0: --gmt, else one reading of the host clock (so
 * that a start at midnight cannot take the time of one day and the date
 * of the next). Returns 0 or an exit status. */
static int start_time(const opts_t *o, uint32_t *ms, int32_t *day)
{
    struct timespec now;
    if (clock_gettime(CLOCK_REALTIME, &now) != 0) {
        now.tv_sec = 0;
        now.tv_nsec = 0;
    }
    const uint64_t now_ms = (uint64_t)now.tv_sec * 1000u + (uint64_t)now.tv_nsec / 1000000u;
    *ms = (uint32_t)(now_ms % SIMTIME_DAY_MS);
    *day = (int32_t)(now_ms / SIMTIME_DAY_MS);
    if (o->gmt != NULL && gmt_arg(o->gmt, ms, day) != 0) {
        return RUN_EXIT_USAGE;
    }
    return 0;
}

bool opts_posix_screen_ok(const opts_t *o)
{
    if (o->headless || isatty(STDIN_FILENO) == 0 || isatty(STDOUT_FILENO) == 0) {
        return false;
    }
    /* -1 (ENOTTY): stdin is not our controlling terminal, or there is none */
    pid_t fg = tcgetpgrp(STDIN_FILENO);
    if (fg == getpgrp()) {
        return true;
    }
    fprintf(stderr, "ins: %s: the line console (as --headless)\n",
            fg < 0 ? "no controlling terminal" : "not the terminal's foreground job");
    return false;
}

int opts_posix_load_script(const opts_t *o)
{
    if (o->script == NULL) {
        return 0;
    }
    size_t slen = 0;
    char *stext = opts_posix_read_file(o->script, &slen, MAX_SCRIPT_FILE);
    if (stext == NULL) {
        return RUN_EXIT_USAGE;
    }
    cmd_script_error_t serr;
    char why[160];
    int rc = cmd_script_check(stext, slen, &serr, why, sizeof why);
    if (rc == 0) {
        rc = cmd_script_load(stext, slen, &serr);
        (void)snprintf(why, sizeof why, "%s", cmd_script_strerror(rc));
    }
    free(stext);
    if (rc != 0) {
        fprintf(stderr, "ins: %s:%d: %s\n", o->script, serr.line, why);
        return RUN_EXIT_USAGE;
    }
    return 0;
}

int opts_posix_script_status(const opts_t *o)
{
    uint32_t n = cmd_script_refused();
    if (o->script == NULL || n == 0u) {
        return 0;
    }
    fprintf(stderr, "ins: %s: the INS refused %lu line%s as %s ran (the first: %s)%s\n",
            o->script, (unsigned long)n, n == 1u ? "" : "s", n == 1u ? "it" : "they",
            cmd_script_first_refused(),
            o->script_lenient ? "" : "; exit status 6 (--script-lenient: 0)");
    return o->script_lenient ? 0 : RUN_EXIT_SCRIPT;
}

/* The options into the run's configuration. Returns 0 or an exit status;
 * *ptext is the parameter file's text (the caller frees it). */
int opts_posix_configure(const opts_t *o, run_opts_t *r, char **ptext)
{
    memset(r, 0, sizeof *r);
    ins_config_t *cfg = &r->cfg;
    cfg->sea_state = o->sea_state;
    cfg->ignore_bit = o->ignore_bit != 0;
    cfg->block_when_full = o->virtual_time != 0;
    cfg->real_time = o->virtual_time == 0;
    cfg->trace_every = o->trace != NULL ? (uint32_t)o->trace_every : 0;
    if (o->params != NULL) {
        *ptext = opts_posix_read_file(o->params, &cfg->params_len, MAX_PARAM_FILE);
        if (*ptext == NULL) {
            return RUN_EXIT_PARAMS;
        }
        cfg->params_text = *ptext;
        cfg->params_name = o->params;
    }
    int32_t day0 = 0;
    int st = start_time(o, &cfg->gmt0_ms, &day0);
    if (st != 0) {
        return st;
    }
    out_posix_set_day0(day0);   /* the NMEA output's date (the INS keeps GMT only) */
    r->mode = o->virtual_time ? PORT_TIMER_VIRTUAL : PORT_TIMER_REAL;
    r->duration_s = o->duration_s;
    r->max_catchup = 8;
    r->rt_priority = o->rt_priority;
    r->quiet = o->quiet != 0;
    r->trace_exact = o->trace_exact != 0;
    return 0;
}
