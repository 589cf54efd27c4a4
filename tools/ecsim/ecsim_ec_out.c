/* ecsim_ec_out.c - the EC's output machine (EC -> INS): SOTM + test message
 * (enabling) and SOM + select data, each with one retransmission after a
 * NAK or a T_RESP expiry, like interface.md 4.2; and the INS's answers to
 * it (RTR, ACK, NAK, ATTN1). */
#include <string.h>

#include "ecsim_ec.h"

/* ecsim waits this much beyond its T_RESP for the INS's answer before it
 * tries again: "not sooner than T_RESP" as the INS measures it, from the
 * moment it read our word to the moment it reads the next, whatever the
 * link's delivery jitter (tens of us on a pty; the INS's acceptance run
 * allows nothing, docs/ec-acceptance.md, ins_silent) */
#define RETRY_MARGIN_NS 500000u

static void out_start(ecsim_t *ec, uint64_t now)
{
    ec_send_ef(ec, ec->cur.ef);
    ec->out = O_WAIT_RTR;
    ec->out_t_ef_ns = now;
    ec->out_deadline_ns = now + ec->t_resp_ns + RETRY_MARGIN_NS;
}

void ec_out_next(ecsim_t *ec, uint64_t now)
{
    if (ec->out != O_IDLE || ec->nqueue == 0) {
        return;
    }
    ec->cur = ec->queue[0];
    memmove(ec->queue, ec->queue + 1, (size_t)(ec->nqueue - 1) * sizeof ec->queue[0]);
    ec->nqueue--;
    ec->attempt = 0;
    out_start(ec, now);
}

void ec_out_submit(ecsim_t *ec, const ecsim_xfer_t *x, uint64_t now)
{
    if (ec->nqueue == ECSIM_OUT_QUEUE) {
        ec->out_queue_full++;
        ec_warn(ec, now, "output queue full: %s not sent", x->what);
        return;
    }
    ec->queue[ec->nqueue++] = *x;
    ec_out_next(ec, now);
}

void ec_out_abort(ecsim_t *ec)
{
    ec->out = O_IDLE;
    ec->nqueue = 0;
}

static void out_done(ecsim_t *ec, uint64_t now, bool nak)
{
    ecsim_xfer_t x = ec->cur;
    ec->out = O_IDLE;
    if (!nak) {
        ec->acks_received++;
    }
    if (x.expect_nak) {
        if (nak) {
            ec->naks_expected++;
            ec_note(ec, now, "<- NAK of the scripted bad %s, as expected", x.what);
        } else {
            ec->unexpected_acks++;
            ec_warn(ec, now, "the INS ACKed a bad %s", x.what);
        }
        if (x.purpose == OT_TEST) {
            ec_enable_retry_later(ec, now);   /* the INS stays DOWN: try again */
            return;
        }
    } else if (x.purpose == OT_TEST) {
        ec_set_state(ec, EC_UP, now);
        ec->got_ins_test = false;
    } else if (x.purpose == OT_SELECT) {
        bool changed = x.sel != ec->sel_in_force;
        ec->sel_in_force = x.sel;
        ec->sel_time_ns = now;
        ec->last_msg_ns = now;
        ec_note(ec, now, "<- ACK of select data 0x%04X%s", x.sel,
                changed ? "" : " (same selection)");
        if (x.sel == 0) {
            ec_go_disabled(ec, now);
            return;
        }
        if (changed) {
            ec_periods_break(ec);  /* the INS counts periods from the new selection */
        }
    }
    ec_out_next(ec, now);
}

/* A NAK or a T_RESP expiry of the transfer open. */
void ec_out_failed(ecsim_t *ec, uint64_t now, const char *why)
{
    if (ec->cur.purpose == OT_TEST) {
        ec_warn(ec, now, "enabling failed (%s): trying again in 1 s", why);
        ec->enable_failures++;
        ec_enable_retry_later(ec, now);
        return;
    }
    if (ec->attempt == 0) {
        ec->attempt = 1;
        ec->cur.stall = false;      /* a scripted stall is the first attempt's only */
        ec->ec_retransmissions++;
        ec_warn(ec, now, "%s: %s retransmitted", why, ec->cur.what);
        out_start(ec, now);
        return;
    }
    ec->drops++;
    ec_warn(ec, now, "%s again: %s dropped", why, ec->cur.what);
    ec->out = O_IDLE;
    ec_out_next(ec, now);
}

static void resp_time(ecsim_t *ec, uint64_t now)
{
    double ms = (double)(now - ec->out_t_ef_ns) / 1e6;
    if (ms > ec->resp_max_ms) {
        ec->resp_max_ms = ms;
    }
}

/* An answer (RTR, ACK, NAK, ATTN1) the output machine is not waiting for.
 * While DOWN it is a stale word of an earlier session (a peer that went
 * away and came back), ignored; otherwise a protocol error. */
static bool unexpected_answer(ecsim_t *ec)
{
    if (ec->state == EC_DOWN || ec->state == EC_DISABLED) {
        ec->ignored_words++;
        return false;
    }
    ec->protocol_errors++;
    return true;
}

void ec_on_rtr(ecsim_t *ec, uint64_t now)
{
    if (ec->out != O_WAIT_RTR) {
        if (!unexpected_answer(ec)) {
            return;
        }
        ec_warn(ec, now, "RTR with nothing awaiting it");
        return;
    }
    resp_time(ec, now);
    if (ec->cur.stall) {
        /* the scripted stall: the words stop; our own timer waits long
         * enough for the INS's T_RESP to run out first (its ATTN1) */
        for (unsigned i = 0; i < 3u && i < ec->cur.m.n; i++) {
            ec_send_word(ec, PIO_DATA, ec->cur.m.w[i]);
        }
        ec->out = O_WAIT_ACK;
        ec->out_t_ef_ns = now;
        ec->out_deadline_ns = now + 10u * ec->t_resp_ns;
        return;
    }
    for (unsigned i = 0; i < ec->cur.m.n; i++) {
        ec_send_word(ec, PIO_DATA, ec->cur.m.w[i]);
    }
    ec_send_ef(ec, PIO_EF_EOM);
    ec->out = O_WAIT_ACK;
    ec->out_t_ef_ns = now;
    ec->out_deadline_ns = now + ec->t_resp_ns + RETRY_MARGIN_NS;
}

void ec_on_ack(ecsim_t *ec, uint64_t now)
{
    if (ec->out != O_WAIT_ACK) {
        if (!unexpected_answer(ec)) {
            return;
        }
        ec_warn(ec, now, "ACK with nothing awaiting it");
        return;
    }
    resp_time(ec, now);
    out_done(ec, now, false);
}

void ec_on_nak(ecsim_t *ec, uint64_t now)
{
    if (ec->out == O_IDLE) {
        if (!unexpected_answer(ec)) {
            return;
        }
        ec_warn(ec, now, "NAK with nothing awaiting it");
        return;
    }
    resp_time(ec, now);
    ec->naks_received++;
    if (ec->cur.expect_nak) {
        out_done(ec, now, true);
        return;
    }
    if (ec->out == O_WAIT_RTR && ec->cur.ef == PIO_EF_SOM) {
        /* 4.1: a SOM is refused at once unless communications are enabled */
        ec_warn(ec, now, "the INS refused SOM (not ENABLED): enabling again");
        ec_enable_start(ec, now, false, false);
        return;
    }
    ec_out_failed(ec, now, "NAK received");
}

void ec_on_attn1(ecsim_t *ec, uint64_t now)
{
    /* the INS times out only on its input, which opens with its RTR: before
     * the words of ours it waits for, an ATTN1 is not about us */
    if (ec->out != O_WAIT_ACK) {
        if (unexpected_answer(ec)) {
            ec_warn(ec, now, "ATTN1 with no transfer of ours awaiting it");
        }
        return;
    }
    ec->attn1_received++;
    ec_warn(ec, now, "ATTN1 from the INS: it timed out on our transfer");
    /* it abandoned its input, our output; a transfer of its own toward us
     * goes on (the INS keeps it open) */
    if (ec->cur.purpose == OT_TEST) {
        ec_enable_retry_later(ec, now);
    } else {
        /* not delivered (2): sent again once, as after a NAK (4.2 mirrored) */
        ec_out_failed(ec, now, "ATTN1 from the INS");
    }
}
