/* nav.c - the navigation state (nav.h), read from the parameter database. */
#include "nav.h"

#include <string.h>

int nav_state(const param_set_t *db, nav_state_t *out)
{
    int rc = 0;
    const double m = db->v[PARAM_NAV_MODE];
    (void)memset(out, 0, sizeof *out);
    out->pos_m = db->v[PARAM_NAV_POS_SIGMA];
    out->vel_mps = db->v[PARAM_NAV_VEL_SIGMA];
    out->hdg_deg = db->v[PARAM_NAV_HDG_SIGMA];
    out->roll_deg = db->v[PARAM_NAV_ROLL_SIGMA];
    out->pitch_deg = db->v[PARAM_NAV_PITCH_SIGMA];
    out->heave_m = db->v[PARAM_NAV_HEAVE_SIGMA];
    if (param_check(PARAM_NAV_MODE, m) == 0) {
        const int mode = (int)m;
        out->mode = (nav_mode_t)mode;
    } else {
        out->mode = NAV_ALIGNING;
        rc = NAV_E_MODE;
    }
    return rc;
}

const char *nav_mode_name(nav_mode_t mode)
{
    const char *name = param_enum_name(PARAM_NAV_MODE, (double)mode);
    return name != NULL ? name : "?";
}

bool nav_aligned(nav_mode_t mode)
{
    return mode == NAV_AIDED || mode == NAV_UNAIDED;
}

bool nav_aided(nav_mode_t mode)
{
    return mode == NAV_AIDED;
}
