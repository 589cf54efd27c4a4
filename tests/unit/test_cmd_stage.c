/* test_cmd_stage - SET / FAULT stage, ENTER applies (the database update of
 * spec 3.5: ranges checked again, "Parameter Changes Completed" / "Fault
 * Changes Completed", DX PARAM and FAULT records at the ENTER's time, the
 * runtime BIT latch cleared), CANCEL discards; FAULT range limits of every
 * field's encoding (interface.md 3.1). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "alert.h"
#include "cmd.h"
#include "evt.h"
#include "ins.h"
#include "rtbit.h"
#include "msg.h"
#include "tcheck.h"

#define MAX_EV 512
static evt_t s_ev[MAX_EV];
static int s_nev;

static void collect(void)
{
    s_nev = 0;
    evt_t e;
    while (evt_pop(&e)) {
        if (s_nev < MAX_EV) {
            s_ev[s_nev++] = e;
        }
    }
}

static int count_alert(alert_id_t id)
{
    int n = 0;
    for (int i = 0; i < s_nev; i++) {
        n += s_ev[i].kind == EVT_ALERT && s_ev[i].code == id;
    }
    return n;
}

static const evt_t *find_dx(dx_kind_t kind, const char *name)
{
    for (int i = 0; i < s_nev; i++) {
        if (s_ev[i].kind == EVT_DX && s_ev[i].code == kind && strcmp(s_ev[i].name, name) == 0) {
            return &s_ev[i];
        }
    }
    return NULL;
}

static uint64_t s_frame;

static void run_frames(uint64_t n)
{
    for (uint64_t i = 0; i < n; i++) {
        ins_frame(NULL, s_frame++);
    }
}

static void boot(void)
{
    ins_config_t cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.sea_state = 3;
    cfg.gmt0_ms = 1000;
    CHECK_EQ(ins_init(&cfg, 0, NULL), 0);
    s_frame = 0;
    run_frames(10);
    collect();
}

/* as the commands task does: in the frame last run (events carry its time) */
/* 0 if accepted, else the alert it raised (never 0 for a command) */
static int exec(const char *line)
{
    alert_id_t a = ALERT_COUNT;
    return cmd_execute(line, s_frame - 1, &a) == 0 ? 0 : (int)a;
}

/* the real path: queued by the background, executed by the next frame;
 * returns that frame */
static uint64_t submit_and_run(const char *line)
{
    CHECK_EQ(ins_submit_line(line), 0);
    uint64_t f = s_frame;
    run_frames(1);
    return f;
}

static void test_set_enter(void)
{
    boot();
    ins_t *g = ins_state();
    double before = g->db.v[PARAM_ROLL_AMP];
    CHECK_EQ(exec("SET ROLL_AMP = 10"), 0);
    CHECK_EQ(exec("SET ROLL_AMP = 12"), 0);         /* the later SET wins */
    CHECK_EQ(exec("SET PITCH_AMP = 1.5"), 0);
    CHECK_NEAR(g->db.v[PARAM_ROLL_AMP], before, 0.0);  /* not until ENTER */
    uint16_t p, f;
    cmd_staged(&p, &f);
    CHECK_EQ(p, 2);
    CHECK_EQ(f, 0);
    run_frames(5);
    collect();
    /* SHOW reports the value in force and the staged one */
    CHECK_EQ(exec("SHOW ROLL_AMP"), 0);
    collect();
    CHECK_EQ(s_nev, 1);
    CHECK_EQ(s_ev[0].kind, EVT_REPLY);
    CHECK_NEAR(s_ev[0].value, before, 0.0);
    CHECK(strstr(s_ev[0].text, "staged 12") != NULL);
    uint64_t enter_frame = submit_and_run("ENTER");
    collect();
    CHECK_NEAR(g->db.v[PARAM_ROLL_AMP], 12.0, 0.0);
    CHECK_NEAR(g->db.v[PARAM_PITCH_AMP], 1.5, 0.0);
    CHECK_EQ(count_alert(ALERT_PARAM_CHANGES_COMPLETED), 1);
    CHECK_EQ(count_alert(ALERT_FAULT_CHANGES_COMPLETED), 0);
    const evt_t *r = find_dx(DX_EV_PARAM, "ROLL_AMP");
    CHECK(r != NULL);
    if (r != NULL) {
        CHECK_NEAR(r->value, 12.0, 0.0);
        CHECK_EQ(r->frame, enter_frame);     /* the time of the ENTER */
    }
    CHECK(find_dx(DX_EV_PARAM, "PITCH_AMP") != NULL);
    cmd_staged(&p, &f);
    CHECK_EQ(p, 0);
    /* the motion uses the new amplitude from the next frame */
    run_frames(2000);
    double maxroll = 0;
    for (int i = 0; i < 5000; i++) {
        run_frames(1);
        double a = fabs(g->motion.s.roll_deg);
        maxroll = a > maxroll ? a : maxroll;
    }
    CHECK(maxroll > 10.0 && maxroll <= 12.0 + 1e-9);
    /* nothing staged now */
    CHECK_EQ(exec("ENTER"), ALERT_INVALID_ENTER);
}

static void test_cancel(void)
{
    boot();
    ins_t *g = ins_state();
    double before = g->db.v[PARAM_YAW_AMP];
    CHECK_EQ(exec("SET YAW_AMP = 4"), 0);
    CHECK_EQ(exec("FAULT ROLL = 10"), 0);
    CHECK_EQ(exec("CANCEL"), 0);
    CHECK_EQ(exec("ENTER"), ALERT_INVALID_ENTER);
    CHECK_NEAR(g->db.v[PARAM_YAW_AMP], before, 0.0);
    CHECK_EQ(cmd_faults()->active, 0);
}

/* The database update checks every value again: a value that became
 * invalid after staging is refused with its alert, the rest is applied. */
static void test_recheck_at_enter(void)
{
    boot();
    ins_t *g = ins_state();
    double before = g->db.v[PARAM_SWAY_AMP];
    CHECK_EQ(exec("SET SWAY_AMP = 3"), 0);
    CHECK_EQ(exec("SET HEAVE_AMP = 2"), 0);
    param_stage_t *st = cmd_param_stage();
    st->v[PARAM_SWAY_AMP] = 99.0;      /* as if corrupted between SET and ENTER */
    collect();
    CHECK_EQ(exec("ENTER"), 0);
    collect();
    CHECK_NEAR(g->db.v[PARAM_SWAY_AMP], before, 0.0);
    CHECK_NEAR(g->db.v[PARAM_HEAVE_AMP], 2.0, 0.0);
    CHECK_EQ(count_alert(ALERT_INVALID_SET), 1);
    CHECK_EQ(count_alert(ALERT_PARAM_CHANGES_COMPLETED), 1);
    bool named = false;
    for (int i = 0; i < s_nev; i++) {
        if (s_ev[i].kind == EVT_ALERT && s_ev[i].code == ALERT_INVALID_SET) {
            named = strcmp(s_ev[i].name, "SWAY_AMP") == 0 && s_ev[i].has_value &&
                    s_ev[i].value == 99.0;
        }
    }
    CHECK(named);
    CHECK(find_dx(DX_EV_PARAM, "SWAY_AMP") == NULL);
    /* all refused: no "Completed" */
    CHECK_EQ(exec("SET SWAY_AMP = 3"), 0);
    st->v[PARAM_SWAY_AMP] = -1.0;
    collect();
    CHECK_EQ(exec("ENTER"), 0);
    collect();
    CHECK_EQ(count_alert(ALERT_INVALID_SET), 1);
    CHECK_EQ(count_alert(ALERT_PARAM_CHANGES_COMPLETED), 0);
}

static void test_ship_course(void)
{
    boot();
    ins_t *g = ins_state();
    CHECK_EQ(exec("TURN TO STARBOARD AT 1 UNTIL COURSE 90"), 0);
    run_frames(400);
    CHECK(g->motion.s.turning);
    CHECK_EQ(exec("SET SHIP_COURSE = 200"), 0);
    run_frames(1);
    CHECK(g->motion.s.turning);               /* staged only */
    CHECK_EQ(exec("ENTER"), 0);
    CHECK(!g->motion.s.turning);
    CHECK_NEAR(g->motion.s.course_deg, 200.0, 0.0);
    run_frames(100);
    CHECK_NEAR(g->motion.s.course_deg, 200.0, 0.0);
    collect();
    CHECK_EQ(exec("SHOW SHIP_COURSE"), 0);
    collect();
    CHECK_NEAR(s_ev[0].value, 200.0, 0.0);
    CHECK_EQ(exec("SET SHIP_COURSE = 360"), 0);
    CHECK_EQ(exec("ENTER"), 0);
    CHECK_NEAR(g->motion.s.course_deg, 0.0, 0.0);
}

static double field_in(uint8_t type, msg_field_id_t id)
{
    msg_buf_t m;
    const ins_t *g = ins_state();
    m = type == MSG_TYPE_ATTITUDE ? g->out_att : g->out_nav;
    double v = -1e300;
    (void)msg_get_field(&m, id, &v);
    return v;
}

static void test_faults(void)
{
    boot();
    CHECK_EQ(exec("FAULT ROLL = 25.5"), 0);
    CHECK_EQ(exec("FAULT TIME_TAG = 1234"), 0);
    CHECK_EQ(cmd_faults()->active, 0);                 /* not until ENTER */
    CHECK_EQ(ins_status_word() & MSG_ST_FAULT_ACTIVE, 0);
    uint16_t p, f;
    cmd_staged(&p, &f);
    CHECK_EQ(p, 0);
    CHECK_EQ(f, 2);                               /* TIME_TAG counts once */
    msg_buf_t broken;
    memset(&broken, 0, sizeof broken);          /* a corrupted output buffer */
    CHECK(rtbit_pass(&broken, NULL) > 0);
    CHECK(rtbit_latched());
    CHECK(ins_bit_word() & MSG_BW_RTBIT);
    collect();
    uint64_t enter_frame = submit_and_run("ENTER");
    collect();
    CHECK_EQ(count_alert(ALERT_FAULT_CHANGES_COMPLETED), 1);
    CHECK_EQ(count_alert(ALERT_PARAM_CHANGES_COMPLETED), 0);
    CHECK(!rtbit_latched());                       /* interface.md 6 */
    CHECK_EQ(ins_bit_word() & MSG_BW_RTBIT, 0);
    CHECK(cmd_faults()->active & (1u << MSG_F_ROLL));
    CHECK(cmd_faults()->active & (1u << MSG_F_ATT_TIME_TAG));
    CHECK(cmd_faults()->active & (1u << MSG_F_NAV_TIME_TAG));   /* both messages */
    CHECK(ins_status_word() & MSG_ST_FAULT_ACTIVE);
    const evt_t *r = find_dx(DX_EV_FAULT, "ROLL");
    CHECK(r != NULL);
    if (r != NULL) {
        CHECK_NEAR(r->value, 25.5, 0.0);
        CHECK_EQ(r->frame, enter_frame);
    }
    int tt = 0;
    for (int i = 0; i < s_nev; i++) {
        tt += s_ev[i].kind == EVT_DX && s_ev[i].code == DX_EV_FAULT &&
              strcmp(s_ev[i].name, "TIME_TAG") == 0;
    }
    CHECK_EQ(tt, 1);
    /* the messages carry the held values: attitude every 24 frames needs
     * the link; build them directly through the same path */
    double v[MSG_F_COUNT];
    memset(v, 0, sizeof v);
    v[MSG_F_ROLL] = 3.0;
    msg_buf_t m;
    CHECK_EQ(msg_build(&m, MSG_TYPE_ATTITUDE, v, cmd_faults()), 0);
    double got;
    CHECK_EQ(msg_get_field(&m, MSG_F_ROLL, &got), 0);
    CHECK_NEAR(got, 25.5, 360.0 / 65536.0);
    CHECK_EQ(msg_get_field(&m, MSG_F_ATT_TIME_TAG, &got), 0);
    CHECK_NEAR(got, 1234.0, 0.0);
    CHECK_EQ(msg_build(&m, MSG_TYPE_NAV, v, cmd_faults()), 0);
    CHECK_EQ(msg_get_field(&m, MSG_F_NAV_TIME_TAG, &got), 0);
    CHECK_NEAR(got, 1234.0, 0.0);
    (void)field_in;
    /* OFF for one, then ALL = OFF */
    CHECK_EQ(exec("FAULT ROLL = OFF"), 0);
    CHECK_EQ(exec("ENTER"), 0);
    collect();
    CHECK_EQ(cmd_faults()->active & (1u << MSG_F_ROLL), 0);
    CHECK(cmd_faults()->active & (1u << MSG_F_ATT_TIME_TAG));
    r = find_dx(DX_EV_FAULT, "ROLL");
    CHECK(r != NULL && !r->has_value && strcmp(r->text, "OFF") == 0);
    CHECK_EQ(exec("FAULT STATUS = 0"), 0);
    CHECK_EQ(exec("ENTER"), 0);
    CHECK(cmd_faults()->active & (1u << MSG_F_NAV_STATUS));
    CHECK(cmd_faults()->active & (1u << MSG_F_TS_STATUS));
    CHECK_EQ(exec("FAULT ALL = OFF"), 0);
    CHECK_EQ(exec("FAULT PITCH = 1"), 0);         /* after ALL = OFF: kept */
    collect();
    CHECK_EQ(exec("ENTER"), 0);
    collect();
    CHECK_EQ(cmd_faults()->active, 1u << MSG_F_PITCH);
    CHECK(find_dx(DX_EV_FAULT, "ALL") != NULL);
    CHECK(find_dx(DX_EV_FAULT, "PITCH") != NULL);
    /* a set then OFF of the same field before ENTER: OFF wins */
    CHECK_EQ(exec("FAULT HEADING = 10"), 0);
    CHECK_EQ(exec("FAULT HEADING = OFF"), 0);
    CHECK_EQ(exec("ENTER"), 0);
    CHECK_EQ(cmd_faults()->active & (1u << MSG_F_HEADING), 0);
    /* SET and FAULT in one ENTER: both alerts */
    CHECK_EQ(exec("SET LIST = 1"), 0);
    CHECK_EQ(exec("FAULT SPEED = 12"), 0);
    collect();
    CHECK_EQ(exec("ENTER"), 0);
    collect();
    CHECK_EQ(count_alert(ALERT_FAULT_CHANGES_COMPLETED), 1);
    CHECK_EQ(count_alert(ALERT_PARAM_CHANGES_COMPLETED), 1);
}

/* A rejected FAULT leaves the stage as it was. */
static void test_fault_reject_keeps_stage(void)
{
    boot();
    CHECK_EQ(exec("FAULT ROLL = 5"), 0);
    cmd_fault_stage_t before = *cmd_fault_stage();
    CHECK_EQ(exec("FAULT ROLL = 500"), ALERT_INVALID_FAULT);
    CHECK(memcmp(&before, cmd_fault_stage(), sizeof before) == 0);
    CHECK_EQ(exec("ENTER"), 0);
    CHECK_NEAR(cmd_faults()->value[MSG_F_ROLL], 5.0, 0.0);
}

static void fmt_value(char *buf, size_t cap, double v)
{
    snprintf(buf, cap, "%.12f", v);
}

/* Every field: the ends of its encoding's range (interface.md 3.1). */
static void test_fault_ranges(void)
{
    for (int i = 0; i < MSG_F_COUNT; i++) {
        const msg_field_t *f = msg_field((msg_field_id_t)i);
        double lo, hi;
        bool open;
        msg_enc_range(f->enc, &lo, &hi, &open);
        /* one LSB of the encoding: the top of an open range is hi - LSB */
        double step = f->enc == MSG_ENC_BAM16S || f->enc == MSG_ENC_BAM16U ? 360.0 / 65536
                      : f->enc == MSG_ENC_RATE16 || f->enc == MSG_ENC_SPEED16 ? 1.0 / 1024
                      : f->enc == MSG_ENC_VEL16 ? 1.0 / 128
                      : f->enc == MSG_ENC_BAM32S ? 360.0 / 4294967296.0
                      : f->enc == MSG_ENC_DIST32 ? 0.125 : 1.0;
        double eps = f->enc == MSG_ENC_TIME32 || f->enc == MSG_ENC_RAW16 ? 1.0 : 1e-6;
        struct {
            double v;
            bool ok;
        } probe[] = {
            {lo, true},
            {lo - eps, false},
            {open ? hi - step : hi, true},
            {open ? hi : hi + eps, false},
            {open ? hi + 1.0 : hi + 1.0, false},
            {eps == 1.0 ? floor((lo + hi) / 2.0) : (lo + hi) / 2.0, true},
        };
        for (size_t k = 0; k < sizeof probe / sizeof probe[0]; k++) {
            boot();
            char num[64], line[128];
            fmt_value(num, sizeof num, probe[k].v);
            snprintf(line, sizeof line, "FAULT %s = %s", f->name, num);
            int rc = exec(line);
            if ((rc == 0) != probe[k].ok) {
                tcheck_fail(__FILE__, __LINE__, "%s: got %d, want %s", line, rc,
                            probe[k].ok ? "accepted" : "Invalid Fault Request");
                continue;
            }
            tcheck_pass();
            if (rc != 0) {
                CHECK_EQ(rc, ALERT_INVALID_FAULT);
                continue;
            }
            /* an accepted value goes into the field and comes back out */
            CHECK_EQ(exec("ENTER"), 0);
            double v[MSG_F_COUNT];
            memset(v, 0, sizeof v);
            msg_buf_t m;
            CHECK_EQ(msg_build(&m, f->type, v, cmd_faults()), 0);
            double got;
            CHECK_EQ(msg_get_field(&m, (msg_field_id_t)i, &got), 0);
            CHECK_NEAR(got, probe[k].v, step / 2.0 + 1e-12);
        }
        /* whole numbers only in counts */
        if (f->enc == MSG_ENC_TIME32 || f->enc == MSG_ENC_RAW16) {
            boot();
            char line[96];
            snprintf(line, sizeof line, "FAULT %s = 10.5", f->name);
            CHECK_EQ(exec(line), ALERT_INVALID_FAULT);
        }
    }
}

int main(void)
{
    test_set_enter();
    test_cancel();
    test_recheck_at_enter();
    test_ship_course();
    test_faults();
    test_fault_reject_keeps_stage();
    test_fault_ranges();
    return tcheck_done();
}
