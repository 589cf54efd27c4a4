/* ecsim_ec.c - the EC (the mirror image of the INS, interface.md 4): its
 * state, its log lines, and the entry points ecsim.c calls (ecsim.h):
 * start, connection, the timers and the scripted faults by time, shutdown.
 *
 * The EC is split along its seams, each file a part of one machine, all
 * sharing ecsim_ec.h:
 *   ecsim_ec_send.c    sending: every byte through a shadow of the INS's
 *                      frame decoder
 *   ecsim_ec_out.c     the output machine (EC -> INS) and the INS's answers
 *   ecsim_ec_enable.c  enabling and the selection
 *   ecsim_ec_in.c      the input machine (INS -> EC), the word dispatch
 *   ecsim_ec_check.c   validation, field ranges, what a message counts for
 *   ecsim_ec_stats.c   the period statistics, the exit status, the summary
 *   ecsim_ec_inject.c  the scripted faults as the EC carries them out
 *
 * Every byte ecsim sends also goes through a shadow of the INS's frame
 * decoder, so injected garbage never forms a frame and never eats a real
 * one: the INS must count exactly garbage_bytes link errors. */
#include <stdarg.h>
#include <stdio.h>

#include "ecsim_ec.h"

#define ENABLE_WATCHDOG_NS (1000 * NS_PER_MS) /* UP without ENABLED this long */
#define SETTLE_NS (100 * NS_PER_MS)           /* see ecsim_ec_connected */
#define MAX_WARNINGS 200u
#define MAX_FIRES_PER_TICK 1000

const char *ec_state_name(ecsim_state_t s)
{
    switch (s) {
    case EC_DOWN: return "DOWN";
    case EC_UP: return "UP";
    case EC_ENABLED: return "ENABLED";
    case EC_DISABLED: return "DISABLED";
    default: return "?";
    }
}

static double rel_s(const ecsim_t *ec, uint64_t now)
{
    return (double)(now - ec->t_start_ns) / 1e9;
}

/* Routine lines: stdout, unless --quiet. */
void ec_note(const ecsim_t *ec, uint64_t now, const char *fmt, ...)
{
    if (ec->quiet) {
        return;
    }
    va_list ap;
    va_start(ap, fmt);
    printf("%11.6f ", rel_s(ec, now));
    vprintf(fmt, ap);
    printf("\n");
    va_end(ap);
}

/* Anomalies: stderr, always (up to MAX_WARNINGS). */
void ec_warn(ecsim_t *ec, uint64_t now, const char *fmt, ...)
{
    ec->warnings++;
    ec->last_anomaly_ns = now;
    if (ec->warnings > MAX_WARNINGS) {
        if (ec->warnings == MAX_WARNINGS + 1) {
            fprintf(stderr, "ecsim: further warnings suppressed (see the summary)\n");
        }
        return;
    }
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "ecsim: %.6f ", rel_s(ec, now));
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, "\n");
    va_end(ap);
}

uint32_t ec_rnd(ecsim_t *ec)
{
    /* xorshift32: deterministic garbage, run after run */
    uint32_t x = ec->rng;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    ec->rng = x;
    return x;
}

void ec_set_state(ecsim_t *ec, ecsim_state_t s, uint64_t now)
{
    if (ec->state != s) {
        ec_note(ec, now, "link %s", ec_state_name(s));
    }
    ec->state = s;
    ec->t_state_ns = now;
}

void ecsim_ec_init(ecsim_t *ec)
{
    pio_dec_init(&ec->dec);
    pio_dec_init(&ec->shadow);
    ec->rng = 0x1234567u;
    ec->state = EC_DOWN;
    ec_period_init(&ec->att, 61.44);
    ec_period_init(&ec->nav, 983.04);
    for (int i = 0; i < ec->nfaults; i++) {
        if (ec->fault[i].kind == ECF_BADTEST && !ec->fault[i].by_time) {
            ec->badtest_attempts_left += ec->fault[i].count;
            ec->fault[i].fired = ec->fault[i].count;
            ec->faults_injected += ec->fault[i].count;
        }
    }
}

void ecsim_ec_connected(ecsim_t *ec, uint64_t now)
{
    pio_dec_init(&ec->shadow);
    ec_note(ec, now, "connected: %s", ec->link->desc);
    /* Enabling starts a little later: what the INS sent before we came is
     * drained meanwhile, and with a FIFO pair the INS opens ins2ec for
     * writing from its background, a few ms after we opened it for reading
     * (until then its answers would wait). */
    ec->retry_at_ns = now + SETTLE_NS;
}

void ecsim_ec_disconnected(ecsim_t *ec, uint64_t now)
{
    ec->disconnects++;
    ec_warn(ec, now, "the INS side went away; waiting for it to come back");
    ec_out_abort(ec);
    ec_in_abort(ec);
    ec_periods_break(ec);
    ec->retry_at_ns = 0;
    ec->reenable_at_ns = 0;
    ec_set_state(ec, EC_DOWN, now);
    /* a half-received frame of the old session is not part of the new one */
    pio_dec_init(&ec->dec);
}

void ecsim_ec_tick(ecsim_t *ec, uint64_t now)
{
    if (ec->in.open && now >= ec->in_deadline_ns) {
        tl_ec_in_abort(&ec->in);
        ec->ec_timeouts++;
        ec_warn(ec, now, "#%u: T_RESP expired after %u words: ATTN1", ec->in_no, ec->in.n);
        ec_send_ef(ec, PIO_EF_ATTN1);
    }
    if (ec->out != O_IDLE && now >= ec->out_deadline_ns) {
        ec->ec_timeouts++;
        if (ec->cur.purpose == OT_TEST && ec->t_enabled_first_ns == 0) {
            ec->startup_timeouts++;
        }
        ec_out_failed(ec, now, ec->out == O_WAIT_RTR ? "T_RESP expired awaiting RTR"
                                                  : "T_RESP expired awaiting ACK");
    }
    if (ec->retry_at_ns != 0 && now >= ec->retry_at_ns) {
        ec->retry_at_ns = 0;
        ec_enable_start(ec, now, false, false);
    }
    if (ec->reenable_at_ns != 0 && now >= ec->reenable_at_ns) {
        ec->reenable_at_ns = 0;
        ec_enable_start(ec, now, false, false);
    }
    if (ec->state == EC_UP && now - ec->t_state_ns > ENABLE_WATCHDOG_NS) {
        ec->enable_failures++;
        ec_warn(ec, now, "UP for 1 s but not enabled: enabling again");
        ec_enable_start(ec, now, false, false);
    }
    if (ec->state == EC_ENABLED && (ec->sel_in_force & MSG_SEL_VALID_MASK) != 0) {
        uint64_t limit = (ec->sel_in_force & MSG_SEL_ATTITUDE) ? 500 * NS_PER_MS
                                                                : 5 * NS_PER_S;
        if (now - ec->last_msg_ns > limit) {
            ec->silences++;
            ec_warn(ec, now, "no message from the INS for %.1f s: enabling again",
                    (double)(now - ec->last_msg_ns) / 1e9);
            ec_enable_start(ec, now, false, false);
        }
    }
    if (ec->t_enabled_first_ns != 0) {
        double rel = (double)(now - ec->t_enabled_first_ns) / 1e9;
        for (int i = 0; i < ec->nfaults; i++) {
            ecsim_fault_t *f = &ec->fault[i];
            int fires = 0;
            while (f->by_time && !f->done && rel >= f->next_s && fires < MAX_FIRES_PER_TICK) {
                ec_fire(ec, f, now);
                fires++;
                if (f->t1_s < 0) {
                    f->done = true;
                } else {
                    f->next_s += f->every_s;
                    if (f->next_s > f->t1_s + 1e-9) {
                        f->done = true;
                    }
                }
            }
        }
    }
    ec_flood(ec);
}

uint64_t ecsim_ec_next_event(const ecsim_t *ec, uint64_t now)
{
    uint64_t t = now + 10 * NS_PER_MS;
#define EARLIER(x) do { if ((x) != 0 && (x) < t) { t = (x); } } while (0)
    if (ec->in.open) {
        EARLIER(ec->in_deadline_ns);
    }
    if (ec->out != O_IDLE) {
        EARLIER(ec->out_deadline_ns);
    }
    EARLIER(ec->retry_at_ns);
    EARLIER(ec->reenable_at_ns);
    if (ec->t_enabled_first_ns != 0) {
        for (int i = 0; i < ec->nfaults; i++) {
            const ecsim_fault_t *f = &ec->fault[i];
            if (f->by_time && !f->done) {
                EARLIER(ec->t_enabled_first_ns + (uint64_t)(f->next_s * 1e9));
            }
        }
    }
#undef EARLIER
    return t < now ? now : t;
}

void ecsim_ec_shutdown(ecsim_t *ec, uint64_t now)
{
    ec->ended = true;
    ec->end_state = ec->state;
    ec->end_sel = ec->state == EC_ENABLED ? ec->sel_in_force : 0;
    ec->end_sel_s = ec->end_sel != 0 ? (double)(now - ec->sel_time_ns) / 1e9 : 0.0;
    if (ec->state == EC_UP || ec->state == EC_ENABLED) {
        ec_note(ec, now, "-> ATTN4 (end of the run)");
        ec_send_ef(ec, PIO_EF_ATTN4);
        ec_go_disabled(ec, now);
    }
}
