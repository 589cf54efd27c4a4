/* nav.h - the INS's navigation state: what a ship's INS reports about
 * itself, its mode and its one-sigma accuracies (docs/nmea-pcap.md, the
 * navigation state).
 * The state is the parameter database's NAV_* parameters (param.h): the
 * frame context owns it with the database, the operator and the script
 * change it with SET / ENTER, and every output (NMEA, console, trace)
 * reads it through nav_state. No storage of its own: the board's RAM. */
#ifndef NAV_H
#define NAV_H

#include <stdbool.h>

#include "param.h"

typedef enum {
    NAV_ALIGNING = PARAM_NAV_ALIGNING,  /* not yet aligned: no valid output */
    NAV_AIDED = PARAM_NAV_AIDED,        /* navigating, aided by GPS */
    NAV_UNAIDED = PARAM_NAV_UNAIDED,    /* navigating, pure inertial (dead reckoning) */
    NAV_MODE_COUNT
} nav_mode_t;

typedef struct {
    nav_mode_t mode;
    double pos_m;           /* horizontal position, one sigma */
    double vel_mps;         /* horizontal velocity */
    double hdg_deg;         /* true heading */
    double roll_deg, pitch_deg;
    double heave_m;
} nav_state_t;

#define NAV_E_MODE (-8001)  /* NAV_MODE holds no mode (never after param_check) */

/* The state in db. Returns 0, or NAV_E_MODE with out as ALIGNING (an
 * INS that does not know its mode claims nothing). */
int nav_state(const param_set_t *db, nav_state_t *out);
/* "ALIGNING", "AIDED", "UNAIDED"; "?" for no mode. */
const char *nav_mode_name(nav_mode_t mode);
/* Aligned: navigating (aided or not). Aided: a GPS fix is in the solution. */
bool nav_aligned(nav_mode_t mode);
bool nav_aided(nav_mode_t mode);

#endif
