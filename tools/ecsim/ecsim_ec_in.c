/* ecsim_ec_in.c - the EC's input machine (INS -> EC): SOM/SOTM -> RTR,
 * words, EOM -> validate (4.3 mirrored, tools/lib/ec) -> ACK or NAK;
 * the dispatch of every word the INS sends. */
#include <string.h>

#include "ecsim_ec.h"

#define DISABLED_GRACE_NS (50 * NS_PER_MS)    /* words already in flight */

void ec_in_abort(ecsim_t *ec)
{
    tl_ec_in_abort(&ec->in);
}

/* A word for the input machine while ecsim takes none: before the INS
 * ACKed our test message (stale words of an earlier session), or disabled. */
static bool in_ignoring(ecsim_t *ec, uint64_t now)
{
    if (ec->state == EC_DOWN) {
        ec->ignored_words++;
        return true;
    }
    if (ec->state == EC_DISABLED) {
        if (now - ec->t_state_ns < DISABLED_GRACE_NS) {
            ec->ignored_words++;
        } else {
            ec->words_while_disabled++;
            ec_warn(ec, now, "a word from the INS while communications are disabled");
        }
        return true;
    }
    return false;
}

static void on_start(ecsim_t *ec, uint16_t ef, uint64_t now)
{
    if (in_ignoring(ec, now)) {
        return;
    }
    if (ec->in.open) {
        ec->protocol_errors++;
        ec_warn(ec, now, "%s while transfer #%u was open: abandoned", pio_ef_name(ef), ec->in_no);
    }
    tl_ec_in_start(&ec->in, ef, now);
    ec->in_no = ++ec->xfer_no;
    if (ec_index_fault(ec, ECF_NORTR, ec->in_no) != NULL) {
        tl_ec_in_abort(&ec->in);
        ec_note(ec, now, "#%u fault nortr: %s not answered", ec->in_no, pio_ef_name(ef));
        ec_periods_break(ec);
        return;
    }
    ec_send_ef(ec, PIO_EF_RTR);
    ec->in_deadline_ns = now + ec->t_resp_ns;
}

static void on_data(ecsim_t *ec, uint16_t w, uint64_t now)
{
    if (tl_ec_in_word(&ec->in, w)) {
        ec->in_deadline_ns = now + ec->t_resp_ns;
        return;
    }
    if (in_ignoring(ec, now)) {
        return;
    }
    ec->protocol_errors++;
    ec_warn(ec, now, "data word 0x%04X with no transfer open", w);
}

static void on_eom(ecsim_t *ec, uint64_t now)
{
    if (!ec->in.open) {
        if (in_ignoring(ec, now)) {
            return;
        }
        ec->protocol_errors++;
        ec_warn(ec, now, "EOM with no transfer open");
        return;
    }
    msg_buf_t m;
    tl_ec_verdict_t v = tl_ec_in_end(&ec->in, &m);
    if (v != TL_EC_VALID) {
        ec->invalid_msgs++;
        ec_send_ef(ec, PIO_EF_NAK);
        ec_warn(ec, now, "#%u rejected with NAK: %s (header 0x%04X, %u words)", ec->in_no,
                tl_ec_verdict_name(v),
                ec->in.n ? ec->in.w[0] : 0, ec->in.n);
        return;
    }
    uint8_t type = (uint8_t)(m.w[0] >> 8);
    /* the test message is the same every time: never a "retransmission" */
    bool retrans = tl_ec_in_repeat(&ec->in, &m);
    if (retrans) {
        ec->retransmissions_seen++;
        ec_periods_break(ec);
        if (ec->acked_last[type]) {
            /* we answered the first one ACK in time as we saw it: our ACK
             * reached the INS after its T_RESP (a deadline missed in transit) */
            ec_warn(ec, now,
                    "#%u %s retransmitted although we ACKed it: our ACK reached the INS late",
                    ec->in_no, tl_msg_tag(type));
        }
    }
    ec->acked_last[type] = false;
    const char *fault = NULL;
    if (ec_index_fault(ec, ECF_NOACK, ec->in_no) != NULL) {
        fault = "noack: EOM not answered";
    } else if (ec_index_fault(ec, ECF_NAK, ec->in_no) != NULL) {
        ec_send_ef(ec, PIO_EF_NAK);
        fault = "nak: answered NAK";
    } else if (ec_index_fault(ec, ECF_ATTN1, ec->in_no) != NULL) {
        ec_send_ef(ec, PIO_EF_ATTN1);
        fault = "attn1: answered ATTN1";
    }
    if (fault != NULL) {
        ec_note(ec, now, "#%u %s fault %s", ec->in_no, tl_msg_tag(type), fault);
        ec_periods_break(ec);
        return;
    }
    ec_send_ef(ec, PIO_EF_ACK);
    ec->acked_last[type] = true;
    ec_on_message(ec, &m, retrans, now);
}

static void on_word(ecsim_t *ec, pio_kind_t kind, uint16_t w, uint64_t now)
{
    ec->words_rx++;
    if (kind == PIO_DATA) {
        on_data(ec, w, now);
        return;
    }
    switch (w) {
    case PIO_EF_SOM:
    case PIO_EF_SOTM: on_start(ec, w, now); break;
    case PIO_EF_EOM: on_eom(ec, now); break;
    case PIO_EF_RTR: ec_on_rtr(ec, now); break;
    case PIO_EF_ACK: ec_on_ack(ec, now); break;
    case PIO_EF_NAK: ec_on_nak(ec, now); break;
    case PIO_EF_ATTN1: ec_on_attn1(ec, now); break;
    default:
        ec->protocol_errors++;
        ec_warn(ec, now, "EF 0x%04X (%s) from the INS: %s", w,
                pio_ef_name(w) ? pio_ef_name(w) : "unknown",
                pio_ef_name(w) ? "only the EC sends it" : "not an EF code");
        break;
    }
}

void ecsim_ec_rx(ecsim_t *ec, const uint8_t *b, size_t n, uint64_t now)
{
    uint32_t before = ec->dec.discarded;
    for (size_t i = 0; i < n; i++) {
        pio_kind_t kind;
        uint16_t w;
        if (pio_dec_push(&ec->dec, b[i], &kind, &w)) {
            on_word(ec, kind, w, now);
        }
    }
    if (ec->dec.discarded != before) {
        ec_warn(ec, now, "%u bytes from the INS discarded (bad line code or check)",
                ec->dec.discarded - before);
    }
}
