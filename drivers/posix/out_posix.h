/* out_posix.h - the ins program's outputs for other people's tools
 * (private to drivers/posix): NMEA 0183 (--nmea pty:PATH | udp:HOST:PORT,
 * both may be given) and the link capture (--pcap FILE).
 *
 * Background only. The frame context samples the state into nmea_feed's
 * queue and the word driver taps every word into pio_tap's; out_posix_drain
 * empties both, formats (nmea.h, pcapng.h) and writes without ever
 * blocking: a pty nobody reads, a full socket or a vanished listener drop
 * sentences (whole sentences, counted), never a frame. */
#ifndef OUT_POSIX_H
#define OUT_POSIX_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#define OUT_POSIX_MAX_NMEA 4

/* Option parsing: remember an --nmea SPEC. Returns 0, -EINVAL (not
 * pty:PATH or udp:HOST:PORT) or -E2BIG (more than OUT_POSIX_MAX_NMEA). */
int out_posix_add_nmea(const char *spec);
/* Remember --pcap FILE. */
void out_posix_set_pcap(const char *path);
/* Open what was given, after ins_init and before the frames start (the
 * sample queue and the tap get their storage here). Prints one line per
 * output on stdout. Returns 0, or a negative errno with err naming the
 * output and the cause (nothing is left open). */
/* The UTC date of frame 0, days since 1970-01-01 (before out_posix_open). */
void out_posix_set_day0(int32_t day);
int out_posix_open(char *err, size_t errlen);
/* Background, every pass: returns 0, or a negative errno the first time
 * the capture file fails, with msg (an alert's detail) filled; the run
 * goes on, the capture's later packets are counted as lost. */
int out_posix_drain(char *msg, size_t msglen);
/* After the last frame: drain, close, remove the pty links. Returns 0,
 * or a negative errno if the capture is incomplete. */
int out_posix_close(void);
/* The end-of-run lines ("nmea: ...", "pcap: ..."), none if nothing given. */
void out_posix_print_stats(FILE *f);

#endif
