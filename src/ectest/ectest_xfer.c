/* ectest_xfer.c - the acceptance run's transfers (ectest_int.h), rebuilt
 * from the protocol's time-tagged events (proto_test_take): an output
 * attempt of the INS (SOM, RTR, words + EOM, the answer, its end), an input
 * transfer of the EC (SOM/SOTM, RTR, EOM, the INS's verdict), each handed,
 * finished, to the duties' judge and to the case running; and the frame's
 * clock and hold-ups. Frame context. */
#include "ectest.h"

#include <errno.h>
#include <string.h>

#include "alert.h"
#include "msg.h"
#include "pio.h"
#include "pio_frame.h"
#include "port_crit.h"
#include "proto.h"
#include "txt.h"

#include "ectest_int.h"

static uint64_t clock_now(uint64_t frame)
{
    return ect_run.cfg.now_us != NULL ? ect_run.cfg.now_us(ect_run.cfg.ctx) : frame * PROTO_FRAME_US;
}

/* ---- the transfers, rebuilt from the events ---- */

static void in_end(uint8_t how, uint64_t t)
{
    if (ect_run.i.st == XI_NONE) {
        return;
    }
    ect_run.i.end = how;
    ect_run.i.t_end = t;
    ect_run.i.st = XI_NONE;
    xin_t done = ect_run.i;
    ect_duty_in(&done);
    ce_t e = {.kind = CE_IN, .i = &done, .t = t};
    ect_dispatch(&e);
}

static void on_tx(const proto_event_t *ev, uint64_t t)
{
    switch (ev->word) {
    case PIO_EF_SOM:
    case PIO_EF_SOTM:   /* the INS's output starts */
        (void)memset(&ect_run.o, 0, sizeof ect_run.o);
        ect_run.o.open = true;
        ect_run.o.no = ++ect_run.out_no;
        ect_run.o.type = ev->type;
        ect_run.o.attempt = ev->attempt;
        ect_run.o.fault_armed = ev->arg;
        ect_run.o.t_som = t;
        ect_run.o.t_ask = t;
        break;
    case PIO_EF_EOM:        /* (after the RTR to the open attempt's SOM) */
        ect_run.o.eom = true;
        ect_run.o.t_eom = t;
        ect_run.o.t_ask = t;
        ect_run.o.fault = ev->arg;
        break;
    case PIO_EF_RTR:        /* (only to a SOM/SOTM the INS took: rx_start) */
        ect_run.i.st = XI_OPEN;
        ect_run.i.t_rtr = t;
        break;
    case PIO_EF_NAK:
        if (ect_run.i.st == XI_WAIT_RTR) {
            in_end(XIN_REFUSED, t);
        }
        break;
    case PIO_EF_ATTN1:
        if (ect_run.i.st == XI_OPEN) {
            in_end(XIN_TIMEOUT, t);
        }
        break;
    default:
        break;
    }
}

/* the EC starts a transfer (SOM or SOTM) */
static void rx_start(uint16_t ef, bool withheld, uint64_t t)
{
    if (ef == PIO_EF_SOM &&
        ((withheld && ect_run.link != PROTO_ENABLED) || ect_run.link == PROTO_DISABLED)) {
        /* a SOM to a dropped or disabled link: the INS takes no transfer
         * from it, it is only a word said */
        return;
    }
    if (ect_run.i.st == XI_OPEN && ect_run.i.eom_withheld) {
        ect_run.restarts_provoked++;
    }
    in_end(XIN_ABANDONED, t);
    (void)memset(&ect_run.i, 0, sizeof ect_run.i);
    ect_run.i.st = XI_WAIT_RTR;
    ect_run.i.no = ++ect_run.in_no;
    ect_run.i.ef = ef;
    ect_run.i.t_start = t;
    if (withheld) {
        in_end(XIN_NO_RTR, t);
    }
}

/* An answer the INS counts as a protocol ect_error (4.7: RTR, ACK or NAK with
 * no transfer of its own awaiting it), as the transfers rebuilt here see
 * it: after a hold-up, answers to transfers the INS gave up meanwhile. */
static bool unexpected(uint16_t ef)
{
    switch (ef) {
    case PIO_EF_RTR: return !(ect_run.o.open && !ect_run.o.rtr);
    case PIO_EF_ACK: return !(ect_run.o.open && ect_run.o.eom);
    case PIO_EF_NAK: return !ect_run.o.open;
    default: return false;
    }
}

static void on_rx(const proto_event_t *ev, uint64_t t)
{
    bool withheld = ev->arg != 0u;
    if (!withheld && ect_run.link != PROTO_DISABLED && unexpected(ev->word)) {
        ect_run.unexpected++;
        ect_run.unexpected_held += ect_held_up(t - STALL_WINDOW_US, t) ? 1u : 0u;
    }
    switch (ev->word) {
    case PIO_EF_RTR:
        if (ect_run.o.open && !ect_run.o.rtr) {
            ect_run.o.rtr = true;
            ect_run.o.t_rtr = t;
        }
        break;
    case PIO_EF_ACK:
    case PIO_EF_NAK:
        if (ect_run.o.open) {         /* (the first answer ends the transfer) */
            ect_run.o.ans = ev->word;
            ect_run.o.ans_withheld = withheld;
            ect_run.o.t_ans = t;
        }
        break;
    case PIO_EF_ATTN1:
        if (ect_run.o.open) {
            ect_run.o.ans = PIO_EF_ATTN1;
            ect_run.o.t_ans = t;
        }
        in_end(XIN_ABANDONED, t);   /* (nothing open while the link is dropped) */
        break;
    case PIO_EF_SOM:
    case PIO_EF_SOTM:
        rx_start(ev->word, withheld, t);
        break;
    case PIO_EF_EOM:
        if (ect_run.i.st == XI_OPEN) {
            ect_run.i.eom = true;
            ect_run.i.t_eom = t;
            ect_run.i.eom_withheld = withheld;
        }
        break;
    case PIO_EF_ATTN2:
    case PIO_EF_ATTN4:
        in_end(XIN_ABANDONED, t);
        break;
    default:
        break;
    }
    ce_t e = {.kind = CE_RX, .word = ev->word, .withheld = withheld, .t = t};
    ect_dispatch(&e);
}

/* (an input the INS judged was opened by a SOM/SOTM it took: ect_run.i) */
static void on_in_end(const proto_event_t *ev, uint64_t t)
{
    ect_run.i.eom = true;         /* its time: the RX EOM before */
    ect_run.i.alert = ev->alert;
    ect_run.i.type = ev->type;
    ect_run.i.n = ev->n;
    ect_run.i.id = ev->word;
    if (ev->arg == (unsigned)PROTO_IN_ACK && ev->type == (unsigned)MSG_TYPE_SELECT) {
        ect_run.sel = ev->word;
        ect_run.sel_t = t;
    }
    in_end(ev->arg, t);
}

static void on_event(const proto_event_t *ev)
{
    uint64_t t = ev->t_us;
    switch (ev->ev) {
    case PROTO_EV_TX:
        on_tx(ev, t);
        return;
    case PROTO_EV_RX:
        on_rx(ev, t);
        return;
    case PROTO_EV_IN_END:
        on_in_end(ev, t);
        return;
    case PROTO_EV_OUT_END: {  /* (of the attempt whose SOM opened ect_run.o) */
        ect_run.o.open = false;
        ect_run.o.end = ev->arg;
        ect_run.o.t_end = t;
        xout_t done = ect_run.o;
        ect_duty_out(&done);
        ce_t e = {.kind = CE_OUT, .o = &done, .t = t};
        ect_dispatch(&e);
        return;
    }
    case PROTO_EV_LINK: {
        /* an input transfer open goes on: the EC's SOTM itself takes the
         * link DOWN before its transfer opens */
        ect_run.link = (proto_link_t)ev->word;
        if (ect_run.link != PROTO_ENABLED) {
            ect_run.sel = 0;
        } else {
            ect_run.ever_enabled = true;
        }
        ce_t e = {.kind = CE_LINK, .word = ev->word, .t = t};
        ect_dispatch(&e);
        return;
    }
    default:
        return;
    }
}

/* The frame's clock (ectest_frame, every frame but the first): its time,
 * the longest gap between frames, the recent lateness and hold-ups. */
void ect_frame_clock(uint64_t frame)
{
    ect_run.frame = frame;
    ect_run.last_now = ect_run.now;
    ect_run.now = clock_now(frame);
    if (!ect_run.started) {
        return;
    }
    uint64_t gap = ect_run.now - ect_run.last_now;
    if (gap > ect_run.scratch.max_gap_us) {
        ect_run.scratch.max_gap_us = gap;
    }
    if (gap > ect_run.run_max_gap_us) {
        ect_run.run_max_gap_us = gap;
    }
    unsigned g = ect_run.ngaps++ % GAP_RING;
    ect_run.gaps[g].t = ect_run.now;
    ect_run.gaps[g].late_us = gap > PROTO_FRAME_US ? (uint32_t)(gap - PROTO_FRAME_US) : 0u;
    if (gap > STALL_US) {
        unsigned k = ect_run.nstall++ % STALL_RING;
        ect_run.stall[k].from = ect_run.last_now;
        ect_run.stall[k].to = ect_run.now;
    }
}

/* The protocol's events since the last frame, each to the transfers it
 * belongs to (and on to the case running); events lost make the case an
 * ERROR. */
void ect_take_events(void)
{
    proto_event_t batch[EV_BATCH];
    uint32_t lost = 0;
    unsigned n;
    do {
        uint32_t l = 0;
        n = proto_test_take(batch, EV_BATCH, &l);
        lost += l;
        for (unsigned k = 0; k < n && !ect_run.finished_all; k++) {
            on_event(&batch[k]);
        }
    } while (n == EV_BATCH && !ect_run.finished_all);
    if (lost != 0u && !ect_run.finished_all) {
        char msg[ECTEST_MSG_LEN] = "";
        txt_buf_t m = ect_sb_of(msg, sizeof msg);
        txt_put_u(&m, lost, 1u);
        txt_put_s(&m, " protocol events lost (the log was full): the evidence is incomplete");
        ect_error(msg, ect_run.now);
    }
}
