/* exec.h - the cyclic executive: one const schedule table, walked each minor
 * frame (2.56 ms). Rows run in table order when frame % period == offset.
 * Every task is timed with port_cycles(); overruns of its budget are counted.
 * The tick source (port_timer.h) only releases frames; nothing here blocks. */
#ifndef EXEC_H
#define EXEC_H

#include <stdbool.h>
#include <stdint.h>

#define EXEC_FRAME_US 2560u          /* minor frame, us */
#define EXEC_MAX_ROWS 17u           /* the table has 17 rows; each row costs 48 B of RAM */

typedef void (*exec_task_fn_t)(uint64_t frame);

typedef struct {
    const char *name;
    exec_task_fn_t fn;
    uint16_t period;      /* frames, >= 1 */
    uint16_t offset;      /* frames, < period */
    uint32_t budget_us;   /* time budget per run, us (> 0) */
} exec_row_t;

typedef struct {
    uint64_t runs;
    uint64_t overruns;    /* runs longer than budget_us */
    uint64_t total_cyc;   /* sum of execution times, port_cycles units */
    uint64_t max_cyc;
} exec_task_stats_t;

typedef struct {
    const exec_row_t *rows;
    uint32_t nrows;
    uint64_t budget_cyc[EXEC_MAX_ROWS];
    uint64_t frame_cyc;       /* the minor frame in cycles */
    exec_task_stats_t task[EXEC_MAX_ROWS];
    uint64_t frames;          /* frames executed */
    uint64_t last_frame;      /* number of the last frame executed */
    uint64_t frame_total_cyc; /* whole-frame execution time */
    uint64_t frame_max_cyc;
    uint64_t frame_overruns;  /* frames longer than the minor frame */
    uint64_t order_errors;    /* frame numbers that went backwards or repeated */
} exec_t;

/* A rate requirement of motion.md section 2: a row of this name must exist
 * with this period, and the rows listed must appear in this order. */
typedef struct {
    const char *name;
    uint16_t period;
} exec_rate_t;

#define EXEC_E_PERIOD   (-1001)  /* period 0, or offset >= period */
#define EXEC_E_BUDGET   (-1002)  /* budget 0 or over the frame */
#define EXEC_E_MISSING  (-1003)  /* a required row is absent */
#define EXEC_E_RATE     (-1004)  /* a required row has the wrong period */
#define EXEC_E_ORDER    (-1005)  /* required rows out of order */
#define EXEC_E_SIZE     (-1006)  /* too many rows, or none */
#define EXEC_E_DUP      (-1007)  /* two rows with one name */

/* Check a table. Returns 0 or an EXEC_E_* code; *bad_row names the row
 * (index into rows, or into req for EXEC_E_MISSING) when not NULL. */
int exec_check_table(const exec_row_t *rows, uint32_t nrows,
                     const exec_rate_t *req, uint32_t nreq, uint32_t *bad_row);
/* Check and adopt a table. cycles_per_us converts budgets to cycles. */
int exec_init(exec_t *ex, const exec_row_t *rows, uint32_t nrows,
              const exec_rate_t *req, uint32_t nreq, double cycles_per_us);
/* Run one frame: every row due in this frame, in table order. */
void exec_frame(exec_t *ex, uint64_t frame);
/* True when row i is due in this frame. */
bool exec_row_due(const exec_row_t *row, uint64_t frame);
const char *exec_strerror(int code);

#endif
