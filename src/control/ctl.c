/* ctl.c - the control port's line parser and JSON writer (see ctl.h). */
#include "ctl.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "alert.h"
#include "con_screen.h"
#include "dx.h"
#include "ectest.h"
#include "exec.h"
#include "linkstat.h"
#include "param.h"
#include "proto.h"
#include "simtime.h"
#include "txt.h"

/* ---- the parser ---- */

static bool is_blank(char c)
{
    return c == ' ' || c == '\t';
}

static char upper(char c)
{
    char u = c;
    if (u >= 'a' && u <= 'z') {
        u += 'A' - 'a';
    }
    return u;
}

static char lower(char c)
{
    char l = c;
    if (l >= 'A' && l <= 'Z') {
        l += 'a' - 'A';
    }
    return l;
}

/* n bytes of a and b equal (no library compare: MISRA 21.14, 21.16) */
static bool same(const char *a, const char *b, size_t n)
{
    bool eq = true;
    for (size_t i = 0; i < n && eq; i++) {
        eq = a[i] == b[i];
    }
    return eq;
}

/* s (n bytes) starts with the word w (case-insensitive), then a blank or
 * the end: returns the bytes taken with the blanks after, else 0. */
static size_t word(const char *s, size_t n, const char *w)
{
    size_t k = 0;
    while (w[k] != '\0') {
        if (k >= n) {
            return 0;
        }
        const char c = upper(s[k]);
        if (c != w[k]) {
            return 0;
        }
        k++;
    }
    if (k < n && !is_blank(s[k])) {
        return 0;
    }
    while (k < n && is_blank(s[k])) {
        k++;
    }
    return k;
}

/* A whole decimal number in s (n bytes) in [0, max]: 0 or -EINVAL. */
static int whole(const char *s, size_t n, uint64_t max, uint64_t *out)
{
    uint64_t v = 0;
    if (n == 0u || n > 12u) {
        return -EINVAL;
    }
    for (size_t i = 0; i < n; i++) {
        if (s[i] < '0' || s[i] > '9') {
            return -EINVAL;
        }
        const uint64_t d = (uint64_t)(unsigned char)s[i] - 48u;   /* '0' */
        v = (v * 10u) + d;
    }
    if (v > max) {
        return -EINVAL;
    }
    *out = v;
    return 0;
}

#define CTL_STEP_MAX 100000000u          /* frames of one STEP (about 71 h) */
#define CTL_RUN_FOR_MAX_S 86400.0        /* seconds of one RUN FOR */

static int refuse(ctl_line_t *out, const char *why)
{
    out->kind = CTL_L_ERROR;
    out->error = why;
    return -EINVAL;
}

/* "RUN FOR X s" (X seconds, a decimal number) or "RUN UNTIL hh:mm:ss[.mmm]" */
static int parse_run(const char *s, size_t n, ctl_line_t *out)
{
    char tmp[32];
    size_t k = word(s, n, "UNTIL");
    bool until = k > 0u;
    if (!until) {
        k = word(s, n, "FOR");
    }
    size_t m = 0;
    while ((k + m) < n && !is_blank(s[k + m])) {
        m++;
    }
    if (k == 0u || m == 0u || m >= sizeof tmp) {
        return refuse(out, "RUN wants UNTIL hh:mm:ss or FOR <seconds> s");
    }
    (void)memcpy(tmp, &s[k], m);
    tmp[m] = '\0';
    size_t rest = k + m;
    while (rest < n && is_blank(s[rest])) {
        rest++;
    }
    if (until) {
        uint32_t ms = 0;
        if (rest != n || simtime_parse_gmt(tmp, &ms) != 0) {
            return refuse(out, "RUN UNTIL wants a simulation time hh:mm:ss[.mmm]");
        }
        /* every frame that starts before T: the next one starts at or after it */
        out->kind = CTL_L_RUN_UNTIL;
        out->frames = (((uint64_t)ms * 1000u) + (EXEC_FRAME_US - 1u)) / EXEC_FRAME_US;
        return 0;
    }
    double sec = -1.0;
    if (txt_parse_number(tmp, m, &sec) != 0 || !(sec >= 0.0) || sec > CTL_RUN_FOR_MAX_S ||
        word(&s[rest], n - rest, "S") != (n - rest) || rest == n) {
        return refuse(out, "RUN FOR wants <seconds> s, 0 to 86400");
    }
    out->kind = CTL_L_RUN_FOR;
    out->frames = simtime_frames(sec);
    return 0;
}

/* ?WATCH={"enable":true,"alert":false,...}: a flat object of booleans. */
static const struct {
    const char *key;
    uint32_t bit;
} k_watch_keys[] = {
    {"enable", 0u}, {"alert", CTL_W_ALERT}, {"link", CTL_W_LINK}, {"dx", CTL_W_DX},
    {"select", CTL_W_SELECT}, {"reply", CTL_W_REPLY}, {"ectest", CTL_W_ECTEST},
};

static size_t skip_ws(const char *s, size_t n, size_t i)
{
    size_t k = i;
    while (k < n && (is_blank(s[k]) || s[k] == '\r' || s[k] == '\n')) {
        k++;
    }
    return k;
}

/* One member "key":true|false at s[*i]; sets or clears its bit. */
static int watch_member(const char *s, size_t n, size_t *i, ctl_line_t *out, uint32_t *given)
{
    size_t k = *i;
    if (k >= n || s[k] != '"') {
        return -EINVAL;
    }
    k++;
    size_t key0 = k;
    while (k < n && s[k] != '"') {
        k++;
    }
    if (k >= n) {
        return -EINVAL;
    }
    size_t klen = k - key0;
    k = skip_ws(s, n, k + 1u);
    if (k >= n || s[k] != ':') {
        return -EINVAL;
    }
    k = skip_ws(s, n, k + 1u);
    bool val = false;
    if ((n - k) >= 4u && same(&s[k], "true", 4u)) {
        val = true;
        k += 4u;
    } else if ((n - k) >= 5u && same(&s[k], "false", 5u)) {
        k += 5u;
    } else {
        return -EINVAL;
    }
    int found = -1;
    for (size_t w = 0; w < (sizeof k_watch_keys / sizeof k_watch_keys[0]); w++) {
        if (strlen(k_watch_keys[w].key) == klen && same(k_watch_keys[w].key, &s[key0], klen)) {
            found = (int)w;
        }
    }
    if (found < 0) {
        return -EINVAL;
    }
    uint32_t bit = k_watch_keys[found].bit;
    if (bit == 0u) {
        out->watch_on = val;
    } else {
        *given |= bit;
        out->watch = val ? (out->watch | bit) : (out->watch & ~bit);
    }
    *i = k;
    return 0;
}

static int parse_watch(const char *s, size_t n, ctl_line_t *out)
{
    out->kind = CTL_L_WATCH;
    out->watch_on = true;
    out->watch = 0u;
    uint32_t given = 0u;
    size_t i = skip_ws(s, n, 0u);
    int rc = (i < n && s[i] == '{') ? 0 : -EINVAL;
    i = skip_ws(s, n, i + 1u);
    bool more = rc == 0 && i < n && s[i] != '}';
    while (rc == 0 && more) {
        rc = watch_member(s, n, &i, out, &given);
        i = skip_ws(s, n, i);
        more = rc == 0 && i < n && s[i] == ',';
        if (more) {
            i = skip_ws(s, n, i + 1u);
        }
    }
    if (rc != 0 || i >= n || s[i] != '}' || skip_ws(s, n, i + 1u) != n) {
        return refuse(out, "?WATCH wants {\"enable\":true|false, \"<class>\":true|false, ...}");
    }
    if (given == 0u) {
        out->watch = out->watch_on ? CTL_W_ALL : 0u;   /* gpsd: enable alone means all */
    }
    return 0;
}

static int parse_query(const char *s, size_t n, ctl_line_t *out)
{
    static const struct {
        const char *name;
        ctl_kind_t kind;
    } k_q[] = {
        {"?STATUS", CTL_L_STATUS}, {"?PARAMS", CTL_L_PARAMS},
        {"?LINK", CTL_L_LINK}, {"?VERSION", CTL_L_VERSION},
    };
    size_t k = 0;
    while (k < n && s[k] != '=' && s[k] != ';' && !is_blank(s[k])) {
        k++;
    }
    if (k == 6u && same(s, "?WATCH", 6u)) {
        return (k < n && s[k] == '=') ? parse_watch(&s[k + 1u], n - k - 1u, out)
                                      : parse_watch("{}", 2u, out);
    }
    for (size_t q = 0; q < (sizeof k_q / sizeof k_q[0]); q++) {
        if (strlen(k_q[q].name) == k && same(k_q[q].name, s, k)) {
            bool tail_ok = (k == n) || (s[k] == ';' && (k + 1u) == n);
            if (!tail_ok) {
                return refuse(out, "a query takes no argument");
            }
            out->kind = k_q[q].kind;
            return 0;
        }
    }
    return refuse(out, "unknown query (?STATUS ?PARAMS ?LINK ?VERSION ?WATCH={...})");
}

/* ---- EC TEST: the acceptance run (docs/control.md) ---- */

/* The next blank-separated token of s (n bytes) from *i: its start and
 * length (0 at the end); *i goes past it and the blanks after. */
static size_t token(const char *s, size_t n, size_t *i, size_t *at)
{
    size_t k = *i;
    while (k < n && is_blank(s[k])) {
        k++;
    }
    *at = k;
    size_t m = 0;
    while ((k + m) < n && !is_blank(s[k + m])) {
        m++;
    }
    *i = k + m;
    return m;
}

/* t (m bytes) is the keyword w, any case */
static bool is_kw(const char *t, size_t m, const char *w)
{
    size_t k = 0;
    bool eq = true;
    while (eq && k < m && w[k] != '\0') {
        const char c = upper(t[k]);
        eq = c == w[k];
        k += eq ? 1u : 0u;
    }
    return eq && k == m && w[k] == '\0';
}

static int setting(const char *t, size_t m, uint64_t lo, uint64_t hi, uint32_t *out)
{
    uint64_t v = 0;
    if (whole(t, m, hi, &v) != 0 || v < lo) {
        return -EINVAL;
    }
    *out = (uint32_t)v;
    return 0;
}

#define EC_NAMES_MAX 400u        /* the spec of every case by name, commas included */

static int parse_ectest(const char *s, size_t n, ctl_line_t *out)
{
    ctl_ectest_t *e = &out->ect;
    out->kind = CTL_L_EC_TEST;
    size_t i = 0, at = 0;
    size_t m = token(s, n, &i, &at);
    if (m == 0u) {
        return refuse(out, "EC TEST wants all, case names (comma separated, ins --ec-test "
                           "list) or STOP");
    }
    if (is_kw(&s[at], m, "STOP")) {
        e->stop = true;
        return token(s, n, &i, &at) == 0u ? 0 : refuse(out, "EC TEST STOP takes nothing more");
    }
    char spec[EC_NAMES_MAX + 1u];
    char bad[24];
    if (m > EC_NAMES_MAX) {
        return refuse(out, "EC TEST: an unknown case name (all, or names of ins --ec-test "
                           "list, comma separated; or STOP)");
    }
    for (size_t k = 0; k < m; k++) {
        spec[k] = lower(s[at + k]);
    }
    spec[m] = '\0';
    if (ectest_parse(spec, &e->cases, bad, sizeof bad) != 0) {
        return refuse(out, "EC TEST: an unknown case name (all, or names of ins --ec-test "
                           "list, comma separated; or STOP)");
    }
    for (;;) {
        size_t kat = 0, vat = 0;
        size_t km = token(s, n, &i, &kat);
        if (km == 0u) {
            return 0;
        }
        size_t vm = token(s, n, &i, &vat);
        const char *k = &s[kat], *v = &s[vat];
        static const char *const k_kw[] = {"JUNIT", "WAIT", "PERIOD", "REPEAT", "REPEAT_NAV"};
        size_t w = 0;
        while (w < 5u && !is_kw(k, km, k_kw[w])) {
            w++;
        }
        if (w == 5u) {
            return refuse(out, "EC TEST: settings are JUNIT NAME, WAIT S, PERIOD S, REPEAT N, "
                               "REPEAT_NAV N");
        }
        if (vm == 0u) {
            return refuse(out, "EC TEST: a setting without its value (JUNIT NAME, WAIT S, "
                               "PERIOD S, REPEAT N, REPEAT_NAV N)");
        }
        int rc;
        if (w == 0u) {
            char name[DX_NAME_MAX + 2u];
            rc = vm <= DX_NAME_MAX ? 0 : -EINVAL;
            if (rc == 0) {
                (void)memcpy(name, v, vm);
                name[vm] = '\0';
                rc = dx_name_check(name, e->junit, sizeof e->junit);
            }
            if (rc != 0) {
                return refuse(out, "EC TEST: JUNIT wants a file name of 1-32 letters, digits, "
                                   "_ - . (not starting with .), made in --dx-dir");
            }
        } else if (w == 1u) {
            rc = setting(v, vm, 1u, 86400u, &e->wait_s);
        } else if (w == 2u) {
            rc = setting(v, vm, 1u, 3600u, &e->period_s);
        } else if (w == 3u) {
            rc = setting(v, vm, 1u, ECTEST_REPEAT_MAX, &e->repeat);
        } else {
            rc = setting(v, vm, 1u, ECTEST_REPEAT_MAX, &e->repeat_nav);
        }
        if (rc != 0) {
            return refuse(out, "EC TEST: WAIT 1-86400 s, PERIOD 1-3600 s, REPEAT and "
                               "REPEAT_NAV 1-1000");
        }
    }
}

int ctl_parse(const char *line, size_t len, ctl_line_t *out)
{
    (void)memset(out, 0, sizeof *out);
    if (len > CTL_LINE_MAX) {
        return refuse(out, "line too long");
    }
    size_t b = 0, n = len;
    while (n > b && (is_blank(line[n - 1u]) || line[n - 1u] == '\r')) {
        n--;
    }
    while (b < n && is_blank(line[b])) {
        b++;
    }
    const char *s = &line[b];
    n -= b;
    out->start = b;
    out->len = n;
    for (size_t i = 0; i < n; i++) {
        if (s[i] == '\0' || s[i] == '\n' || s[i] == '\r') {
            return refuse(out, "a control byte in the line");
        }
    }
    if (n == 0u) {
        out->kind = CTL_L_EMPTY;
        return 0;
    }
    if (s[0] == '?') {
        return parse_query(s, n, out);
    }
    size_t k = word(s, n, "STEP");
    if (k > 0u) {
        if (whole(&s[k], n - k, CTL_STEP_MAX, &out->frames) != 0 || out->frames == 0u) {
            return refuse(out, "STEP wants a number of frames, 1 to 100000000");
        }
        out->kind = CTL_L_STEP;
        return 0;
    }
    k = word(s, n, "RUN");
    if (k > 0u) {
        return parse_run(&s[k], n - k, out);
    }
    k = word(s, n, "ESC");
    if (k > 0u) {
        /* the key, not a command of the console's language: nothing after it */
        out->kind = CTL_L_ESC;
        return (k == n) ? 0 : refuse(out, "ESC takes nothing after it");
    }
    size_t e = word(s, n, "EC");
    size_t t = e > 0u ? word(&s[e], n - e, "TEST") : 0u;
    if (t > 0u) {
        return parse_ectest(&s[e + t], n - e - t, out);
    }
    if (n > CMD_LINE_MAX) {
        return refuse(out, "command longer than the console's line");
    }
    out->kind = CTL_L_COMMAND;
    return 0;
}

/* ---- the JSON writer ---- */

void ctl_json_begin(ctl_json_t *j, char *buf, size_t cap)
{
    j->buf = buf;
    j->cap = cap;
    j->len = 0;
    j->overflow = cap < 4u;     /* "{}\n" and the NUL at least */
    j->depth = 0;
    j->first[0] = true;
    if (!j->overflow) {
        buf[0] = '{';
        buf[1] = '\0';
        j->len = 1;
    }
}

/* s (n bytes) appended, keeping room for keep bytes after it. */
static void put_keep(ctl_json_t *j, const char *s, size_t n, size_t keep)
{
    if (j->overflow || n > j->cap || (j->cap - n) < (j->len + keep)) {
        j->overflow = true;
        return;
    }
    (void)memcpy(&j->buf[j->len], s, n);
    j->len += n;
    j->buf[j->len] = '\0';
}

/* Room kept for what closes the object: a '}' per open level, "}\n", the NUL. */
static void put(ctl_json_t *j, const char *s, size_t n)
{
    put_keep(j, s, n, (size_t)j->depth + 3u);
}

static void put_str(ctl_json_t *j, const char *s)
{
    char esc[8];
    put(j, "\"", 1u);
    for (const char *p = s; *p != '\0'; p++) {
        unsigned char c = (unsigned char)*p;
        if (c == (unsigned char)'"' || c == (unsigned char)'\\') {
            esc[0] = '\\';
            esc[1] = (char)c;
            put(j, esc, 2u);
        } else if (c < 0x20u || c >= 0x7Fu) {
            /* control bytes and every non-ASCII byte (as Latin-1): the
             * object stays valid JSON whatever the line held */
            (void)snprintf(esc, sizeof esc, "\\u%04x", (unsigned)c);
            put(j, esc, 6u);
        } else {
            put(j, (const char *)p, 1u);
        }
    }
    put(j, "\"", 1u);
}

static void key(ctl_json_t *j, const char *k)
{
    if (!j->first[j->depth]) {
        put(j, ",", 1u);
    }
    j->first[j->depth] = false;
    put_str(j, k);
    put(j, ":", 1u);
}

void ctl_json_str(ctl_json_t *j, const char *k, const char *val)
{
    key(j, k);
    put_str(j, val != NULL ? val : "");
}

static void raw(ctl_json_t *j, const char *k, const char *text)
{
    key(j, k);
    put(j, text, strlen(text));
}

void ctl_json_num(ctl_json_t *j, const char *k, double val)
{
    char t[32];
    if (isfinite(val) != 0) {
        (void)snprintf(t, sizeof t, "%.17g", val);   /* exact: a rerun compares bits */
    } else {
        (void)snprintf(t, sizeof t, "null");
    }
    raw(j, k, t);
}

void ctl_json_uint(ctl_json_t *j, const char *k, uint64_t val)
{
    char t[24];
    (void)snprintf(t, sizeof t, "%llu", (unsigned long long)val);
    raw(j, k, t);
}

void ctl_json_int(ctl_json_t *j, const char *k, int64_t val)
{
    char t[24];
    (void)snprintf(t, sizeof t, "%lld", (long long)val);
    raw(j, k, t);
}

void ctl_json_bool(ctl_json_t *j, const char *k, bool val)
{
    raw(j, k, val ? "true" : "false");
}

void ctl_json_open(ctl_json_t *j, const char *k)
{
    if ((j->depth + 1) >= CTL_JSON_DEPTH) {
        j->overflow = true;
        return;
    }
    key(j, k);
    put(j, "{", 1u);
    j->depth++;
    j->first[j->depth] = true;
}

void ctl_json_close(ctl_json_t *j)
{
    if (j->depth > 0) {
        j->depth--;
        put(j, "}", 1u);
    }
}

int ctl_json_end(ctl_json_t *j)
{
    while (j->depth > 0) {
        ctl_json_close(j);
    }
    put_keep(j, "}\n", 2u, 1u);
    if (j->overflow) {
        static const char k_err[] = "{\"class\":\"ERROR\",\"error\":\"object too long\"}\n";
        if (j->cap >= sizeof k_err) {
            (void)memcpy(j->buf, k_err, sizeof k_err);
        }
        return -ENOSPC;
    }
    return (int)j->len;
}

/* ---- the objects ---- */

static const char *k_dx_names[] = {"OFF", "ON", "ERROR"};

static void time_members(ctl_json_t *j, uint64_t frame, uint32_t gmt_ms)
{
    char g[16];
    ctl_json_uint(j, "frame", frame);
    ctl_json_num(j, "sim_s", simtime_s(frame));
    (void)simtime_fmt_gmt(gmt_ms, g, sizeof g);
    ctl_json_str(j, "gmt", g);
}

static void motion_members(ctl_json_t *j, const motion_state_t *m)
{
    ctl_json_open(j, "attitude");
    ctl_json_num(j, "roll_deg", m->roll_deg);
    ctl_json_num(j, "pitch_deg", m->pitch_deg);
    ctl_json_num(j, "heading_deg", m->heading_deg);
    ctl_json_num(j, "yaw_deg", m->yaw_deg);
    ctl_json_num(j, "course_deg", m->course_deg);
    ctl_json_close(j);
    ctl_json_open(j, "rates");
    ctl_json_num(j, "roll_dps", m->roll_rate_dps);
    ctl_json_num(j, "pitch_dps", m->pitch_rate_dps);
    ctl_json_num(j, "yaw_dps", m->yaw_rate_dps);
    ctl_json_num(j, "heading_dps", m->heading_rate_dps);
    ctl_json_close(j);
    ctl_json_open(j, "velocity");
    ctl_json_num(j, "speed_kt", m->speed_kt);
    ctl_json_num(j, "north_fps", m->vel_n_fps);
    ctl_json_num(j, "east_fps", m->vel_e_fps);
    ctl_json_num(j, "down_fps", m->vel_z_fps);
    ctl_json_close(j);
    ctl_json_open(j, "position");
    ctl_json_num(j, "lat_deg", m->lat_rad * (180.0 / 3.14159265358979323846));
    ctl_json_num(j, "lon_deg", m->lon_rad * (180.0 / 3.14159265358979323846));
    ctl_json_close(j);
}

static void counters(ctl_json_t *j, const ins_snapshot_t *s)
{
    linkstat_t st[LINKSTAT_COUNT];
    linkstat_list(&s->proto, &s->pio, st);
    ctl_json_open(j, "counters");
    for (int i = 0; i < LINKSTAT_COUNT; i++) {
        ctl_json_uint(j, st[i].name, st[i].value);
    }
    ctl_json_close(j);
}

int ctl_fmt_status(char *buf, size_t cap, const ins_snapshot_t *s, uint32_t pending)
{
    ctl_json_t j;
    ctl_json_begin(&j, buf, cap);
    ctl_json_str(&j, "class", "STATUS");
    time_members(&j, s->frame, s->gmt_ms);
    motion_members(&j, &s->motion);
    ctl_json_uint(&j, "sea_state", (uint64_t)(s->sea_state > 0 ? s->sea_state : 0));
    ctl_json_str(&j, "link", proto_link_name(s->link));
    ctl_json_uint(&j, "data_id", s->data_id);
    ctl_json_uint(&j, "status_word", s->status);
    ctl_json_uint(&j, "bit_word", s->bit_word);
    ctl_json_uint(&j, "faults_active", s->fault_active);
    ctl_json_str(&j, "dx", k_dx_names[(unsigned)s->dx < 3u ? (unsigned)s->dx : 2u]);
    ctl_json_uint(&j, "alerts_pending", pending);
    const char *mode = param_enum_name(PARAM_NAV_MODE, s->db.v[PARAM_NAV_MODE]);
    ctl_json_str(&j, "nav_mode", mode != NULL ? mode : "?");
    ctl_json_uint(&j, "staged_params", s->staged_params);
    ctl_json_uint(&j, "staged_faults", s->staged_faults);
    ctl_json_uint(&j, "events_dropped", s->events_dropped);
    counters(&j, s);
    return ctl_json_end(&j);
}

int ctl_fmt_params(char *buf, size_t cap, const ins_snapshot_t *s)
{
    ctl_json_t j;
    ctl_json_begin(&j, buf, cap);
    ctl_json_str(&j, "class", "PARAMS");
    time_members(&j, s->frame, s->gmt_ms);
    ctl_json_open(&j, "params");
    for (int i = 0; i < (int)PARAM_COUNT; i++) {
        ctl_json_num(&j, param_info((param_id_t)i)->name, s->db.v[i]);
    }
    ctl_json_close(&j);
    return ctl_json_end(&j);
}

int ctl_fmt_link(char *buf, size_t cap, const ins_snapshot_t *s)
{
    ctl_json_t j;
    ctl_json_begin(&j, buf, cap);
    ctl_json_str(&j, "class", "LINK");
    time_members(&j, s->frame, s->gmt_ms);
    ctl_json_str(&j, "state", proto_link_name(s->link));
    ctl_json_uint(&j, "data_id", s->data_id);
    counters(&j, s);
    return ctl_json_end(&j);
}

/* The class and watch bit of an event, "" / 0 when not streamed. */
static const char *event_class(const evt_t *e, int part, uint32_t *cls)
{
    const char *name = "";
    *cls = 0u;
    if (part == 1) {
        if (e->kind == (uint8_t)EVT_ALERT && e->code == (uint16_t)ALERT_SELECT_RECEIVED) {
            name = "SELECT";
            *cls = CTL_W_SELECT;
        }
    } else if (e->kind == (uint8_t)EVT_ALERT) {
        name = "ALERT";
        *cls = CTL_W_ALERT;
    } else if (e->kind == (uint8_t)EVT_DX && e->code == (uint16_t)DX_EV_COMMS) {
        name = "LINK_STATE";     /* ?LINK's reply is class LINK */
        *cls = CTL_W_LINK;
    } else if (e->kind == (uint8_t)EVT_DX_CTRL) {
        name = "DX";
        *cls = CTL_W_DX;
    } else if (e->kind == (uint8_t)EVT_REPLY) {
        name = "ANSWER";
        *cls = CTL_W_REPLY;
    } else { /* DX records and console requests are not streamed */ }
    return name;
}

int ctl_fmt_event(char *buf, size_t cap, const evt_t *e, int part, uint32_t *cls)
{
    const char *name = event_class(e, part, cls);
    if (*cls == 0u) {
        return 0;
    }
    char d[ALERT_DETAIL_FULL];
    ctl_json_t j;
    ctl_json_begin(&j, buf, cap);
    ctl_json_str(&j, "class", name);
    time_members(&j, e->frame, e->gmt_ms);
    if (*cls == CTL_W_ALERT) {
        alert_id_t id = e->code < (uint16_t)ALERT_COUNT ? (alert_id_t)e->code : ALERT_INVALID_ENTRY;
        ctl_json_str(&j, "alert", alert_text(id));
        con_fmt_alert_detail(d, sizeof d, e);
        ctl_json_str(&j, "detail", d);
    } else if (*cls == CTL_W_SELECT) {
        ctl_json_uint(&j, "data_id", e->has_value != 0u ? (uint64_t)e->value : 0u);
    } else if (*cls == CTL_W_LINK) {
        ctl_json_str(&j, "state", e->text);
    } else if (*cls == CTL_W_DX) {
        ctl_json_str(&j, "state", e->code == (uint16_t)EVT_DX_ON ? "ON" : "OFF");
        ctl_json_str(&j, "file", e->text);
    } else {
        con_fmt_reply(d, sizeof d, e);
        ctl_json_str(&j, "text", d);
    }
    return ctl_json_end(&j);
}

int ctl_fmt_error(char *buf, size_t cap, const char *error, const char *line, size_t len)
{
    char l[CTL_LINE_MAX + 1u];
    size_t n = len < CTL_LINE_MAX ? len : CTL_LINE_MAX;
    (void)memcpy(l, line, n);
    l[n] = '\0';
    ctl_json_t j;
    ctl_json_begin(&j, buf, cap);
    ctl_json_str(&j, "class", "REPLY");
    ctl_json_bool(&j, "ok", false);
    ctl_json_str(&j, "error", error);
    ctl_json_str(&j, "line", l);
    return ctl_json_end(&j);
}
