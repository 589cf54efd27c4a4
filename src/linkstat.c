/* linkstat.c - see linkstat.h. */
#include "linkstat.h"

#include "msg.h"

void linkstat_list(const proto_counters_t *p, const pio_counters_t *io,
                   linkstat_t out[LINKSTAT_COUNT])
{
    /* the word driver counts the bytes resynchronisation discarded */
    uint32_t link_err = io->link_errors > p->link_errors ? io->link_errors : p->link_errors;
    const linkstat_t all[LINKSTAT_COUNT] = {
        {"BYTES RX", io->rx_bytes},
        {"WORDS RX", io->rx_words},
        {"WORDS TX", io->tx_words},
        {"LINK ERRORS", link_err},
        {"PROTOCOL ERRORS", p->protocol_errors},
        {"UNKNOWN EF", p->unknown_ef},
        {"STRAY DATA", p->stray_data},
        {"WORDS BEYOND 32", p->excess_words},
        {"IGNORED DISABLED", p->ignored},
        {"ACK RX", p->acks_received},
        {"ACK TX", p->acks_sent},
        {"NAK RX", p->naks_received},
        {"NAK TX", p->naks_sent},
        {"TIMEOUTS", p->timeouts},
        {"RETRANSMISSIONS", p->retransmissions},
        {"DROPS", p->drops},
        {"ABORTED", p->aborted},
        {"REPLACED", p->replaced},
        {"ATTN1 RX", p->attn1_received},
        {"ATTN1 TX", p->attn1_sent},
        {"ATTN2 RX", p->attn2_received},
        {"ATTN4 RX", p->attn4_received},
        {"SENT ATTITUDE", p->msgs_sent[MSG_TYPE_ATTITUDE]},
        {"SENT NAVIGATION", p->msgs_sent[MSG_TYPE_NAV]},
        {"SENT TIME+STATUS", p->msgs_sent[MSG_TYPE_TIME_STATUS]},
        {"SENT TEST", p->msgs_sent[MSG_TYPE_TEST]},
        {"RECEIVED TEST", p->msgs_received[MSG_TYPE_TEST]},
        {"RECEIVED SELECT", p->msgs_received[MSG_TYPE_SELECT]},
        {"TX OVERFLOW", io->tx_overflow > p->tx_overflow ? io->tx_overflow : p->tx_overflow},
        {"TX PEER FULL", io->tx_blocked},
        {"TX NO READER", io->tx_discarded},
        {"TX ERRORS", io->tx_errors},
    };
    for (int i = 0; i < LINKSTAT_COUNT; i++) {
        out[i] = all[i];
    }
}
