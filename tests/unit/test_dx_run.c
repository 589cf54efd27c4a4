/* test_dx_run - the DX file of a scripted run (operator.md 5, spec 3.15):
 * a script executed by the frame context, an external computer on the
 * loopback link that enables communications, selects output and later
 * disables it, and an ESC from the console. Every event kind must be in
 * the file, each at the right time (ENTER's time for PARAM and FAULT, the
 * frame of the link change for COMMS, ...), and the file must be exactly
 * the same when the run is repeated. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "con_testkit.h"
#include "msg.h"
#include "pio_frame.h"
#include "port_link.h"
#include "proto.h"
#include "simtime.h"
#include "test_port.h"

/* ---- a minimal external computer on the loopback link ---- */
typedef struct {
    pio_dec_t dec;
    uint16_t pending[16];         /* our message waiting for the INS's RTR */
    int npending;
    bool send_attn4;
} ec_t;

static ec_t s_ec;

static void ec_send(pio_kind_t kind, uint16_t w)
{
    uint8_t b[PIO_FRAME_BYTES];
    pio_frame_encode(b, kind, w);
    test_link_inject(b, sizeof b);
}

/* start an input transfer to the INS: SOTM + test message or SOM + select */
static void ec_start(bool test, uint16_t select)
{
    msg_buf_t m;
    if (test) {
        msg_build_test(&m);
    } else {
        msg_build_select(&m, select);
    }
    memcpy(s_ec.pending, m.w, m.n * sizeof m.w[0]);
    s_ec.npending = m.n;
    ec_send(PIO_EF, test ? PIO_EF_SOTM : PIO_EF_SOM);
}

/* answer what the INS sent: RTR to its SOM/SOTM, ACK to its EOM, our words
 * to its RTR */
static void ec_service(void)
{
    uint8_t buf[4096];
    size_t n;
    while ((n = test_link_take(buf, sizeof buf)) > 0) {
        for (size_t i = 0; i < n; i++) {
            pio_kind_t k;
            uint16_t w;
            if (!pio_dec_push(&s_ec.dec, buf[i], &k, &w) || k != PIO_EF) {
                continue;
            }
            if (w == PIO_EF_SOM || w == PIO_EF_SOTM) {
                ec_send(PIO_EF, PIO_EF_RTR);
            } else if (w == PIO_EF_EOM) {
                ec_send(PIO_EF, PIO_EF_ACK);
            } else if (w == PIO_EF_RTR && s_ec.npending > 0) {
                for (int j = 0; j < s_ec.npending; j++) {
                    ec_send(PIO_DATA, s_ec.pending[j]);
                }
                s_ec.npending = 0;
                ec_send(PIO_EF, PIO_EF_EOM);
            }
        }
    }
}

static const char k_script[] =
    "# every DX event kind, at known times\n"
    "@0     DX ON Run-1.CSV\n"
    "@0.5   SET ROLL_AMP = 10\n"
    "@0.5   SET LAC_A = -12.5\n"
    "@0.5   ENTER\n"
    "@1.2   FAULT ROLL_RATE = 20\n"
    "@1.2   FAULT TIME_TAG = 5000\n"
    "@1.2   ENTER\n"
    "@2     no such command\n"
    "@3.5   FAULT ALL = OFF\n"
    "@3.5   ENTER\n"
    "@5     DX OFF\n";

/* frame at which the script line at t runs: the first starting at or after t */
static uint64_t frame_of(double t)
{
    return (uint64_t)ceil(t * 1e6 / 2560.0 - 1e-9);
}

static void t_of(uint64_t frame, char *out, size_t cap)
{
    uint64_t ms = (simtime_us(frame) + 500) / 1000;
    snprintf(out, cap, "%llu.%03u", (unsigned long long)(ms / 1000), (unsigned)(ms % 1000));
}

/* the line of the file with this event and name, or NULL */
static const char *dx_line(const char *event, const char *name, char *out, size_t cap)
{
    char key[96];
    snprintf(key, sizeof key, ",%s,%s,", event, name);
    const char *p = strstr(kit_file, key);
    if (p == NULL) {
        return NULL;
    }
    while (p > kit_file && p[-1] != '\n') {
        p--;
    }
    const char *e = strchr(p, '\n');
    size_t n = e != NULL ? (size_t)(e - p) : strlen(p);
    n = n < cap - 1 ? n : cap - 1;
    memcpy(out, p, n);
    out[n] = '\0';
    return out;
}

static void check_time(const char *event, const char *name, uint64_t frame)
{
    char line[400], t[32], g[16];
    if (dx_line(event, name, line, sizeof line) == NULL) {
        tcheck_fail(__FILE__, __LINE__, "no %s %s record", event, name);
        return;
    }
    t_of(frame, t, sizeof t);
    simtime_fmt_gmt(simtime_gmt_ms(36000000u, frame), g, sizeof g);
    char want[64];
    snprintf(want, sizeof want, "%s,%s,%s,", g, t, event);
    if (strncmp(line, want, strlen(want)) != 0) {
        tcheck_fail(__FILE__, __LINE__, "%s %s: \"%s\", want it to start \"%s\"", event, name,
                    line, want);
    } else {
        tcheck_pass();
    }
}

static char s_first[KIT_FILE_CAP];

static void one_run(void)
{
    memset(&s_ec, 0, sizeof s_ec);
    pio_dec_init(&s_ec.dec);
    kit_boot(&kit_lines_port, 36000000u);           /* GMT 10:00:00 */
    CHECK_EQ(port_link_open("loop"), 0);
    cmd_script_error_t err;
    CHECK_EQ(cmd_script_load(k_script, strlen(k_script), &err), 0);
    CHECK_EQ(cmd_script_lines(), 11);
    for (uint64_t f = 0; f < frame_of(6.0); f++) {
        if (f == 50) {
            ec_start(true, 0);                   /* enable: test message */
        }
        if (f == 150) {
            ec_start(false, MSG_SEL_ATTITUDE | MSG_SEL_NAV);   /* select both */
        }
        if (f == frame_of(4.0)) {
            ec_send(PIO_EF, PIO_EF_ATTN4);       /* disable */
        }
        if (f == frame_of(2.5)) {
            kit_key(CON_KEY_ESC);                /* the operator removes an alert */
        }
        kit_run(1);
        ec_service();
    }
    CHECK_EQ(cmd_script_done(), 11);
    con_close(&kit_con);
}

/* "RTBIT_EXIT,12.3us," -> "RTBIT_EXIT,us," in place */
static void strip_durations(char *f)
{
    const char *key = "RTBIT_EXIT,";
    for (char *p = strstr(f, key); p != NULL; p = strstr(p, key)) {
        p += strlen(key);
        size_t n = strspn(p, "0123456789.");
        memmove(p, p + n, strlen(p + n) + 1);
    }
}

int main(void)
{
    one_run();
    if (getenv("DX_DUMP") != NULL) {
        fputs(kit_file, stdout);
    }
    CHECK_STR(kit_file_name, "run-1.csv");      /* folded to lower case */
    CHECK(strncmp(kit_file, "gmt,sim_time_s,event,name,value\n", 32) == 0);
    /* every kind */
    const char *kinds[] = {"DATASET", "PARAM", "FAULT", "COMMS", "ALERT",
                           "ALERT_REMOVED", "RTBIT_ENTRY", "RTBIT_EXIT"};
    for (size_t i = 0; i < sizeof kinds / sizeof kinds[0]; i++) {
        if (kit_dx_count(kinds[i], NULL) == 0) {
            tcheck_fail(__FILE__, __LINE__, "no %s record in\n%s", kinds[i], kit_file);
        } else {
            tcheck_pass();
        }
    }
    /* DATASET at parameter initialization (frame 0), with the sea state */
    char line[400];
    CHECK(dx_line("DATASET", "defaults", line, sizeof line) != NULL);
    CHECK(strcmp(line, "10:00:00.000,0.000,DATASET,defaults,3") == 0);
    /* PARAM and FAULT: the time of their ENTER */
    check_time("PARAM", "ROLL_AMP", frame_of(0.5));
    check_time("PARAM", "LAC_A", frame_of(0.5));
    CHECK(dx_line("PARAM", "LAC_A", line, sizeof line) != NULL && strstr(line, ",-12.5") != NULL);
    check_time("FAULT", "ROLL_RATE", frame_of(1.2));
    check_time("FAULT", "TIME_TAG", frame_of(1.2));
    check_time("FAULT", "ALL", frame_of(3.5));
    CHECK(dx_line("FAULT", "ALL", line, sizeof line) != NULL && strstr(line, ",OFF") != NULL);
    CHECK_EQ(kit_dx_count("FAULT", "TIME_TAG"), 1);   /* one name, two fields */
    /* alerts at the frame that raised them */
    check_time("ALERT", "Parameter Changes Completed", frame_of(0.5));
    check_time("ALERT", "Fault Changes Completed", frame_of(1.2));
    check_time("ALERT", "Invalid Entry", frame_of(2.0));
    CHECK(dx_line("ALERT", "Invalid Entry", line, sizeof line) != NULL &&
          strstr(line, "no such command") != NULL);
    /* ESC at the background step after frame_of(2.5) */
    check_time("ALERT_REMOVED", "Parameter Initialization Complete", frame_of(2.5));
    /* the link: UP and ENABLED after frame 50, DISABLED at the ATTN4 */
    CHECK_EQ(kit_dx_count("COMMS", NULL), 4);          /* DOWN (replayed), UP, ENABLED, DISABLED */
    CHECK(strstr(kit_file, "COMMS,,UP\n") != NULL);
    CHECK(strstr(kit_file, "COMMS,,ENABLED\n") != NULL);
    CHECK(strstr(kit_file, "COMMS,,DISABLED\n") != NULL);
    /* the ATTN4 arrives before frame_of(4.0) runs: the link handler stamps
     * it with the frame current then, the one before */
    char t[32];
    t_of(frame_of(4.0) - 1, t, sizeof t);
    char want[64];
    snprintf(want, sizeof want, ",%s,COMMS,,DISABLED", t);
    CHECK(strstr(kit_file, want) != NULL);
    /* runtime BIT while enabled: at offset + 384 k frames; the held ROLL_RATE
     * of 20 deg/s is out of its [-12, 12] bounds */
    int entries = kit_dx_count("RTBIT_ENTRY", NULL);
    CHECK(entries >= 3);
    CHECK_EQ(entries, kit_dx_count("RTBIT_EXIT", NULL));
    /* RTBIT_EXIT carries the pass's measured duration in its name column */
    CHECK(strstr(kit_file, "us,PASS\n") != NULL);
    CHECK(strstr(kit_file, "us,ROLL_RATE") != NULL);
    CHECK_EQ(kit_dx_count("RTBIT_EXIT", NULL), entries);
    CHECK(strstr(kit_file, "ALERT,Runtime Bit Failure,ROLL_RATE") != NULL);
    uint64_t rt_offset = 0;
    for (uint32_t i = 0; i < ins_schedule_rows; i++) {
        if (strcmp(ins_schedule[i].name, "rtbit") == 0) {
            rt_offset = ins_schedule[i].offset;
        }
    }
    t_of(rt_offset + 384 * 2, t, sizeof t);
    snprintf(want, sizeof want, ",%s,RTBIT_ENTRY,,", t);
    CHECK(strstr(kit_file, want) != NULL);
    /* nothing after DX OFF at 5 s */
    t_of(frame_of(5.0), t, sizeof t);
    double last = 0, tmax = atof(t);
    bool ordered = true;
    for (const char *p = kit_file; (p = strchr(p, '\n')) != NULL && p[1] != '\0'; p++) {
        const char *c = strchr(p + 1, ',');
        double ts = c != NULL ? atof(c + 1) : 0;
        ordered = ordered && ts + 1e-9 >= last && ts <= tmax + 1e-9;
        last = ts;
    }
    CHECK(ordered);
    CHECK_EQ(kit_con.dx.lost, 0);
    CHECK_EQ(evt_dropped(), 0);
    /* the same run again: the same file, byte for byte, but for the
     * measured durations of the runtime BIT passes (CPU time, not
     * simulation time) */
    strip_durations(kit_file);
    memcpy(s_first, kit_file, strlen(kit_file) + 1);
    one_run();
    strip_durations(kit_file);
    CHECK_STR(kit_file, s_first);
    return tcheck_done();
}
