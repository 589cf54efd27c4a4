/* link_stats.c - figures of the link benchmark from a tools/insmon log
 * (bench/link_bench.sh runs it; see docs/performance.md).
 *
 *   link_stats [--kv] LOG
 *
 * From the time tags of the monitor (us, CLOCK_MONOTONIC, taken where the
 * words pass between the INS and the EC):
 *  - attitude and navigation message periods: the interval between the
 *    SOMs of consecutive messages of the type (a retransmission - the same
 *    words again - is not a new message); mean, mean error against 61.44 /
 *    983.04 ms, and the p50 / p99 / max of |interval - nominal|. An interval
 *    of two or more periods is a gap (messages missing), reported apart;
 *  - the INS's response latency: EC SOM/SOTM -> INS RTR (or NAK), EC EOM ->
 *    INS ACK (or NAK), EC RTR -> the INS's first data word; p50 / p99 / max.
 * Percentiles are nearest-rank. */
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "msg.h"
#include "pio_frame.h"
#include "toollib.h"

typedef struct {
    double *v;
    size_t n, cap;
} series_t;

static void push(series_t *s, double x)
{
    if (s->n == s->cap) {
        s->cap = s->cap ? s->cap * 2 : 1024;
        s->v = realloc(s->v, s->cap * sizeof *s->v);
        if (s->v == NULL) {
            fprintf(stderr, "link_stats: out of memory\n");
            exit(1);
        }
    }
    s->v[s->n++] = x;
}

/* nearest rank; the series is sorted in place */
static double pct(series_t *s, double p)
{
    return tl_pct(s->v, s->n, p);
}

typedef struct {
    const char *name;
    double nominal_ms;
    uint64_t last_us;
    bool have_last;
    msg_buf_t last;
    bool have_msg;
    series_t period_ms, dev_ms;
    unsigned gaps, retrans, msgs;
} per_t;

static void per_add(per_t *p, uint64_t t_us, const msg_buf_t *m)
{
    if (p->have_msg && memcmp(&p->last, m, sizeof *m) == 0) {
        p->retrans++;
        return;
    }
    p->last = *m;
    p->have_msg = true;
    p->msgs++;
    if (p->have_last) {
        double dt = (double)(t_us - p->last_us) / 1000.0;
        long k = lround(dt / p->nominal_ms);
        if (k >= 2) {
            p->gaps += (unsigned)(k - 1);
        } else {
            push(&p->period_ms, dt);
            push(&p->dev_ms, fabs(dt - p->nominal_ms));
        }
    }
    p->last_us = t_us;
    p->have_last = true;
}

static double mean(const series_t *s)
{
    double sum = 0;
    for (size_t i = 0; i < s->n; i++) {
        sum += s->v[i];
    }
    return s->n ? sum / (double)s->n : NAN;
}

/* what the log told so far */
typedef struct {
    per_t att, nav;
    series_t som_rtr, eom_ack, rtr_data;    /* the INS's answer latencies, us */
    uint64_t pend_som, pend_eom, pend_rtr;  /* the EC's word waiting for one */
    bool ie_open;                           /* an INS transfer being read */
    uint64_t ie_som_us;
    msg_buf_t ie_msg;
    unsigned long long bad_ei, bad_ie, words, lines;
    uint64_t t_first, t_last;
} stats_t;

/* A word of the log at t (us): the latency clocks, the INS's messages. */
static void on_word(stats_t *st, uint64_t t, bool ie, bool ef, uint16_t w)
{
    if (!ie) {
        /* EC -> INS: start the latency clocks */
        if (ef && (w == PIO_EF_SOM || w == PIO_EF_SOTM)) {
            st->pend_som = t;
        } else if (ef && w == PIO_EF_EOM) {
            st->pend_eom = t;
        } else if (ef && w == PIO_EF_RTR) {
            st->pend_rtr = t;
        }
        return;
    }
    /* INS -> EC */
    if (ef && (w == PIO_EF_RTR || w == PIO_EF_NAK) && st->pend_som != 0) {
        push(&st->som_rtr, (double)(t - st->pend_som));
        st->pend_som = 0;
    }
    if (ef && (w == PIO_EF_ACK || w == PIO_EF_NAK) && st->pend_eom != 0) {
        push(&st->eom_ack, (double)(t - st->pend_eom));
        st->pend_eom = 0;
    }
    if (!ef && st->pend_rtr != 0) {
        push(&st->rtr_data, (double)(t - st->pend_rtr));
        st->pend_rtr = 0;
    }
    msg_buf_t *m = &st->ie_msg;
    if (ef && (w == PIO_EF_SOM || w == PIO_EF_SOTM)) {
        st->ie_open = true;
        st->ie_som_us = t;
        memset(m, 0, sizeof *m);
    } else if (!ef && st->ie_open) {
        if (m->n < MSG_MAX_WORDS) {
            m->w[m->n++] = w;
        }
    } else if (ef && w == PIO_EF_EOM && st->ie_open) {
        st->ie_open = false;
        uint8_t type = m->n ? (uint8_t)(m->w[0] >> 8) : 0;
        if (type == MSG_TYPE_ATTITUDE && msg_check_frame(m, type) == 0) {
            per_add(&st->att, st->ie_som_us, m);
        } else if (type == MSG_TYPE_NAV && msg_check_frame(m, type) == 0) {
            per_add(&st->nav, st->ie_som_us, m);
        }
    } else if (ef && (w == PIO_EF_ATTN1)) {
        st->ie_open = false;
    }
}

/* One line of insmon's log. */
static void on_line(stats_t *st, const char *line)
{
    if (line[0] == '#' || line[0] == '\n') {
        return;
    }
    unsigned long long t;
    char dir[8], kind[8];
    unsigned val;
    int n = sscanf(line, "%llu %7s %7s %x", &t, dir, kind, &val);
    if (n < 4) {
        return;
    }
    st->lines++;
    if (st->t_first == 0) {
        st->t_first = t;
    }
    st->t_last = t;
    bool ie = strcmp(dir, "I>E") == 0;
    if (strcmp(kind, "BAD") == 0) {
        /* "BAD <n>": sscanf read n as hex; read it again as decimal */
        unsigned long long nb = 0;
        const char *p = strstr(line, "BAD");
        if (p != NULL) {
            nb = strtoull(p + 3, NULL, 10);
        }
        if (ie) {
            st->bad_ie += nb;
        } else {
            st->bad_ei += nb;
        }
        return;
    }
    st->words++;
    on_word(st, t, ie, strcmp(kind, "EF") == 0, (uint16_t)val);
}

static const char *const k_lat_name[3] = {"som_rtr", "eom_ack", "rtr_data"};
static const char *const k_lat_text[3] = {"SOM -> RTR", "EOM -> ACK", "RTR -> first data word"};

/* --kv: key=value lines */
static void print_kv(stats_t *st, double span_s)
{
    per_t *per[2] = {&st->att, &st->nav};
    series_t *lat[3] = {&st->som_rtr, &st->eom_ack, &st->rtr_data};
    printf("span_s=%.3f\nwords=%llu\nbad_bytes_ec_to_ins=%llu\nbad_bytes_ins_to_ec=%llu\n",
           span_s, st->words, st->bad_ei, st->bad_ie);
    for (int i = 0; i < 2; i++) {
        per_t *p = per[i];
        double m = mean(&p->period_ms);
        printf("%s_msgs=%u\n%s_retrans=%u\n%s_gaps=%u\n%s_periods=%zu\n", p->name, p->msgs,
               p->name, p->retrans, p->name, p->gaps, p->name, p->period_ms.n);
        printf("%s_period_mean_ms=%.4f\n%s_period_mean_error_pct=%.5f\n", p->name, m,
               p->name, (m - p->nominal_ms) / p->nominal_ms * 100.0);
        printf("%s_dev_p50_ms=%.4f\n%s_dev_p99_ms=%.4f\n%s_dev_max_ms=%.4f\n", p->name,
               pct(&p->dev_ms, 50), p->name, pct(&p->dev_ms, 99), p->name,
               pct(&p->dev_ms, 100));
    }
    for (int i = 0; i < 3; i++) {
        printf("%s_n=%zu\n%s_p50_us=%.0f\n%s_p99_us=%.0f\n%s_max_us=%.0f\n", k_lat_name[i],
               lat[i]->n, k_lat_name[i], pct(lat[i], 50), k_lat_name[i], pct(lat[i], 99),
               k_lat_name[i], pct(lat[i], 100));
    }
}

/* the text form */
static void print_text(stats_t *st, const char *path, double span_s)
{
    per_t *per[2] = {&st->att, &st->nav};
    series_t *lat[3] = {&st->som_rtr, &st->eom_ack, &st->rtr_data};
    printf("%s: %.1f s, %llu words, bytes discarded EC->INS %llu, INS->EC %llu\n", path,
           span_s, st->words, st->bad_ei, st->bad_ie);
    for (int i = 0; i < 2; i++) {
        per_t *p = per[i];
        double m = mean(&p->period_ms);
        printf("  %s period: %u msgs, %zu intervals, mean %.4f ms (error %+.5f %%), "
               "|dev| p50 %.4f p99 %.4f max %.4f ms, gaps %u, retransmissions %u\n",
               p->name, p->msgs, p->period_ms.n, m, (m - p->nominal_ms) / p->nominal_ms * 100,
               pct(&p->dev_ms, 50), pct(&p->dev_ms, 99), pct(&p->dev_ms, 100), p->gaps,
               p->retrans);
    }
    for (int i = 0; i < 3; i++) {
        printf("  %-22s n=%zu p50 %.0f us, p99 %.0f us, max %.0f us\n", k_lat_text[i],
               lat[i]->n, pct(lat[i], 50), pct(lat[i], 99), pct(lat[i], 100));
    }
}

int main(int argc, char **argv)
{
    bool kv = false;
    const char *path = NULL;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--kv") == 0) {
            kv = true;
        } else if (path == NULL) {
            path = argv[i];
        } else {
            path = NULL;
            break;
        }
    }
    if (path == NULL) {
        fprintf(stderr, "usage: link_stats [--kv] INSMON_LOG\n");
        return 2;
    }
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        perror(path);
        return 1;
    }
    static stats_t st = {.att = {.name = "att", .nominal_ms = 61.44},
                         .nav = {.name = "nav", .nominal_ms = 983.04}};
    char line[512];
    while (fgets(line, sizeof line, f) != NULL) {
        on_line(&st, line);
    }
    fclose(f);
    if (st.lines == 0) {
        fprintf(stderr, "link_stats: %s: no words\n", path);
        return 1;
    }
    double span_s = (double)(st.t_last - st.t_first) / 1e6;
    if (kv) {
        print_kv(&st, span_s);
    } else {
        print_text(&st, path, span_s);
    }
    per_t *per[2] = {&st.att, &st.nav};
    series_t *lat[3] = {&st.som_rtr, &st.eom_ack, &st.rtr_data};
    for (int i = 0; i < 2; i++) {
        free(per[i]->period_ms.v);
        free(per[i]->dev_ms.v);
    }
    for (int i = 0; i < 3; i++) {
        free(lat[i]->v);
    }
    return 0;
}
