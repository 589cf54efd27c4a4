/* con_screen.c - the console's screen model and formatting (see
 * con_screen.h). Background only. */
#include "con_screen.h"

#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "linkstat.h"
#include "motion.h"
#include "msg.h"
#include "nav.h"
#include "proto.h"
#include "simtime.h"
#include "txt.h"

#define RAD2DEG 57.29577951308232

/* ---- the grid ---- */

static void fill_row(char *dst, const char *text)
{
    size_t k = 0;
    for (; text != NULL && text[k] != '\0' && k < (size_t)CON_COLS; k++) {
        char c = text[k];
        dst[k] = (char)((c >= ' ' && c <= '~') ? c : ' ');
    }
    for (; k < (size_t)CON_COLS; k++) {
        dst[k] = ' ';
    }
    dst[CON_COLS] = '\0';
}

void con_screen_init(con_screen_t *s)
{
    (void)memset(s, 0, sizeof *s);
    for (int r = 0; r < CON_ROWS; r++) {
        fill_row(s->row[r], "");
    }
    s->dirty = ((uint32_t)1u << CON_ROWS) - 1u;
    s->cur_row = CON_INPUT_ROW;
    s->cur_col = (int)strlen(CON_PROMPT);
}

void con_screen_put(con_screen_t *s, int r, const char *text)
{
    if (r < 0 || r >= CON_ROWS) {
        return;
    }
    char tmp[CON_COLS + 1];
    fill_row(tmp, text);
    if (memcmp(tmp, s->row[r], CON_COLS) != 0) {
        (void)memcpy(s->row[r], tmp, sizeof tmp);
        s->dirty |= (uint32_t)1u << (unsigned)r;
    }
}

void con_screen_size(con_screen_t *s, int rows, int cols)
{
    bool small = rows < CON_ROWS || cols < CON_COLS;
    if (small != s->small) {
        s->dirty = ((uint32_t)1u << CON_ROWS) - 1u;
    }
    s->small = small;
    if (small) {
        (void)snprintf(s->small_msg, sizeof s->small_msg,
                       "Terminal too small: the console needs 80 x 24, this one is %d x %d. "
                       "Enlarge it.", cols, rows);
    }
}

/* ---- pieces ---- */

void con_fmt_latlon(char *out, size_t cap, double deg, bool is_lat)
{
    char hemi = (char)(is_lat ? (deg < 0.0 ? 'S' : 'N') : (deg < 0.0 ? 'W' : 'E'));
    double a = fabs(deg);
    /* round to the 1e-4 minute shown, then split, so 59.99995' carries */
    double tenk = floor(a * 60.0 * 10000.0 + 0.5);
    long long whole_min = (long long)(tenk / 10000.0);
    int d = (int)(whole_min / 60);
    double m = (tenk - (double)d * 60.0 * 10000.0) / 10000.0;
    (void)snprintf(out, cap, is_lat ? "%c %02d %07.4f'" : "%c %03d %07.4f'", hemi, d, m);
}

double con_param_value(const ins_snapshot_t *s, param_id_t id)
{
    switch (id) {
    case PARAM_SHIP_COURSE: return s->motion.course_deg;
    case PARAM_LATITUDE: return s->motion.lat_rad * RAD2DEG;
    case PARAM_LONGITUDE: return s->motion.lon_rad * RAD2DEG;
    case PARAM_SPEED: return s->motion.speed_kt;
    case PARAM_SEA_STATE: return (double)s->sea_state;
    default: return (unsigned)id < (unsigned)PARAM_COUNT ? s->db.v[id] : 0.0;
    }
}

/* ---- the navigation state (nav.h): its own row ---- */

void con_fmt_nav(char *out, size_t cap, const param_set_t *db)
{
    nav_state_t n;
    char line[160];
    (void)nav_state(db, &n);
    /* at most 80 characters at the ranges' ends (param.c) */
    (void)snprintf(line, sizeof line, "NAV %-8s SIGMA POS %.4g m VEL %.3g m/s HDG %.4g R %.4g P %.4g deg HV %.3g m",
                   nav_mode_name(n.mode), n.pos_m, n.vel_mps, n.hdg_deg, n.roll_deg,
                   n.pitch_deg, n.heave_m);
    (void)txt_copy(out, cap, line);
}

/* ---- status display area ---- */

void con_fmt_status(char rows[CON_STATUS_ROWS][CON_COLS + 1], const ins_snapshot_t *s)
{
    const motion_state_t *m = &s->motion;
    char gmt[16], tgr[16], lat[24], lon[24];
    (void)simtime_fmt_gmt(s->gmt_ms, gmt, sizeof gmt);
    (void)simtime_fmt_gmt(s->tgr_ms, tgr, sizeof tgr);
    con_fmt_latlon(lat, sizeof lat, m->lat_rad * RAD2DEG, true);
    con_fmt_latlon(lon, sizeof lon, m->lon_rad * RAD2DEG, false);
    char r[CON_STATUS_ROWS][128];
    (void)memset(r, 0, sizeof r);
    (void)snprintf(r[0], sizeof r[0], "GMT %s   TGR %s   SIM %11.3f s   SEA STATE %d",
                   gmt, tgr, s->t_s, s->sea_state);
    (void)snprintf(r[1], sizeof r[1], "LATITUDE  %s     LONGITUDE  %s", lat, lon);
    (void)snprintf(r[2], sizeof r[2], "HEADING %8.3f deg     COURSE %8.3f deg     SPEED %7.3f kt",
                   m->heading_deg, m->course_deg, m->speed_kt);
    if (m->turning) {
        (void)snprintf(r[3], sizeof r[3], "TURN    TO %s AT %.3f deg/s UNTIL COURSE %.3f",
                       m->turn_dir < 0 ? "PORT" : "STARBOARD", m->turn_rate_dps, m->turn_to_deg);
    } else {
        (void)snprintf(r[3], sizeof r[3], "TURN    none");
    }
    if (m->speed_changing) {
        double left = m->spd_t0_s + m->spd_dur_s - s->t_s;
        (void)snprintf(r[4], sizeof r[4], "SPEED CHANGE  %s TO %.3f kt, %.1f s to go",
                       m->spd_to_kt >= m->spd_from_kt ? "INCREASE" : "DECREASE", m->spd_to_kt,
                       left > 0.0 ? left : 0.0);
    } else {
        (void)snprintf(r[4], sizeof r[4], "SPEED CHANGE  none");
    }
    (void)snprintf(r[5], sizeof r[5], "ROLL  %+9.3f deg    ROLL RATE    %+9.4f deg/s    V_N %+9.3f ft/s",
                   m->roll_deg, m->roll_rate_dps, m->vel_n_fps);
    (void)snprintf(r[6], sizeof r[6], "PITCH %+9.3f deg    PITCH RATE   %+9.4f deg/s    V_E %+9.3f ft/s",
                   m->pitch_deg, m->pitch_rate_dps, m->vel_e_fps);
    (void)snprintf(r[7], sizeof r[7], "YAW   %+9.3f deg    HEADING RATE %+9.4f deg/s    V_Z %+9.3f ft/s",
                   m->yaw_deg, m->heading_rate_dps, m->vel_z_fps);
    (void)snprintf(r[8], sizeof r[8], "VEL INTEGRAL  N %+13.3f ft    E %+13.3f ft", m->vi_n_ft, m->vi_e_ft);
    (void)snprintf(r[9], sizeof r[9], "SURGE %+8.3f ft      SWAY %+8.3f ft      HEAVE %+8.3f ft",
                   m->surge_ft, m->sway_ft, m->heave_ft);
    char faults[24], staged[48];
    if (s->fault_active == 0u) {
        (void)snprintf(faults, sizeof faults, "none");
    } else {
        int n = 0;
        for (int i = 0; i < (int)MSG_F_COUNT; i++) {
            if (((s->fault_active >> (unsigned)i) & 1u) != 0u) {
                n++;
            }
        }
        (void)snprintf(faults, sizeof faults, "%d field%s held", n, n == 1 ? "" : "s");
    }
    if (s->staged_params == 0u && s->staged_faults == 0u) {
        (void)snprintf(staged, sizeof staged, "none");
    } else {
        (void)snprintf(staged, sizeof staged, "%u SET %u FAULT",
                       (unsigned)s->staged_params, (unsigned)s->staged_faults);
    }
    (void)snprintf(r[10], sizeof r[10], "STATUS 0x%04X  BIT_WORD 0x%04X  FAULTS %s  STAGED %s",
                   (unsigned)s->status, (unsigned)s->bit_word, faults, staged);
    if (s->staged_params != 0u || s->staged_faults != 0u) {
        nav_state_t n;
        (void)nav_state(&s->db, &n);
        (void)snprintf(r[11], sizeof r[11], "staged changes wait for ENTER (CANCEL discards them)   NAV %s",
                       nav_mode_name(n.mode));
    } else {
        con_fmt_nav(r[11], sizeof r[11], &s->db);
    }
    for (int i = 0; i < CON_STATUS_ROWS; i++) {
        fill_row(rows[i], r[i]);
    }
}

/* cell k of a page of three columns of 26 characters, rows 1..10/11 */
static void put_cell(char r[][CON_COLS + 1], int row, int col, const char *cell)
{
    size_t len = strlen(r[row]);
    while ((int)len < col) {
        r[row][len++] = ' ';
    }
    r[row][len] = '\0';
    (void)txt_copy(r[row] + len, (size_t)CON_COLS + 1u - len, cell);
}

void con_fmt_show_all(char rows[CON_STATUS_ROWS][CON_COLS + 1], const ins_snapshot_t *s)
{
    char r[CON_STATUS_ROWS][CON_COLS + 1];
    (void)memset(r, 0, sizeof r);
    (void)snprintf(r[0], sizeof r[0], "ALL PARAMETERS (periodic display suspended: RESUME restores it)");
    /* 28 parameters in three columns of 26 characters, rows 1..10: the
     * longest name has 11 characters, the longest unit ("RAD/S") 5, and a
     * blank stays between the columns; the navigation state's on row 11 */
    for (int i = 0; i < (int)PARAM_NAV_MODE; i++) {
        const param_info_t *pi = param_info((param_id_t)i);
        char cell[40];
        (void)snprintf(cell, sizeof cell, "%-11s%8.4g %-5s", pi->name,
                       con_param_value(s, (param_id_t)i), pi->unit);
        put_cell(r, 1 + i % 10, (i / 10) * 26, cell);
    }
    con_fmt_nav(r[11], sizeof r[11], &s->db);
    for (int i = 0; i < CON_STATUS_ROWS; i++) {
        fill_row(rows[i], r[i]);
    }
}

void con_fmt_show_link(char rows[CON_STATUS_ROWS][CON_COLS + 1], const ins_snapshot_t *s)
{
    char r[CON_STATUS_ROWS][CON_COLS + 1];
    (void)memset(r, 0, sizeof r);
    (void)snprintf(r[0], sizeof r[0], "LINK %s, OUTPUT 0x%04X (display suspended: RESUME restores it)",
                   proto_link_name(s->link), (unsigned)s->data_id);
    linkstat_t st[LINKSTAT_COUNT];
    linkstat_list(&s->proto, &s->pio, st);
    /* 32 counters in three columns of 26 characters, rows 1..11 */
    for (int i = 0; i < LINKSTAT_COUNT; i++) {
        char cell[40];
        (void)snprintf(cell, sizeof cell, "%-16s%9" PRIu32, st[i].name, st[i].value);
        put_cell(r, 1 + i % 11, (i / 11) * 26, cell);
    }
    for (int i = 0; i < CON_STATUS_ROWS; i++) {
        fill_row(rows[i], r[i]);
    }
}

void con_fmt_dx_label(char *out, size_t cap, const char *link_desc)
{
    char t[CON_COLS * 2];
    (void)snprintf(t, sizeof t, "-- DX / INTERFACE: %s ", link_desc != NULL ? link_desc : "?");
    size_t n = strlen(t);
    while (n < (size_t)CON_COLS && n + 1u < sizeof t) {
        t[n++] = '-';
    }
    t[n < (size_t)CON_COLS ? n : (size_t)CON_COLS] = '\0';
    (void)txt_copy(out, cap, t);
}

/* ---- alert display area ---- */

void con_fmt_alert(char rows[2][CON_COLS + 1], const alert_list_t *l)
{
    const alert_t *a = alert_list_displayed(l);
    char r0[128], r1[ALERT_DETAIL_LEN + 4u];
    uint32_t pending = alert_list_pending(l);
    if (a == NULL) {
        (void)snprintf(r0, sizeof r0, "no alert");
        r1[0] = '\0';
    } else {
        char gmt[16];
        (void)simtime_fmt_gmt(a->gmt_ms, gmt, sizeof gmt);
        char pend[24];
        (void)snprintf(pend, sizeof pend, "%u PENDING", (unsigned)pending);
        (void)snprintf(r0, sizeof r0, "%s  %-50.50s %13s", gmt, alert_text(a->id), pend);
        /* a detail the indented row cannot hold takes the whole row (at
         * most 75 characters come from the longest names: test_con_screen) */
        const size_t dl = strlen(a->detail);
        (void)snprintf(r1, sizeof r1, "%s%s", dl + 2u <= (size_t)CON_COLS ? "  " : "",
                       a->detail);
    }
    fill_row(rows[0], r0);
    fill_row(rows[1], r1);
}

/* ---- DX and interface status area ---- */

static const char *selection_name(uint16_t id)
{
    switch (id & MSG_SEL_VALID_MASK) {
    case 0: return "none";
    case MSG_SEL_ATTITUDE: return "ATT";
    case MSG_SEL_NAV: return "NAV";
    default: return "ATT+NAV";
    }
}

void con_fmt_dx_link(char rows[4][CON_COLS + 1], const ins_snapshot_t *s,
                     bool have_snap, const dx_writer_t *dx, const char *link_desc)
{
    char r[4][160];
    (void)memset(r, 0, sizeof r);
    if (dx == NULL) {
        (void)snprintf(r[0], sizeof r[0], "DX %s", have_snap && s->dx == CMD_DX_ON ? "ON" : "OFF");
    } else if (dx->state == DX_STATE_ON) {
        /* counts as %.0f: exact below 2^53; newlib-nano has no %llu */
        const uint64_t records = dx->records + dx->buf_records;
        (void)snprintf(r[0], sizeof r[0], "DX ON     file %s   %.0f records", dx->name,
                       (double)records);
    } else if (dx->state == DX_STATE_ERROR) {
        (void)snprintf(r[0], sizeof r[0], "DX ERROR  file %s: %s failed: %s (DX ON retries)",
                       dx->name, dx->err_op != NULL ? dx->err_op : "?", strerror(-dx->err));
    } else if (dx->name[0] != '\0') {
        (void)snprintf(r[0], sizeof r[0], "DX OFF    last file %s, %.0f records", dx->name,
                       (double)dx->records);
    } else {
        (void)snprintf(r[0], sizeof r[0], "DX OFF");
    }
    (void)link_desc;     /* named on the label row (con_fmt_dx_label) */
    if (!have_snap) {
        (void)snprintf(r[1], sizeof r[1], "LINK ?");
    } else {
        const proto_counters_t *p = &s->proto;
        (void)snprintf(r[1], sizeof r[1],
                       "LINK %-8s  OUTPUT %s (0x%04X)   ATTN RX 1:%" PRIu32 " 2:%" PRIu32
                       " 4:%" PRIu32 "  TX 1:%" PRIu32,
                       proto_link_name(s->link), selection_name(s->data_id), (unsigned)s->data_id,
                       p->attn1_received, p->attn2_received, p->attn4_received, p->attn1_sent);
        (void)snprintf(r[2], sizeof r[2],
                       "SENT att %" PRIu32 " nav %" PRIu32 " t&s %" PRIu32 " test %" PRIu32
                       "  RECEIVED test %" PRIu32 " select %" PRIu32 "  NAK rx %" PRIu32
                       " tx %" PRIu32,
                       p->msgs_sent[MSG_TYPE_ATTITUDE], p->msgs_sent[MSG_TYPE_NAV],
                       p->msgs_sent[MSG_TYPE_TIME_STATUS], p->msgs_sent[MSG_TYPE_TEST],
                       p->msgs_received[MSG_TYPE_TEST], p->msgs_received[MSG_TYPE_SELECT],
                       p->naks_received, p->naks_sent);
        /* every anomaly, compactly (SHOW LINK names them in full); the word
         * driver counts the bytes resynchronisation discarded */
        uint32_t link_err = s->pio.link_errors > p->link_errors ? s->pio.link_errors
                                                                : p->link_errors;
        (void)snprintf(r[3], sizeof r[3],
                       "RETX %" PRIu32 " DROP %" PRIu32 " TMO %" PRIu32 " ABRT %" PRIu32
                       " REPL %" PRIu32 "  ERR link %" PRIu32 " proto %" PRIu32 " stray %" PRIu32
                       " >32 %" PRIu32 " ign %" PRIu32,
                       p->retransmissions, p->drops, p->timeouts, p->aborted, p->replaced,
                       link_err, p->protocol_errors, p->stray_data, p->excess_words, p->ignored);
    }
    for (int i = 0; i < 4; i++) {
        fill_row(rows[i], r[i]);
    }
}

/* ---- input display area ---- */

void con_fmt_input(char *row, size_t cap, const char *line, uint32_t cursor, int *cur_col)
{
    const int width = CON_COLS - (int)strlen(CON_PROMPT) - 1;  /* keep the last column free */
    size_t len = strlen(line);
    size_t start = 0;
    if ((int)cursor > width) {
        start = cursor - (uint32_t)width;
    }
    (void)snprintf(row, cap, "%s%.*s", CON_PROMPT, width, start < len ? line + start : "");
    if (cur_col != NULL) {
        const size_t shown = cursor - start;   /* 0..width */
        *cur_col = (int)strlen(CON_PROMPT) + (int)shown;
    }
}

/* ---- plain lines ---- */

void con_fmt_alert_detail(char *out, size_t cap, const evt_t *e)
{
    size_t k = 0;
    out[0] = '\0';
    if (e->name[0] != '\0') {
        k += (size_t)snprintf(out + k, cap - k, "%s", e->name);
    }
    if (e->has_value && k < cap) {
        k += (size_t)snprintf(out + k, cap - k, "%s%.10g", k > 0u ? " = " : "", e->value);
    }
    if (e->text[0] != '\0' && k < cap) {
        /* the reason in parentheses after a name or value, else alone */
        k += (size_t)snprintf(out + k, cap - k, k > 0u ? " (%s)" : "%s", e->text);
    }
    (void)k;
}

void con_fmt_alert_line(char *out, size_t cap, const alert_t *a)
{
    char gmt[16];
    (void)simtime_fmt_gmt(a->gmt_ms, gmt, sizeof gmt);
    if (a->detail[0] != '\0') {
        (void)snprintf(out, cap, "%s ALERT %s: %s", gmt, alert_text(a->id), a->detail);
    } else {
        (void)snprintf(out, cap, "%s ALERT %s", gmt, alert_text(a->id));
    }
}

void con_fmt_reply(char *out, size_t cap, const evt_t *e)
{
    if (e->has_value != 0u) {
        (void)snprintf(out, cap, "%s = %.10g%s%s", e->name, e->value, e->text[0] ? " " : "", e->text);
    } else {
        (void)snprintf(out, cap, "%s%s%s", e->name, e->text[0] ? " " : "", e->text);
    }
}

void con_fmt_status_line(char *out, size_t cap, const ins_snapshot_t *s,
                         const dx_writer_t *dx)
{
    char gmt[16];
    (void)simtime_fmt_gmt(s->gmt_ms, gmt, sizeof gmt);
    const motion_state_t *m = &s->motion;
    const char *dxs = dx != NULL ? dx_state_name(dx->state)
                                 : (s->dx == CMD_DX_ON ? "ON" : "OFF");
    /* the navigation mode last: a line console shows it too (nav.h) */
    const char *nav = param_enum_name(PARAM_NAV_MODE, s->db.v[PARAM_NAV_MODE]);
    (void)snprintf(out, cap,
                   "%s t=%.2f hdg %.2f crs %.2f spd %.2f roll %.2f pitch %.2f "
                   "lat %.5f lon %.5f link %s dx %s status 0x%04X nav %s",
                   gmt, s->t_s, m->heading_deg, m->course_deg, m->speed_kt, m->roll_deg,
                   m->pitch_deg, m->lat_rad * RAD2DEG, m->lon_rad * RAD2DEG,
                   proto_link_name(s->link), dxs, (unsigned)s->status,
                   nav != NULL ? nav : "?");
}

void con_fmt_link_counters(char *out, size_t cap, const proto_counters_t *p,
                           const pio_counters_t *io)
{
    linkstat_t st[LINKSTAT_COUNT];
    linkstat_list(p, io, st);
    size_t k = (size_t)snprintf(out, cap, "link counters:");
    for (int i = 0; i < LINKSTAT_COUNT && k < cap; i++) {
        k += (size_t)snprintf(out + k, cap - k, "%s %s %" PRIu32, i > 0 ? "," : "", st[i].name,
                              st[i].value);
    }
}
