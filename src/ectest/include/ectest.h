/* ectest.h - the INS as a test instrument: an acceptance run of the external
 * computer (EC) against interface.md, case by case (docs/ec-acceptance.md).
 *
 * The run is a state machine in the frame context (the schedule row
 * `ectest`, after `msg_output`): it arms one-shot faults and withheld
 * answers through the protocol's test interface (proto.h, proto_test_*),
 * reads the protocol's time-tagged events, and judges what the EC did.
 * It never formats with stdio and never blocks. The background reads the
 * results: a case's result is final once ectest_finished() counts it
 * (release/acquire), and everything is final once ectest_done() is true;
 * the report (JUnit XML, the summary table) is written from there
 * (ectest_report.c). Off unless a run was armed: before the frames start
 * (ectest_start, ins --ec-test), or while they run (ectest_request, the
 * control port's EC TEST: the frame starts it at its next `ectest` row). */
#ifndef ECTEST_H
#define ECTEST_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define ECTEST_T_RESP_US 10240u      /* interface.md 4: T_RESP */
#define ECTEST_MAX_CASES 32u
#define ECTEST_REPEAT_DEFAULT 10u    /* an EC that validates half the time passes 1 in 1024 */
#define ECTEST_REPEAT_MAX 1000u
#define ECTEST_REPEAT_NAV_DEFAULT 3u  /* nak_nav: 14 kinds x 3, about 45 s */
#define ECTEST_MSG_LEN 240u
#define ECTEST_TEXT_LEN 3072u

typedef enum {
    ECTEST_NOT_RUN = 0,
    ECTEST_PASS,
    ECTEST_FAIL,        /* the EC did not do what the clause asks */
    ECTEST_ERROR,       /* the case could not judge (events lost, a fault not applied,
                         * the run stopped before it ended) */
} ectest_verdict_t;

typedef struct {
    const char *name;
    const char *clause;     /* "interface.md 4.4" */
    const char *title;      /* what it checks, one line */
    const char *assumes;    /* what it assumes where interface.md is silent, or NULL */
} ectest_case_t;

typedef struct {
    uint8_t verdict;        /* ectest_verdict_t */
    uint64_t t_start_us;    /* since the run started */
    uint64_t t_end_us;
    char message[ECTEST_MSG_LEN];    /* one line: the verdict's reason */
    char evidence[ECTEST_TEXT_LEN];  /* what was sent, what came back, with time tags */
    char figures[ECTEST_TEXT_LEN];   /* measurements (JUnit system-out) */
} ectest_result_t;

typedef struct {
    uint32_t cases;         /* bit i: case i runs (ectest_parse) */
    uint32_t ec_wait_s;     /* how long to wait for the EC to enable the link */
    uint32_t period_s;      /* length of the `periods` case (interface.md 4.5: 60) */
    uint32_t repeat;        /* probes of each 4.3 case (--ec-repeat; 0: ECTEST_REPEAT_DEFAULT) */
    uint32_t repeat_nav;    /* probes of each kind in nak_nav (--ec-repeat-nav; 0:
                             * ECTEST_REPEAT_NAV_DEFAULT): the navigation message comes
                             * once a second, so each probe costs a second */
    /* real time in microseconds, or NULL: frame time (virtual time, tests) */
    uint64_t (*now_us)(void *ctx);
    void *ctx;
    /* The run's first frame drops the link (DOWN, every word ignored until
     * the EC's next SOTM, as link_drop does), so that the run starts as at
     * the INS's start whatever the link was doing: the EC enables it, and
     * the enable case judges that enabling. A run started while the INS
     * runs (ectest_request) wants it; one armed before frame 0 does not. */
    bool drop_first;
} ectest_cfg_t;

/* Error codes: the -7000 range is the acceptance run's (exec -1000, param -2000,
 * motion -3000, ins -4000, cmd -5000, dx -6000). */
#define ECTEST_E_NAME (-7001)   /* ectest_parse: an unknown case name */

/* The cases, in the order they run. */
unsigned ectest_count(void);
const ectest_case_t *ectest_case(unsigned i);
/* Index of the case of this name, or -1. */
int ectest_find(const char *name, size_t len);
/* "all" or "NAME,NAME,...": the mask of cases. Returns 0, or ECTEST_E_NAME
 * with the offending name copied to bad (cap bytes). */
int ectest_parse(const char *spec, uint32_t *mask, char *bad, size_t cap);

/* Arm a run (before the frames start). Returns 0 or -EINVAL. It is run 1
 * (ectest_run_id). */
int ectest_start(const ectest_cfg_t *cfg);
/* Frame context (the state of the run is the frame's). */
bool ectest_active(void);
/* The schedule row (frame context, every frame; nothing when not active):
 * starts a requested run, stops one asked to stop, then runs the case. */
void ectest_frame(uint64_t frame);

/* ---- a run started and stopped while the frames run (background) ----
 * The background hands the configuration over and the frame starts the
 * run at its next `ectest` row: the run's state stays the frame's. */
/* Ask for a run. Returns 0 with *id the number the run will have
 * (ectest_run_id() reaches it when the frame started it), -EBUSY while a
 * run is requested or going (not ectest_done), or -EINVAL (as
 * ectest_start). The caller must be done reading the last run's results. */
int ectest_request(const ectest_cfg_t *cfg, uint32_t *id);
/* Ask the frame to stop run id (requested or going): the case running and
 * those not yet run become ERROR ("stopped ... (EC TEST STOP)"); once
 * ectest_run_id() is id, ectest_done() follows. A run requested and
 * stopped before its first frame is armed and stopped in that frame.
 * Returns 0, or -ESRCH when id is neither requested nor going. */
int ectest_request_stop(uint32_t id);
/* The run started last (0: none yet), and the frame it started in.
 * ectest_done(), ectest_finished() and the results are that run's: until
 * the frame starts a run requested, they are still the last one's. */
uint32_t ectest_run_id(void);
uint64_t ectest_start_frame(void);

/* ---- background ---- */
bool ectest_done(void);
/* Cases whose results are final, counted in run order over the whole table
 * (a case not selected counts as soon as its turn has passed). */
unsigned ectest_finished(void);
/* Result of case i: final once i < ectest_finished() (or after the frames
 * stopped). */
const ectest_result_t *ectest_result(unsigned i);
/* What the run waits for now (a prompt for the operator of a real EC), or
 * NULL; *seq changes whenever the prompt does. */
const char *ectest_prompt(uint32_t *seq);
/* After the frames stopped: mark the case that was running, and those that
 * never started, as not finished (ECTEST_ERROR, "the run stopped"). */
void ectest_abandon(void);

/* ---- the report (ectest_report.c, background) ---- */
typedef int (*ectest_sink_t)(void *ctx, const char *s, size_t n);
/* What the report says about where and when the run was made. */
typedef struct {
    const char *link_desc;  /* the EC's link ("pty:/tmp/x"), or NULL */
    const char *timestamp;  /* the run's start, UTC, "YYYY-MM-DDTHH:MM:SS" (the Ant
                             * schema's form: no zone), or NULL: the epoch */
    const char *hostname;   /* or NULL / "": "localhost", as the schema asks */
} ectest_junit_meta_t;
/* JUnit XML in the Ant format (tests/junit/ant-junit.xsd): one testsuite
 * with the suite's and every case's properties, one testcase per case run
 * (a failure or an error with the evidence as its text), every case's
 * figures in the suite's system-out. Returns 0 or the sink's error. */
int ectest_write_junit(ectest_sink_t sink, void *ctx, const ectest_junit_meta_t *meta);
/* The summary table, one line per case run, then a totals line. */
int ectest_write_summary(ectest_sink_t sink, void *ctx);
/* The cases with the clause each checks (ins --ec-test list). */
int ectest_write_list(ectest_sink_t sink, void *ctx);
/* Counts over the cases run. */
void ectest_totals(unsigned *run, unsigned *failed, unsigned *errors);

#endif
