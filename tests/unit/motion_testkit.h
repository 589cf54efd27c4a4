/* motion_testkit.h - shared pieces of the motion tests (test_motion.c,
 * test_motion_cmd.c, test_position.c; header only, static): a fresh INS
 * from a parameter file's text, a frame with its events discarded, and
 * angles in degrees wrapped. */
#ifndef MOTION_TESTKIT_H
#define MOTION_TESTKIT_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "evt.h"
#include "ins.h"
#include "msg.h"
#include "tcheck.h"

/* not every test uses every piece */
#define MKIT __attribute__((unused)) static

/* ins_init with initial BIT passed: the defaults of sea_state, then the
 * parameter text params (NULL: none); GMT gmt0_ms at frame 0. */
MKIT ins_t *mkit_start(const char *params, int sea_state, uint32_t gmt0_ms)
{
    ins_config_t cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.sea_state = sea_state;
    cfg.params_text = params;
    cfg.params_len = params != NULL ? strlen(params) : 0;
    cfg.gmt0_ms = gmt0_ms;
    CHECK_EQ(ins_init(&cfg, MSG_BW_IBIT_RUN, NULL), 0);
    return ins_state();
}

/* Frame n, and the events it raised discarded. */
MKIT void mkit_frame(uint64_t n)
{
    evt_t e;
    ins_frame(NULL, n);
    while (evt_pop(&e)) {
    }
}

/* degrees wrapped to [0, 360) */
MKIT double wrap360(double d)
{
    double r = d - 360.0 * floor(d / 360.0);
    return r >= 360.0 ? r - 360.0 : r;
}

/* angle difference in degrees, wrapped to [-180, 180) */
MKIT double adiff(double a, double b)
{
    double d = fmod(a - b, 360.0);
    if (d >= 180.0) {
        d -= 360.0;
    } else if (d < -180.0) {
        d += 360.0;
    }
    return d;
}

#endif
