/* exec.c - cyclic executive (see exec.h). */
#include "exec.h"

#include <string.h>

#include "port_clock.h"

const char *exec_strerror(int code)
{
    switch (code) {
    case 0: return "ok";
    case EXEC_E_PERIOD: return "period is 0 or offset is not below the period";
    case EXEC_E_BUDGET: return "budget is 0 or longer than the minor frame";
    case EXEC_E_MISSING: return "a required task is missing";
    case EXEC_E_RATE: return "a task does not run at its required rate";
    case EXEC_E_ORDER: return "tasks are not in the frame order of motion.md 2";
    case EXEC_E_SIZE: return "empty table or too many rows";
    case EXEC_E_DUP: return "two rows have the same name";
    default: return "unknown executive error";
    }
}

static int find_row(const exec_row_t *rows, uint32_t nrows, const char *name)
{
    for (uint32_t i = 0; i < nrows; i++) {
        if (strcmp(rows[i].name, name) == 0) {
            return (int)i;
        }
    }
    return -1;
}

int exec_check_table(const exec_row_t *rows, uint32_t nrows,
                     const exec_rate_t *req, uint32_t nreq, uint32_t *bad_row)
{
    uint32_t dummy;
    if (bad_row == NULL) {
        bad_row = &dummy;
    }
    *bad_row = 0;
    if (rows == NULL || nrows == 0u || nrows > EXEC_MAX_ROWS) {
        return EXEC_E_SIZE;
    }
    for (uint32_t i = 0; i < nrows; i++) {
        *bad_row = i;
        if (rows[i].fn == NULL || rows[i].name == NULL || rows[i].period == 0u ||
            rows[i].offset >= rows[i].period) {
            return EXEC_E_PERIOD;
        }
        if (rows[i].budget_us == 0u || rows[i].budget_us > EXEC_FRAME_US) {
            return EXEC_E_BUDGET;
        }
        if (find_row(rows, i, rows[i].name) >= 0) {
            return EXEC_E_DUP;
        }
    }
    int prev = -1;
    for (uint32_t k = 0; k < nreq; k++) {
        int i = find_row(rows, nrows, req[k].name);
        if (i < 0) {
            *bad_row = k;
            return EXEC_E_MISSING;
        }
        *bad_row = (uint32_t)i;
        if (rows[i].period != req[k].period) {
            return EXEC_E_RATE;
        }
        if (i <= prev) {
            return EXEC_E_ORDER;
        }
        prev = i;
    }
    return 0;
}

int exec_init(exec_t *ex, const exec_row_t *rows, uint32_t nrows,
              const exec_rate_t *req, uint32_t nreq, double cycles_per_us)
{
    int rc = exec_check_table(rows, nrows, req, nreq, NULL);
    if (rc != 0) {
        return rc;
    }
    (void)memset(ex, 0, sizeof *ex);
    ex->rows = rows;
    ex->nrows = nrows;
    ex->frame_cyc = (uint64_t)((double)EXEC_FRAME_US * cycles_per_us);
    for (uint32_t i = 0; i < nrows; i++) {
        ex->budget_cyc[i] = (uint64_t)((double)rows[i].budget_us * cycles_per_us);
    }
    return 0;
}

/* frame % period == offset in 32-bit arithmetic: on the Cortex-M3 a 64-bit
 * remainder is a library call of a few hundred cycles, and every row asks
 * every frame (15 rows: about a tenth of the board's mean frame). With
 * frame = hi * 2^32 + lo, frame % p = ((hi % p) * (2^32 % p) + lo % p) % p,
 * where every product stays below p * p < 2^32 (p <= 65 535). */
bool exec_row_due(const exec_row_t *row, uint64_t frame)
{
    uint32_t p = row->period;
    if (p <= 1u) {
        return row->offset == 0u;     /* period 1: every frame */
    }
    uint32_t m = (uint32_t)frame % p;
    uint32_t hi = (uint32_t)(frame >> 32);
    if (hi != 0u) {
        uint32_t two32_mod_p = (0xFFFFFFFFu % p + 1u) % p;
        m = ((hi % p) * two32_mod_p % p + m) % p;
    }
    return m == row->offset;
}

void exec_frame(exec_t *ex, uint64_t frame)
{
    if (ex->frames != 0u && frame <= ex->last_frame) {
        ex->order_errors++;
    }
    uint64_t start = port_cycles();
    uint64_t t0 = start;
    for (uint32_t i = 0; i < ex->nrows; i++) {
        const exec_row_t *row = &ex->rows[i];
        if (!exec_row_due(row, frame)) {
            continue;
        }
        row->fn(frame);
        /* one clock read per task: the end of one is the start of the next */
        uint64_t t1 = port_cycles();
        uint64_t d = t1 - t0;
        exec_task_stats_t *st = &ex->task[i];
        st->runs++;
        st->total_cyc += d;
        if (d > st->max_cyc) {
            st->max_cyc = d;
        }
        if (d > ex->budget_cyc[i]) {
            st->overruns++;
        }
        t0 = t1;
    }
    uint64_t d = t0 - start;
    ex->frame_total_cyc += d;
    if (d > ex->frame_max_cyc) {
        ex->frame_max_cyc = d;
    }
    if (d > ex->frame_cyc) {
        ex->frame_overruns++;
    }
    ex->frames++;
    ex->last_frame = frame;
}
