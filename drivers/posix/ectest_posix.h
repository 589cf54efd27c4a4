/* ectest_posix.h - ins --ec-test on the host (private to drivers/posix): the
 * options, the start of the run, its progress lines, and at the end the
 * JUnit file and the summary table (docs/ec-acceptance.md). The run itself
 * is src/ectest/ectest.c, in the frame context; this is the background side. */
#ifndef ECTEST_POSIX_H
#define ECTEST_POSIX_H

#include <stdbool.h>
#include <stdint.h>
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
/* Background, every pass: new progress lines and prompts of any run (the
 * console's notice on the screen, else stderr). Returns true once the run
 * of --ec-test is over (the caller stops the frames); a run of the control
 * port ends without stopping anything. */
bool ectest_posix_poll(con_t *con);
/* After the frames stopped: the JUnit file (--junit), the summary table on
 * f. Returns the exit status: RUN_EXIT_OK when every case passed,
 * RUN_EXIT_ERROR when a case failed (the EC's fault) or the report could
 * not be written, RUN_EXIT_INCONCLUSIVE when no case failed but one could
 * not judge (or none ran). */
int ectest_posix_finish(FILE *f, const char *link_desc);
/* The verdict of the totals of the last run: "PASSED" (every case run
 * passed), "FAILED" (one failed: the EC's fault), "INCONCLUSIVE" (none
 * failed, one could not judge, or none ran). */
const char *ectest_posix_verdict(void);

/* ---- runs started by the control port (EC TEST, docs/control.md) ----
 * Background context. One run at a time; the settings not given are the
 * command line's (--ec-wait, --ec-period, --ec-repeat, --ec-repeat-nav) or
 * their defaults; the run starts by dropping the link (ectest_cfg_t). */
typedef struct {
    uint32_t cases;              /* ectest_parse's mask (not 0) */
    const char *junit;           /* the JUnit file, a name in the DX directory
                                  * (dx_name_check'd), or NULL: none */
    uint32_t wait_s, period_s, repeat, repeat_nav;   /* 0: the command line's */
} ectest_posix_req_t;
/* Ask for a run. Returns 0 with *id its number, or a negative errno with
 * *why (a constant sentence): -EBUSY (one is going, or --ec-test's), -EPERM
 * (virtual time, no link), -EINVAL. */
int ectest_posix_request(const ectest_posix_req_t *r, uint32_t *id, const char **why);
/* Stop the port's run (asked for or going): 0 with *id its number (its
 * end follows, also when it was just over), or -ESRCH with *why. */
int ectest_posix_stop(uint32_t *id, const char **why);
/* The port's run id was started by the frame: true, with its first frame. */
bool ectest_posix_started(uint32_t id, uint64_t *frame);
typedef struct {
    const char *verdict;         /* as ectest_posix_verdict */
    unsigned run, failed, errors;
    const char *junit;           /* the report's name in the DX directory, or NULL */
    const char *junit_error;     /* why it was not written, or NULL */
} ectest_posix_end_t;
/* Run id (of the port) is over and its report written: true, *out filled. */
bool ectest_posix_ended(uint32_t id, ectest_posix_end_t *out);
/* Every pass (ectest_posix_poll calls it): the port's run, once done,
 * gets its report: the JUnit file, the summary on stdout (not under the
 * screen), the verdict line on the console. */
void ectest_posix_service(con_t *con);
/* After the frames: the port's run still going is abandoned (what was
 * left is not judged) and reported. */
void ectest_posix_port_close(con_t *con);

#endif
