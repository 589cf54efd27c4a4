/* ectest_judge.c - the acceptance run's verdicts (ectest_int.h): what a
 * transfer shows, the verdict of a case with its evidence and figures, the
 * host's hold-ups that leave a transfer unjudged, the EC's duties over the
 * whole run (conduct), and the text of it all without stdio. Frame
 * context. */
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

/* ---- text without stdio ---- */

/* a writer that goes on after what p holds (evidence, figures, messages) */
txt_buf_t ect_sb_of(char *p, size_t cap)
{
    txt_buf_t b;
    txt_buf_append(&b, p, cap);
    return b;
}

void ect_sb_hex(txt_buf_t *b, uint16_t v)
{
    static const char k_hex[] = "0123456789ABCDEF";
    char t[7] = {'0', 'x', k_hex[v >> 12], k_hex[(v >> 8) & 15u], k_hex[(v >> 4) & 15u],
                 k_hex[v & 15u], '\0'};
    txt_put_s(b, t);
}

/* v with `digits` (1 to 6) decimals of fraction, from an integer in
 * 10^-digits units */
void ect_sb_fixed(txt_buf_t *b, uint64_t v, unsigned digits)
{
    uint64_t scale = 1;
    for (unsigned i = 0; i < digits; i++) {
        scale *= 10u;
    }
    txt_put_u(b, v / scale, 1u);
    txt_put_c(b, '.');
    txt_put_u(b, v % scale, digits);
}

/* since the run started (every event is recorded after its first frame) */
uint64_t ect_rel(uint64_t t)
{
    return t - ect_run.t0;
}

/* a time tag: seconds since the run started, to the microsecond */
void ect_sb_tt(txt_buf_t *b, uint64_t t)
{
    ect_sb_fixed(b, ect_rel(t), 6);
    txt_put_s(b, " s");
}

void ect_sb_dus(txt_buf_t *b, uint64_t dt)
{
    txt_put_u(b, dt, 1u);
    txt_put_s(b, " us");
}

/* the INS's messages (types 1 to 4) */
const char *ect_type_name(uint8_t type)
{
    static const char *const k_name[8] = {
        [MSG_TYPE_ATTITUDE] = "attitude", [MSG_TYPE_NAV] = "navigation",
        [MSG_TYPE_TIME_STATUS] = "time and status", [MSG_TYPE_TEST] = "test message",
    };
    return k_name[type & 7u];
}

const char *ect_fault_name(uint8_t f)
{
    static const char *const k_name[PROTO_TF_COUNT] = {
        [PROTO_TF_NONE] = "",
        [PROTO_TF_BAD_TYPE] = "header type 0x07",
        [PROTO_TF_BAD_COUNT] = "header count N + 1 (N words sent)",
        [PROTO_TF_BAD_FIRST] = "word 2 = 0xAAAB",
        [PROTO_TF_BAD_LAST] = "word N = 0x5554",
        [PROTO_TF_BAD_CHECK] = "one frame in the middle with a bad check byte",
        [PROTO_TF_RANGE] = "ROLL = 90 deg",
        [PROTO_TF_BAD_TEST] = "test word 6 = 0xFF01",
        [PROTO_TF_TYPE_0] = "header type 0x00",
        [PROTO_TF_TYPE_5] = "header type 0x05",
        [PROTO_TF_TYPE_6] = "header type 0x06",
        [PROTO_TF_OTHER_TYPE] = "the header type of another message with this one's count",
        [PROTO_TF_COUNT_LESS] = "header count N - 1 (N words sent)",
        [PROTO_TF_FIRST_HI] = "word 2 = 0x2AAA",
        [PROTO_TF_LAST_HI] = "word N = 0xD555",
        [PROTO_TF_CHECK_FIRST] = "the first frame (the header) with a bad check byte",
        [PROTO_TF_CHECK_LAST] = "the last frame (word N) with a bad check byte",
    };
    return k_name[f % (unsigned)PROTO_TF_COUNT];
}

/* (the events carry codes of section 2 only; sb_s takes NULL as "") */
const char *ect_ef_name(uint16_t ef)
{
    return pio_ef_name(ef);
}

/* the lines of an output attempt: what the INS sent, what came back */
void ect_sb_out(txt_buf_t *b, const xout_t *o)
{
    txt_put_s(b, "  ");
    ect_sb_tt(b, o->t_som);
    txt_put_s(b, o->type == MSG_TYPE_TEST ? "  INS>EC SOTM  (" : "  INS>EC SOM   (");
    txt_put_s(b, ect_type_name(o->type));
    txt_put_s(b, ", INS transfer #");
    txt_put_u(b, o->no, 1u);
    txt_put_s(b, o->attempt ? ", retransmission)\n" : ")\n");
    if (o->rtr) {
        txt_put_s(b, "  ");
        ect_sb_tt(b, o->t_rtr);
        txt_put_s(b, "  EC>INS RTR   after ");
        ect_sb_dus(b, o->t_rtr - o->t_som);
        txt_put_s(b, "\n");
    } else {
        txt_put_s(b, "  (no RTR)\n");
    }
    if (o->eom) {
        txt_put_s(b, "  ");
        ect_sb_tt(b, o->t_eom);
        txt_put_s(b, "  INS>EC the words and EOM");
        if (o->fault != (unsigned)PROTO_TF_NONE) {
            txt_put_s(b, ", carrying ");
            txt_put_s(b, ect_fault_name(o->fault));
        }
        txt_put_s(b, "\n");
    }
    if (o->ans != 0u) {
        txt_put_s(b, "  ");
        ect_sb_tt(b, o->t_ans);
        txt_put_s(b, "  EC>INS ");
        txt_put_s(b, ect_ef_name(o->ans));
        txt_put_s(b, o->ans == PIO_EF_ATTN1 ? " " : "   ");
        txt_put_s(b, "after ");
        ect_sb_dus(b, o->t_ans - o->t_ask);
        txt_put_s(b, o->ans_withheld ? " (the INS ignored it: the test)\n" : "\n");
    } else if (o->eom) {
        txt_put_s(b, "  (no answer to EOM)\n");
    } else { /* otherwise nothing to do */ }
    txt_put_s(b, "  ");
    ect_sb_tt(b, o->t_end);
    switch (o->end) {
    case PROTO_OUT_ACK: txt_put_s(b, "  the transfer is complete\n"); break;
    case PROTO_OUT_NAK: txt_put_s(b, "  the INS takes the NAK\n"); break;
    case PROTO_OUT_NO_RTR: txt_put_s(b, "  the INS's T_RESP expired waiting for RTR\n"); break;
    case PROTO_OUT_NO_ACK: txt_put_s(b, "  the INS's T_RESP expired waiting for ACK\n"); break;
    default: txt_put_s(b, "  the transfer was abandoned\n"); break;
    }
}

void ect_sb_in(txt_buf_t *b, const xin_t *i)
{
    txt_put_s(b, "  ");
    ect_sb_tt(b, i->t_start);
    txt_put_s(b, "  EC>INS ");
    txt_put_s(b, ect_ef_name(i->ef));
    txt_put_s(b, i->ef == PIO_EF_SOTM ? "  (EC transfer #" : "   (EC transfer #");
    txt_put_u(b, i->no, 1u);
    txt_put_s(b, ")\n");
    if (i->end == XIN_NO_RTR) {
        txt_put_s(b, "  (the INS did not answer it: the test)\n");
        return;
    }
    if (i->end == XIN_REFUSED) {
        txt_put_s(b, "  INS>EC NAK at once: communications not ENABLED (4.1)\n");
        return;
    }
    txt_put_s(b, "  ");          /* (the INS answers a SOM/SOTM it takes at once) */
    ect_sb_tt(b, i->t_rtr);
    txt_put_s(b, "  INS>EC RTR\n");
    if (i->eom) {
        txt_put_s(b, "  ");
        ect_sb_tt(b, i->t_eom);
        txt_put_s(b, "  EC>INS ");
        txt_put_u(b, i->n, 1u);
        txt_put_s(b, " words (header type ");
        ect_sb_hex(b, i->type);
        if (i->type == MSG_TYPE_SELECT) {
            txt_put_s(b, ", identification ");
            ect_sb_hex(b, i->id);
        }
        txt_put_s(b, "), EOM\n");
    }
    txt_put_s(b, "  ");
    ect_sb_tt(b, i->t_end);
    switch (i->end) {
    case XIN_ACK: txt_put_s(b, "  INS>EC ACK\n"); break;
    case XIN_NAK:
        txt_put_s(b, "  INS>EC NAK: ");
        txt_put_s(b, i->alert != 0u ? alert_text((alert_id_t)i->alert)
                              : "the link was no longer ENABLED");
        txt_put_s(b, "\n");
        break;
    case XIN_WITHHELD: txt_put_s(b, "  (the INS did not answer the EOM: the test)\n"); break;
    case XIN_TEST_NAK: txt_put_s(b, "  INS>EC NAK (the test: as if invalid)\n"); break;
    case XIN_ATTN1: txt_put_s(b, "  INS>EC ATTN1 (the test)\n"); break;
    case XIN_TIMEOUT:
        txt_put_s(b, i->eom_withheld ? "  INS>EC ATTN1: the INS's T_RESP expired (it ignored the EOM: "
                                  "the test)\n"
                                : "  INS>EC ATTN1: the INS's T_RESP expired (no EOM)\n");
        break;
    default: txt_put_s(b, "  the transfer was abandoned\n"); break;
    }
}

/* ---- verdicts ---- */

static ectest_result_t *cur_result(void)
{
    return &ect_run.res[ect_run.cur];
}

txt_buf_t ect_evidence(void)
{
    return ect_sb_of(cur_result()->evidence, sizeof cur_result()->evidence);
}

txt_buf_t ect_figures(void)
{
    return ect_sb_of(cur_result()->figures, sizeof cur_result()->figures);
}

static void verdict(ectest_verdict_t v, const char *why, uint64_t t)
{
    ectest_result_t *r = cur_result();
    r->verdict = (uint8_t)v;
    r->t_end_us = ect_rel(t);
    (void)txt_copy(r->message, sizeof r->message, why);
    /* the host's part: how long the INS itself was held up (conduct: in the
     * whole run) */
    uint64_t gap = ect_run.cur == C_CONDUCT ? ect_run.run_max_gap_us : ect_run.scratch.max_gap_us;
    txt_buf_t fig = ect_figures();
    txt_put_s(&fig, "the INS's frames: the longest time between two ");
    ect_sb_fixed(&fig, gap / 10u, 2);
    txt_put_s(&fig, " ms (nominal 2.56 ms)\n");
    if (v != ECTEST_PASS && gap > STALL_US) {
        txt_buf_t m = ect_sb_of(r->message, sizeof r->message);
        txt_put_s(&m, " [the host held the INS up ");
        ect_sb_fixed(&m, gap / 10u, 2);
        txt_put_s(&m, " ms during the case]");
    }
    ect_arms_off();
    ect_next_case(t);
}

void ect_pass(const char *why, uint64_t t)
{
    verdict(ECTEST_PASS, why, t);
}

void ect_fail(const char *why, uint64_t t)
{
    verdict(ECTEST_FAIL, why, t);
}

void ect_error(const char *why, uint64_t t)
{
    verdict(ECTEST_ERROR, why, t);
}

/* ---- judging a transfer ---- */

bool ect_rtr_ok(const xout_t *o)
{
    return o->rtr && o->t_rtr - o->t_som <= ECTEST_T_RESP_US;
}

bool ect_ans_ok(const xout_t *o, uint16_t want)
{
    return o->eom && o->ans == want && o->t_ans - o->t_eom <= ECTEST_T_RESP_US;
}

/* RTR and ACK within T_RESP, and the transfer complete */
bool ect_answered(const xout_t *o)
{
    return ect_rtr_ok(o) && ect_ans_ok(o, PIO_EF_ACK) && o->end == (unsigned)PROTO_OUT_ACK;
}

/* one line saying what went wrong with a transfer that was not answered */
static void why_not(txt_buf_t *b, const xout_t *o, uint16_t want)
{
    if (!o->rtr) {
        txt_put_s(b, "no RTR to the SOM");
    } else if (!ect_rtr_ok(o)) {
        txt_put_s(b, "RTR after ");
        ect_sb_dus(b, o->t_rtr - o->t_som);
        txt_put_s(b, " (T_RESP 10240 us)");
    } else if (!o->eom) {
        txt_put_s(b, "the transfer ended before the words were sent");
    } else if (o->ans == 0u) {
        txt_put_s(b, "no answer to EOM (want ");
        txt_put_s(b, ect_ef_name(want));
        txt_put_s(b, ")");
    } else if (o->ans != want) {
        txt_put_s(b, ect_ef_name(o->ans));
        txt_put_s(b, " to EOM, want ");
        txt_put_s(b, ect_ef_name(want));
    } else {
        txt_put_s(b, ect_ef_name(o->ans));
        txt_put_s(b, " after ");
        ect_sb_dus(b, o->t_ans - o->t_eom);
        txt_put_s(b, " (T_RESP 10240 us)");
    }
}

/* Did the host hold the INS up (frames more than STALL_US apart) at some
 * moment of [t0, t1]? Its receive handler runs on the frame's thread: an
 * answer that came meanwhile was read late, and its time tag says nothing
 * about the EC. */
bool ect_held_up(uint64_t t0, uint64_t t1)
{
    unsigned n = ect_run.nstall < STALL_RING ? ect_run.nstall : STALL_RING;
    for (unsigned k = 0; k < n; k++) {
        if (ect_run.stall[k].from <= t1 + HELD_MARGIN_US && ect_run.stall[k].to + HELD_MARGIN_US >= t0) {
            return true;
        }
    }
    return false;
}

/* How late, at most, the INS's frames came around time t (the frames
 * released in the 2.56 ms either side of it): as late, at most, may the INS
 * have read a word it tagged t. */
uint32_t ect_late_near(uint64_t t)
{
    unsigned n = ect_run.ngaps < GAP_RING ? ect_run.ngaps : GAP_RING;
    uint32_t late = 0;
    for (unsigned k = 0; k < n; k++) {
        if (ect_run.gaps[k].t + PROTO_FRAME_US >= t && ect_run.gaps[k].t <= t + (uint64_t)2u * PROTO_FRAME_US &&
            ect_run.gaps[k].late_us > late) {
            late = ect_run.gaps[k].late_us;
        }
    }
    return late;
}

static bool out_held_up(const xout_t *o)
{
    return ect_held_up(o->t_som, o->t_end);
}

/* FAIL, or ERROR when the host held the INS up while the EC's answer was due */
void ect_fail_or_held(char *msg, bool held, uint64_t t)
{
    if (held) {
        txt_buf_t m = ect_sb_of(msg, ECTEST_MSG_LEN);
        txt_put_s(&m, NOT_JUDGED);
        ect_error(msg, t);
    } else {
        ect_fail(msg, t);
    }
}

/* fail the case over one transfer: the message and the transfer's lines */
void ect_fail_out(const char *what, const xout_t *o, uint16_t want, uint64_t t)
{
    char msg[ECTEST_MSG_LEN] = "";
    txt_buf_t m = ect_sb_of(msg, sizeof msg);
    txt_put_s(&m, what);
    txt_put_s(&m, ": ");
    why_not(&m, o, want);
    txt_buf_t ev = ect_evidence();
    ect_sb_out(&ev, o);
    ect_fail_or_held(msg, out_held_up(o), t);
}

void ect_fail_in(const char *msg, const xin_t *i, uint64_t t)
{
    txt_buf_t ev = ect_evidence();
    ect_sb_in(&ev, i);
    ect_fail(msg, t);
}

/* sort (shell sort: a few thousand compares for a thousand samples) */
static void sort_u32(uint32_t *v, uint32_t n)
{
    static const uint32_t k_gaps[] = {701, 301, 132, 57, 23, 10, 4, 1};
    for (unsigned g = 0; g < sizeof k_gaps / sizeof k_gaps[0]; g++) {
        uint32_t gap = k_gaps[g];
        for (uint32_t i = gap; i < n; i++) {
            uint32_t x = v[i];
            uint32_t j = i;
            while (j >= gap && v[j - gap] > x) {
                v[j] = v[j - gap];
                j -= gap;
            }
            v[j] = x;
        }
    }
}

/* p-th percentile (nearest rank) of a sorted array */
static uint32_t pct(const uint32_t *v, uint32_t n, uint32_t p)
{
    return v[(p * n + 99u) / 100u - 1u];   /* n > 0, p > 0: the rank is 1 .. n */
}

void ect_sample(const xout_t *o)
{
    if (ect_run.scratch.first_no == 0u) {
        ect_run.scratch.first_no = o->no;
    }
    ect_run.scratch.last_no = o->no;
    uint32_t rtr = (uint32_t)(o->t_rtr - o->t_som), ack = (uint32_t)(o->t_ans - o->t_eom);
    if (o->rtr && ect_run.scratch.nrtr < MAX_SAMPLES) {
        ect_run.scratch.rtr_us[ect_run.scratch.nrtr++] = rtr;
        ect_run.scratch.max_rtr = rtr > ect_run.scratch.max_rtr ? rtr : ect_run.scratch.max_rtr;
    }
    if (o->eom && o->ans != 0u && ect_run.scratch.nack < MAX_SAMPLES) {
        ect_run.scratch.ack_us[ect_run.scratch.nack++] = ack;
        ect_run.scratch.max_ack = ack > ect_run.scratch.max_ack ? ack : ect_run.scratch.max_ack;
    }
}

void ect_sb_range(txt_buf_t *b)
{
    txt_put_s(b, "INS transfers #");
    txt_put_u(b, ect_run.scratch.first_no, 1u);
    txt_put_s(b, " to #");
    txt_put_u(b, ect_run.scratch.last_no, 1u);
    txt_put_s(b, " (numbered as ecsim numbers them when no word was lost)\n");
}

void ect_sb_stats(txt_buf_t *b, const char *what, uint32_t *v, uint32_t n)
{
    sort_u32(v, n);
    txt_put_s(b, what);
    txt_put_s(b, ": n ");
    txt_put_u(b, n, 1u);
    if (n > 0u) {
        txt_put_s(b, ", min ");
        txt_put_u(b, v[0], 1u);
        txt_put_s(b, " us, p50 ");
        txt_put_u(b, pct(v, n, 50), 1u);
        txt_put_s(b, " us, p99 ");
        txt_put_u(b, pct(v, n, 99), 1u);
        txt_put_s(b, " us, max ");
        txt_put_u(b, v[n - 1u], 1u);
        txt_put_s(b, " us");
    }
    txt_put_s(b, "\n");
}

/* A bad transfer among many: counted, the first few shown in full. */
void ect_note_bad(const xout_t *o)
{
    ect_run.scratch.bad++;
    ect_run.scratch.bad_held += out_held_up(o) ? 1u : 0u;
    if (ect_run.scratch.bad <= MAX_EVIDENCE_ITEMS) {
        txt_buf_t ev = ect_evidence();
        txt_put_s(&ev, "- ");
        why_not(&ev, o, PIO_EF_ACK);
        txt_put_s(&ev, ":\n");
        ect_sb_out(&ev, o);
    }
}

/* ---- the EC's duties over the whole run (conduct) ---- */

static const char *const k_duty[D_KINDS] = {
    [D_NO_RTR] = "EC Response Timeout: no RTR to the INS's SOM or SOTM (4.2)",
    [D_LATE_RTR] = "RTR to the INS's SOM or SOTM later than T_RESP (4, 4.2)",
    [D_NO_ANS] = "EC Response Timeout: no ACK or NAK to the INS's EOM (4.2)",
    [D_LATE_ANS] = "ACK or NAK to the INS's EOM later than T_RESP (4, 4.2)",
    [D_NAK_VALID] = "NAK to a valid message: the INS retransmitted it (4.2, 4.3)",
    [D_ATTN1] = "ATTN1 to the INS's transfer: the message not accepted (2, 4.2)",
    [D_IN_TIMEOUT] = "the INS's ATTN1: the EC's transfer stopped after RTR, T_RESP ran out (4.1)",
};

/* the 4.3 faults call for NAK; no fault and an out-of-range field for ACK */
static bool fault_wants_nak(uint8_t f)
{
    return f != (unsigned)PROTO_TF_NONE && f != (unsigned)PROTO_TF_RANGE;
}

/* The duty the answers to an INS output attempt show broken, D_KINDS when
 * none: an answer a test arm withheld, or the NAK a fault calls for, is
 * not the EC's failing. */
static unsigned duty_of_answers(const xout_t *o)
{
    unsigned d = D_KINDS;
    if (!o->rtr) {
        d = D_NO_RTR;
    } else if (o->t_rtr - o->t_som > ECTEST_T_RESP_US) {
        d = D_LATE_RTR;
    } else if (o->eom && !o->ans_withheld) {
        if (o->ans == 0u) {
            d = D_NO_ANS;
        } else if (o->t_ans - o->t_eom > ECTEST_T_RESP_US) {
            d = D_LATE_ANS;
        } else if (o->ans == PIO_EF_NAK && !fault_wants_nak(o->fault)) {
            d = D_NAK_VALID;
        } else { /* otherwise every answer came, in time */ }
    } else { /* the words were never sent, or the answer was withheld: nothing owed */ }
    return d;
}

/* The duty an INS output attempt shows broken, D_KINDS when none. An
 * attempt the EC's SOTM, ATTN2 or ATTN4 (its rights) or a dropped link
 * aborted is not judged. */
static unsigned duty_of_out(const xout_t *o)
{
    unsigned d = D_KINDS;
    if (o->ans == PIO_EF_ATTN1) {
        d = D_ATTN1;
    } else if (o->end != (unsigned)PROTO_OUT_ABORTED) {
        d = duty_of_answers(o);
    } else { /* aborted: not judged */ }
    return d;
}

/* one failure of a duty: counted, the first few shown with their transfer */
static void duty_note(unsigned d, bool held, const xout_t *o, const xin_t *i)
{
    duty_t *D = &ect_run.duty;
    if (held) {
        D->held++;          /* the host's hold-up decides it: not judged */
        return;
    }
    D->bad++;
    D->k[d]++;
    if (D->bad == 1u) {
        txt_buf_t m = ect_sb_of(D->first, sizeof D->first);
        txt_put_s(&m, k_duty[d]);
        txt_put_s(&m, o != NULL ? ", INS transfer #" : ", EC transfer #");
        txt_put_u(&m, o != NULL ? o->no : i->no, 1u);
        txt_put_s(&m, " at ");
        ect_sb_tt(&m, o != NULL ? o->t_som : i->t_start);
    }
    if (D->bad <= MAX_EVIDENCE_ITEMS) {
        txt_buf_t ev = ect_sb_of(D->ev, sizeof D->ev);
        txt_put_s(&ev, "- ");
        txt_put_s(&ev, k_duty[d]);
        txt_put_s(&ev, ":\n");
        if (o != NULL) {
            ect_sb_out(&ev, o);
        } else {
            ect_sb_in(&ev, i);
        }
    }
}

/* every INS output attempt, whichever case runs (or none) */
void ect_duty_out(const xout_t *o)
{
    if (o->end == (unsigned)PROTO_OUT_ABORTED && o->ans != PIO_EF_ATTN1) {
        return;
    }
    ect_run.duty.judged++;
    bool provoked = o->ans_withheld || (o->ans == PIO_EF_NAK && fault_wants_nak(o->fault));
    ect_run.duty.provoked += provoked ? 1u : 0u;
    unsigned d = duty_of_out(o);
    if (d != D_KINDS) {
        duty_note(d, out_held_up(o), o, NULL);
    }
}

/* every input transfer of the EC the INS opened with its RTR */
void ect_duty_in(const xin_t *i)
{
    if (i->end == XIN_NO_RTR || i->end == XIN_REFUSED) {
        return;
    }
    ect_run.duty.judged++;
    bool provoked = i->end == XIN_WITHHELD || i->end == XIN_ATTN1 || i->end == XIN_TEST_NAK ||
                    (i->end == XIN_TIMEOUT && i->eom_withheld);
    ect_run.duty.provoked += provoked ? 1u : 0u;
    ect_run.duty.test_naks += i->end == XIN_TEST_NAK ? 1u : 0u;
    if (i->end == XIN_TIMEOUT && !provoked) {
        duty_note(D_IN_TIMEOUT, ect_held_up(i->t_rtr, i->t_end), NULL, i);
    }
}

/* A probe's failure: counted (or, when the host held the INS up while the
 * answer was due, left open), the first one's line kept for the verdict,
 * the first few shown in full. */
void ect_probe_bad(const char *what, const xout_t *o, uint16_t want)
{
    scratch_t *scratch = &ect_run.scratch;
    if (out_held_up(o)) {
        scratch->bad_held++;
    } else {
        scratch->bad++;
    }
    char line[ECTEST_MSG_LEN] = "";
    txt_buf_t m = ect_sb_of(line, sizeof line);
    txt_put_s(&m, what);
    txt_put_s(&m, ": ");
    why_not(&m, o, want);
    if (scratch->bad + scratch->bad_held == 1u) {
        (void)txt_copy(scratch->first, sizeof scratch->first, line);
    }
    if (scratch->bad + scratch->bad_held <= MAX_EVIDENCE_ITEMS) {
        txt_buf_t ev = ect_evidence();
        txt_put_s(&ev, "- probe ");
        txt_put_u(&ev, scratch->rep + 1u, 1u);
        txt_put_s(&ev, ": ");
        txt_put_s(&ev, line);
        txt_put_s(&ev, out_held_up(o) ? " (the host held the INS up: not judged)\n" : "\n");
        ect_sb_out(&ev, o);
    }
}

/* the verdict of K probes: each failure the EC's, or left open by the host */
void ect_probes_verdict(unsigned k, const char *good, uint64_t t)
{
    scratch_t *scratch = &ect_run.scratch;
    char msg[ECTEST_MSG_LEN] = "";
    txt_buf_t m = ect_sb_of(msg, sizeof msg);
    txt_put_u(&m, k - scratch->bad - scratch->bad_held, 1u);
    txt_put_s(&m, "/");
    txt_put_u(&m, k, 1u);
    txt_put_s(&m, " probes passed");
    txt_buf_t fig = ect_figures();
    txt_put_s(&fig, "probes: ");
    txt_put_s(&fig, msg);
    txt_put_s(&fig, " (failed ");
    txt_put_u(&fig, scratch->bad, 1u);
    txt_put_s(&fig, ", not judged ");
    txt_put_u(&fig, scratch->bad_held, 1u);
    txt_put_s(&fig, ")\n");
    if (scratch->bad + scratch->bad_held == 0u) {
        txt_put_s(&m, ": ");
        txt_put_s(&m, good);
        ect_pass(msg, t);
        return;
    }
    txt_put_s(&m, "; the first failure: ");
    txt_put_s(&m, scratch->first);
    ect_fail_or_held(msg, scratch->bad == 0u, t);
}

bool ect_heard_nothing(void)
{
    conduct_t c;
    ect_conduct_now(&c);
    return c.rx_bytes == ect_run.c0.rx_bytes;
}

void ect_conduct_now(conduct_t *c)
{
    port_crit_t k = port_crit_enter();
    const proto_counters_t *p = proto_counters();
    const pio_counters_t *io = pio_counters();
    c->link_errors = io->link_errors;
    c->unknown_ef = p->unknown_ef;
    c->protocol_errors = p->protocol_errors;
    c->stray_data = p->stray_data;
    c->excess_words = p->excess_words;
    c->naks_sent = p->naks_sent;
    c->ignored = p->ignored;
    c->attn2 = p->attn2_received;
    c->attn4 = p->attn4_received;
    c->withheld = p->test_withheld;
    c->timeouts = p->timeouts;
    c->retransmissions = p->retransmissions;
    c->attn1_sent = p->attn1_sent;
    c->rx_bytes = io->rx_bytes;
    port_crit_exit(k);
}

/* conduct's figures: the duties judged and the INS's own counters of what
 * the EC's failures make it do (T_RESP expiries, retransmissions, ATTN1) */
void ect_conduct_duty_figures(const conduct_t *c)
{
    const duty_t *D = &ect_run.duty;
    txt_buf_t fig = ect_figures();
    txt_put_s(&fig, "transfers judged over the whole run (RTR, the answer to EOM, the EC's words "
               "after RTR): ");
    txt_put_u(&fig, D->judged, 1u);
    txt_put_s(&fig, "; failures of the EC's: ");
    txt_put_u(&fig, D->bad, 1u);
    txt_put_s(&fig, "; not judged, the host held the INS up: ");
    txt_put_u(&fig, D->held, 1u);
    txt_put_s(&fig, "; provoked by the cases: ");
    txt_put_u(&fig, D->provoked, 1u);
    txt_put_s(&fig, "\n");
    for (unsigned k = 0; k < (unsigned)D_KINDS; k++) {
        txt_put_s(&fig, "  ");
        txt_put_s(&fig, k_duty[k]);
        txt_put_s(&fig, ": ");
        txt_put_u(&fig, D->k[k], 1u);
        txt_put_s(&fig, "\n");
    }
    txt_put_s(&fig, "the INS's counters over the run: T_RESP expiries ");
    txt_put_u(&fig, c->timeouts - ect_run.c0.timeouts, 1u);
    txt_put_s(&fig, ", retransmissions ");
    txt_put_u(&fig, c->retransmissions - ect_run.c0.retransmissions, 1u);
    txt_put_s(&fig, ", ATTN1 sent ");
    txt_put_u(&fig, c->attn1_sent - ect_run.c0.attn1_sent, 1u);
    txt_put_s(&fig, "\n");
}

/* the duties' part of conduct's evidence: a line per kind broken, then the
 * first few failures in full */
void ect_conduct_duty_evidence(void)
{
    const duty_t *D = &ect_run.duty;
    txt_buf_t ev = ect_evidence();
    for (unsigned k = 0; k < (unsigned)D_KINDS; k++) {
        if (D->k[k] != 0u) {
            txt_put_s(&ev, k_duty[k]);
            txt_put_s(&ev, ": ");
            txt_put_u(&ev, D->k[k], 1u);
            txt_put_s(&ev, "\n");
        }
    }
    txt_put_s(&ev, D->ev);
}

/* The counters of the EC's misconduct since the run started, a line each
 * in the figures (and the evidence when not 0). Returns how many are not 0. */
uint32_t ect_conduct_counters(const conduct_t *c, uint32_t *excused)
{
    static const char *const k_names[] = {
        "link errors (1.1)", "unknown EFs (2)", "protocol errors (2, 4.7)",
        "stray data words (2)", "words beyond 32 (4.1)", "NAKs the INS sent (4.1, 4.3)",
        "words ignored while disabled (4.6)",
    };
    /* an answer the INS read late because the host held it up is not the
     * EC's misconduct (its transfer is not judged either) */
    uint32_t pe = c->protocol_errors - ect_run.c0.protocol_errors;
    pe -= pe < ect_run.restarts_provoked ? pe : ect_run.restarts_provoked;
    *excused = pe < ect_run.unexpected_held ? pe : ect_run.unexpected_held;
    const uint32_t d[] = {
        c->link_errors - ect_run.c0.link_errors, c->unknown_ef - ect_run.c0.unknown_ef, pe - *excused,
        c->stray_data - ect_run.c0.stray_data, c->excess_words - ect_run.c0.excess_words,
        c->naks_sent - ect_run.c0.naks_sent - ect_run.duty.test_naks, c->ignored - ect_run.c0.ignored,
    };
    txt_buf_t fig = ect_figures();
    txt_buf_t ev = ect_evidence();
    uint32_t bad = 0;
    for (unsigned k = 0; k < sizeof d / sizeof d[0]; k++) {
        txt_put_s(&fig, k_names[k]);
        txt_put_s(&fig, ": ");
        txt_put_u(&fig, d[k], 1u);
        txt_put_s(&fig, "\n");
        if (d[k] != 0u) {
            bad++;
            txt_put_s(&ev, k_names[k]);
            txt_put_s(&ev, ": ");
            txt_put_u(&ev, d[k], 1u);
            txt_put_s(&ev, "\n");
        }
    }
    txt_put_s(&fig, "protocol errors while the host held the INS up (answers it read after its "
               "T_RESP ran out): ");
    txt_put_u(&fig, ect_run.unexpected_held, 1u);
    txt_put_s(&fig, " of ");
    txt_put_u(&fig, ect_run.unexpected, 1u);
    txt_put_s(&fig, " seen\nATTN2 received: ");
    txt_put_u(&fig, c->attn2 - ect_run.c0.attn2, 1u);
    txt_put_s(&fig, ", ATTN4 received: ");
    txt_put_u(&fig, c->attn4 - ect_run.c0.attn4, 1u);
    txt_put_s(&fig, ", words the test withheld: ");
    txt_put_u(&fig, c->withheld - ect_run.c0.withheld, 1u);
    txt_put_s(&fig, "\nobserved for ");
    ect_sb_fixed(&fig, (ect_run.now - ect_run.t0) / 1000u, 3);
    txt_put_s(&fig, " s\n");
    return bad;
}
