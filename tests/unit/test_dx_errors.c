/* test_dx_errors - DX file names, the CSV format, and the failures: an open
 * that fails ("Unable To Open DX File"), a write that fails on a full disk
 * ("DX Disk File Write Error", with /dev/full and with a sink that runs out
 * of room): the alert, the ERROR state on both sides (writer and frame,
 * STATUS bit 6), the simulation going on, DX ON working again; records the
 * event queue dropped reported as an ALERT record; a stale failure report
 * never touching a newer session. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cmd.h"
#include "con_testkit.h"
#include "msg.h"
#include "simtime.h"

static void test_names(void)
{
    static const struct {
        const char *in, *out;
    } ok[] = {
        {"run1.csv", "run1.csv"}, {"RUN1.CSV", "run1.csv"}, {"a", "a"},
        {"A-b_C.9", "a-b_c.9"}, {"x.", "x."}, {"-x", "-x"},
        {"abcdefghijklmnopqrstuvwxyz012345", "abcdefghijklmnopqrstuvwxyz012345"},
    };
    static const char *const bad[] = {
        "", ".hidden", "..", "a/b", "../x", "/etc/passwd", "a b", "a\tb", "a*b", "a,b",
        "a\\b", "abcdefghijklmnopqrstuvwxyz0123456", "\xc3\xa9t\xc3\xa9",
    };
    char out[DX_NAME_MAX + 1];
    for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++) {
        CHECK_EQ(dx_name_check(ok[i].in, out, sizeof out), 0);
        CHECK_STR(out, ok[i].out);
    }
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        if (dx_name_check(bad[i], out, sizeof out) != -EINVAL) {
            tcheck_fail(__FILE__, __LINE__, "\"%s\" accepted as a DX file name", bad[i]);
        } else {
            tcheck_pass();
        }
    }
    CHECK_EQ(dx_name_check("a", out, 8), -EINVAL);     /* no room for the longest */
}

static void test_format(void)
{
    char line[DX_LINE_MAX];
    /* frame 391 = 1.00096 s -> 1.001; GMT 23:59:59.500 + 1.001 wraps */
    int n = dx_format(line, sizeof line, DX_EV_PARAM, 501, 391, "ROLL_AMP", "10");
    CHECK(n > 0);
    CHECK_STR(line, "00:00:00.501,1.001,PARAM,ROLL_AMP,10\n");
    dx_format(line, sizeof line, DX_EV_ALERT, 0, 0, "Invalid Fault Request",
              "HEADING = 400 (BAM16u holds [0, 360))");
    CHECK_STR(line, "00:00:00.000,0.000,ALERT,Invalid Fault Request,"
                    "\"HEADING = 400 (BAM16u holds [0, 360))\"\n");
    dx_format(line, sizeof line, DX_EV_ALERT, 0, 0, "Invalid Entry", "say \"hi\"");
    CHECK_STR(line, "00:00:00.000,0.000,ALERT,Invalid Entry,\"say \"\"hi\"\"\"\n");
    dx_format(line, sizeof line, DX_EV_RTBIT_ENTRY, 0, 384, NULL, NULL);
    CHECK_STR(line, "00:00:00.000,0.983,RTBIT_ENTRY,,\n");
    CHECK_EQ(dx_format(line, 20, DX_EV_PARAM, 0, 0, "ROLL_AMP", "10"), -ENOSPC);
    CHECK_STR(dx_header(), "gmt,sim_time_s,event,name,value\n");
}

static void test_open_error(void)
{
    kit_boot(&kit_lines_port, 0);
    kit_open_err = -EACCES;
    CHECK_EQ(ins_submit_line("DX ON denied.csv"), 0);
    kit_run(3);
    CHECK_EQ(con_dx(&kit_con)->state, DX_STATE_ERROR);
    CHECK_EQ(cmd_dx_state(), CMD_DX_ERROR);             /* the frame followed */
    CHECK_EQ(ins_status_word() & MSG_ST_DX_ON, 0);
    CHECK(kit_find_line("ALERT Unable To Open DX File", "denied.csv") >= 0);
    CHECK(kit_find_line("Permission denied", NULL) >= 0);
    /* DX OFF from ERROR is accepted (the state becomes OFF), DX ON retries */
    CHECK_EQ(ins_submit_line("DX OFF"), 0);
    kit_run(2);
    CHECK_EQ(cmd_dx_state(), CMD_DX_OFF);
    CHECK(kit_find_line("Invalid Data Extract Request", NULL) < 0);
    CHECK_EQ(ins_submit_line("DX ON again.csv"), 0);
    kit_run(2);
    CHECK_EQ(cmd_dx_state(), CMD_DX_ON);
    CHECK_EQ(con_dx(&kit_con)->state, DX_STATE_ON);
    CHECK(ins_status_word() & MSG_ST_DX_ON);
    /* DX ON straight from ERROR works too */
    CHECK_EQ(ins_submit_line("DX OFF"), 0);
    kit_run(2);
    kit_open_err = -ENOENT;
    CHECK_EQ(ins_submit_line("DX ON gone.csv"), 0);
    kit_run(2);
    CHECK_EQ(cmd_dx_state(), CMD_DX_ERROR);
    CHECK_EQ(ins_submit_line("DX ON back.csv"), 0);
    kit_run(2);
    CHECK_EQ(cmd_dx_state(), CMD_DX_ON);
    CHECK_STR(kit_file_name, "back.csv");
    con_close(&kit_con);
}

/* The sink runs out of room after the first records. */
static void test_write_error(void)
{
    kit_boot(&kit_lines_port, 0);
    CHECK_EQ(ins_submit_line("DX ON full.csv"), 0);
    kit_run(3);
    CHECK_EQ(con_dx(&kit_con)->state, DX_STATE_ON);
    kit_write_room = 0;                   /* the disk is full now */
    CHECK_EQ(ins_submit_line("SET ROLL_AMP = 4"), 0);
    CHECK_EQ(ins_submit_line("ENTER"), 0);
    uint64_t f0 = kit_frame;
    double t0 = ins_state()->motion.s.roll_deg;
    kit_run(3);
    CHECK_EQ(con_dx(&kit_con)->state, DX_STATE_ERROR);
    CHECK_EQ(cmd_dx_state(), CMD_DX_ERROR);
    CHECK_EQ(ins_status_word() & MSG_ST_DX_ON, 0);
    CHECK(kit_find_line("ALERT DX Disk File Write Error", "No space left on device") >= 0);
    CHECK(con_dx(&kit_con)->lost >= 2);   /* PARAM and the alert: counted, not silent */
    CHECK(kit_closes >= 1);
    /* the simulation goes on */
    kit_run(400);
    CHECK(kit_frame == f0 + 403);
    CHECK(ins_state()->motion.s.roll_deg != t0);
    CHECK(alert_list_displayed(con_alerts(&kit_con)) != NULL);
    /* and DX ON works again once there is room */
    kit_write_room = -1;
    CHECK_EQ(ins_submit_line("DX ON ok.csv"), 0);
    kit_run(2);
    CHECK_EQ(cmd_dx_state(), CMD_DX_ON);
    CHECK(strncmp(kit_file, "gmt,", 4) == 0);
    con_close(&kit_con);
}

/* A sink on a real file descriptor, pointed at /dev/full. */
static int s_fd = -1;

static int full_open(void *ctx, const char *name)
{
    (void)ctx;
    (void)name;
    s_fd = open("/dev/full", O_WRONLY | O_CLOEXEC);
    return s_fd < 0 ? -errno : 0;
}

static int full_write(void *ctx, const char *buf, size_t len)
{
    (void)ctx;
    ssize_t n = write(s_fd, buf, len);
    if (n < 0) {
        return -errno;
    }
    return (size_t)n == len ? 0 : -EIO;
}

static int full_close(void *ctx)
{
    (void)ctx;
    int rc = close(s_fd);
    s_fd = -1;
    return rc != 0 ? -errno : 0;
}

static void test_dev_full(void)
{
    if (access("/dev/full", W_OK) != 0) {
        printf("no /dev/full: the memory sink above covers the write error\n");
        return;
    }
    ins_config_t cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.sea_state = 5;
    CHECK_EQ(ins_init(&cfg, 0, NULL), 0);
    kit_reset_term();
    dx_sink_t sink = {.open = full_open, .write = full_write, .close = full_close};
    con_cfg_t cc = {.port = &kit_lines_port, .dx_sink = &sink, .link_desc = "none"};
    CHECK_EQ(con_init(&kit_con, &cc), 0);
    kit_frame = 0;
    CHECK_EQ(ins_submit_line("DX ON disk.csv"), 0);
    kit_run(2);
    CHECK_EQ(con_dx(&kit_con)->state, DX_STATE_ERROR);
    CHECK_STR(con_dx(&kit_con)->err_op, "write");
    CHECK_EQ(con_dx(&kit_con)->err, -ENOSPC);
    CHECK_EQ(cmd_dx_state(), CMD_DX_ERROR);
    CHECK(kit_find_line("ALERT DX Disk File Write Error", "disk.csv") >= 0);
    kit_run(1000);
    CHECK_EQ(ins_exec()->frames, 1002);
    CHECK_EQ(s_fd, -1);                       /* closed after the failure */
    con_close(&kit_con);
}

/* Events the queue dropped are reported in the file when room returns. */
static void test_lost_events(void)
{
    kit_boot(&kit_lines_port, 0);
    CHECK_EQ(ins_submit_line("DX ON lost.csv"), 0);
    kit_run(2);
    /* the frame context posts more than the queue holds, nobody drains */
    for (int i = 0; i < 400; i++) {
        evt_dx_value(DX_EV_PARAM, "BURST", (double)i);
    }
    uint32_t dropped = evt_dropped();
    CHECK(dropped > 0);
    kit_run(2);
    CHECK_EQ(ins_submit_line("DX OFF"), 0);
    kit_run(2);
    char want[96];
    snprintf(want, sizeof want, "ALERT,DX Records Lost,%u events lost", (unsigned)dropped);
    CHECK(strstr(kit_file, want) != NULL);
    CHECK_EQ(kit_dx_count("PARAM", "BURST"), 400 - (int)dropped);
    con_close(&kit_con);
}

/* DX ON a (fails), DX OFF, DX ON b (works) before the frame hears of the
 * failure: the old report must not put the new session in ERROR. */
static void test_stale_report(void)
{
    kit_boot(&kit_lines_port, 0);
    kit_run(1);
    kit_open_err = -EACCES;
    /* three commands in one frame, the background after it */
    CHECK_EQ(ins_submit_line("DX ON a.csv"), 0);
    CHECK_EQ(ins_submit_line("DX OFF"), 0);
    CHECK_EQ(ins_submit_line("DX ON b.csv"), 0);
    kit_run(1);
    CHECK_EQ(con_dx(&kit_con)->state, DX_STATE_ON);
    CHECK_STR(kit_file_name, "b.csv");
    kit_run(5);
    CHECK_EQ(cmd_dx_state(), CMD_DX_ON);
    CHECK(dx_failed_session() != 0 && dx_failed_session() != cmd_dx_session());
    con_close(&kit_con);
}

int main(void)
{
    test_names();
    test_format();
    test_open_error();
    test_write_error();
    test_dev_full();
    test_lost_events();
    test_stale_report();
    return tcheck_done();
}
