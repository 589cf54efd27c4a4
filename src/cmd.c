/* cmd.c - operator commands (see cmd.h): motion commands and RESET GYRO.
 * Input is normalized first (blanks and tabs dropped, upper case), so
 * "turn to port at 1 until course 270" and "TURNTOPORTAT1UNTILCOURSE270"
 * are the same command. */
#include "cmd.h"

#include <string.h>

#include "alert.h"
#include "evt.h"
#include "ins.h"
#include "proto.h"
#include "simtime.h"
#include "txt.h"

void cmd_init(void)
{
}

/* Length of the number at s (sign, digits, point), 0 if none. */
static size_t number_len(const char *s)
{
    size_t i = 0;
    if (s[i] == '+' || s[i] == '-') {
        i++;
    }
    while ((s[i] >= '0' && s[i] <= '9') || s[i] == '.') {
        i++;
    }
    return i;
}

/* Parse a number at *s and advance. Returns 0 or -1. */
static int take_number(const char **s, double *v)
{
    size_t n = number_len(*s);
    if (n == 0 || txt_parse_number(*s, n, v) != 0) {
        return -1;
    }
    *s += n;
    return 0;
}

static int take(const char **s, const char *word)
{
    if (!txt_starts(*s, word)) {
        return -1;
    }
    *s += strlen(word);
    return 0;
}

static int cmd_turn(const char *s, uint64_t frame)
{
    ins_t *g = ins_state();
    motion_turn_dir_t dir;
    double rate, course;
    if (take(&s, "PORT") == 0) {
        dir = MOTION_PORT;
    } else if (take(&s, "STARBOARD") == 0) {
        dir = MOTION_STARBOARD;
    } else {
        return ALERT_INVALID_TURN_COMMAND;
    }
    if (take(&s, "AT") != 0 || take_number(&s, &rate) != 0 ||
        take(&s, "UNTILCOURSE") != 0) {
        return ALERT_INVALID_TURN_COMMAND;
    }
    if (take_number(&s, &course) != 0 || *s != '\0') {
        return ALERT_INVALID_COURSE_CHANGE;
    }
    int rc = motion_turn(&g->motion, dir, rate, course, simtime_s(frame));
    if (rc == MOTION_E_RATE) {
        return ALERT_INVALID_TURN_COMMAND;
    }
    if (rc != 0) {
        return ALERT_INVALID_COURSE_CHANGE;
    }
    return 0;
}

static int cmd_speed(const char *s, motion_speed_dir_t dir, uint64_t frame)
{
    ins_t *g = ins_state();
    double kt, minutes;
    if (take_number(&s, &kt) != 0 || take(&s, "IN") != 0 ||
        take_number(&s, &minutes) != 0 || *s != '\0') {
        return ALERT_INVALID_SPEED_CHANGE;
    }
    if (motion_speed_change(&g->motion, dir, kt, minutes, simtime_s(frame)) != 0) {
        return ALERT_INVALID_SPEED_CHANGE;
    }
    return 0;
}

static void reset_gyro(uint64_t frame)
{
    ins_t *g = ins_state();
    g->tgr_ms = simtime_gmt_ms(g->gmt0_ms, frame);
    motion_reset_gyro(&g->motion);
    proto_request_time_status();
}

int cmd_execute(const char *line, uint64_t frame)
{
    char buf[128];
    int n = txt_normalize(line, strlen(line), buf, sizeof buf);
    int alert = 0;
    const char *s = buf;
    if (n <= 0) {
        return n == 0 ? 0 : ALERT_INVALID_ENTRY;
    }
    if (take(&s, "TURNTO") == 0) {
        alert = cmd_turn(s, frame);
    } else if (take(&s, "INCREASESPEEDTO") == 0) {
        alert = cmd_speed(s, MOTION_INCREASE, frame);
    } else if (take(&s, "DECREASESPEEDTO") == 0) {
        alert = cmd_speed(s, MOTION_DECREASE, frame);
    } else if (strcmp(buf, "RESETGYRO") == 0) {
        reset_gyro(frame);
    } else if (strcmp(buf, "QUIT") == 0) {
        evt_simple(EVT_CONSOLE, EVT_CON_QUIT, NULL);
    } else {
        alert = ALERT_INVALID_ENTRY;
    }
    if (alert != 0) {
        evt_alert((alert_id_t)alert, NULL, line);
    }
    return alert;
}
