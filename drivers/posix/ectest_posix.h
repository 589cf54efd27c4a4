/* ectest_posix.h - ins --ec-test on the host (private to drivers/posix): the
 * options, the start of the run, its progress lines, and at the end the
 * JUnit file and the summary table (docs/ec-acceptance.md). The run itself
 * is src/ectest/ectest.c, in the frame context; this is the background side. */
#ifndef ECTEST_POSIX_H
#define ECTEST_POSIX_H

#include <stdbool.h>
#include <stdio.h>

#include "con.h"

/* One of --ec-test SPEC, --junit FILE, --ec-wait S, --ec-period S (name
 * without the dashes). Returns 0, or -1 with the reason on stderr. */
int ectest_posix_option(const char *name, const char *arg);
/* --ec-test list was given: print the cases and exit. */
bool ectest_posix_listing(void);
void ectest_posix_list(FILE *f);
/* A run was asked for. */
bool ectest_posix_on(void);
/* The options fit together (real time, a link). Returns 0 or -1 (stderr). */
int ectest_posix_check(const char *link, bool virtual_time);
/* Arm the run, before the frames start. Returns 0 or a negative errno. */
int ectest_posix_begin(void);
/* Background, every pass: new progress lines and prompts (the console's
 * notice on the screen, else stderr). Returns true once the run is over
 * (the caller stops the frames). */
bool ectest_posix_poll(con_t *con);
/* After the frames stopped: the JUnit file (--junit), the summary table on
 * f. Returns the exit status: RUN_EXIT_OK when every case passed,
 * RUN_EXIT_ERROR when a case failed (the EC's fault) or the report could
 * not be written, RUN_EXIT_INCONCLUSIVE when no case failed but one could
 * not judge (or none ran). */
int ectest_posix_finish(FILE *f, const char *link_desc);

#endif
