/* test_exec.c - the cyclic executive: exec_check_table accepts the INS
 * schedule and rejects bad tables (offset >= period, wrong order, wrong
 * rate, missing row, ...); exec_frame runs every row when it is due, in
 * table order; the per-task statistics count runs and budget overruns; and
 * the INS schedule, driven through ins_init() + ins_frame(), has the rates
 * and the frame order of motion.md 2 (typed in again here). */
#include <stdio.h>
#include <string.h>

#include "evt.h"
#include "exec.h"
#include "ins.h"
#include "msg.h"
#include "port_clock.h"
#include "tcheck.h"

/* ---- a task log ---- */
#define LOG_MAX 64
static int s_log[LOG_MAX];
static int s_nlog;
static uint64_t s_runs[8];
static uint64_t s_last_frame[8];

static void note(int task, uint64_t frame)
{
    if (s_nlog < LOG_MAX) {
        s_log[s_nlog++] = task;
    }
    s_runs[task]++;
    s_last_frame[task] = frame;
}

static void t0(uint64_t f) { note(0, f); }
static void t1(uint64_t f) { note(1, f); }
static void t2(uint64_t f) { note(2, f); }
static void t3(uint64_t f) { note(3, f); }
static void t4(uint64_t f) { note(4, f); }

/* Spins for about 30 us of port_clock_ns. */
static void t_slow(uint64_t f)
{
    uint64_t end = port_clock_ns() + 30000u;
    while (port_clock_ns() < end) {
    }
    note(5, f);
}

static void reset_log(void)
{
    s_nlog = 0;
    memset(s_runs, 0, sizeof s_runs);
    memset(s_last_frame, 0, sizeof s_last_frame);
}

/* number of n in [0, frames) with n % period == offset */
static uint64_t due_count(uint64_t frames, uint64_t period, uint64_t offset)
{
    return frames > offset ? (frames - 1 - offset) / period + 1 : 0;
}

static const exec_row_t k_good[] = {
    {"a", t0, 1, 0, 100},
    {"b", t1, 16, 3, 100},
    {"c", t2, 508, 0, 100},
    {"d", t3, 24, 0, 100},
    {"e", t4, 384, 192, 2560},
};
static const exec_rate_t k_req[] = {{"a", 1}, {"b", 16}, {"c", 508}, {"e", 384}};

static void test_check_table(void)
{
    uint32_t bad = 99;
    CHECK_EQ(exec_check_table(k_good, 5, k_req, 4, &bad), 0);
    CHECK_EQ(exec_check_table(k_good, 5, NULL, 0, &bad), 0);
    CHECK_EQ(exec_check_table(k_good, 5, k_req, 4, NULL), 0);

    exec_row_t t[6];
    /* offset >= period */
    memcpy(t, k_good, sizeof k_good);
    t[1].offset = 16;
    CHECK_EQ(exec_check_table(t, 5, k_req, 4, &bad), EXEC_E_PERIOD);
    CHECK_EQ(bad, 1);
    t[1].offset = 17;
    CHECK_EQ(exec_check_table(t, 5, k_req, 4, &bad), EXEC_E_PERIOD);
    memcpy(t, k_good, sizeof k_good);
    t[0].offset = 1;   /* period 1: only offset 0 */
    CHECK_EQ(exec_check_table(t, 5, k_req, 4, &bad), EXEC_E_PERIOD);
    CHECK_EQ(bad, 0);
    /* period 0 */
    memcpy(t, k_good, sizeof k_good);
    t[2].period = 0;
    CHECK_EQ(exec_check_table(t, 5, k_req, 4, &bad), EXEC_E_PERIOD);
    CHECK_EQ(bad, 2);
    /* no function, no name */
    memcpy(t, k_good, sizeof k_good);
    t[3].fn = NULL;
    CHECK_EQ(exec_check_table(t, 5, k_req, 4, &bad), EXEC_E_PERIOD);
    CHECK_EQ(bad, 3);
    memcpy(t, k_good, sizeof k_good);
    t[3].name = NULL;
    CHECK_EQ(exec_check_table(t, 5, k_req, 4, &bad), EXEC_E_PERIOD);
    /* budgets: 0 and over the frame refused, exactly the frame allowed */
    memcpy(t, k_good, sizeof k_good);
    t[4].budget_us = 0;
    CHECK_EQ(exec_check_table(t, 5, k_req, 4, &bad), EXEC_E_BUDGET);
    CHECK_EQ(bad, 4);
    t[4].budget_us = 2561;
    CHECK_EQ(exec_check_table(t, 5, k_req, 4, &bad), EXEC_E_BUDGET);
    t[4].budget_us = 2560;
    CHECK_EQ(exec_check_table(t, 5, k_req, 4, &bad), 0);
    /* wrong rate */
    memcpy(t, k_good, sizeof k_good);
    t[1].period = 8;
    CHECK_EQ(exec_check_table(t, 5, k_req, 4, &bad), EXEC_E_RATE);
    CHECK_EQ(bad, 1);
    memcpy(t, k_good, sizeof k_good);
    t[2].period = 507;
    CHECK_EQ(exec_check_table(t, 5, k_req, 4, &bad), EXEC_E_RATE);
    CHECK_EQ(bad, 2);
    /* wrong order: c before b */
    memcpy(t, k_good, sizeof k_good);
    t[1] = k_good[2];
    t[2] = k_good[1];
    CHECK_EQ(exec_check_table(t, 5, k_req, 4, &bad), EXEC_E_ORDER);
    /* wrong order: e first */
    memcpy(t, k_good, sizeof k_good);
    t[0] = k_good[4];
    t[4] = k_good[0];
    CHECK_EQ(exec_check_table(t, 5, k_req, 4, &bad), EXEC_E_ORDER);
    /* rows not named in the requirements may sit anywhere */
    memcpy(t, k_good, sizeof k_good);
    t[0] = k_good[3];
    t[1] = k_good[0];
    t[2] = k_good[1];
    t[3] = k_good[2];
    CHECK_EQ(exec_check_table(t, 5, k_req, 4, &bad), 0);
    /* missing row: bad_row indexes the requirement */
    memcpy(t, k_good, sizeof k_good);
    t[2].name = "c2";
    CHECK_EQ(exec_check_table(t, 5, k_req, 4, &bad), EXEC_E_MISSING);
    CHECK_EQ(bad, 2);
    CHECK_EQ(exec_check_table(k_good, 4, k_req, 4, &bad), EXEC_E_MISSING);
    CHECK_EQ(bad, 3);
    /* duplicate name */
    memcpy(t, k_good, sizeof k_good);
    t[5] = k_good[1];
    CHECK_EQ(exec_check_table(t, 6, k_req, 4, &bad), EXEC_E_DUP);
    CHECK_EQ(bad, 5);
    /* size */
    CHECK_EQ(exec_check_table(k_good, 0, k_req, 4, &bad), EXEC_E_SIZE);
    CHECK_EQ(exec_check_table(NULL, 3, k_req, 4, &bad), EXEC_E_SIZE);
    exec_row_t many[EXEC_MAX_ROWS + 1];
    char names[EXEC_MAX_ROWS + 1][8];
    for (uint32_t i = 0; i < EXEC_MAX_ROWS + 1; i++) {
        snprintf(names[i], sizeof names[i], "r%u", i);
        many[i] = (exec_row_t){names[i], t0, 1, 0, 10};
    }
    CHECK_EQ(exec_check_table(many, EXEC_MAX_ROWS, NULL, 0, &bad), 0);
    CHECK_EQ(exec_check_table(many, EXEC_MAX_ROWS + 1, NULL, 0, &bad), EXEC_E_SIZE);

    /* exec_init refuses what the check refuses */
    exec_t ex;
    memcpy(t, k_good, sizeof k_good);
    t[1].period = 8;
    CHECK_EQ(exec_init(&ex, t, 5, k_req, 4, 1000.0), EXEC_E_RATE);
    CHECK_EQ(exec_init(&ex, k_good, 5, k_req, 4, 1000.0), 0);
    /* every code has a message */
    static const int codes[] = {EXEC_E_PERIOD, EXEC_E_BUDGET, EXEC_E_MISSING,
                                EXEC_E_RATE, EXEC_E_ORDER, EXEC_E_SIZE, EXEC_E_DUP};
    for (size_t i = 0; i < sizeof codes / sizeof codes[0]; i++) {
        CHECK(strcmp(exec_strerror(codes[i]), exec_strerror(12345)) != 0);
    }
}

static void test_frames(void)
{
    exec_t ex;
    CHECK_EQ(exec_init(&ex, k_good, 5, k_req, 4, port_cycles_per_us()), 0);
    reset_log();
    /* frame 0: a, c, d (offset 0) in table order */
    exec_frame(&ex, 0);
    CHECK_EQ(s_nlog, 3);
    CHECK_EQ(s_log[0], 0);
    CHECK_EQ(s_log[1], 2);
    CHECK_EQ(s_log[2], 3);
    /* frame 3: a, b */
    reset_log();
    exec_frame(&ex, 3);
    CHECK_EQ(s_nlog, 2);
    CHECK_EQ(s_log[0], 0);
    CHECK_EQ(s_log[1], 1);
    /* frame 192: a, d, e */
    reset_log();
    exec_frame(&ex, 192);
    CHECK_EQ(s_nlog, 3);
    CHECK_EQ(s_log[0], 0);
    CHECK_EQ(s_log[1], 3);
    CHECK_EQ(s_log[2], 4);
    /* frame 1: a only */
    reset_log();
    exec_frame(&ex, 1);
    CHECK_EQ(s_nlog, 1);
    CHECK_EQ(s_log[0], 0);

    /* counts over many frames, against the closed count */
    CHECK_EQ(exec_init(&ex, k_good, 5, k_req, 4, port_cycles_per_us()), 0);
    reset_log();
    const uint64_t N = 508u * 384u + 77u;
    for (uint64_t n = 0; n < N; n++) {
        exec_frame(&ex, n);
    }
    for (int i = 0; i < 5; i++) {
        uint64_t want = due_count(N, k_good[i].period, k_good[i].offset);
        CHECK_EQ(s_runs[i], want);
        CHECK_EQ(ex.task[i].runs, want);
        CHECK(ex.task[i].max_cyc <= ex.task[i].total_cyc);
    }
    CHECK_EQ(ex.frames, N);
    CHECK_EQ(ex.last_frame, N - 1);
    CHECK_EQ(ex.order_errors, 0);
    CHECK(ex.frame_max_cyc <= ex.frame_total_cyc);
    /* the last run of each row was its last due frame */
    CHECK_EQ(s_last_frame[2], 508u * 384u);
    CHECK_EQ(s_last_frame[4], 192u + 384u * 508u - 384u);

    /* a repeated or backward frame number is counted */
    exec_frame(&ex, N - 1);
    exec_frame(&ex, 5);
    CHECK_EQ(ex.order_errors, 2);
    exec_frame(&ex, 6);
    CHECK_EQ(ex.order_errors, 2);
    CHECK(exec_row_due(&k_good[1], 19));
    CHECK(!exec_row_due(&k_good[1], 18));
    /* the 32-bit remainder against the 64-bit one, beyond 2^32 frames too,
     * for the schedule's periods and the largest one */
    static const uint16_t k_periods[] = {1, 2, 3, 16, 384, 508, 1000, 65521, 65535};
    uint64_t x = 0x9E3779B97F4A7C15ull;
    for (unsigned k = 0; k < sizeof k_periods / sizeof k_periods[0]; k++) {
        for (int n = 0; n < 2000; n++) {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            uint64_t f = n < 1000 ? x : (x >> (n % 40));     /* small and huge frames */
            exec_row_t r = {.name = "r", .fn = NULL, .period = k_periods[k],
                            .offset = (uint16_t)(f % k_periods[k]), .budget_us = 1};
            CHECK(exec_row_due(&r, f));
            r.offset = (uint16_t)((f + 1u) % k_periods[k]);
            CHECK(exec_row_due(&r, f) == (k_periods[k] == 1u));
        }
    }
}

static void test_overruns(void)
{
    static const exec_row_t rows[] = {
        {"fast", t0, 1, 0, 2560},
        {"slow", t_slow, 2, 1, 5},     /* 30 us against 5 us */
        {"roomy", t_slow, 4, 0, 2000}, /* 30 us against 2000 us */
    };
    exec_t ex;
    CHECK_EQ(exec_init(&ex, rows, 3, NULL, 0, port_cycles_per_us()), 0);
    reset_log();
    for (uint64_t n = 0; n < 100; n++) {
        exec_frame(&ex, n);
    }
    CHECK_EQ(ex.task[0].runs, 100);
    CHECK_EQ(ex.task[0].overruns, 0);
    CHECK_EQ(ex.task[1].runs, 50);
    CHECK_EQ(ex.task[1].overruns, 50);
    CHECK_EQ(ex.task[2].runs, 25);
    /* the same work within a roomy budget: not an overrun (allowing for the
     * odd preemption on a shared host) */
    CHECK(ex.task[2].overruns < 5);
    /* 30 us spins: max and mean at least 30 us of cycles */
    double cyc_us = port_cycles_per_us();
    CHECK((double)ex.task[1].max_cyc >= 29.0 * cyc_us);
    CHECK((double)ex.task[1].total_cyc >= 50.0 * 29.0 * cyc_us);
    CHECK(ex.frame_max_cyc >= ex.task[1].max_cyc);
}

/* ---- the INS schedule ---- */

typedef struct {
    const char *name;
    uint16_t period;
} rate_t;

/* motion.md 2, in its frame order; msg_output carries the attitude (24) and
 * navigation (384) messages, which the protocol counts. */
static const rate_t k_motion_md[] = {
    {"attitude", 1}, {"heading", 1},   {"speed", 16}, {"displacement", 16},
    {"velocity", 16}, {"position", 508}, {"msg_output", 1},
};

static int row_index(const char *name)
{
    for (uint32_t i = 0; i < ins_schedule_rows; i++) {
        if (strcmp(ins_schedule[i].name, name) == 0) {
            return (int)i;
        }
    }
    return -1;
}

static void test_ins_schedule(void)
{
    uint32_t bad = 0;
    CHECK_EQ(exec_check_table(ins_schedule, ins_schedule_rows, ins_required_rates,
                              ins_required_rate_count, &bad), 0);
    /* against motion.md 2 directly */
    int prev = -1;
    for (size_t k = 0; k < sizeof k_motion_md / sizeof k_motion_md[0]; k++) {
        int i = row_index(k_motion_md[k].name);
        if (i < 0) {
            fprintf(stderr, "schedule has no row %s\n", k_motion_md[k].name);
        }
        CHECK(i >= 0);
        if (i < 0) {
            continue;
        }
        CHECK_EQ(ins_schedule[i].period, k_motion_md[k].period);
        CHECK(i > prev);
        prev = i;
    }
    /* runtime BIT at least once per second */
    int rb = row_index("rtbit");
    CHECK(rb >= 0);
    if (rb >= 0) {
        CHECK(ins_schedule[rb].period * 2560u <= 1000000u);
    }
    /* the operator commands run before the motion of the frame */
    int cmd = row_index("commands");
    CHECK(cmd >= 0 && cmd < row_index("attitude"));
    /* the requirement list covers motion.md 2 */
    for (size_t k = 0; k < sizeof k_motion_md / sizeof k_motion_md[0]; k++) {
        int found = 0;
        for (uint32_t r = 0; r < ins_required_rate_count; r++) {
            if (strcmp(ins_required_rates[r].name, k_motion_md[k].name) == 0 &&
                ins_required_rates[r].period == k_motion_md[k].period) {
                found = 1;
            }
        }
        CHECK(found);
    }

    /* drive the real frame: every row runs as often as its rate says */
    ins_config_t cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.sea_state = 7;
    CHECK_EQ(ins_init(&cfg, MSG_BW_IBIT_RUN, NULL), 0);
    const uint64_t N = 508u * 16u * 3u + 11u;   /* 24 395 frames, ~62 s */
    evt_t e;
    for (uint64_t n = 0; n < N; n++) {
        ins_frame(NULL, n);
        while (evt_pop(&e)) {
        }
    }
    const exec_t *ex = ins_exec();
    CHECK_EQ(ex->frames, N);
    CHECK_EQ(ex->order_errors, 0);
    for (uint32_t i = 0; i < ins_schedule_rows; i++) {
        uint64_t want = due_count(N, ins_schedule[i].period, ins_schedule[i].offset);
        if (ex->task[i].runs != want) {
            fprintf(stderr, "row %s ran %llu times, want %llu\n", ins_schedule[i].name,
                    (unsigned long long)ex->task[i].runs, (unsigned long long)want);
        }
        CHECK_EQ(ex->task[i].runs, want);
    }
    /* the position moved in each of its frames but frame 0 (the initial
     * position) */
    for (uint32_t i = 0; i < ins_schedule_rows; i++) {
        if (strcmp(ins_schedule[i].name, "position") == 0) {
            uint64_t off = ins_schedule[i].offset;
            CHECK_EQ(ins_state()->motion.s.pos_updates,
                     due_count(N, 508, off) - (off == 0 ? 1 : 0));
        }
    }
}

int main(void)
{
    test_check_table();
    test_frames();
    test_overruns();
    test_ins_schedule();
    return tcheck_done();
}
