/* ecsim_ec_inject.c - the scripted faults (parsed by ecsim_fault.c) as the
 * EC carries them out: those by transfer number (@N), asked for by the
 * machines, and those by time (@T), fired by ecsim_ec_tick(). */
#include <string.h>

#include "ecsim_ec.h"

/* The index fault of this kind covering transfer no, if any. */
ecsim_fault_t *ec_index_fault(ecsim_t *ec, ecsim_fault_kind_t kind, uint32_t no)
{
    for (int i = 0; i < ec->nfaults; i++) {
        ecsim_fault_t *f = &ec->fault[i];
        if (f->kind == kind && f->by_index && no >= f->index &&
            (no - f->index) % f->stride == 0 && (no - f->index) / f->stride < f->count) {
            f->fired++;
            ec->faults_injected++;
            return f;
        }
    }
    return NULL;
}

/* A select data the INS must refuse (badtype, badcount, badpattern: NAK
 * expected) or never gets whole (stall: 3 words, then nothing). */
static void send_bad_select(ecsim_t *ec, ecsim_fault_kind_t kind, uint64_t now)
{
    ecsim_xfer_t x;
    memset(&x, 0, sizeof x);
    x.purpose = OT_BAD;     /* no selection of ours: the INS never takes it */
    x.ef = PIO_EF_SOM;
    msg_build_select(&x.m, ec->sel_in_force);
    if (kind == ECF_STALL) {
        x.stall = true;
        x.what = "select data (stalled after 3 words)";
    } else {
        x.expect_nak = true;
        if (kind == ECF_BADTYPE) {
            x.m.w[0] = 0x0704;          /* no such type */
            x.what = "select data (header type 0x07)";
        } else if (kind == ECF_BADCOUNT) {
            x.m.w[0] = 0x0505;          /* says 5 words, 4 sent */
            x.what = "select data (header count 5)";
        } else {
            x.m.w[1] = 0xAAAB;
            x.what = "select data (test word 0xAAAB)";
        }
    }
    ec_out_submit(ec, &x, now);
}

/* garbage: bytes that never form a frame (the shadow keeps ours whole);
 * rawgarbage: anything, line codes included - it may form frames and
 * break transfers; the shadow follows, so our own frames stay whole.
 * Dropped (and counted) over the queue's soft cap. */
static void send_garbage(ecsim_t *ec, const ecsim_fault_t *f)
{
    if (ecsim_link_pending(ec->link) > ECSIM_QUEUE_SOFT_CAP) {
        ec->link->tx_dropped += f->count;
        return;
    }
    if (f->kind == ECF_GARBAGE) {
        for (uint32_t i = 0; i < f->count; i++) {
            ec_queue_garbage_byte(ec, (uint8_t)ec_rnd(ec));
        }
        ec_shadow_flush(ec);
        return;
    }
    for (uint32_t i = 0; i < f->count; i++) {
        uint8_t b = (uint8_t)ec_rnd(ec);
        pio_kind_t k;
        uint16_t w;
        (void)pio_dec_push(&ec->shadow, b, &k, &w);
        ec_queue_raw(ec, &b, 1);
    }
    ec->rawgarbage_bytes += f->count;
}

void ec_fire(ecsim_t *ec, ecsim_fault_t *f, uint64_t now)
{
    f->fired++;
    ec->faults_injected++;
    if (f->fired <= 3 || f->t1_s < 0) {
        ec_note(ec, now, "fault %s%s", f->text,
                f->fired == 3 && f->t1_s >= 0 ? " (and so on)" : "");
    }
    switch (f->kind) {
    case ECF_ATTN1:
        ec_send_ef(ec, PIO_EF_ATTN1);
        ec_in_abort(ec);
        if (ec->out != O_IDLE) {
            ec->out = O_IDLE;
            ec_out_next(ec, now);
        }
        break;
    case ECF_BADTYPE:
    case ECF_BADCOUNT:
    case ECF_BADPATTERN:
    case ECF_STALL: send_bad_select(ec, f->kind, now); break;
    case ECF_BADTEST:
        ec_enable_start(ec, now, false, true);
        break;
    case ECF_GARBAGE:
    case ECF_RAWGARBAGE: send_garbage(ec, f); break;
    case ECF_HALFFRAME: {
        static const uint8_t half[2] = {PIO_LINE_DATA, 0xAA};
        ec_shadow_flush(ec);
        ec_queue_garbage_byte(ec, half[0]);
        ec_queue_garbage_byte(ec, half[1]);
        break;
    }
    case ECF_FLOOD:
        ec->pending_flood += f->count;
        break;
    case ECF_EFFLOOD:
        for (uint32_t i = 0; i < f->count; i++) {
            ec_send_word(ec, PIO_EF, (uint16_t)(0x0200u | (i & 0xFFu)));
        }
        ec->flood_words += f->count;
        break;
    case ECF_ATTN2:
        ec_enable_start(ec, now, true, false);
        break;
    case ECF_ATTN4:
        ec_send_ef(ec, PIO_EF_ATTN4);
        ec_go_disabled(ec, now);
        if (f->reenable_s >= 0) {
            ec->reenable_at_ns = now + (uint64_t)(f->reenable_s * 1e9);
        }
        break;
    case ECF_SELECT0:
        ec_submit_select(ec, 0, OT_SELECT, now);
        if (f->reenable_s >= 0) {
            ec->reenable_at_ns = now + (uint64_t)(f->reenable_s * 1e9);
        }
        break;
    case ECF_SELECT:
        ec_submit_select(ec, f->sel, OT_SELECT, now);
        break;
    case ECF_SOTM:
        ec_enable_start(ec, now, false, false);
        break;
    default:
        break;
    }
}

void ec_flood(ecsim_t *ec)
{
    /* stray data words: only between our own transfers, never inside one */
    if (ec->pending_flood == 0 || ec->out != O_IDLE) {
        return;
    }
    uint32_t n = ec->pending_flood < 4096u ? ec->pending_flood : 4096u;
    for (uint32_t i = 0; i < n; i++) {
        ec_send_word(ec, PIO_DATA, (uint16_t)ec_rnd(ec));
    }
    ec->pending_flood -= n;
    ec->flood_words += n;
}
