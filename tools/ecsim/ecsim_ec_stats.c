/* ecsim_ec_stats.c - the period statistics of the periodic messages, the
 * exit status and the summary (key=value lines, docs/ecsim.md). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ecsim_ec.h"

void ec_period_init(ecsim_period_t *p, double nominal_ms)
{
    memset(p, 0, sizeof *p);
    p->nominal_ms = nominal_ms;
}

static void period_break(ecsim_period_t *p)
{
    p->have_last = false;
}

void ec_period_add(ecsim_period_t *p, uint64_t t_ns)
{
    if (p->have_last) {
        double dt = (double)(t_ns - p->last_ns) / 1e6;
        long k = lround(dt / p->nominal_ms);
        if (k >= 2) {
            p->gaps += (uint32_t)(k - 1);
        } else {
            double dev = fabs(dt - p->nominal_ms);
            p->n++;
            p->sum_ms += dt;
            if (dev > p->max_dev_ms) {
                p->max_dev_ms = dev;
            }
            if (p->ndev == p->capdev) {
                size_t cap = p->capdev ? p->capdev * 2 : 1024;
                double *d = realloc(p->dev_ms, cap * sizeof *d);
                if (d == NULL) {
                    fprintf(stderr, "ecsim: out of memory\n");
                    exit(1);
                }
                p->dev_ms = d;
                p->capdev = cap;
            }
            p->dev_ms[p->ndev++] = dev;
        }
    }
    p->last_ns = t_ns;
    p->have_last = true;
}

static double period_p99(const ecsim_period_t *p)
{
    if (p->ndev == 0) {
        return 0.0;
    }
    double *d = malloc(p->ndev * sizeof *d);
    if (d == NULL) {
        return NAN;
    }
    memcpy(d, p->dev_ms, p->ndev * sizeof *d);
    double v = tl_pct(d, p->ndev, 99.0);
    free(d);
    return v;
}

void ec_periods_break(ecsim_t *ec)
{
    period_break(&ec->att);
    period_break(&ec->nav);
}

static double mean_ms(const ecsim_period_t *p)
{
    return p->n ? p->sum_ms / (double)p->n : 0.0;
}

typedef struct {
    bool bad;
    const char *why;
} ec_check_t;

int ecsim_ec_verdict(const ecsim_t *ec, char *why, size_t cap)
{
    bool scripted = false;
    for (int i = 0; i < ec->nfaults; i++) {
        scripted = scripted || ec->fault[i].kind != ECF_SELECT;
    }
    /* the enabling attempts that timed out before the first success do
     * not count: the INS was starting */
    const uint32_t timeouts = ec->ec_timeouts - ec->startup_timeouts;
    const uint32_t attempts = ec->enable_attempts - ec->startup_timeouts;
    const ec_check_t always[] = {
        {ec->enabled_count == 0, "the link was never enabled"},
        {ec->invalid_msgs != 0, "invalid messages received"},
        {ec->range_errors != 0, "values out of range"},
        {ec->dec.discarded != 0, "link errors (bytes discarded)"},
        {ec->protocol_errors != 0, "protocol errors"},
        {ec->words_while_disabled != 0, "words while disabled"},
        {ec->unexpected_acks != 0, "unexpected ACKs"},
    };
    const ec_check_t clean[] = {
        {ec->naks_sent != 0, "NAKs sent"},
        {ec->naks_received != 0, "NAKs received"},
        {timeouts != 0, "T_RESP timeouts"},
        {ec->attn1_received != 0, "ATTN1 received"},
        {ec->retransmissions_seen != 0, "retransmissions"},
        {ec->att.gaps + ec->nav.gaps != 0, "gaps in the message periods"},
        {ec->drops != 0, "messages dropped"},
        {ec->silences != 0, "the INS fell silent"},
        {ec->disconnects != 0, "the INS went away and came back"},
        {attempts > 1, "enabled more than once"},
        {ec->out_queue_full != 0, "the output queue was full"},
    };
    const char *r = NULL;
    for (size_t i = 0; r == NULL && i < sizeof always / sizeof always[0]; i++) {
        r = always[i].bad ? always[i].why : NULL;
    }
    for (size_t i = 0; !scripted && r == NULL && i < sizeof clean / sizeof clean[0]; i++) {
        r = clean[i].bad ? clean[i].why : NULL;
    }
    if (why != NULL && cap > 0) {
        snprintf(why, cap, "%s", r != NULL ? r : "");
    }
    return r != NULL ? 1 : 0;
}

int ecsim_ec_exit_status(const ecsim_t *ec)
{
    return ecsim_ec_verdict(ec, NULL, 0);
}

void ecsim_ec_summary(const ecsim_t *ec, FILE *f, uint64_t now)
{
    ecsim_state_t st = ec->ended ? ec->end_state : ec->state;
    uint16_t sel = ec->ended ? ec->end_sel : (ec->state == EC_ENABLED ? ec->sel_in_force : 0);
    double sel_s = ec->ended ? ec->end_sel_s
                   : sel != 0 ? (double)(now - ec->sel_time_ns) / 1e9 : 0.0;
    fprintf(f, "enabled=%d\n", ec->enabled_count > 0);
    fprintf(f, "enable_time_s=%.6f\n", ec->t_enabled_first_ns
            ? (double)(ec->t_enabled_first_ns - ec->t_first_sotm_ns) / 1e9 : -1.0);
    fprintf(f, "att_msgs=%u\n", ec->att_msgs);
    fprintf(f, "nav_msgs=%u\n", ec->nav_msgs);
    fprintf(f, "ts_msgs=%u\n", ec->ts_msgs);
    fprintf(f, "test_msgs=%u\n", ec->test_msgs);
    fprintf(f, "att_period_mean_ms=%.4f\n", mean_ms(&ec->att));
    fprintf(f, "att_period_max_dev_ms=%.4f\n", ec->att.max_dev_ms);
    fprintf(f, "att_period_p99_dev_ms=%.4f\n", period_p99(&ec->att));
    fprintf(f, "att_period_samples=%llu\n", (unsigned long long)ec->att.n);
    fprintf(f, "nav_period_mean_ms=%.4f\n", mean_ms(&ec->nav));
    fprintf(f, "nav_period_max_dev_ms=%.4f\n", ec->nav.max_dev_ms);
    fprintf(f, "nav_period_p99_dev_ms=%.4f\n", period_p99(&ec->nav));
    fprintf(f, "nav_period_samples=%llu\n", (unsigned long long)ec->nav.n);
    fprintf(f, "naks_sent=%u\n", ec->naks_sent);
    fprintf(f, "naks_received=%u\n", ec->naks_received);
    fprintf(f, "timeouts=%u\n", ec->ec_timeouts + ec->attn1_received);
    fprintf(f, "link_errors=%u\n", ec->dec.discarded);
    fprintf(f, "protocol_errors=%u\n", ec->protocol_errors);
    fprintf(f, "invalid_msgs=%u\n", ec->invalid_msgs);
    /* beyond the agreed keys */
    fprintf(f, "state=%s\n", ec_state_name(st));
    fprintf(f, "data_id=0x%04X\n", sel);
    fprintf(f, "select_time_s=%.6f\n", sel_s);
    fprintf(f, "enable_attempts=%u\n", ec->enable_attempts);
    fprintf(f, "enabled_count=%u\n", ec->enabled_count);
    fprintf(f, "enable_failures=%u\n", ec->enable_failures);
    fprintf(f, "startup_timeouts=%u\n", ec->startup_timeouts);
    fprintf(f, "gaps=%u\n", ec->att.gaps + ec->nav.gaps);
    fprintf(f, "retransmissions_seen=%u\n", ec->retransmissions_seen);
    fprintf(f, "ec_timeouts=%u\n", ec->ec_timeouts);
    fprintf(f, "attn1_received=%u\n", ec->attn1_received);
    fprintf(f, "ec_retransmissions=%u\n", ec->ec_retransmissions);
    fprintf(f, "drops=%u\n", ec->drops);
    fprintf(f, "naks_expected=%u\n", ec->naks_expected);
    fprintf(f, "unexpected_acks=%u\n", ec->unexpected_acks);
    fprintf(f, "range_errors=%u\n", ec->range_errors);
    fprintf(f, "silences=%u\n", ec->silences);
    fprintf(f, "disconnects=%u\n", ec->disconnects);
    fprintf(f, "words_while_disabled=%u\n", ec->words_while_disabled);
    fprintf(f, "ignored_words=%u\n", ec->ignored_words);
    fprintf(f, "words_rx=%llu\n", (unsigned long long)ec->words_rx);
    fprintf(f, "words_tx=%llu\n", (unsigned long long)ec->words_tx);
    fprintf(f, "garbage_bytes=%llu\n", (unsigned long long)ec->garbage_bytes);
    fprintf(f, "flood_words=%llu\n", (unsigned long long)ec->flood_words);
    fprintf(f, "rawgarbage_bytes=%llu\n", (unsigned long long)ec->rawgarbage_bytes);
    fprintf(f, "garbage_not_sent_bytes=%llu\n", (unsigned long long)ec->link->tx_dropped);
    fprintf(f, "last_anomaly_s=%.6f\n", ec->last_anomaly_ns
            ? (double)(ec->last_anomaly_ns - ec->t_start_ns) / 1e9 : -1.0);
    fprintf(f, "last_msg_s=%.6f\n", ec->last_msg_rx_ns
            ? (double)(ec->last_msg_rx_ns - ec->t_start_ns) / 1e9 : -1.0);
    fprintf(f, "faults_injected=%u\n", ec->faults_injected);
    fprintf(f, "resp_max_ms=%.4f\n", ec->resp_max_ms);
    fprintf(f, "exit=%d\n", ecsim_ec_exit_status(ec));
}

void ecsim_ec_free(ecsim_t *ec)
{
    free(ec->att.dev_ms);
    free(ec->nav.dev_ms);
    ec->att.dev_ms = ec->nav.dev_ms = NULL;
}
