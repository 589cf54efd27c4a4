/* bench_cmd - the time one command takes in the frame context (cmd_execute),
 * against the 200 us budget of the schedule's "commands" row. For each
 * command: median, 99th percentile and maximum of N runs, and the ratio of
 * the median to the budget, side by side in one run. The event queue is
 * drained between runs (not timed): the background's part.
 *   usage: bench_cmd [runs per command, default 20000] */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cmd.h"
#include "evt.h"
#include "ins.h"
#include "port_clock.h"

static int cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : x > y;
}

static void drain(void)
{
    evt_t e;
    while (evt_pop(&e)) {
    }
}

typedef struct {
    const char *line;
    const char *undo;     /* run after each (untimed) so that every run is alike */
} bench_t;

int main(int argc, char **argv)
{
    int runs = argc > 1 ? atoi(argv[1]) : 20000;
    if (runs < 100) {
        runs = 100;
    }
    ins_config_t cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.sea_state = 3;
    if (ins_init(&cfg, 0, NULL) != 0) {
        fprintf(stderr, "bench_cmd: ins_init failed\n");
        return 1;
    }
    for (uint64_t f = 0; f < 100; f++) {
        ins_frame(NULL, f);
    }
    drain();
    static const bench_t k[] = {
        {"SET ROLL_AMP = 10", "CANCEL"},
        {"set  roll_amp\t=  10.000001", "CANCEL"},
        {"SET NO_SUCH = 1", NULL},
        {"FAULT TIME_TAG = 86399999", "CANCEL"},
        {"FAULT HEADING = 400", NULL},
        {"SHOW ROLL_AMP", NULL},
        {"SHOW ALL", NULL},
        {"TURN TO STARBOARD AT 1.5 UNTIL COURSE 270", NULL},
        {"INCREASE SPEED TO 20 IN 5", "DECREASE SPEED TO 0 IN 0"},
        {"RESET GYRO", NULL},
        {"DX ON abcdefghijklmnopqrstuvwxyz012345", "DX OFF"},
        {"THIS IS NOT A COMMAND AT ALL", NULL},
        {"CANCEL", NULL},
    };
    /* ENTER with everything staged: the heaviest command */
    static const char *const k_stage_all[] = {
        "SET HEAVE_AMP = 1", "SET HEAVE_FREQ = 0.1", "SET HEAVE_PHASE = 10", "SET LAC_A = 1",
        "SET LAC_B = 1", "SET LAC_C = 1", "SET LIST = 1", "SET PITCH_AMP = 1",
        "SET PITCH_FREQ = 0.1", "SET PITCH_PHASE = 1", "SET ROLL_AMP = 1", "SET ROLL_FREQ = 0.1",
        "SET ROLL_PHASE = 1", "SET SHIP_COURSE = 1", "SET SURGE_AMP = 1", "SET SURGE_FREQ = 0.1",
        "SET SURGE_PHASE = 1", "SET SWAY_AMP = 1", "SET SWAY_FREQ = 0.1", "SET SWAY_PHASE = 1",
        "SET TRIM = 1", "SET YAW_AMP = 1", "SET YAW_FREQ = 0.1", "SET YAW_PHASE = 1",
        "FAULT ROLL = 1", "FAULT TIME_TAG = 5", "FAULT STATUS = 1", "FAULT SPEED = 1",
    };
    uint64_t *t = malloc(sizeof *t * (size_t)runs);
    if (t == NULL) {
        return 1;
    }
    const double budget_us = 200.0;
    printf("%-44s %10s %10s %10s %12s\n", "command (frame context)", "median_us", "p99_us",
           "max_us", "median/budget");
    size_t n = sizeof k / sizeof k[0];
    for (size_t i = 0; i <= n; i++) {
        const char *label = i < n ? k[i].line : "ENTER (24 SET + 4 FAULT staged)";
        for (int r = 0; r < runs; r++) {
            if (i == n) {
                for (size_t s = 0; s < sizeof k_stage_all / sizeof k_stage_all[0]; s++) {
                    cmd_execute(k_stage_all[s], 100, NULL);
                }
                drain();
            }
            uint64_t a = port_clock_ns();
            cmd_execute(i < n ? k[i].line : "ENTER", 100, NULL);
            uint64_t b = port_clock_ns();
            t[r] = b - a;
            drain();
            if (i < n && k[i].undo != NULL) {
                cmd_execute(k[i].undo, 100, NULL);
                drain();
            }
        }
        qsort(t, (size_t)runs, sizeof *t, cmp_u64);
        double med = (double)t[runs / 2] / 1000.0;
        double p99 = (double)t[(size_t)runs * 99 / 100] / 1000.0;
        double mx = (double)t[runs - 1] / 1000.0;
        printf("%-44.44s %10.3f %10.3f %10.3f %12.4f\n", label, med, p99, mx, med / budget_us);
    }
    free(t);
    printf("runs per command: %d; clock: CLOCK_MONOTONIC around each call\n", runs);
    return 0;
}
