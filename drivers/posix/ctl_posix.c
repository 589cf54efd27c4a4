/* ctl_posix.c - the control port's sockets and clients (see ctl_posix.h;
 * the protocol is docs/control.md, the parser and the JSON src/control/ctl.c).
 *
 * Background context only: the listening socket and every client socket
 * are non-blocking and served once per background pass. A client's lines
 * are taken one at a time: a line that waits (a command until the frame
 * executed it, STEP until its frames ran, a query until a snapshot came)
 * holds that client's next lines back, never another client or the frame.
 * Commands go to the console's command queue (ins_submit_line_seq), so a
 * line from here is the same event as one typed; one command of the
 * control port is in flight at a time outside lockstep, so that the
 * answers the frame posts while it runs (SHOW) belong to it. */
#include "ctl_posix.h"

#include <arpa/inet.h>
#include <errno.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include "alert.h"
#include "cmd.h"
#include "ctl.h"
#include "ectest.h"
#include "ectest_posix.h"
#include "run.h"
#include "ins.h"
#include "ins_version.h"
#include "lockstep_posix.h"
#include "port_clock.h"
#include "port_timer.h"
#include "simtime.h"

#define INBUF 4096u                 /* bytes read from a client, not yet taken as lines */
#define RESULTS_MAX 16u             /* lockstep: queued commands whose RESULT is owed */

typedef enum {
    W_NONE = 0,
    W_SUBMIT,      /* a command not yet queued (queue full, or another in flight) */
    W_CMD,         /* a command queued: its result */
    W_STEP,        /* STEP / RUN: until the frames ran */
    W_SNAP,        /* ?STATUS ?PARAMS ?LINK: until a snapshot came */
    W_ECTEST,      /* EC TEST: until the frame started the run */
    W_ECSTOP,      /* EC TEST STOP: until the frame stopped it */
} wait_t;

typedef struct {
    int fd;                          /* -1: a free slot */
    char in[INBUF];
    size_t in_n;
    bool discarding;                 /* a line too long: the rest up to its newline */
    char out[CTL_POSIX_OUTQ];
    size_t out_off, out_n;
    uint32_t watch;                  /* CTL_W_* streamed to it */
    wait_t wait;
    ctl_line_t what;
    char line[CTL_LINE_MAX + 1u];    /* the line waiting */
    uint32_t seq;                    /* W_CMD: its queue number */
    uint64_t target;                 /* W_STEP: frames to have run */
    uint32_t ec_id;                  /* W_ECTEST, W_ECSTOP: the acceptance run */
    bool snap_had;                   /* W_SNAP: the console had a snapshot at the request, */
    uint64_t snap_frame;             /* of this frame */
    uint32_t results[RESULTS_MAX];   /* lockstep: queued commands, RESULT owed */
    char result_line[RESULTS_MAX][CMD_LINE_MAX + 1u];
    uint32_t nresults;
} client_t;

/* ---- the typed lines' results (ins_set_line_hook) ----
 * The frame tells every line it executed, in the order they were queued
 * (a line's number is ins_submit_line_seq's; ins_observer_t); the background reads a slot
 * only after s_done passed it (release / acquire), and only while the
 * frame is at least two frames' lines away from writing it again. */
#define RESULTS 64u
#define RESULTS_MARGIN (2u * CMD_TYPED_PER_FRAME)

typedef struct {
    uint32_t seq;
    int rc;                          /* 0 or CMD_E_REJECTED */
    alert_id_t alert;                /* of a rejection; ALERT_COUNT when accepted */
    uint64_t frame;
} line_result_t;

static line_result_t s_res[RESULTS];
static atomic_uint s_done;

/* Frame context: stores only. */
static void line_hook(int rc, alert_id_t alert, uint64_t frame)
{
    unsigned d = atomic_load_explicit(&s_done, memory_order_relaxed);
    line_result_t *r = &s_res[d % RESULTS];
    r->seq = (uint32_t)d;
    r->rc = rc;
    r->alert = alert;
    r->frame = frame;
    atomic_store_explicit(&s_done, d + 1u, memory_order_release);
}

/* Line seq's result: 0, -EAGAIN (not executed yet) or -ENOENT (too long ago). */
static int line_result(uint32_t seq, line_result_t *out)
{
    uint32_t ahead = (uint32_t)atomic_load_explicit(&s_done, memory_order_acquire) - seq;
    if (ahead == 0u || ahead > 0x80000000u) {
        return -EAGAIN;
    }
    if (ahead + RESULTS_MARGIN > RESULTS) {
        return -ENOENT;
    }
    *out = s_res[seq % RESULTS];
    return out->seq == seq ? 0 : -ENOENT;
}

static struct {
    const char *spec;
    bool any;
    int lfd;
    bool is_unix;
    char path[sizeof(((struct sockaddr_un *)NULL)->sun_path)];
    client_t cl[CTL_POSIX_MAX_CLIENTS];
    int inflight;                    /* client of the command in flight, -1 none */
    char answer[512];                /* what the frame answered it (EVT_REPLY texts) */
    uint32_t accepted, dropped, refused;
    uint32_t ec_id;                  /* the acceptance run streamed (ECTEST), 0 none yet */
    unsigned ec_reported;            /* its cases streamed */
    uint32_t ec_prompt_seq;
    bool ec_done_sent;
    int ec_owner;                    /* the client that started it (EC TEST), -1 none */
    char obj[CTL_JSON_MAX];          /* one object being formatted */
    ins_snapshot_t snap;
} S = {.lfd = -1, .inflight = -1, .ec_owner = -1};

/* ---- options and the listening socket ---- */

int ctl_posix_option(const char *spec, bool any_address)
{
    if (spec != NULL && !((strncmp(spec, "unix:", 5) == 0 && spec[5] != '\0') ||
                          (strncmp(spec, "tcp:", 4) == 0 && spec[4] != '\0'))) {
        fprintf(stderr, "ins: --control %s: wants unix:PATH, tcp:ADDR:PORT or tcp:[ADDR]:PORT\n",
                spec);
        return -1;
    }
    S.spec = spec;
    S.any = any_address;
    return 0;
}

bool ctl_posix_wanted(void)
{
    return S.spec != NULL;
}

static int nonblock(int fd)
{
    int fl = fcntl(fd, F_GETFL);
    return (fl < 0 || fcntl(fd, F_SETFL, fl | O_NONBLOCK) != 0) ? -errno : 0;
}

/* unix:PATH: mode 0600, in a directory the user owns; a stale socket of a
 * run before is replaced, any other file is refused. */
static int open_unix(const char *path)
{
    struct sockaddr_un a;
    memset(&a, 0, sizeof a);
    a.sun_family = AF_UNIX;
    if (strlen(path) >= sizeof a.sun_path) {
        fprintf(stderr, "ins: --control unix:%s: path longer than %zu bytes\n", path,
                sizeof a.sun_path - 1);
        return -ENAMETOOLONG;
    }
    char dir[sizeof a.sun_path];
    snprintf(dir, sizeof dir, "%s", path);
    char *slash = strrchr(dir, '/');
    if (slash == dir) {
        slash[1] = '\0';
    } else if (slash != NULL) {
        *slash = '\0';
    } else {
        snprintf(dir, sizeof dir, ".");
    }
    struct stat st;
    if (stat(dir, &st) != 0 || st.st_uid != getuid() || (st.st_mode & S_IWOTH) != 0) {
        fprintf(stderr, "ins: --control unix:%s: the directory %s must be the user's own, "
                "not writable by others\n", path, dir);
        return -EPERM;
    }
    if (lstat(path, &st) == 0) {
        if (!S_ISSOCK(st.st_mode) || st.st_uid != getuid()) {
            fprintf(stderr, "ins: --control unix:%s: exists and is not our socket\n", path);
            return -EEXIST;
        }
        (void)unlink(path);
    }
    snprintf(a.sun_path, sizeof a.sun_path, "%s", path);
    int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0) {
        return -errno;
    }
    mode_t old = umask(0177);        /* created 0600: no window of a wider mode */
    int rc = bind(fd, (struct sockaddr *)&a, sizeof a);
    umask(old);
    if (rc != 0 || chmod(path, 0600) != 0 || listen(fd, 8) != 0) {
        rc = -errno;
        fprintf(stderr, "ins: --control unix:%s: %s\n", path, strerror(-rc));
        close(fd);
        return rc;
    }
    snprintf(S.path, sizeof S.path, "%s", path);
    S.is_unix = true;
    return fd;
}

/* The address of tcp:ADDR:PORT (IPv4) or tcp:[ADDR]:PORT (IPv6, in
 * brackets as URLs write it; a zone as fe80::1%lo is taken) into *a and
 * *al; host: ADDR as written, without the brackets. 0 or -EINVAL (said
 * why on stderr). An IPv6 address without brackets is refused: in
 * "::1:5025" the port cannot be told from the address. */
static int tcp_address(const char *spec, char *host, size_t hcap, struct sockaddr_storage *a,
                       socklen_t *al)
{
    const bool v6 = spec[0] == '[';
    const char *h = v6 ? spec + 1 : spec;
    const char *rb = v6 ? strchr(spec, ']') : NULL;
    const char *colon = v6 ? ((rb != NULL && rb[1] == ':') ? rb + 1 : NULL) : strrchr(spec, ':');
    char *end = NULL;
    long port = colon != NULL ? strtol(colon + 1, &end, 10) : -1;
    size_t hl = colon != NULL ? (size_t)((v6 ? rb : colon) - h) : 0u;
    if (colon == NULL || hl == 0u || hl >= hcap || end == colon + 1 || *end != '\0' ||
        port < 0 || port > 65535) {
        fprintf(stderr, "ins: --control tcp:%s: wants tcp:ADDR:PORT (IPv4) or tcp:[ADDR]:PORT "
                "(IPv6), port 0-65535\n", spec);
        return -EINVAL;
    }
    memcpy(host, h, hl);
    host[hl] = '\0';
    memset(a, 0, sizeof *a);
    if (!v6) {
        struct sockaddr_in *a4 = (struct sockaddr_in *)a;
        a4->sin_family = AF_INET;
        a4->sin_port = htons((uint16_t)port);
        *al = sizeof *a4;
        if (inet_pton(AF_INET, host, &a4->sin_addr) == 1) {
            return 0;
        }
        if (strchr(host, ':') != NULL) {
            fprintf(stderr, "ins: --control tcp:%s: an IPv6 address goes in brackets: "
                    "tcp:[ADDR]:PORT\n", spec);
        } else {
            fprintf(stderr, "ins: --control tcp:%s: %s is not an IPv4 address\n", spec, host);
        }
        return -EINVAL;
    }
    /* numeric only (no name lookup); AF_INET6 only: [127.0.0.1] is refused */
    const struct addrinfo hints = {.ai_family = AF_INET6, .ai_socktype = SOCK_STREAM,
                                   .ai_flags = AI_NUMERICHOST | AI_NUMERICSERV};
    struct addrinfo *ai = NULL;
    char ps[8];
    snprintf(ps, sizeof ps, "%ld", port);
    if (getaddrinfo(host, ps, &hints, &ai) != 0 || ai == NULL ||
        ai->ai_addrlen > sizeof *a) {
        fprintf(stderr, "ins: --control tcp:%s: %s is not an IPv6 address\n", spec, host);
        if (ai != NULL) {
            freeaddrinfo(ai);
        }
        return -EINVAL;
    }
    memcpy(a, ai->ai_addr, ai->ai_addrlen);
    *al = ai->ai_addrlen;
    freeaddrinfo(ai);
    return 0;
}

/* 127.0.0.0/8, ::1 or an IPv4-mapped ::ffff:127.x.y.z */
static bool tcp_loopback(const struct sockaddr_storage *a)
{
    if (a->ss_family == AF_INET) {
        return (ntohl(((const struct sockaddr_in *)a)->sin_addr.s_addr) >> 24) == 127u;
    }
    const struct in6_addr *x = &((const struct sockaddr_in6 *)a)->sin6_addr;
    return IN6_IS_ADDR_LOOPBACK(x) || (IN6_IS_ADDR_V4MAPPED(x) && x->s6_addr[12] == 127u);
}

/* tcp:ADDR:PORT, tcp:[ADDR]:PORT: bound to ADDR only (an IPv6 socket is
 * IPV6_V6ONLY unless ADDR is IPv4-mapped, so [::] is not also every IPv4
 * address); not a loopback address only with --control-any-address.
 * Port 0: the kernel's choice, printed. */
static int open_tcp(const char *spec)
{
    char host[64];
    struct sockaddr_storage a;
    socklen_t al = 0;
    int rc = tcp_address(spec, host, sizeof host, &a, &al);
    if (rc != 0) {
        return rc;
    }
    if (!tcp_loopback(&a) && !S.any) {
        fprintf(stderr, "ins: --control tcp:%s: not a loopback address; anyone on that network "
                "could drive the INS (--control-any-address allows it)\n", spec);
        return -EACCES;
    }
    const bool v6 = a.ss_family == AF_INET6;
    int v6only = v6 && !IN6_IS_ADDR_V4MAPPED(&((struct sockaddr_in6 *)&a)->sin6_addr) ? 1 : 0;
    int fd = socket(a.ss_family, SOCK_STREAM | SOCK_CLOEXEC, 0);
    int one = 1;
    if (fd < 0 || setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) != 0 ||
        (v6 && setsockopt(fd, IPPROTO_IPV6, IPV6_V6ONLY, &v6only, sizeof v6only) != 0) ||
        bind(fd, (struct sockaddr *)&a, al) != 0 || listen(fd, 8) != 0) {
        rc = -errno;
        fprintf(stderr, "ins: --control tcp:%s: %s\n", spec, strerror(-rc));
        if (fd >= 0) {
            close(fd);
        }
        return rc;
    }
    al = sizeof a;
    if (getsockname(fd, (struct sockaddr *)&a, &al) == 0) {
        uint16_t p = v6 ? ((struct sockaddr_in6 *)&a)->sin6_port
                        : ((struct sockaddr_in *)&a)->sin_port;
        printf("ins: control tcp:%s%s%s:%u\n", v6 ? "[" : "", host, v6 ? "]" : "",
               (unsigned)ntohs(p));
    }
    return fd;
}

int ctl_posix_open(bool lockstep)
{
    if (lockstep) {
        posix_lockstep_enable();      /* frame 0 waits for the first STEP / RUN */
    }
    for (int i = 0; i < CTL_POSIX_MAX_CLIENTS; i++) {
        S.cl[i].fd = -1;
    }
    if (S.spec == NULL) {
        return 0;
    }
    static const ins_observer_t k_obs = {.line_done = line_hook, .event = ctl_posix_tap};
    ins_set_observer(&k_obs);
    int fd = strncmp(S.spec, "unix:", 5) == 0 ? open_unix(S.spec + 5) : open_tcp(S.spec + 4);
    if (fd < 0) {
        return fd;
    }
    int rc = nonblock(fd);
    if (rc != 0) {
        close(fd);
        return rc;
    }
    S.lfd = fd;
    if (S.is_unix) {
        printf("ins: control unix:%s\n", S.path);
    }
    return 0;
}

/* ---- output ---- */

static void drop(client_t *c)
{
    if (c->fd >= 0) {
        close(c->fd);
    }
    c->fd = -1;
    int idx = (int)(c - S.cl);
    if (S.inflight == idx) {
        S.inflight = -1;       /* its command still runs; nobody waits for its result */
    }
    if (S.ec_owner == idx) {
        S.ec_owner = -1;       /* its run goes on, for the watchers */
    }
}

/* Queue one object (n bytes) to c; a client whose queue cannot take it is
 * dropped (it does not read: it must never hold up the INS). */
static void send_obj(client_t *c, const char *obj, int n)
{
    if (c->fd < 0 || n <= 0) {
        return;
    }
    if (c->out_off > 0u && (c->out_off + c->out_n + (size_t)n) > sizeof c->out) {
        memmove(c->out, c->out + c->out_off, c->out_n);
        c->out_off = 0;
    }
    if ((c->out_off + c->out_n + (size_t)n) > sizeof c->out) {
        S.dropped++;
        drop(c);
        return;
    }
    memcpy(c->out + c->out_off + c->out_n, obj, (size_t)n);
    c->out_n += (size_t)n;
}

static bool flush_out(client_t *c)
{
    bool did = false;
    while (c->fd >= 0 && c->out_n > 0u) {
        ssize_t w = send(c->fd, c->out + c->out_off, c->out_n, MSG_DONTWAIT | MSG_NOSIGNAL);
        if (w > 0) {
            c->out_off += (size_t)w;
            c->out_n -= (size_t)w;
            did = true;
        } else if (w < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) {
            break;
        } else {
            drop(c);
        }
    }
    if (c->out_n == 0u) {
        c->out_off = 0;
    }
    return did;
}

/* {"class":"REPLY","ok":true,"line":...,"frame":...,...}: the start of
 * every positive reply. */
static void reply_head(ctl_json_t *j, const char *line, bool ok)
{
    ctl_json_begin(j, S.obj, sizeof S.obj);
    ctl_json_str(j, "class", "REPLY");
    ctl_json_bool(j, "ok", ok);
    ctl_json_str(j, "line", line);
}

/* After `frames` frames ran (the frames paused or over): "frame" the last
 * one run (a snapshot's frame; 0 before any), its time, and "frames_run". */
static void time_now(ctl_json_t *j, uint64_t frames)
{
    char g[16];
    uint64_t last;
    uint32_t gmt;
    simtime_now(&last, &gmt);       /* set by the last frame (ins_init: frame 0) */
    ctl_json_uint(j, "frame", last);
    ctl_json_num(j, "sim_s", simtime_s(last));
    (void)simtime_fmt_gmt(gmt, g, sizeof g);
    ctl_json_str(j, "gmt", g);
    ctl_json_uint(j, "frames_run", frames);
}

static void reply_error(client_t *c, const char *why, const char *line)
{
    S.refused++;
    send_obj(c, S.obj, ctl_fmt_error(S.obj, sizeof S.obj, why, line, strlen(line)));
}

/* ---- events ---- */

static void send_watchers(uint32_t cls, const char *obj, int n);

void ctl_posix_tap(const evt_t *e)
{
    if (e->kind == (uint8_t)EVT_REPLY && S.inflight >= 0) {
        char r[CON_COLS + 40];
        con_fmt_reply(r, sizeof r, e);
        size_t k = strlen(S.answer);
        (void)snprintf(S.answer + k, sizeof S.answer - k, "%s%s", k > 0u ? "; " : "", r);
    }
    for (int part = 0; part < 2; part++) {
        uint32_t cls = 0;
        int n = ctl_fmt_event(S.obj, sizeof S.obj, e, part, &cls);
        send_watchers(cls, S.obj, n);
    }
}

/* ---- the lines ---- */

static void reply_version(client_t *c, const char *line)
{
    ctl_json_t j;
    reply_head(&j, line, true);
    ctl_json_str(&j, "release", INS_VERSION);
    ctl_json_str(&j, "proto", "1");
    ctl_json_bool(&j, "lockstep", posix_lockstep_on());
    ctl_json_uint(&j, "line_max", CTL_LINE_MAX);
    ctl_json_uint(&j, "clients_max", CTL_POSIX_MAX_CLIENTS);
    send_obj(c, S.obj, ctl_json_end(&j));
}

static void reply_watch(client_t *c, const char *line)
{
    c->watch = c->what.watch_on ? c->what.watch : 0u;
    ctl_json_t j;
    reply_head(&j, line, true);
    ctl_json_open(&j, "watch");
    ctl_json_bool(&j, "enable", c->watch != 0u);
    ctl_json_bool(&j, "alert", (c->watch & CTL_W_ALERT) != 0u);
    ctl_json_bool(&j, "link", (c->watch & CTL_W_LINK) != 0u);
    ctl_json_bool(&j, "dx", (c->watch & CTL_W_DX) != 0u);
    ctl_json_bool(&j, "select", (c->watch & CTL_W_SELECT) != 0u);
    ctl_json_bool(&j, "reply", (c->watch & CTL_W_REPLY) != 0u);
    ctl_json_bool(&j, "ectest", (c->watch & CTL_W_ECTEST) != 0u);
    ctl_json_close(&j);
    send_obj(c, S.obj, ctl_json_end(&j));
}

/* ESC: the console's ESC key. The control port runs in the background
 * context, the console's own, so it may call the console's key function
 * itself: the alert displayed is removed (its ALERT_REMOVED DX record and
 * the console's "ESC: ..." line as for the operator's key) and the next
 * pending one displayed. "removed": its text, "" when none was displayed. */
static void reply_esc(client_t *c, const char *line)
{
    con_t *con = run_console();
    const alert_t *shown = alert_list_displayed(con_alerts(con));
    const char *removed = shown != NULL ? alert_text(shown->id) : "";   /* a constant */
    con_key(con, CON_KEY_ESC, port_clock_ns());
    ctl_json_t j;
    reply_head(&j, line, true);
    ctl_json_str(&j, "removed", removed);
    ctl_json_uint(&j, "alerts_pending", alert_list_pending(con_alerts(con)));
    send_obj(c, S.obj, ctl_json_end(&j));
}

/* Frames that may still run: lockstep STEP / RUN. */
static void start_step(client_t *c)
{
    uint64_t ran = posix_lockstep_ran();
    if (c->what.kind == CTL_L_STEP) {
        c->target = ran + c->what.frames;
    } else if (c->what.kind == CTL_L_RUN_FOR) {
        c->target = ran + c->what.frames;
    } else {
        c->target = c->what.frames > ran ? c->what.frames : ran;   /* RUN UNTIL: absolute */
    }
    posix_lockstep_allow(c->target);
    c->wait = W_STEP;
}

/* EC TEST ...: handed to the frame (ectest_posix_request), answered when
 * the frame started it; EC TEST STOP: answered when it stopped. */
static void start_ectest(client_t *c)
{
    const char *why = NULL;
    const ctl_ectest_t *e = &c->what.ect;
    if (e->stop) {
        if (ectest_posix_stop(&c->ec_id, &why) != 0) {
            reply_error(c, why, c->line);
            return;
        }
        c->wait = W_ECSTOP;
        return;
    }
    ectest_posix_req_t r = {
        .cases = e->cases,
        .junit = e->junit[0] != '\0' ? e->junit : NULL,
        .wait_s = e->wait_s,
        .period_s = e->period_s,
        .repeat = e->repeat,
        .repeat_nav = e->repeat_nav,
    };
    uint32_t id = 0;
    if (ectest_posix_request(&r, &id, &why) != 0) {
        reply_error(c, why, c->line);
        return;
    }
    c->ec_id = id;
    c->wait = W_ECTEST;
    S.ec_owner = (int)(c - S.cl);
}

/* One line of c, parsed into c->what. */
static void take_line(client_t *c)
{
    switch (c->what.kind) {
    case CTL_L_EMPTY:
        break;
    case CTL_L_ERROR:
        reply_error(c, c->what.error, c->line);
        break;
    case CTL_L_VERSION:
        reply_version(c, c->line);
        break;
    case CTL_L_WATCH:
        reply_watch(c, c->line);
        break;
    case CTL_L_ESC:
        reply_esc(c, c->line);
        break;
    case CTL_L_STATUS:
    case CTL_L_PARAMS:
    case CTL_L_LINK:
        c->snap_had = run_console()->have_snap;
        c->snap_frame = run_console()->snap.frame;
        ins_snapshot_request();
        c->wait = W_SNAP;
        break;
    case CTL_L_STEP:
    case CTL_L_RUN_UNTIL:
    case CTL_L_RUN_FOR:
        if (posix_lockstep_on()) {
            start_step(c);
        } else {
            reply_error(c, "STEP and RUN need ins --virtual-time --lockstep", c->line);
        }
        break;
    case CTL_L_EC_TEST:
        start_ectest(c);
        break;
    case CTL_L_COMMAND:
    default:
        c->wait = W_SUBMIT;
        break;
    }
}

/* The next whole line of c's input into c->line / c->what; a line too
 * long is refused once and the rest of it discarded. Returns true if one
 * was taken. */
static bool next_line(client_t *c)
{
    char *nl = memchr(c->in, '\n', c->in_n);
    if (nl == NULL) {
        if (c->in_n > CTL_LINE_MAX) {
            if (!c->discarding) {
                (void)ctl_parse(c->in, c->in_n, &c->what);     /* "line too long" */
                snprintf(c->line, sizeof c->line, "%.*s", 32, c->in);
                c->discarding = true;
                take_line(c);
            }
            c->in_n = 0;
        }
        return false;
    }
    size_t n = (size_t)(nl - c->in);
    if (c->discarding) {
        c->discarding = false;
    } else {
        (void)ctl_parse(c->in, n, &c->what);
        if (c->what.kind == CTL_L_COMMAND) {
            /* the command as the console would take it: without its blanks */
            snprintf(c->line, sizeof c->line, "%.*s", (int)c->what.len, c->in + c->what.start);
        } else {
            snprintf(c->line, sizeof c->line, "%.*s", (int)(n < CTL_LINE_MAX ? n : 32u), c->in);
        }
        take_line(c);
    }
    memmove(c->in, nl + 1, c->in_n - n - 1u);
    c->in_n -= n + 1u;
    return true;
}

/* ---- the waits ---- */

static void reply_result(client_t *c, const char *line, const line_result_t *r)
{
    ctl_json_t j;
    reply_head(&j, line, r->rc == 0);
    if (r->rc != 0) {
        ctl_json_str(&j, "error", alert_text(r->alert));
    }
    ctl_json_uint(&j, "frame", r->frame);
    ctl_json_num(&j, "sim_s", simtime_s(r->frame));
    if (S.answer[0] != '\0') {
        ctl_json_str(&j, "answer", S.answer);
    }
    send_obj(c, S.obj, ctl_json_end(&j));
}

/* A RESULT object (lockstep): class first, then the same members. */
static void send_result(client_t *c, const char *line, const line_result_t *r)
{
    ctl_json_t j;
    ctl_json_begin(&j, S.obj, sizeof S.obj);
    ctl_json_str(&j, "class", "RESULT");
    ctl_json_bool(&j, "ok", r->rc == 0);
    ctl_json_str(&j, "line", line);
    if (r->rc != 0) {
        ctl_json_str(&j, "error", alert_text(r->alert));
    }
    ctl_json_uint(&j, "frame", r->frame);
    ctl_json_num(&j, "sim_s", simtime_s(r->frame));
    send_obj(c, S.obj, ctl_json_end(&j));
}

/* Queue the command; outside lockstep one at a time (its answers are its
 * own), and a full queue is tried again next pass (nothing lost). */
static void try_submit(client_t *c)
{
    bool ls = posix_lockstep_on();
    if (!ls && S.inflight >= 0) {
        return;
    }
    if (ls && c->nresults >= RESULTS_MAX) {
        reply_error(c, "lockstep: 16 commands queued; STEP first", c->line);
        c->wait = W_NONE;
        return;
    }
    uint32_t seq = 0;
    if (ins_submit_line_seq(c->line, &seq) != 0) {
        if (ls) {
            reply_error(c, "the command queue is full; STEP first", c->line);
            c->wait = W_NONE;
        }
        return;
    }
    if (ls) {
        /* time stands still: the line runs in the next frame stepped; its
         * RESULT follows as an event of this client */
        c->results[c->nresults] = seq;
        snprintf(c->result_line[c->nresults], sizeof c->result_line[0], "%.*s", (int)CMD_LINE_MAX, c->line);
        c->nresults++;
        ctl_json_t j;
        reply_head(&j, c->line, true);
        ctl_json_bool(&j, "queued", true);
        time_now(&j, posix_lockstep_ran());
        send_obj(c, S.obj, ctl_json_end(&j));
        c->wait = W_NONE;
        return;
    }
    c->seq = seq;
    c->wait = W_CMD;
    S.inflight = (int)(c - S.cl);
    S.answer[0] = '\0';
}

static void check_cmd(client_t *c)
{
    line_result_t r;
    int rc = line_result(c->seq, &r);
    if (rc == -EAGAIN) {
        return;
    }
    if (rc != 0) {
        reply_error(c, "the command's result was lost (the background fell behind)", c->line);
    } else {
        reply_result(c, c->line, &r);
    }
    S.inflight = -1;
    c->wait = W_NONE;
}

static void check_results(client_t *c)
{
    uint32_t k = 0;
    for (uint32_t i = 0; i < c->nresults; i++) {
        line_result_t r;
        int rc = line_result(c->results[i], &r);
        if (rc == 0) {
            send_result(c, c->result_line[i], &r);
        } else if (rc == -EAGAIN) {
            c->results[k] = c->results[i];
            memmove(c->result_line[k], c->result_line[i], sizeof c->result_line[0]);
            k++;
        } else {
            reply_error(c, "the command's result was lost", c->result_line[i]);
        }
    }
    c->nresults = k;
}

static void check_step(client_t *c)
{
    uint64_t ran = posix_lockstep_ran();
    if (ran < c->target && !port_timer_done()) {
        return;
    }
    check_results(c);           /* the commands those frames ran answer first */
    ctl_json_t j;
    reply_head(&j, c->line, ran >= c->target);
    if (ran < c->target) {
        ctl_json_str(&j, "error", "the run ended before that frame");
    }
    time_now(&j, ran);
    send_obj(c, S.obj, ctl_json_end(&j));
    c->wait = W_NONE;
}

/* Run id is armed (or a later one: it was, and is over) and done. */
static bool ec_run_over(uint32_t id)
{
    uint32_t ahead = ectest_run_id() - id;      /* (modulo 2^32) */
    return ahead < 0x80000000u && (ahead > 0u || ectest_done());
}

/* The frame started the run (W_ECTEST) or stopped it (W_ECSTOP). */
static void check_ectest(client_t *c)
{
    uint64_t f = 0;
    bool started = ectest_posix_started(c->ec_id, &f);
    bool over = c->wait == W_ECSTOP ? (ec_run_over(c->ec_id) || port_timer_done())
                                    : (started || port_timer_done());
    if (!over) {
        return;
    }
    bool ok = c->wait == W_ECSTOP ? ec_run_over(c->ec_id) : started;
    ctl_json_t j;
    reply_head(&j, c->line, ok);
    if (!ok) {
        ctl_json_str(&j, "error", c->wait == W_ECSTOP ? "the run ended before the stop was done"
                                  : "the run ended before the acceptance run started");
    }
    ctl_json_uint(&j, "run_id", c->ec_id);
    if (c->wait == W_ECSTOP) {
        uint32_t gmt;
        simtime_now(&f, &gmt);         /* the last frame run */
        ctl_json_uint(&j, "frame", f);
        ctl_json_num(&j, "sim_s", simtime_s(f));
    } else if (started) {
        unsigned n = 0;
        for (unsigned i = 0; i < ectest_count(); i++) {
            n += (c->what.ect.cases >> i) & 1u;
        }
        ctl_json_uint(&j, "frame", f);
        ctl_json_num(&j, "sim_s", simtime_s(f));
        ctl_json_uint(&j, "cases", n);
        if (c->what.ect.junit[0] != '\0') {
            ctl_json_str(&j, "junit", c->what.ect.junit);
        }
    } else { /* not started: the error said it */ }
    send_obj(c, S.obj, ctl_json_end(&j));
    c->wait = W_NONE;
}

/* A snapshot after the request: the frame's answer, or the console's
 * (which polls the same hand-over); lockstep paused: the state itself
 * (the frame thread is at its gate, nothing moves). */
static bool have_snapshot(client_t *c)
{
    const con_t *con = run_console();
    if (posix_lockstep_on() && posix_lockstep_paused()) {
        ins_snapshot_take(&S.snap);
        return true;
    }
    if (ins_snapshot_ready(&S.snap)) {
        return true;
    }
    if (con->have_snap && (!c->snap_had || con->snap.frame > c->snap_frame)) {
        S.snap = con->snap;
        return true;
    }
    if (port_timer_done()) {
        ins_snapshot_take(&S.snap);     /* the frames are over: the final state */
        return true;
    }
    return false;
}

static void check_snap(client_t *c)
{
    if (!have_snapshot(c)) {
        return;
    }
    int n;
    if (c->what.kind == CTL_L_STATUS) {
        n = ctl_fmt_status(S.obj, sizeof S.obj, &S.snap,
                           alert_list_pending(con_alerts(run_console())));
    } else if (c->what.kind == CTL_L_PARAMS) {
        n = ctl_fmt_params(S.obj, sizeof S.obj, &S.snap);
    } else {
        n = ctl_fmt_link(S.obj, sizeof S.obj, &S.snap);
    }
    send_obj(c, S.obj, n);
    c->wait = W_NONE;
}

/* ---- the acceptance run's progress (ins --ec-test; watch class ectest) ---- */

static void send_watchers(uint32_t cls, const char *obj, int n)
{
    for (int i = 0; n > 0 && i < CTL_POSIX_MAX_CLIENTS; i++) {
        if (S.cl[i].fd >= 0 && (S.cl[i].watch & cls) != 0u) {
            send_obj(&S.cl[i], obj, n);
        }
    }
}

/* An ECTEST event: to the watchers of its class, and to the client that
 * started the run (it gets its run's events without ?WATCH). */
static void send_ectest(int n)
{
    for (int i = 0; n > 0 && i < CTL_POSIX_MAX_CLIENTS; i++) {
        if (S.cl[i].fd >= 0 && ((S.cl[i].watch & CTL_W_ECTEST) != 0u || i == S.ec_owner)) {
            send_obj(&S.cl[i], S.obj, n);
        }
    }
}

static void ectest_case_event(unsigned i, const ectest_result_t *r)
{
    static const char *const k_verdict[] = {"NOT_RUN", "PASS", "FAIL", "ERROR"};
    ctl_json_t j;
    ctl_json_begin(&j, S.obj, sizeof S.obj);
    ctl_json_str(&j, "class", "ECTEST");
    ctl_json_uint(&j, "run_id", S.ec_id);
    ctl_json_str(&j, "case", ectest_case(i)->name);
    ctl_json_str(&j, "clause", ectest_case(i)->clause);
    ctl_json_str(&j, "verdict", k_verdict[r->verdict < 4u ? r->verdict : 3u]);
    ctl_json_num(&j, "t_start_s", (double)r->t_start_us / 1e6);
    ctl_json_num(&j, "t_end_s", (double)r->t_end_us / 1e6);
    ctl_json_str(&j, "message", r->message);
    send_ectest(ctl_json_end(&j));
}

/* The run's end: its totals and verdict; a run of the control port once
 * its report is written (with the report's name, or why it was not). */
static bool ectest_done_event(void)
{
    ectest_posix_end_t end;
    bool port = ectest_posix_ended(S.ec_id, &end);
    if (!port) {
        if (!ectest_posix_on() || !ectest_done()) {
            return false;       /* (a port run: its report first) */
        }
        end.verdict = ectest_posix_verdict();    /* --ec-test's: its report comes at the end */
        ectest_totals(&end.run, &end.failed, &end.errors);
        end.junit = end.junit_error = NULL;
    }
    ctl_json_t j;
    ctl_json_begin(&j, S.obj, sizeof S.obj);
    ctl_json_str(&j, "class", "ECTEST");
    ctl_json_uint(&j, "run_id", S.ec_id);
    ctl_json_bool(&j, "done", true);
    ctl_json_uint(&j, "run", end.run);
    ctl_json_uint(&j, "failed", end.failed);
    ctl_json_uint(&j, "errors", end.errors);
    ctl_json_str(&j, "verdict", end.verdict);
    if (end.junit != NULL && end.junit_error == NULL) {
        ctl_json_str(&j, "junit", end.junit);
    }
    if (end.junit_error != NULL) {
        ctl_json_str(&j, "junit_error", end.junit_error);
    }
    send_ectest(ctl_json_end(&j));
    S.ec_owner = -1;
    return true;
}

/* New verdicts, a new prompt, the end of the run: as ECTEST events. The
 * run's number first (a new run's counts restart), the end before the
 * count of cases final (the last case is final before the end: its event
 * goes first), the number again before a prompt (it is that run's). */
static void ectest_events(void)
{
    uint32_t id = ectest_run_id();
    if (id == 0u) {
        return;
    }
    if (id != S.ec_id) {
        S.ec_id = id;
        S.ec_reported = 0;
        S.ec_done_sent = false;
    }
    const bool done = ectest_done();
    for (unsigned upto = ectest_finished(); S.ec_reported < upto && S.ec_reported < ectest_count();
         S.ec_reported++) {
        const ectest_result_t *r = ectest_result(S.ec_reported);
        if (r->verdict != (uint8_t)ECTEST_NOT_RUN) {
            ectest_case_event(S.ec_reported, r);
        }
    }
    ctl_json_t j;
    uint32_t seq = 0;
    const char *p = ectest_prompt(&seq);
    if (ectest_run_id() != id) {
        return;                 /* a new run meanwhile: its prompt next pass */
    }
    if (seq != S.ec_prompt_seq) {
        S.ec_prompt_seq = seq;
        ctl_json_begin(&j, S.obj, sizeof S.obj);
        ctl_json_str(&j, "class", "ECTEST");
        ctl_json_uint(&j, "run_id", S.ec_id);
        ctl_json_str(&j, "prompt", p != NULL ? p : "");
        send_ectest(ctl_json_end(&j));
    }
    if (!S.ec_done_sent && done) {
        S.ec_done_sent = ectest_done_event();
    }
}

/* ---- the pass ---- */

static void accept_clients(void)
{
    for (;;) {
        int fd = accept4(S.lfd, NULL, NULL, SOCK_NONBLOCK | SOCK_CLOEXEC);
        if (fd < 0) {
            return;
        }
        int slot = -1;
        for (int i = 0; i < CTL_POSIX_MAX_CLIENTS && slot < 0; i++) {
            if (S.cl[i].fd < 0) {
                slot = i;
            }
        }
        if (slot < 0) {
            static const char k_full[] = "{\"class\":\"ERROR\",\"error\":\"too many clients\"}\n";
            (void)send(fd, k_full, sizeof k_full - 1u, MSG_DONTWAIT | MSG_NOSIGNAL);
            close(fd);
            S.refused++;
            continue;
        }
        client_t *c = &S.cl[slot];
        memset(c, 0, sizeof *c);
        c->fd = fd;
        S.accepted++;
    }
}

/* Read what c sent (as much as the buffer takes) and take its lines while
 * none waits. */
static bool serve(client_t *c)
{
    bool did = false;
    if (c->wait == W_NONE && c->in_n < sizeof c->in) {
        ssize_t r = recv(c->fd, c->in + c->in_n, sizeof c->in - c->in_n, MSG_DONTWAIT);
        if (r == 0 || (r < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
            drop(c);
            return true;
        }
        if (r > 0) {
            c->in_n += (size_t)r;
            did = true;
        }
    }
    while (c->fd >= 0 && c->wait == W_NONE && next_line(c)) {
        did = true;
    }
    return did;
}

static void check_wait(client_t *c)
{
    switch (c->wait) {
    case W_SUBMIT: try_submit(c); break;
    case W_CMD: check_cmd(c); break;
    case W_STEP: check_step(c); break;
    case W_SNAP: check_snap(c); break;
    case W_ECTEST:
    case W_ECSTOP: check_ectest(c); break;
    case W_NONE:
    default:
        if (c->nresults > 0u) {
            check_results(c);
        }
        break;
    }
}

bool ctl_posix_step(con_t *con)
{
    if (S.lfd < 0) {
        return false;
    }
    accept_clients();
    /* the events the frames posted so far first (the console's own
     * drain), so that a command's answers and alerts precede its REPLY */
    (void)con_drain(con, port_clock_ns());
    ectest_events();
    bool did = false;
    for (int i = 0; i < CTL_POSIX_MAX_CLIENTS; i++) {
        client_t *c = &S.cl[i];
        if (c->fd < 0) {
            continue;
        }
        check_wait(c);
        did = serve(c) || did;
        check_wait(c);        /* a line just taken may be answerable at once */
        did = flush_out(c) || did;
    }
    return did;
}

void ctl_posix_close(void)
{
    if (S.lfd < 0) {
        return;
    }
    /* the port's acceptance run still going: stopped, reported, its
     * verdicts and end sent before the END */
    ectest_posix_port_close(NULL);     /* (the console is closed: stdout, stderr) */
    ectest_events();
    for (int i = 0; i < CTL_POSIX_MAX_CLIENTS; i++) {
        client_t *c = &S.cl[i];
        if (c->fd >= 0) {
            check_wait(c);              /* what waits for the end is answered first */
            check_results(c);
        }
        if (c->fd >= 0 && c->wait != W_NONE) {
            reply_error(c, "the run ended before the line was answered", c->line);
        }
        for (uint32_t k = 0; c->fd >= 0 && k < c->nresults; k++) {
            ctl_json_t j;
            ctl_json_begin(&j, S.obj, sizeof S.obj);
            ctl_json_str(&j, "class", "RESULT");
            ctl_json_bool(&j, "ok", false);
            ctl_json_str(&j, "line", c->result_line[k]);
            ctl_json_str(&j, "error", "the run ended before the line ran");
            send_obj(c, S.obj, ctl_json_end(&j));
        }
    }
    char end[256];
    ctl_json_t j;
    ctl_json_begin(&j, end, sizeof end);
    ctl_json_str(&j, "class", "END");
    time_now(&j, ins_exec()->frames);
    int n = ctl_json_end(&j);
    for (int i = 0; i < CTL_POSIX_MAX_CLIENTS; i++) {
        client_t *c = &S.cl[i];
        if (c->fd >= 0) {
            send_obj(c, end, n);
            (void)flush_out(c);     /* as far as it reads now; never waits */
            drop(c);
        }
    }
    close(S.lfd);
    S.lfd = -1;
    if (S.is_unix) {
        (void)unlink(S.path);
    }
}

void ctl_posix_stats(uint32_t *accepted, uint32_t *dropped, uint32_t *refused)
{
    *accepted = S.accepted;
    *dropped = S.dropped;
    *refused = S.refused;
}

/* The release latency's percentiles (port_timer_latency_hist, 1 us bins):
 * what a client costs the frames (bench/control_cost.sh reads them). */
static void print_release(FILE *f)
{
    static uint64_t hist[4096];
    int nb = port_timer_latency_hist(hist, 4096u);
    if (nb <= 0) {
        return;
    }
    uint32_t bins = (uint32_t)nb < 4096u ? (uint32_t)nb : 4096u;
    uint64_t total = 0;
    for (uint32_t i = 0; i < bins; i++) {
        total += hist[i];
    }
    const double q[3] = {0.50, 0.99, 0.999};
    uint32_t at[3] = {0, 0, 0};
    for (int k = 0; k < 3; k++) {
        uint64_t need = (uint64_t)(q[k] * (double)total + 0.5), acc = 0;
        uint32_t i = 0;
        while (i + 1u < bins && acc + hist[i] < need) {
            acc += hist[i];
            i++;
        }
        at[k] = i;
    }
    if (total == 0u) {
        return;         /* virtual time: no release measured */
    }
    fprintf(f, "control: frame release latency p50 %u us, p99 %u us, p99.9 %u us (%.0f frames)\n",
            at[0], at[1], at[2], (double)total);
}

void ctl_posix_print_stats(FILE *f)
{
    if (S.spec != NULL) {
        fprintf(f, "control: %s; clients %lu, dropped (not reading) %lu, lines refused %lu\n",
                S.spec, (unsigned long)S.accepted, (unsigned long)S.dropped,
                (unsigned long)S.refused);
        print_release(f);
    }
}
