/* insmon_log.c - insmon's word log and capture of one direction: the
 * decode column (EF names, a word's place in the message, the field it
 * completes) and the pcapng packets, the discarded bytes included
 * (insmon.h). */
#include <stdio.h>
#include <string.h>

#include "insmon.h"
#include "toollib.h"

/* ---- one direction's decoder and message tracker ---- */


/* The decode column of a data word: word i (1-based) of the open transfer. */
static void decode_data(insmon_dir_t *d, uint16_t w, char *out, size_t len)
{
    if (!d->open) {
        snprintf(out, len, "stray (no transfer open)");
        return;
    }
    unsigned i = ++d->idx;
    if (i <= MSG_MAX_WORDS) {
        d->m.w[i - 1] = w;
        d->m.n = (uint8_t)i;
    }
    if (i == 1) {
        d->type = (uint8_t)(w >> 8);
        unsigned n = msg_type_words(d->type);
        snprintf(out, len, "w1 header %s n=%u%s", tl_msg_tag(d->type), w & 0xFFu,
                 n != 0 && (w & 0xFFu) == n ? "" : " (bad)");
        return;
    }
    unsigned N = msg_type_words(d->type);
    if (i == 2) {
        snprintf(out, len, "w2 test%s", w == MSG_TEST_WORD_FIRST ? "" : " (bad)");
        return;
    }
    if (N != 0 && i == N) {
        snprintf(out, len, "w%u test%s", i, w == MSG_TEST_WORD_LAST ? "" : " (bad)");
        return;
    }
    if (N == 0 || i > N) {
        snprintf(out, len, "w%u (beyond the message)", i);
        return;
    }
    if (d->type == MSG_TYPE_TEST) {
        snprintf(out, len, "w%u pattern%s", i, w == msg_test_word(i - 1) ? "" : " (bad)");
        return;
    }
    if (d->type == MSG_TYPE_SELECT) {
        snprintf(out, len, "w%u DATA_ID=0x%04X", i, w);
        return;
    }
    for (int f = 0; f < MSG_F_COUNT; f++) {
        const msg_field_t *fd = msg_field((msg_field_id_t)f);
        if (fd->type != d->type) {
            continue;
        }
        unsigned nw = msg_enc_words(fd->enc);
        if (i == fd->word && nw == 2) {
            snprintf(out, len, "w%u %s (msw)", i, fd->name);
            return;
        }
        if (i == fd->word + nw - 1) {
            /* the field is complete: decode it from the words so far */
            msg_buf_t full = d->m;
            full.n = (uint8_t)N;
            double v;
            char vb[40] = "?";
            if (msg_get_field(&full, (msg_field_id_t)f, &v) == 0) {
                tl_fmt_field(vb, sizeof vb, fd->enc, v);
            }
            snprintf(out, len, "w%u %s=%s", i, fd->name, vb);
            return;
        }
    }
    snprintf(out, len, "w%u", i);
}

static void decode_ef(insmon_dir_t *d, uint16_t w, char *out, size_t len)
{
    const char *name = pio_ef_name(w);
    if (w == PIO_EF_SOM || w == PIO_EF_SOTM) {
        d->open = true;
        d->idx = 0;
        d->type = 0;
        memset(&d->m, 0, sizeof d->m);
        snprintf(out, len, "%s", name);
    } else if (w == PIO_EF_EOM) {
        if (d->open) {
            snprintf(out, len, "EOM (%s, %u words)", tl_msg_tag(d->type), d->idx);
        } else {
            snprintf(out, len, "EOM (no transfer open)");
        }
        d->open = false;
    } else if (w == PIO_EF_ATTN1 || w == PIO_EF_ATTN2 || w == PIO_EF_ATTN4) {
        d->open = false;
        snprintf(out, len, "%s", name);
    } else if (name != NULL) {
        snprintf(out, len, "%s", name);
    } else {
        snprintf(out, len, "unknown EF");
    }
}

pcap_posix_t *insmon_pcap;
int insmon_pcap_err;

static void cap(const insmon_dir_t *d, uint64_t t_ns, const uint8_t *b, unsigned n)
{
    if (insmon_pcap != NULL) {
        int rc = pcap_posix_packet(insmon_pcap, t_ns, d->pcap_dir, b, n);
        if (rc != 0 && insmon_pcap_err == 0) {
            insmon_pcap_err = rc;
            fprintf(stderr, "insmon: --pcap %s: %s (the capture stops, the relay goes on)\n",
                    insmon_pcap->path, strerror(-rc));
        }
    }
}

static void cap_junk_flush(insmon_dir_t *d, uint64_t t_ns)
{
    if (d->njunk > 0) {
        cap(d, t_ns, d->junk, d->njunk);
        d->njunk = 0;
    }
}

/* The decoder discards from the front of what it holds: the k bytes it
 * dropped on one push are the first k of its buffer before the push and
 * the byte pushed. */
static void cap_discarded(insmon_dir_t *d, const uint8_t *held, unsigned nheld, uint8_t byte,
                          unsigned k, uint64_t t_ns)
{
    for (unsigned i = 0; i < k; i++) {
        d->junk[d->njunk++] = i < nheld ? held[i] : byte;
        if (d->njunk == sizeof d->junk) {
            cap_junk_flush(d, t_ns);
        }
    }
}

/* Bytes passed in one direction at time t: log every completed word. */
void insmon_log_bytes(FILE *log, insmon_dir_t *d, const uint8_t *b, size_t n, uint64_t t_ns)
{
    uint64_t us = t_ns / 1000u;
    uint32_t before = d->dec.discarded;
    for (size_t i = 0; i < n; i++) {
        pio_kind_t kind;
        uint16_t w;
        uint32_t disc = d->dec.discarded;
        uint8_t held[PIO_FRAME_BYTES];
        unsigned nheld = d->dec.n;
        memcpy(held, d->dec.buf, nheld);
        bool done = pio_dec_push(&d->dec, b[i], &kind, &w);
        cap_discarded(d, held, nheld, b[i], d->dec.discarded - disc, t_ns);
        if (!done) {
            continue;
        }
        cap_junk_flush(d, t_ns);
        uint8_t fr[PIO_FRAME_BYTES];
        pio_frame_encode(fr, kind, w);
        cap(d, t_ns, fr, PIO_FRAME_BYTES);
        if (d->dec.discarded != disc && log != NULL) {
            /* garbage right before this word: keep the order in the log */
            fprintf(log, "%llu %s BAD %u\n", (unsigned long long)us, d->name,
                    d->dec.discarded - before);
            before = d->dec.discarded;
        }
        d->words++;
        char dec[160];
        if (kind == PIO_EF) {
            decode_ef(d, w, dec, sizeof dec);
        } else {
            decode_data(d, w, dec, sizeof dec);
        }
        if (log != NULL) {
            fprintf(log, "%llu %s %s 0x%04X %s\n", (unsigned long long)us, d->name,
                    kind == PIO_EF ? "EF" : "D", w, dec);
        }
    }
    if (d->dec.discarded != before && log != NULL) {
        fprintf(log, "%llu %s BAD %u\n", (unsigned long long)us, d->name,
                d->dec.discarded - before);
    }
    cap_junk_flush(d, t_ns);
    d->bad_bytes = d->dec.discarded;
}
