/* out_posix.c - NMEA 0183 and link-capture outputs of the host
 * (out_posix.h).
 *
 * pty: as the link's (pty_posix.h): the INS creates the master, keeps the
 * slave open itself (a reader may come, go and come back; the master never
 * reads EIO) and makes PATH a symbolic link to the slave. Sentences are
 * written to the master whole or not at all: a write the pty takes in part
 * leaves the rest pending, written before anything new, and while it
 * waits new sentences are dropped (counted). What a reader writes back
 * (gpsd probes its devices) is read and discarded.
 * udp: one datagram per sentence, sent on a connected non-blocking socket;
 * a full socket buffer drops the sentence, a refusal (nobody listens on a
 * local port) is counted, both without stopping anything. */
#include <errno.h>
#include <fcntl.h>
#include <netdb.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "nmea.h"
#include "nmea_feed.h"
#include "out_posix.h"
#include "pcap_posix.h"
#include "pio_tap.h"
#include "pty_posix.h"

#define SAMPLE_QUEUE 4096u      /* 410 s of samples (virtual time: 5 ms of the background's period) */
#define TAP_QUEUE 16384u        /* words: ~45 s of an enabled link */
#define PENDING_MAX 128u

typedef enum { OUT_PTY = 0, OUT_UDP } out_kind_t;

typedef struct {
    out_kind_t kind;
    char spec[256];             /* the PATH, or HOST:PORT */
    char desc[400];             /* "pty /dev/pts/N <- PATH" */
    int fd;                     /* pty master, or the socket */
    int slave;                  /* pty: the slave, held open */
    char pending[PENDING_MAX];  /* pty: the rest of a sentence taken in part */
    size_t npending;
    uint64_t written, dropped, refused, errors, bytes_in;
    int last_err;
} nmea_out_t;

static nmea_out_t s_out[OUT_POSIX_MAX_NMEA];
static int s_nout;
static const char *s_pcap_path;
static pcap_posix_t s_pcap;
static bool s_pcap_open;
static int s_pcap_err;
static uint64_t s_samples, s_sentences;

static nmea_sample_t s_sample_store[SAMPLE_QUEUE];
static pio_tap_rec_t s_tap_store[TAP_QUEUE];

static void copy(char *dst, size_t len, const char *src)
{
    size_t n = strlen(src);
    if (n >= len) {
        n = len - 1;
    }
    memcpy(dst, src, n);
    dst[n] = '\0';
}

int out_posix_add_nmea(const char *spec)
{
    if (s_nout >= OUT_POSIX_MAX_NMEA) {
        return -E2BIG;
    }
    nmea_out_t *o = &s_out[s_nout];
    memset(o, 0, sizeof *o);
    o->fd = o->slave = -1;
    if (strncmp(spec, "pty:", 4) == 0 && spec[4] != '\0' && strlen(spec + 4) < sizeof o->spec) {
        o->kind = OUT_PTY;
        copy(o->spec, sizeof o->spec, spec + 4);
    } else if (strncmp(spec, "udp:", 4) == 0 && strlen(spec + 4) < sizeof o->spec) {
        const char *colon = strrchr(spec + 4, ':');
        if (colon == NULL || colon == spec + 4 || colon[1] == '\0' ||
            strspn(colon + 1, "0123456789") != strlen(colon + 1) || atoi(colon + 1) < 1 ||
            atoi(colon + 1) > 65535) {
            return -EINVAL;
        }
        o->kind = OUT_UDP;
        copy(o->spec, sizeof o->spec, spec + 4);
    } else {
        return -EINVAL;
    }
    s_nout++;
    return 0;
}

void out_posix_set_pcap(const char *path)
{
    s_pcap_path = path;
}

static int open_pty(nmea_out_t *o)
{
    pty_posix_t p;
    int rc = pty_posix_open(&p, o->spec);
    if (rc != 0) {
        return rc;
    }
    o->fd = p.master;
    o->slave = p.slave;
    snprintf(o->desc, sizeof o->desc, "pty %s <- %s", p.slave_name, o->spec);
    return 0;
}

static int open_udp(nmea_out_t *o)
{
    char host[256];
    copy(host, sizeof host, o->spec);
    char *colon = strrchr(host, ':');
    *colon = '\0';
    const char *port = colon + 1;
    /* [::1]:10110 */
    char *h = host;
    size_t hl = strlen(h);
    if (hl >= 2 && h[0] == '[' && h[hl - 1] == ']') {
        h[hl - 1] = '\0';
        h++;
    }
    struct addrinfo hints, *ai = NULL;
    memset(&hints, 0, sizeof hints);
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_DGRAM;
    hints.ai_flags = AI_NUMERICSERV;
    int g = getaddrinfo(h, port, &hints, &ai);
    if (g != 0) {
        return g == EAI_SYSTEM ? -errno : -EHOSTUNREACH;
    }
    int rc = -EADDRNOTAVAIL;
    for (struct addrinfo *a = ai; a != NULL; a = a->ai_next) {
        int fd = socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC,
                        a->ai_protocol);
        if (fd < 0) {
            rc = -errno;
            continue;
        }
        if (connect(fd, a->ai_addr, a->ai_addrlen) != 0) {
            rc = -errno;
            close(fd);
            continue;
        }
        o->fd = fd;
        rc = 0;
        break;
    }
    freeaddrinfo(ai);
    if (rc == 0) {
        snprintf(o->desc, sizeof o->desc, "udp %s", o->spec);
    }
    return rc;
}

static void close_out(nmea_out_t *o)
{
    if (o->fd >= 0) {
        close(o->fd);
        o->fd = -1;
    }
    if (o->slave >= 0) {
        close(o->slave);
        o->slave = -1;
        unlink(o->spec);
    }
}

/* the pty links go away at any exit, also on an error path of main */
static void unlink_ptys(void)
{
    for (int i = 0; i < s_nout; i++) {
        if (s_out[i].kind == OUT_PTY && s_out[i].slave >= 0) {
            unlink(s_out[i].spec);
        }
    }
}

/* the UTC date of frame 0 (the INS keeps GMT only): opts_posix.c sets it
 * from the same reading of the host clock as GMT, or from --gmt */
static int32_t s_day0;

void out_posix_set_day0(int32_t day)
{
    s_day0 = day;
}

int out_posix_open(char *err, size_t errlen)
{
    for (int i = 0; i < s_nout; i++) {
        nmea_out_t *o = &s_out[i];
        int rc = o->kind == OUT_PTY ? open_pty(o) : open_udp(o);
        if (rc != 0) {
            snprintf(err, errlen, "--nmea %s:%s: %s", o->kind == OUT_PTY ? "pty" : "udp",
                     o->spec, rc == -EHOSTUNREACH ? "unknown host" : strerror(-rc));
            for (int j = 0; j < i; j++) {
                close_out(&s_out[j]);
            }
            return rc;
        }
    }
    if (s_nout > 0) {
        atexit(unlink_ptys);
    }
    if (s_pcap_path != NULL) {
        int rc = pcap_posix_open(&s_pcap, s_pcap_path, "ins (INS simulator)");
        if (rc != 0 && s_pcap.fd < 0) {
            snprintf(err, errlen, "--pcap %s: %s", s_pcap_path, strerror(-rc));
            for (int j = 0; j < s_nout; j++) {
                close_out(&s_out[j]);
            }
            return rc;
        }
        /* the header did not fit (a full disk): raised as an alert by the
         * first drain, the run goes on */
        s_pcap_open = true;
        (void)pio_tap_init(s_tap_store, TAP_QUEUE);
        printf("ins: pcap %s\n", s_pcap_path);
    }
    if (s_nout > 0) {
        (void)nmea_feed_init(s_sample_store, SAMPLE_QUEUE, s_day0);
        for (int i = 0; i < s_nout; i++) {
            printf("ins: nmea %s\n", s_out[i].desc);
        }
    }
    return 0;
}

/* ---- NMEA ---- */

static bool pty_flush_pending(nmea_out_t *o)
{
    while (o->npending > 0) {
        ssize_t k = write(o->fd, o->pending, o->npending);
        if (k > 0) {
            memmove(o->pending, o->pending + k, o->npending - (size_t)k);
            o->npending -= (size_t)k;
            continue;
        }
        if (k < 0 && errno == EINTR) {
            continue;
        }
        return false;
    }
    return true;
}

static void out_write(nmea_out_t *o, const char *s, size_t n)
{
    if (o->kind == OUT_UDP) {
        ssize_t k = send(o->fd, s, n, MSG_DONTWAIT | MSG_NOSIGNAL);
        if (k == (ssize_t)n) {
            o->written++;
        } else if (k < 0 && (errno == ECONNREFUSED)) {
            o->refused++;       /* nobody listens (yet): the sentence is gone */
        } else if (k < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS)) {
            o->dropped++;
        } else {
            o->errors++;
            o->last_err = k < 0 ? errno : EMSGSIZE;
        }
        return;
    }
    if (!pty_flush_pending(o)) {
        o->dropped++;           /* the reader is slow or absent */
        return;
    }
    ssize_t k;
    do {
        k = write(o->fd, s, n);
    } while (k < 0 && errno == EINTR);
    if (k == (ssize_t)n) {
        o->written++;
    } else if (k > 0) {
        /* taken in part: the rest goes first next time, whole */
        o->npending = n - (size_t)k;
        memcpy(o->pending, s + k, o->npending);
        o->written++;
    } else if (k < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
        o->dropped++;
    } else {
        o->errors++;
        o->last_err = k < 0 ? errno : EIO;
    }
}

/* what a reader sent back (gpsd's probes): read and forgotten */
static void pty_discard_input(nmea_out_t *o)
{
    char buf[512];
    for (int i = 0; i < 16; i++) {
        ssize_t k = read(o->fd, buf, sizeof buf);
        if (k <= 0) {
            return;
        }
        o->bytes_in += (uint64_t)k;
    }
}

static void drain_nmea(void)
{
    nmea_sample_t s;
    for (int i = 0; i < s_nout; i++) {
        if (s_out[i].kind == OUT_PTY) {
            pty_discard_input(&s_out[i]);
        }
    }
    while (nmea_feed_pop(&s)) {
        nmea_id_t ids[NMEA_COUNT];
        int n = nmea_plan(&s, ids);
        s_samples++;
        for (int k = 0; k < n; k++) {
            char line[NMEA_BUF_LEN];
            int len = nmea_format(ids[k], &s, line, sizeof line);
            if (len <= 0) {
                continue;
            }
            s_sentences++;
            for (int i = 0; i < s_nout; i++) {
                out_write(&s_out[i], line, (size_t)len);
            }
        }
    }
}

/* ---- capture ---- */

static int drain_pcap(char *msg, size_t msglen)
{
    if (!s_pcap_open) {
        return 0;
    }
    int rc = 0;
    if (s_pcap.w.err != 0 && s_pcap_err == 0) {
        rc = s_pcap.w.err;      /* the header block failed at open */
    }
    pio_tap_rec_t r;
    while (pio_tap_pop(&r)) {
        int e = pcap_posix_packet(&s_pcap, r.t_ns, r.dir, r.bytes, r.n);
        if (e != 0 && e != -EINVAL && rc == 0) {
            rc = e;
        }
    }
    if (rc != 0 && s_pcap_err == 0) {
        s_pcap_err = rc;
        snprintf(msg, msglen, "pcap: %s", strerror(-rc));
        return rc;
    }
    return 0;
}

int out_posix_drain(char *msg, size_t msglen)
{
    if (s_nout > 0) {
        drain_nmea();
    }
    return drain_pcap(msg, msglen);
}

int out_posix_close(void)
{
    char msg[64];
    (void)out_posix_drain(msg, sizeof msg);
    for (int i = 0; i < s_nout; i++) {
        nmea_out_t *o = &s_out[i];
        if (o->npending > 0 && !pty_flush_pending(o)) {
            o->dropped++;       /* the torn sentence never went out whole */
        }
        close_out(o);
    }
    int rc = 0;
    if (s_pcap_open) {
        rc = pcap_posix_close(&s_pcap);
    }
    return rc;
}

void out_posix_print_stats(FILE *f)
{
    if (s_nout > 0) {
        fprintf(f, "nmea: %llu samples, %u dropped (queue full); %llu sentences",
                (unsigned long long)s_samples, nmea_feed_dropped(),
                (unsigned long long)s_sentences);
        for (int i = 0; i < s_nout; i++) {
            const nmea_out_t *o = &s_out[i];
            fprintf(f, "; %s: %llu written, %llu dropped (no room: reader slow or absent)",
                    o->desc, (unsigned long long)o->written, (unsigned long long)o->dropped);
            if (o->kind == OUT_UDP) {
                fprintf(f, ", %llu refused (nobody listening)", (unsigned long long)o->refused);
            }
            if (o->errors > 0) {
                fprintf(f, ", %llu errors (%s)", (unsigned long long)o->errors,
                        strerror(o->last_err));
            }
        }
        fputc('\n', f);
    }
    if (s_pcap_open) {
        fprintf(f, "pcap: %s: %llu packets, %llu bytes; %u dropped (queue full), %llu lost",
                s_pcap.path, (unsigned long long)s_pcap.w.packets,
                (unsigned long long)s_pcap.w.bytes, pio_tap_dropped(),
                (unsigned long long)s_pcap.w.lost);
        if (s_pcap.w.err != 0) {
            fprintf(f, " (write error: %s)", strerror(-s_pcap.w.err));
        }
        fputc('\n', f);
    }
}
