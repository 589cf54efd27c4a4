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

static ins_t g;

static trace_sample_t s_trace_store[INS_TRACE_QUEUE_LEN];
static ring_t s_trace;

typedef struct {
    char text[INS_LINE_LEN];
} line_t;
static line_t s_cmd_store[INS_CMD_QUEUE_LEN];
static ring_t s_cmd;

/* snapshot hand-over: the background raises req, the frame fills buf, clears
 * req and bumps seq; the background reads buf only after seq moved. */
static ins_snapshot_t s_snap;
static atomic_uint s_snap_req;
static atomic_uint s_snap_seq;
static unsigned s_snap_seen;

ins_t *ins_state(void)
{
    return &g;
}

uint16_t ins_bit_word(void)
{
    return (uint16_t)(g.bit_word | (rtbit_latched() ? MSG_BW_RTBIT : 0u));
}

const exec_t *ins_exec(void)
{
    return &g.exec;
}

/* ---- status ---- */

uint16_t ins_status_word(void)
{
    uint16_t st = 0;
    if (proto_link_state() == PROTO_ENABLED) {
        st |= MSG_ST_COMMS_ENABLED;
    }
    if (g.ibit_passed) {
        st |= MSG_ST_IBIT_PASSED;
    }
    if (rtbit_latched()) {
        st |= MSG_ST_RTBIT_FAIL;
    }
    if (g.motion.s.turning) {
        st |= MSG_ST_TURN;
    }
    if (g.motion.s.speed_changing) {
        st |= MSG_ST_SPEED_CHANGE;
    }
    if (cmd_faults()->active != 0u) {
        st |= MSG_ST_FAULT_ACTIVE;
    }
    if (cmd_dx_state() == CMD_DX_ON) {
        st |= MSG_ST_DX_ON;
    }
    st |= (uint16_t)(((unsigned)g.sea_state << MSG_ST_SEA_SHIFT) & MSG_ST_SEA_MASK);
    return st;
}

/* ---- messages: sampled in the frame they fall due, built later ---- */

/* The data of the current frame for a message of this type (proto's
 * sample hook: the frame it falls due, interface.md 4.5). */
static int sample_message(void *ctx, uint8_t type)
{
    (void)ctx;
    const motion_state_t *m = &g.motion.s;
    double *v = g.sample;
    uint32_t gmt = simtime_gmt_ms(g.gmt0_ms, g.frame);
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
        break;
    case MSG_TYPE_NAV:
        v[MSG_F_NAV_TIME_TAG] = gmt;
        v[MSG_F_LATITUDE] = motion_lat_deg(&g.motion);
        v[MSG_F_LONGITUDE] = motion_lon_deg(&g.motion);
        v[MSG_F_VEL_INT_NORTH] = m->vi_n_ft;
        v[MSG_F_VEL_INT_EAST] = m->vi_e_ft;
        v[MSG_F_SPEED] = m->speed_kt;
        v[MSG_F_NAV_STATUS] = status;
        break;
    case MSG_TYPE_TIME_STATUS:
        v[MSG_F_GMT] = gmt;
        v[MSG_F_TGR] = g.tgr_ms;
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
    int rc = msg_build(out, type, g.sample, NULL);
    if (rc != 0) {
        return rc;
    }
    /* these are the output buffers that runtime BIT checks */
    if (type == MSG_TYPE_ATTITUDE) {
        g.out_att = *out;
        g.out_att_valid = true;
    } else if (type == MSG_TYPE_NAV) {
        g.out_nav = *out;
        g.out_nav_valid = true;
    } else { /* otherwise nothing to do */ }
    if (type == MSG_TYPE_ATTITUDE || type == MSG_TYPE_NAV) {
        g.built_frame = g.frame;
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
    return motion_turn(&g.motion, dir, rate_dps, course_deg, simtime_s(frame));
}

static int app_speed_change(motion_speed_dir_t dir, double kt, double minutes, uint64_t frame)
{
    return motion_speed_change(&g.motion, dir, kt, minutes, simtime_s(frame));
}

static int app_commit(param_stage_t *stage, param_cb_t on_change, param_cb_t on_reject,
                      void *ctx)
{
    return param_commit(&g.db, stage, on_change, on_reject, ctx);
}

static void app_set_course(double course_deg)
{
    motion_set_course(&g.motion, course_deg);
}

static void app_reset_gyro(uint64_t frame)
{
    g.tgr_ms = simtime_gmt_ms(g.gmt0_ms, frame);
    motion_reset_gyro(&g.motion);
    proto_request_time_status();
}

static double app_value(param_id_t id)
{
    switch (id) {
    case PARAM_SHIP_COURSE: return g.motion.s.course_deg;
    case PARAM_LATITUDE: return motion_lat_deg(&g.motion);
    case PARAM_LONGITUDE: return motion_lon_deg(&g.motion);
    case PARAM_SPEED: return g.motion.s.speed_kt;
    case PARAM_SEA_STATE: return (double)g.sea_state;
    default: return g.db.v[id];
    }
}

static const cmd_app_t k_cmd_app = {
    .turn = app_turn,
    .speed_change = app_speed_change,
    .commit = app_commit,
    .set_course = app_set_course,
    .reset_gyro = app_reset_gyro,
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
    g.bit_word = bit_word;
    bool bit_ran = (bit_word & MSG_BW_IBIT_RUN) != 0u;
    bool bit_failed = false;
    for (size_t i = 0; i < sizeof k_bit_alerts / sizeof k_bit_alerts[0]; i++) {
        if ((g.bit_word & k_bit_alerts[i].bit) != 0u) {
            (void)evt_alert(k_bit_alerts[i].alert, NULL, NULL);
            bit_failed = true;
        }
    }
    if (bit_ran && !bit_failed) {
        (void)evt_alert(ALERT_IBIT_OK, NULL, NULL);
    }
    g.ibit_passed = bit_ran && !bit_failed;
    return bit_failed;
}

/* Parameter initialization (spec 3.2): the file, or the defaults of the
 * sea state. Returns 0 or the PARAM_E_* code, its alert raised. */
static int init_params(const ins_config_t *cfg, param_file_error_t *perr)
{
    (void)memset(perr, 0, sizeof *perr);
    int rc;
    if (cfg->params_text != NULL) {
        rc = param_parse_file(cfg->params_text, cfg->params_len, cfg->sea_state, &g.db, perr);
    } else {
        rc = param_defaults(&g.db, cfg->sea_state);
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
    (void)memset(&g, 0, sizeof g);
    g.cfg = *cfg;
    evt_init(cfg->block_when_full);
    (void)ring_init(&s_trace, s_trace_store, sizeof s_trace_store[0], INS_TRACE_QUEUE_LEN);
    (void)ring_init(&s_cmd, s_cmd_store, sizeof s_cmd_store[0], INS_CMD_QUEUE_LEN);
    atomic_store(&s_snap_req, 0);
    atomic_store(&s_snap_seq, 0);
    s_snap_seen = 0;
    g.gmt0_ms = cfg->gmt0_ms % SIMTIME_DAY_MS;
    simtime_set_now(0, g.gmt0_ms);
    if (report_bit(bit_word) && !cfg->ignore_bit) {
        return INS_E_BIT;
    }
    param_file_error_t local;
    if (init_params(cfg, perr != NULL ? perr : &local) != 0) {
        return INS_E_PARAM;
    }
    g.sea_state = (int)g.db.v[PARAM_SEA_STATE];
    motion_init(&g.motion, &g.db);
    /* spec 3.1: the time of gyro reset is the clock time at initialization */
    g.tgr_ms = g.gmt0_ms;
    if (exec_init(&g.exec, ins_schedule, ins_schedule_rows, ins_required_rates,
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
                       (double)g.sea_state);
    (void)evt_dx(DX_EV_COMMS, NULL, proto_link_name(proto_link_state()));
    return 0;
}

/* ---- the frame ---- */

void ins_frame(void *ctx, uint64_t frame)
{
    (void)ctx;
    g.frame = frame;
    simtime_set_now(frame, simtime_gmt_ms(g.gmt0_ms, frame));
    exec_frame(&g.exec, frame);
}

void ins_task_commands(uint64_t frame)
{
    char line[INS_LINE_LEN];
    cmd_frame(frame);   /* DX session reports, script lines due now */
    /* a few lines per frame at most, so that a burst cannot overrun it */
    for (uint32_t i = 0; i < CMD_TYPED_PER_FRAME && ins_take_line(line, sizeof line); i++) {
        (void)cmd_execute(line, frame, NULL);   /* a rejection raised its alert */
    }
}

void ins_task_attitude(uint64_t frame)
{
    motion_attitude_frame(&g.motion, frame);
}

void ins_task_heading(uint64_t frame)
{
    motion_heading_frame(&g.motion, frame);
}

void ins_task_speed(uint64_t frame)
{
    motion_speed_frame(&g.motion, frame);
}

void ins_task_displacement(uint64_t frame)
{
    motion_displacement_frame(&g.motion, frame);
}

void ins_task_velocity(uint64_t frame)
{
    motion_velocity_frame(&g.motion, frame);
}

void ins_task_position(uint64_t frame)
{
    motion_position_frame(&g.motion, frame);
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
    proto_frame(frame, !g.rtbit_deferred);
    port_crit_exit(c);
}

/* Runtime BIT checks what is being sent: a buffer of a type the EC no
 * longer selects is forgotten (a reselection waits for a fresh one). */
int ins_rtbit_pass(void)
{
    uint16_t sel = proto_data_id();
    if ((sel & MSG_SEL_ATTITUDE) == 0u) {
        g.out_att_valid = false;
    }
    if ((sel & MSG_SEL_NAV) == 0u) {
        g.out_nav_valid = false;
    }
    return rtbit_pass(g.out_att_valid ? &g.out_att : NULL, g.out_nav_valid ? &g.out_nav : NULL);
}

/* Runtime BIT's pass never shares a frame with the building of a periodic
 * message (the board's worst frame: an attitude message and the pass
 * together came to over 640 us): when this frame built one, the pass runs
 * in the next frame (rtbit_late), in which the message task builds none
 * (a message sampled then is built in the frame after). */
void ins_task_rtbit(uint64_t frame)
{
    if (g.built_frame == frame && (g.out_att_valid || g.out_nav_valid)) {
        g.rtbit_deferred = true;
        return;
    }
    if (proto_link_state() == PROTO_ENABLED) {
        (void)ins_rtbit_pass();
    }
}

void ins_task_rtbit_late(uint64_t frame)
{
    (void)frame;
    if (!g.rtbit_deferred) {
        return;
    }
    g.rtbit_deferred = false;
    if (proto_link_state() == PROTO_ENABLED) {
        (void)ins_rtbit_pass();
    }
}

static void fill_snapshot(ins_snapshot_t *s)
{
    s->frame = g.frame;
    s->t_s = simtime_s(g.frame);
    s->gmt_ms = simtime_gmt_ms(g.gmt0_ms, g.frame);
    s->tgr_ms = g.tgr_ms;
    s->motion = g.motion.s;
    s->sea_state = g.sea_state;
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
    s->db = g.db;
    cmd_staged(&s->staged_params, &s->staged_faults);
}

void ins_snapshot_take(ins_snapshot_t *out)
{
    fill_snapshot(out);
}

void ins_task_trace(uint64_t frame)
{
    if (g.cfg.trace_every != 0u && frame % g.cfg.trace_every == 0u) {
        const motion_state_t *m = &g.motion.s;
        trace_sample_t t = {
            .frame = frame, .t_s = simtime_s(frame),
            .gmt_ms = simtime_gmt_ms(g.gmt0_ms, frame),
            .roll_deg = m->roll_deg, .pitch_deg = m->pitch_deg, .yaw_deg = m->yaw_deg,
            .heading_deg = m->heading_deg, .course_deg = m->course_deg,
            .roll_rate_dps = m->roll_rate_dps, .pitch_rate_dps = m->pitch_rate_dps,
            .heading_rate_dps = m->heading_rate_dps, .speed_kt = m->speed_kt,
            .surge_ft = m->surge_ft, .sway_ft = m->sway_ft, .heave_ft = m->heave_ft,
            .vel_n_fps = m->vel_n_fps, .vel_e_fps = m->vel_e_fps, .vel_z_fps = m->vel_z_fps,
            .vi_n_ft = m->vi_n_ft, .vi_e_ft = m->vi_e_ft,
            .lat_deg = motion_lat_deg(&g.motion), .lon_deg = motion_lon_deg(&g.motion),
        };
        nav_state_t nav;
        (void)nav_state(&g.db, &nav);   /* an impossible mode reads as ALIGNING */
        t.nav_mode = (uint8_t)nav.mode;
        while (g.cfg.block_when_full && !ring_has_room(&s_trace)) {
            port_yield();   /* virtual time: wait for the writer, lose nothing */
        }
        (void)ring_push(&s_trace, &t);   /* real time: a full queue counts a drop */
    }
}

/* NMEA (nmea_feed.h): the state ten times a second, in the first frame of
 * every 100 ms of GMT. */
void ins_task_nmea(uint64_t frame)
{
    uint8_t rate = nmea_feed_take_due(g.gmt0_ms, frame);
    if (rate == 0u) {
        return;
    }
    const motion_state_t *m = &g.motion.s;
    nmea_sample_t s;
    (void)memset(&s, 0, sizeof s);
    s.frame = frame;
    s.rate = rate;
    s.lat_deg = motion_lat_deg(&g.motion);
    s.lon_deg = motion_lon_deg(&g.motion);
    s.speed_kt = m->speed_kt;
    s.course_deg = m->course_deg;
    s.heading_deg = m->heading_deg;
    s.heading_rate_dps = m->heading_rate_dps;
    s.roll_deg = m->roll_deg;
    s.pitch_deg = m->pitch_deg;
    s.heave_ft = m->heave_ft;
    /* the navigation state in force (nav.h): the validity of every sentence */
    nav_state_t nav;
    (void)nav_state(&g.db, &nav);   /* an impossible mode reads as ALIGNING */
    s.nav_mode = (uint8_t)nav.mode;
    s.roll_sigma_deg = nav.roll_deg;
    s.pitch_sigma_deg = nav.pitch_deg;
    s.hdg_sigma_deg = nav.hdg_deg;
    nmea_feed_push(&s, g.gmt0_ms, g.cfg.block_when_full);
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
        for (uint32_t i = 0; i < g.exec.nrows; i++) {
            if (strcmp(g.exec.rows[i].name, k_varying_rows[k]) == 0) {
                s_ahead.total[s_ahead.n++] = &g.exec.task[i].total_cyc;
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
    motion_ahead_frame(&g.motion, frame, busy);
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
    line_t l;
    (void)txt_copy(l.text, sizeof l.text, line);
    return ring_push(&s_cmd, &l) ? 0 : -ENOSPC;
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
