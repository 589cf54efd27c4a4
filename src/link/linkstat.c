/* linkstat.c - see linkstat.h. */
#include "linkstat.h"

#include "msg.h"

/* the names, in the order of linkstat_get's switch */
static const char *const k_names[LINKSTAT_COUNT] = {
    "BYTES RX", "WORDS RX", "WORDS TX", "LINK ERRORS", "PROTOCOL ERRORS", "UNKNOWN EF",
    "STRAY DATA", "WORDS BEYOND 32", "IGNORED DISABLED", "ACK RX", "ACK TX", "NAK RX",
    "NAK TX", "TIMEOUTS", "RETRANSMISSIONS", "DROPS", "ABORTED", "REPLACED", "ATTN1 RX",
    "ATTN1 TX", "ATTN2 RX", "ATTN4 RX", "SENT ATTITUDE", "SENT NAVIGATION",
    "SENT TIME+STATUS", "SENT TEST", "RECEIVED TEST", "RECEIVED SELECT", "TX OVERFLOW",
    "TX PEER FULL", "TX NO READER", "TX ERRORS",
};

static uint32_t larger(uint32_t a, uint32_t b)
{
    return a > b ? a : b;
}

/* Counter i's value: a switch, not a table of values (no stack). */
static uint32_t value_of(const proto_counters_t *p, const pio_counters_t *io, int i)
{
    switch (i) {
    case 0: return io->rx_bytes;
    case 1: return io->rx_words;
    case 2: return io->tx_words;
    case 3: return larger(io->link_errors, p->link_errors);   /* the word driver's count */
    case 4: return p->protocol_errors;
    case 5: return p->unknown_ef;
    case 6: return p->stray_data;
    case 7: return p->excess_words;
    case 8: return p->ignored;
    case 9: return p->acks_received;
    case 10: return p->acks_sent;
    case 11: return p->naks_received;
    case 12: return p->naks_sent;
    case 13: return p->timeouts;
    case 14: return p->retransmissions;
    case 15: return p->drops;
    case 16: return p->aborted;
    case 17: return p->replaced;
    case 18: return p->attn1_received;
    case 19: return p->attn1_sent;
    case 20: return p->attn2_received;
    case 21: return p->attn4_received;
    case 22: return p->msgs_sent[MSG_TYPE_ATTITUDE];
    case 23: return p->msgs_sent[MSG_TYPE_NAV];
    case 24: return p->msgs_sent[MSG_TYPE_TIME_STATUS];
    case 25: return p->msgs_sent[MSG_TYPE_TEST];
    case 26: return p->msgs_received[MSG_TYPE_TEST];
    case 27: return p->msgs_received[MSG_TYPE_SELECT];
    case 28: return larger(io->tx_overflow, p->tx_overflow);
    case 29: return io->tx_blocked;
    case 30: return io->tx_discarded;
    case 31: return io->tx_errors;
    default: return 0;
    }
}

linkstat_t linkstat_get(const proto_counters_t *p, const pio_counters_t *io, int i)
{
    linkstat_t st = {"?", 0};
    if (i >= 0 && i < LINKSTAT_COUNT) {
        st.name = k_names[i];
        st.value = value_of(p, io, i);
    }
    return st;
}

void linkstat_list(const proto_counters_t *p, const pio_counters_t *io,
                   linkstat_t out[LINKSTAT_COUNT])
{
    for (int i = 0; i < LINKSTAT_COUNT; i++) {
        out[i] = linkstat_get(p, io, i);
    }
}
