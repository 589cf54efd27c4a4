/* ins.c - the INS application: init, frame tasks, background interfaces
 * (see ins.h). */
#include "ins.h"

#include <errno.h>
#include <stdatomic.h>
#include <string.h>

#include "alert.h"
#include "cmd.h"
#include "evt.h"
#include "ins_config.h"
#include "ins_tasks.h"
#include "nav.h"
#include "nmea_feed.h"
#include "pio.h"
#include "port_clock.h"
#include "port_crit.h"
#include "port_link.h"
#include "ring.h"
#include "rtbit.h"
#include "simtime.h"
#include "txt.h"

static ins_t ins_mod;

static trace_sample_t s_trace_store[INS_TRACE_QUEUE_LEN];
static ring_t s_trace;

typedef struct {
    char text[INS_LINE_LEN];
} line_t;
static line_t s_cmd_store[INS_CMD_QUEUE_LEN];
static ring_t s_cmd;
/* told of every typed line executed and every event (ins_set_observer) */
static const ins_observer_t *s_observer;

/* snapshot hand-over: the background raises req, the frame fills buf, clears
 * req and bumps seq; the background reads buf only after seq moved. */
static ins_snapshot_t s_snap;
static atomic_uint s_snap_req;
static atomic_uint s_snap_seq;
static unsigned s_snap_seen;

ins_t *ins_state(void)
{
    return &ins_mod;
}

uint16_t ins_bit_word(void)
{
    return (uint16_t)(ins_mod.bit_word | (rtbit_latched() ? MSG_BW_RTBIT : 0u));
}

const exec_t *ins_exec(void)
{
    return &ins_mod.exec;
}

bool ins_errors_on(void)
{
    return ins_mod.trace_true;
}

/* ---- what the INS reports: the truth, and the error model's error ---- */

/* The one place the outputs take the ship's state from (the EC messages,
 * NMEA, the trace's reported columns, the console's snapshot and SHOW):
 * the quantities an INS computes, the truth plus the model's error of its
 * last step (errm.h) when ERRORS = 1, the truth itself (copied, bit for
 * bit) when 0. Rates, displacements and the vertical channel carry no
 * error (docs/errors.md, what the error reaches): the outputs read them
 * from the truth. A few values, not a whole motion_state_t: the board's
 * stack. */
typedef struct {
    double lat_deg, lon_deg;
    double roll_deg, pitch_deg, heading_deg, course_deg;
    double speed_kt, vel_n_fps, vel_e_fps, vi_n_ft, vi_e_ft;
} ins_reported_t;

#define INS_PI 3.14159265358979323846

/* an angle within a turn of [0, 360) back into it (the error is small);
 * compared on its bits (the board's soft compares cost more than an add):
 * for x >= 0 the bits order as the values */
static double wrap_deg(double x)
{
    static const double k_turn = 360.0;
    double r = x;
    uint64_t b, turn;
    (void)memcpy(&b, &x, sizeof b);
    (void)memcpy(&turn, &k_turn, sizeof turn);
    if ((b >> 63) != 0u && (b << 1) != 0u) {
        r += 360.0;     /* below 0 (not -0.0, which is 0) */
    } else if ((b >> 63) == 0u && b >= turn) {
        r -= 360.0;
    } else { /* in range */ }
    return r;
}

static double wrap_lon_rad(double x)
{
    double r = x;
    if (r >= INS_PI) {
        r -= 2.0 * INS_PI;
    } else if (r < -INS_PI) {
        r += 2.0 * INS_PI;
    } else { /* in range */ }
    return r;
}

/* m with the error added in place (a copy of the truth). */
static void add_error(motion_state_t *m)
{
    const errm_delta_t *d = &ins_mod.errm.d;
    m->lat_rad += d->lat_rad;
    m->lon_rad = wrap_lon_rad(m->lon_rad + d->lon_rad);
    m->vel_n_fps += d->vn_fps;
    m->vel_e_fps += d->ve_fps;
    m->vi_n_ft += d->vin_ft;
    m->vi_e_ft += d->vie_ft;
    m->heading_deg = wrap_deg(m->heading_deg + d->hdg_deg);
    m->course_deg = wrap_deg(m->course_deg + d->hdg_deg);
    m->roll_deg += d->roll_deg;
    m->pitch_deg += d->pitch_deg;
    m->speed_kt += d->speed_kt;
}

static void reported_of(const motion_state_t *m, ins_reported_t *r)
{
    r->lat_deg = m->lat_rad * (180.0 / INS_PI);
    r->lon_deg = m->lon_rad * (180.0 / INS_PI);
    r->roll_deg = m->roll_deg;
    r->pitch_deg = m->pitch_deg;
    r->heading_deg = m->heading_deg;
    r->course_deg = m->course_deg;
    r->speed_kt = m->speed_kt;
    r->vel_n_fps = m->vel_n_fps;
    r->vel_e_fps = m->vel_e_fps;
    r->vi_n_ft = m->vi_n_ft;
    r->vi_e_ft = m->vi_e_ft;
}

static void reported(ins_reported_t *r)
{
    const motion_state_t *m = &ins_mod.motion.s;
    const errm_delta_t *d = &ins_mod.errm.d;
    reported_of(m, r);
    if (ins_mod.errm.on) {
        r->lat_deg = ins_mod.errm.rep_lat_deg;
        r->lon_deg = ins_mod.errm.rep_lon_deg;
        r->roll_deg += d->roll_deg;
        r->pitch_deg += d->pitch_deg;
        r->heading_deg = wrap_deg(r->heading_deg + d->hdg_deg);
        r->course_deg = wrap_deg(r->course_deg + d->hdg_deg);
        r->speed_kt += d->speed_kt;
        r->vel_n_fps += d->vn_fps;
        r->vel_e_fps += d->ve_fps;
        r->vi_n_ft += d->vin_ft;
        r->vi_e_ft += d->vie_ft;
    }
}

/* ---- status ---- */

uint16_t ins_status_word(void)
{
    uint16_t st = 0;
    if (proto_link_state() == PROTO_ENABLED) {
        st |= MSG_ST_COMMS_ENABLED;
    }
    if (ins_mod.ibit_passed) {
        st |= MSG_ST_IBIT_PASSED;
    }
    if (rtbit_latched()) {
        st |= MSG_ST_RTBIT_FAIL;
    }
    if (ins_mod.motion.s.turning) {
        st |= MSG_ST_TURN;
    }
    if (ins_mod.motion.s.speed_changing) {
        st |= MSG_ST_SPEED_CHANGE;
    }
    if (cmd_faults()->active != 0u) {
        st |= MSG_ST_FAULT_ACTIVE;
    }
    if (cmd_dx_state() == CMD_DX_ON) {
        st |= MSG_ST_DX_ON;
    }
    st |= (uint16_t)(((unsigned)ins_mod.sea_state << MSG_ST_SEA_SHIFT) & MSG_ST_SEA_MASK);
    return st;
}

/* ---- messages: sampled in the frame they fall due, built later ---- */

/* The error added to a message's own fields, in place (ERRORS = 1): the
 * same sums as reported(), no more (the board's frame). */
static void reported_att_fields(double *v)
{
    const errm_delta_t *d = &ins_mod.errm.d;
    v[MSG_F_ROLL] += d->roll_deg;
    v[MSG_F_PITCH] += d->pitch_deg;
    v[MSG_F_HEADING] = wrap_deg(v[MSG_F_HEADING] + d->hdg_deg);
    v[MSG_F_VEL_NORTH] += d->vn_fps;
    v[MSG_F_VEL_EAST] += d->ve_fps;
}

static void reported_nav_fields(double *v)
{
    const errm_delta_t *d = &ins_mod.errm.d;
    v[MSG_F_LATITUDE] = ins_mod.errm.rep_lat_deg;     /* errm_position: kept current */
    v[MSG_F_LONGITUDE] = ins_mod.errm.rep_lon_deg;
    v[MSG_F_VEL_INT_NORTH] += d->vin_ft;
    v[MSG_F_VEL_INT_EAST] += d->vie_ft;
    v[MSG_F_SPEED] += d->speed_kt;
}

/* The data of the current frame for a message of this type (proto's
 * sample hook: the frame it falls due, interface.md 4.5). */
static int sample_message(void *ctx, uint8_t type)
{
    (void)ctx;
    const motion_state_t *m = &ins_mod.motion.s;
    ins_mod.sampled_now = true;
    double *v = ins_mod.sample;
    uint32_t gmt = simtime_gmt_ms(ins_mod.gmt0_ms, ins_mod.frame);
    uint16_t status = ins_status_word();
    switch (type) {
    case MSG_TYPE_ATTITUDE:
        v[MSG_F_ATT_TIME_TAG] = gmt;
        v[MSG_F_ROLL] = m->roll_deg;
        v[MSG_F_PITCH] = m->pitch_deg;
        v[MSG_F_HEADING] = m->heading_deg;
        v[MSG_F_ROLL_RATE] = m->roll_rate_dps;
        v[MSG_F_PITCH_RATE] = m->pitch_rate_dps;
        v[MSG_F_HEADING_RATE] = m->heading_rate_dps;
        v[MSG_F_VEL_NORTH] = m->vel_n_fps;
        v[MSG_F_VEL_EAST] = m->vel_e_fps;
        v[MSG_F_VEL_VERTICAL] = m->vel_z_fps;
        if (ins_mod.errm.on) {
            reported_att_fields(v);
        }
        break;
    case MSG_TYPE_NAV:
        v[MSG_F_NAV_TIME_TAG] = gmt;
        v[MSG_F_LATITUDE] = motion_lat_deg(&ins_mod.motion);   /* replaced when ERRORS = 1 */
        v[MSG_F_LONGITUDE] = motion_lon_deg(&ins_mod.motion);
        v[MSG_F_VEL_INT_NORTH] = m->vi_n_ft;
        v[MSG_F_VEL_INT_EAST] = m->vi_e_ft;
        v[MSG_F_SPEED] = m->speed_kt;
        if (ins_mod.errm.on) {
            reported_nav_fields(v);
        }
        v[MSG_F_NAV_STATUS] = status;
        break;
    case MSG_TYPE_TIME_STATUS:
        v[MSG_F_GMT] = gmt;
        v[MSG_F_TGR] = ins_mod.tgr_ms;
        v[MSG_F_TS_STATUS] = status;
        v[MSG_F_BIT_WORD] = ins_bit_word();
        v[MSG_F_DATA_ID] = proto_data_id();
        break;
    default:
        return -EINVAL;
    }
    msg_apply_faults(v, type, cmd_faults());
    return 0;
}

/* The message of this type from its latest sample (proto's build hook: at
 * most one a frame, so that the attitude and navigation messages due in
 * the same frame are not both built in it). */
static int build_message(void *ctx, uint8_t type, msg_buf_t *out)
{
    (void)ctx;
    int rc = msg_build(out, type, ins_mod.sample, NULL);
    if (rc != 0) {
        return rc;
    }
    /* these are the output buffers that runtime BIT checks */
    if (type == MSG_TYPE_ATTITUDE) {
        ins_mod.out_att = *out;
        ins_mod.out_att_valid = true;
    } else if (type == MSG_TYPE_NAV) {
        ins_mod.out_nav = *out;
        ins_mod.out_nav_valid = true;
    } else { /* otherwise nothing to do */ }
    if (type == MSG_TYPE_ATTITUDE || type == MSG_TYPE_NAV) {
        ins_mod.built_frame = ins_mod.frame;
    } else { /* time and status: not a buffer runtime BIT checks */ }
    return 0;
}

static uint64_t clock_us(void *ctx)
{
    (void)ctx;
    return port_clock_ns() / 1000u;
}

static int send_word(void *ctx, pio_kind_t kind, uint16_t word)
{
    (void)ctx;
    return pio_tx_word(kind, word);
}

static int send_word_bad_check(void *ctx, pio_kind_t kind, uint16_t word)
{
    (void)ctx;
    return pio_tx_word_bad_check(kind, word);
}

/* ---- what the commands change (cmd.h): the application owns it ---- */

static int app_turn(motion_turn_dir_t dir, double rate_dps, double course_deg, uint64_t frame)
{
    return motion_turn(&ins_mod.motion, dir, rate_dps, course_deg, simtime_s(frame));
}

static int app_speed_change(motion_speed_dir_t dir, double kt, double minutes, uint64_t frame)
{
    return motion_speed_change(&ins_mod.motion, dir, kt, minutes, simtime_s(frame));
}

static int app_commit(param_stage_t *stage, param_cb_t on_change, param_cb_t on_reject,
                      void *ctx)
{
    const bool was_on = ins_mod.errm.on;
    const int n = param_commit(&ins_mod.db, stage, on_change, on_reject, ctx);
    if (!was_on && ins_mod.db.v[PARAM_ERRORS] != 0.0) {
        /* turned on: errors from zero, now, with the seed in force */
        errm_start(&ins_mod.errm, &ins_mod.db, ins_mod.frame);
        ins_errm_started();
    } else {
        errm_configure(&ins_mod.errm, &ins_mod.db);
    }
    return n;
}

static void app_set_course(double course_deg)
{
    motion_set_course(&ins_mod.motion, course_deg);
}

static void app_reset_gyro(uint64_t frame)
{
    ins_mod.tgr_ms = simtime_gmt_ms(ins_mod.gmt0_ms, frame);
    motion_reset_gyro(&ins_mod.motion);
    errm_align(&ins_mod.errm, frame);   /* aligning for ALIGN_TIME, errors restart */
    ins_errm_started();
    proto_request_time_status();
}

static int app_navsat_fix(double acc_ft, uint64_t frame)
{
    const int rc = errm_fix(&ins_mod.errm, acc_ft, frame);
    errm_position(&ins_mod.errm, ins_mod.motion.s.lat_rad, ins_mod.motion.s.lon_rad);
    return rc;
}

static void app_emlog(bool on)
{
    errm_damping(&ins_mod.errm, on);
}

static double app_value(param_id_t id)
{
    ins_reported_t r;
    reported(&r);       /* SHOW: the INS's position, as SHOW ALL */
    switch (id) {
    case PARAM_SHIP_COURSE: return ins_mod.motion.s.course_deg;
    case PARAM_LATITUDE: return r.lat_deg;
    case PARAM_LONGITUDE: return r.lon_deg;
    case PARAM_SPEED: return ins_mod.motion.s.speed_kt;
    case PARAM_SEA_STATE: return (double)ins_mod.sea_state;
    default: return ins_mod.db.v[id];
    }
}

static const cmd_app_t k_cmd_app = {
    .turn = app_turn,
    .speed_change = app_speed_change,
    .commit = app_commit,
    .set_course = app_set_course,
    .reset_gyro = app_reset_gyro,
    .navsat_fix = app_navsat_fix,
    .emlog = app_emlog,
    .value = app_value,
};

/* ---- init ---- */

static const struct {
    uint16_t bit;
    alert_id_t alert;
} k_bit_alerts[] = {
    {MSG_BW_REGISTER, ALERT_IBIT_REGISTER},
    {MSG_BW_ADDRESS, ALERT_IBIT_ADDRESS},
    {MSG_BW_ARITHMETIC, ALERT_IBIT_ARITHMETIC},
    {MSG_BW_CHECKSUM, ALERT_IBIT_CHECKSUM},
};

/* Initial BIT's result, reported before parameter initialization. Without
 * MSG_BW_IBIT_RUN the caller did not run it: no BIT alert, and STATUS does
 * not claim a pass. Returns true if a test failed. */
static bool report_bit(uint16_t bit_word)
{
    ins_mod.bit_word = bit_word;
    bool bit_ran = (bit_word & MSG_BW_IBIT_RUN) != 0u;
    bool bit_failed = false;
    for (size_t i = 0; i < sizeof k_bit_alerts / sizeof k_bit_alerts[0]; i++) {
        if ((ins_mod.bit_word & k_bit_alerts[i].bit) != 0u) {
            (void)evt_alert(k_bit_alerts[i].alert, NULL, NULL);
            bit_failed = true;
        }
    }
    if (bit_ran && !bit_failed) {
        (void)evt_alert(ALERT_IBIT_OK, NULL, NULL);
    }
    ins_mod.ibit_passed = bit_ran && !bit_failed;
    return bit_failed;
}

/* Parameter initialization (spec 3.2): the file, or the defaults of the
 * sea state. Returns 0 or the PARAM_E_* code, its alert raised. */
static int init_params(const ins_config_t *cfg, param_file_error_t *perr)
{
    (void)memset(perr, 0, sizeof *perr);
    int rc;
    if (cfg->params_text != NULL) {
        rc = param_parse_file(cfg->params_text, cfg->params_len, cfg->sea_state, &ins_mod.db, perr);
    } else {
        rc = param_defaults(&ins_mod.db, cfg->sea_state);
        if (rc != 0) {
            perr->code = rc;
            (void)txt_copy(perr->name, sizeof perr->name, "SEA_STATE");
            perr->value = cfg->sea_state;
        }
    }
    if (rc == 0) {
        return 0;
    }
    if (perr->beyond) {
        (void)evt_alert(ALERT_INVALID_SET, perr->name, "out of range (beyond a double)");
    } else if (perr->code == PARAM_E_RANGE || perr->code == PARAM_E_SEA) {
        (void)evt_alert_value(ALERT_INVALID_SET, perr->name, perr->value);
    } else {
        (void)evt_alert(ALERT_INVALID_SET, perr->name, param_strerror(perr->code));
    }
    return rc;
}

static int ahead_init(void);

int ins_init(const ins_config_t *cfg, uint16_t bit_word, param_file_error_t *perr)
{
    (void)memset(&ins_mod, 0, sizeof ins_mod);
    ins_mod.cfg = *cfg;
    evt_init(cfg->block_when_full);
    (void)ring_init(&s_trace, s_trace_store, sizeof s_trace_store[0], INS_TRACE_QUEUE_LEN);
    (void)ring_init(&s_cmd, s_cmd_store, sizeof s_cmd_store[0], INS_CMD_QUEUE_LEN);
    atomic_store(&s_snap_req, 0);
    atomic_store(&s_snap_seq, 0);
    s_snap_seen = 0;
    ins_mod.gmt0_ms = cfg->gmt0_ms % SIMTIME_DAY_MS;
    simtime_set_now(0, ins_mod.gmt0_ms);
    if (report_bit(bit_word) && !cfg->ignore_bit) {
        return INS_E_BIT;
    }
    param_file_error_t local;
    if (init_params(cfg, perr != NULL ? perr : &local) != 0) {
        return INS_E_PARAM;
    }
    ins_mod.sea_state = (int)ins_mod.db.v[PARAM_SEA_STATE];
    motion_init(&ins_mod.motion, &ins_mod.db);
    errm_init(&ins_mod.errm, &ins_mod.db, ins_mod.motion.s.lat_rad, 0u);
    ins_mod.trace_true = ins_mod.errm.on;   /* the trace's columns are the start's */
    ins_errm_started();
    /* spec 3.1: the time of gyro reset is the clock time at initialization */
    ins_mod.tgr_ms = ins_mod.gmt0_ms;
    if (exec_init(&ins_mod.exec, ins_schedule, ins_schedule_rows, ins_required_rates,
                  ins_required_rate_count, port_cycles_per_us()) != 0) {
        return INS_E_SCHED;
    }
    if (ahead_init() != 0) {
        return INS_E_SCHED;
    }
    pio_init();
    proto_hooks_t hooks = {.sample = sample_message, .build = build_message, .send = send_word,
                           .send_bad_check = send_word_bad_check,
                           .now_us = cfg->real_time ? clock_us : NULL, .ctx = NULL};
    proto_init(&hooks);
    rtbit_init();
    cmd_init(&k_cmd_app);
    (void)evt_alert(ALERT_PARAM_INIT_COMPLETE, cfg->params_name, NULL);
    (void)evt_dx_value(DX_EV_DATASET, cfg->params_name != NULL ? cfg->params_name : "defaults",
                       (double)ins_mod.sea_state);
    (void)evt_dx(DX_EV_COMMS, NULL, proto_link_name(proto_link_state()));
    return 0;
}

/* ---- the frame ---- */

void ins_frame(void *ctx, uint64_t frame)
{
    (void)ctx;
    ins_mod.frame = frame;
    ins_mod.sampled_now = false;
    simtime_set_now(frame, simtime_gmt_ms(ins_mod.gmt0_ms, frame));
    exec_frame(&ins_mod.exec, frame);
}

void ins_task_commands(uint64_t frame)
{
    char line[INS_LINE_LEN];
    cmd_frame(frame);   /* DX session reports, script lines due now */
    /* a few lines per frame at most, so that a burst cannot overrun it */
    for (uint32_t i = 0; i < CMD_TYPED_PER_FRAME && ins_take_line(line, sizeof line); i++) {
        alert_id_t why = ALERT_COUNT;
        int rc = cmd_execute(line, frame, &why);   /* a rejection raised its alert */
        if (s_observer != NULL && s_observer->line_done != NULL) {
            s_observer->line_done(rc, rc != 0 ? why : ALERT_COUNT, frame);
        }
    }
}

void ins_task_attitude(uint64_t frame)
{
    motion_attitude_frame(&ins_mod.motion, frame);
}

void ins_task_heading(uint64_t frame)
{
    motion_heading_frame(&ins_mod.motion, frame);
}

void ins_task_speed(uint64_t frame)
{
    motion_speed_frame(&ins_mod.motion, frame);
}

void ins_task_displacement(uint64_t frame)
{
    motion_displacement_frame(&ins_mod.motion, frame);
}

void ins_task_velocity(uint64_t frame)
{
    motion_velocity_frame(&ins_mod.motion, frame);
}

void ins_task_position(uint64_t frame)
{
    motion_position_frame(&ins_mod.motion, frame);
    if (ins_mod.errm.on) {
        errm_position(&ins_mod.errm, ins_mod.motion.s.lat_rad, ins_mod.motion.s.lon_rad);
    }
}

/* First in the frame: input already arrived is taken before any deadline
 * is judged, and the expiry comes at a fixed, early point of the frame. */
void ins_task_link_timers(uint64_t frame)
{
    port_crit_t c = port_crit_enter();
    port_link_service();
    proto_timers(frame);
    port_crit_exit(c);
}

void ins_task_msg_output(uint64_t frame)
{
    port_crit_t c = port_crit_enter();
    port_link_service();
    /* runtime BIT's moved pass has this frame to itself (ins_task_rtbit) */
    proto_frame(frame, !ins_mod.rtbit_deferred);
    port_crit_exit(c);
}

/* Runtime BIT checks what is being sent: a buffer of a type the EC no
 * longer selects is forgotten (a reselection waits for a fresh one). */
int ins_rtbit_pass(void)
{
    uint16_t sel = proto_data_id();
    if ((sel & MSG_SEL_ATTITUDE) == 0u) {
        ins_mod.out_att_valid = false;
    }
    if ((sel & MSG_SEL_NAV) == 0u) {
        ins_mod.out_nav_valid = false;
    }
    return rtbit_pass(ins_mod.out_att_valid ? &ins_mod.out_att : NULL, ins_mod.out_nav_valid ? &ins_mod.out_nav : NULL);
}

/* Runtime BIT's pass never shares a frame with the building of a periodic
 * message (the board's worst frame: an attitude message and the pass
 * together came to over 640 us): when this frame built one, the pass runs
 * in the next frame (rtbit_late), in which the message task builds none
 * (a message sampled then is built in the frame after). */
void ins_task_rtbit(uint64_t frame)
{
    if (ins_mod.built_frame == frame && (ins_mod.out_att_valid || ins_mod.out_nav_valid)) {
        ins_mod.rtbit_deferred = true;
        return;
    }
    if (proto_link_state() == PROTO_ENABLED) {
        (void)ins_rtbit_pass();
    }
}

void ins_task_rtbit_late(uint64_t frame)
{
    (void)frame;
    if (!ins_mod.rtbit_deferred) {
        return;
    }
    ins_mod.rtbit_deferred = false;
    if (proto_link_state() == PROTO_ENABLED) {
        (void)ins_rtbit_pass();
    }
}

static void fill_snapshot(ins_snapshot_t *s)
{
    s->frame = ins_mod.frame;
    s->t_s = simtime_s(ins_mod.frame);
    s->gmt_ms = simtime_gmt_ms(ins_mod.gmt0_ms, ins_mod.frame);
    s->tgr_ms = ins_mod.tgr_ms;
    s->motion = ins_mod.motion.s;
    if (ins_mod.errm.on) {
        add_error(&s->motion);
    }
    s->sea_state = ins_mod.sea_state;
    port_crit_t c = port_crit_enter();
    s->link = proto_link_state();
    s->data_id = proto_data_id();
    s->proto = *proto_counters();
    s->pio = *pio_counters();
    port_crit_exit(c);
    s->status = ins_status_word();
    s->bit_word = ins_bit_word();
    s->fault_active = cmd_faults()->active;
    s->dx = cmd_dx_state();
    s->events_dropped = evt_dropped();
    s->trace_dropped = ring_dropped(&s_trace);
    s->cmd_dropped = ring_dropped(&s_cmd);
    s->db = ins_mod.db;
    cmd_staged(&s->staged_params, &s->staged_faults);
}

void ins_snapshot_take(ins_snapshot_t *out)
{
    fill_snapshot(out);
}

void ins_task_trace(uint64_t frame)
{
    if (ins_mod.cfg.trace_every != 0u && frame % ins_mod.cfg.trace_every == 0u) {
        const motion_state_t *m = &ins_mod.motion.s;
        ins_reported_t r;
        reported(&r);
        trace_sample_t t = {
            .frame = frame, .t_s = simtime_s(frame),
            .gmt_ms = simtime_gmt_ms(ins_mod.gmt0_ms, frame),
            .roll_deg = r.roll_deg, .pitch_deg = r.pitch_deg, .yaw_deg = m->yaw_deg,
            .heading_deg = r.heading_deg, .course_deg = r.course_deg,
            .roll_rate_dps = m->roll_rate_dps, .pitch_rate_dps = m->pitch_rate_dps,
            .heading_rate_dps = m->heading_rate_dps, .speed_kt = r.speed_kt,
            .surge_ft = m->surge_ft, .sway_ft = m->sway_ft, .heave_ft = m->heave_ft,
            .vel_n_fps = r.vel_n_fps, .vel_e_fps = r.vel_e_fps, .vel_z_fps = m->vel_z_fps,
            .vi_n_ft = r.vi_n_ft, .vi_e_ft = r.vi_e_ft,
            .lat_deg = r.lat_deg, .lon_deg = r.lon_deg,
        };
        if (ins_mod.trace_true) {
            /* the true_ twins: the truth of the same quantities */
            reported_of(m, &r);
            t.has_true = 1u;
            double *v = t.truth.v;
            v[TRACE_T_ROLL] = r.roll_deg;
            v[TRACE_T_PITCH] = r.pitch_deg;
            v[TRACE_T_HEADING] = r.heading_deg;
            v[TRACE_T_COURSE] = r.course_deg;
            v[TRACE_T_SPEED] = r.speed_kt;
            v[TRACE_T_VEL_N] = r.vel_n_fps;
            v[TRACE_T_VEL_E] = r.vel_e_fps;
            v[TRACE_T_VI_N] = r.vi_n_ft;
            v[TRACE_T_VI_E] = r.vi_e_ft;
            v[TRACE_T_LAT] = r.lat_deg;
            v[TRACE_T_LON] = r.lon_deg;
        }
        nav_state_t nav;
        (void)nav_state(&ins_mod.db, &nav);   /* an impossible mode reads as ALIGNING */
        t.nav_mode = (uint8_t)nav.mode;
        while (ins_mod.cfg.block_when_full && !ring_has_room(&s_trace)) {
            port_yield();   /* virtual time: wait for the writer, lose nothing */
        }
        (void)ring_push(&s_trace, &t);   /* real time: a full queue counts a drop */
    }
}

/* NMEA (nmea_feed.h): the state ten times a second, in the first frame of
 * every 100 ms of GMT. */
void ins_task_nmea(uint64_t frame)
{
    uint8_t rate = nmea_feed_take_due(ins_mod.gmt0_ms, frame);
    if (rate == 0u) {
        return;
    }
    const motion_state_t *m = &ins_mod.motion.s;
    ins_reported_t r;
    reported(&r);
    nmea_sample_t s;
    (void)memset(&s, 0, sizeof s);
    s.frame = frame;
    s.rate = rate;
    s.lat_deg = r.lat_deg;
    s.lon_deg = r.lon_deg;
    s.speed_kt = r.speed_kt;
    s.course_deg = r.course_deg;
    s.heading_deg = r.heading_deg;
    s.heading_rate_dps = m->heading_rate_dps;
    s.roll_deg = r.roll_deg;
    s.pitch_deg = r.pitch_deg;
    s.heave_ft = m->heave_ft;
    /* the navigation state in force (nav.h): the validity of every sentence */
    nav_state_t nav;
    (void)nav_state(&ins_mod.db, &nav);   /* an impossible mode reads as ALIGNING */
    s.nav_mode = (uint8_t)nav.mode;
    s.roll_sigma_deg = nav.roll_deg;
    s.pitch_sigma_deg = nav.pitch_deg;
    s.hdg_sigma_deg = nav.hdg_deg;
    nmea_feed_push(&s, ins_mod.gmt0_ms, ins_mod.cfg.block_when_full);
}

/* After the frame's own work: a slice of the next 16-frame block start's
 * and the next position frame's work (motion.h), which changes nothing the
 * other rows or the messages of this frame read. None in a frame made long
 * by the rows whose time varies - a message built, runtime BIT (in its
 * frame or the next), a snapshot, a command - more than AHEAD_BUSY_US together (they take 38 us
 * of the board's frame when idle, a message 150-450): the slice waits for
 * a lighter frame. Their time by the executive's own clock: what they
 * added to their totals in this frame. */
#define AHEAD_BUSY_US 100u

static const char *const k_varying_rows[] = {"commands", "msg_output", "rtbit", "rtbit_late",
                                             "snapshot"};
#define VARYING_ROWS (sizeof k_varying_rows / sizeof k_varying_rows[0])

static struct {
    const uint64_t *total[VARYING_ROWS];   /* the varying rows' time totals */
    uint32_t n;
    uint64_t prev, busy_cyc;
} s_ahead;

/* At ins_init, once the executive has its rows: each varying row must be
 * one of them (a row renamed or added without its name here would let the
 * slice share a frame with it: rtbit_late did, 629 us on the board). */
static int ahead_init(void)
{
    (void)memset(&s_ahead, 0, sizeof s_ahead);
    const double busy_cyc = (double)AHEAD_BUSY_US * port_cycles_per_us();
    s_ahead.busy_cyc = (uint64_t)busy_cyc;
    for (uint32_t k = 0; k < VARYING_ROWS; k++) {
        for (uint32_t i = 0; i < ins_mod.exec.nrows; i++) {
            if (strcmp(ins_mod.exec.rows[i].name, k_varying_rows[k]) == 0) {
                s_ahead.total[s_ahead.n++] = &ins_mod.exec.task[i].total_cyc;
            }
        }
    }
    return s_ahead.n == VARYING_ROWS ? 0 : INS_E_SCHED;
}

void ins_task_motion_ahead(uint64_t frame)
{
    uint64_t sum = 0;
    for (uint32_t k = 0; k < s_ahead.n; k++) {
        sum += *s_ahead.total[k];
    }
    bool busy = sum - s_ahead.prev > s_ahead.busy_cyc;
    s_ahead.prev = sum;
    motion_ahead_frame(&ins_mod.motion, frame, busy);
}

/* The snapshot the background asked for, taken at the end of a frame (the
 * last row) that runs none of the heavy rows (see ins_sched.c). */
void ins_task_snapshot(uint64_t frame)
{
    (void)frame;
    if (atomic_load_explicit(&s_snap_req, memory_order_acquire) != 0) {
        fill_snapshot(&s_snap);
        atomic_store_explicit(&s_snap_req, 0, memory_order_relaxed);
        atomic_fetch_add_explicit(&s_snap_seq, 1, memory_order_release);
    }
}

/* ---- background side ---- */

int ins_submit_line(const char *line)
{
    uint32_t seq = 0;
    return ins_submit_line_seq(line, &seq);
}

int ins_submit_line_seq(const char *line, uint32_t *seq)
{
    line_t l;
    (void)txt_copy(l.text, sizeof l.text, line);
    /* the background is the queue's only producer: the count of lines
     * queued so far is this line's number */
    const uint32_t n = atomic_load_explicit(&s_cmd.head, memory_order_relaxed);
    if (!ring_push(&s_cmd, &l)) {
        return -ENOSPC;
    }
    *seq = n;
    return 0;
}

void ins_set_observer(const ins_observer_t *obs)
{
    s_observer = obs;
}

const ins_observer_t *ins_observer(void)
{
    return s_observer;
}

bool ins_take_line(char *buf, size_t len)
{
    line_t l;
    if (!ring_pop(&s_cmd, &l)) {
        return false;
    }
    (void)txt_copy(buf, len, l.text);
    return true;
}

void ins_snapshot_request(void)
{
    s_snap_seen = atomic_load_explicit(&s_snap_seq, memory_order_acquire);
    atomic_store_explicit(&s_snap_req, 1, memory_order_release);
}

bool ins_snapshot_ready(ins_snapshot_t *out)
{
    unsigned seq = atomic_load_explicit(&s_snap_seq, memory_order_acquire);
    if (seq == s_snap_seen) {
        return false;
    }
    *out = s_snap;
    s_snap_seen = seq;
    return true;
}

bool ins_trace_pop(trace_sample_t *out)
{
    return ring_pop(&s_trace, out);
}

uint32_t ins_trace_dropped(void)
{
    return ring_dropped(&s_trace);
}

/* ---- the error model's step (errm.h), ERRORS = 1 only ---- */

/* The report also drives the navigation state (nav.h): with the model on,
 * NAV_MODE and the NAV_*_SIGMA of position, velocity, heading and tilt are
 * the model's (a SET of them lasts until the next step). */
static void nav_from_model(void)
{
    const errm_nav_t *n = &ins_mod.errm.nav;
    ins_mod.db.v[PARAM_NAV_MODE] = (double)n->mode;
    ins_mod.db.v[PARAM_NAV_POS_SIGMA] = n->pos_m;
    ins_mod.db.v[PARAM_NAV_VEL_SIGMA] = n->vel_mps;
    ins_mod.db.v[PARAM_NAV_HDG_SIGMA] = n->hdg_deg;
    ins_mod.db.v[PARAM_NAV_ROLL_SIGMA] = n->tilt_deg;
    ins_mod.db.v[PARAM_NAV_PITCH_SIGMA] = n->tilt_deg;
}

/* A slice of the model's step, but not in a frame that sampled or built a
 * message (a message and a slice together would not fit the board's
 * frame; runtime
 * BIT and the snapshot never share the row's frames, ins_sched.c). By the
 * frame's own work, not a time: the same frames on the host and the board
 * for the same run, so the same bits. */
void ins_task_errm(uint64_t frame)
{
    if (ins_mod.errm.on && ins_mod.built_frame != frame && !ins_mod.sampled_now) {
        errm_slice(&ins_mod.errm, frame, ins_mod.motion.s.heading_deg, ins_mod.motion.s.lat_rad);
        errm_position(&ins_mod.errm, ins_mod.motion.s.lat_rad, ins_mod.motion.s.lon_rad);
        nav_from_model();
    }
}

void ins_errm_started(void)
{
    errm_position(&ins_mod.errm, ins_mod.motion.s.lat_rad, ins_mod.motion.s.lon_rad);
    if (ins_mod.errm.on) {
        nav_from_model();   /* from frame 0 (or the ENTER), not the first step */
    }
}
