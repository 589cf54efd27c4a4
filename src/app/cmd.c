/* cmd.c - the operator command language (see cmd.h), frame context.
 *
 * A line is normalized first (blanks and tabs dropped, letters upper case:
 * operator.md 2 means it literally), so "turn to port at 1 until course 270"
 * and "TURNTOPORTAT1UNTILCOURSE270" are the same command. The first keyword
 * decides the command and so the alert of every error in it; a line that
 * starts with no keyword is an "Invalid Entry". Every rejection names its
 * reason (evt name / value / text) and changes nothing. */
#include "cmd.h"

#include <errno.h>
#include <stddef.h>
#include <string.h>

#include "alert.h"
#include "dx.h"
#include "errm.h"
#include "evt.h"
#include "linkstat.h"
#include "pio.h"
#include "port_crit.h"
#include "motion.h"
#include "msg.h"
#include "param.h"
#include "proto.h"
#include "rtbit.h"
#include "simtime.h"
#include "txt.h"

static param_stage_t s_pstage;
static cmd_fault_stage_t s_fstage;
static uint32_t s_dx_session;      /* never reset: a stale report cannot match */
static bool s_quit;
static const cmd_app_t *s_app;   /* the application's data the commands change */
static msg_faults_t s_faults;    /* the holds in force (ENTER applies the stage) */
static cmd_dx_state_t s_dx;      /* STATUS bit 6 follows it */
/* cmd_check's dry run: every check, no effect (no event, no staging, no
 * motion, no DX request). Set only around cmd_check, before the frames
 * start or in a test, so the frame context never sees it set. */
static bool s_dry;

/* the reason of a rejection, posted with the alert */
/* Why a command was rejected: its alert (errors and alerts are different
 * things: a handler returns false and says which alert here) and the
 * alert's detail. */
typedef struct {
    alert_id_t alert;
    char name[EVT_NAME_LEN];
    char text[EVT_TEXT_LEN];
    bool has_value;
    double value;
} why_t;

static bool reject(why_t *w, alert_id_t alert)
{
    w->alert = alert;
    return false;
}

/* ---- bounded text (txt_buf_t, txt.h) ---- */

/* A plain decimal: up to 6 fraction digits, trailing zeros trimmed. Good
 * for the bounded values of ranges and replies (|v| < 1e15). */
static void put_decimal(txt_buf_t *b, double v)
{
    if (v != v) {
        txt_put_s(b, "nan");
        return;
    }
    if (v < 0.0) {
        txt_put_c(b, '-');
        v = -v;
    }
    if (v >= 1e15) {
        txt_put_s(b, "huge");
        return;
    }
    uint64_t ip, fp;
    if (v >= 1e12) {
        ip = (uint64_t)(v + 0.5);      /* no room for a fraction in 64 bits */
        fp = 0;
    } else {
        const double scaled_f = v * 1e6 + 0.5;
        uint64_t scaled = (uint64_t)scaled_f;
        ip = scaled / 1000000u;
        fp = scaled % 1000000u;
    }
    txt_put_u(b, ip, 1u);
    if (fp != 0u) {
        unsigned digits = 6u;      /* the fraction's, trailing zeros trimmed */
        while (fp % 10u == 0u) {
            fp /= 10u;
            digits--;
        }
        txt_put_c(b, '.');
        txt_put_u(b, fp, digits);
    }
}

static void why_name(why_t *w, const char *s, size_t n)
{
    size_t k = n < sizeof w->name - 1u ? n : sizeof w->name - 1u;
    (void)memcpy(w->name, s, k);
    w->name[k] = '\0';
}

static void why_text(why_t *w, const char *s)
{
    (void)txt_copy(w->text, sizeof w->text, s);
}

static void why_value(why_t *w, double v)
{
    w->has_value = true;
    w->value = v;
}

static void post_alert(alert_id_t id, const why_t *w)
{
    if (s_dry) {
        return;
    }
    evt_t e;
    (void)memset(&e, 0, sizeof e);
    e.kind = EVT_ALERT;
    e.code = (uint16_t)id;
    if (w != NULL) {
        (void)txt_copy(e.name, sizeof e.name, w->name);
        (void)txt_copy(e.text, sizeof e.text, w->text);
        e.has_value = w->has_value ? 1 : 0;
        e.value = w->value;
    }
    (void)evt_post(&e);
}

static void post_reply(uint16_t code, const char *name, const char *text,
                       bool has_value, double value)
{
    if (s_dry) {
        return;
    }
    evt_t e;
    (void)memset(&e, 0, sizeof e);
    e.kind = EVT_REPLY;
    e.code = code;
    e.has_value = has_value ? 1 : 0;
    e.value = value;
    (void)txt_copy(e.name, sizeof e.name, name);
    (void)txt_copy(e.text, sizeof e.text, text);
    (void)evt_post(&e);
}

/* ---- lexing of the normalized line ---- */

/* Length of the number at s (sign, digits, points), 0 if none. */
static size_t number_len(const char *s)
{
    size_t i = 0;
    if (s[i] == '+' || s[i] == '-') {
        i++;
    }
    while ((s[i] >= '0' && s[i] <= '9') || s[i] == '.') {
        i++;
    }
    /* an exponent, as at the end of a line (operator.md 2): E[+|-]digits;
     * no keyword that follows a number starts with E (UNTIL, IN) */
    if (i > 0u && s[i] == 'E') {
        size_t j = i + 1u;
        if (s[j] == '+' || s[j] == '-') {
            j++;
        }
        if (s[j] >= '0' && s[j] <= '9') {
            while (s[j] >= '0' && s[j] <= '9') {
                j++;
            }
            i = j;
        }
    }
    return i;
}

/* Parse a number at *s and advance. Returns 0 or -1. */
static int take_number(const char **s, double *v)
{
    size_t n = number_len(*s);
    if (n == 0u || txt_parse_number(*s, n, v) != 0) {
        return -1;
    }
    *s += n;
    return 0;
}

/* The whole rest s is one number. Returns 0, -EINVAL or -ERANGE (a
 * number beyond what a double holds). */
static int whole_number(const char *s, double *v)
{
    size_t n = strlen(s);
    return n > 0u ? txt_parse_number(s, n, v) : -EINVAL;
}


static int take(const char **s, const char *word)
{
    if (!txt_starts(*s, word)) {
        return -1;
    }
    *s += strlen(word);
    return 0;
}

/* ---- "did you mean": names within two edits ----
 * An edit is a letter changed, dropped, added, or two neighbours swapped
 * (TRUN -> TURN). Three levels without recursion, a few bytes of stack
 * each: it runs in the frame context, on the error path only. */

static size_t common_prefix(const char *a, const char *b)
{
    size_t i = 0;
    while (a[i] != '\0' && a[i] == b[i]) {
        i++;
    }
    return i;
}

static bool near0(const char *a, const char *b)
{
    return strcmp(a, b) == 0;
}

static bool near1(const char *a0, const char *b0)
{
    const size_t i = common_prefix(a0, b0);
    const char *a = &a0[i];
    const char *b = &b0[i];
    bool ok = near0(a, b);
    if (!ok && a[0] != '\0' && b[0] != '\0') {
        ok = near0(a + 1, b + 1) ||
             (a[0] == b[1] && a[1] == b[0] && a[1] != '\0' && near0(a + 2, b + 2));
    }
    if (!ok && a[0] != '\0') {
        ok = near0(a + 1, b);
    }
    if (!ok && b[0] != '\0') {
        ok = near0(a, b + 1);
    }
    return ok;
}

static bool near2(const char *a0, const char *b0)
{
    const size_t i = common_prefix(a0, b0);
    const char *a = &a0[i];
    const char *b = &b0[i];
    bool ok = near1(a, b);
    if (!ok && a[0] != '\0' && b[0] != '\0') {
        ok = near1(a + 1, b + 1) ||
             (a[0] == b[1] && a[1] == b[0] && a[1] != '\0' && near1(a + 2, b + 2));
    }
    if (!ok && a[0] != '\0') {
        ok = near1(a + 1, b);
    }
    if (!ok && b[0] != '\0') {
        ok = near1(a, b + 1);
    }
    return ok;
}

/* name is close to a known one: one edit for names up to 4 letters (DX,
 * SET), two for longer ones */
static bool near_name(const char *typed, const char *known)
{
    return strlen(known) <= 4u ? near1(typed, known) : near2(typed, known);
}

/* "unknown, did you mean <name>?" into the reason when typed is near one
 * of the parameters (fields: false) or message fields (the longest name,
 * 13 characters, fits in it); else lead alone. */
static void suggest_text(why_t *w, const char *lead, const char *typed, bool fields)
{
    const char *best = NULL;
    const int n = fields ? (int)MSG_F_COUNT : (int)PARAM_COUNT;
    for (int i = 0; i < n && best == NULL; i++) {
        const char *name = fields ? msg_field((msg_field_id_t)i)->name
                                  : param_info((param_id_t)i)->name;
        if (near_name(typed, name)) {
            best = name;
        }
    }
    txt_buf_t b;
    txt_buf_init(&b, w->text, sizeof w->text);
    if (best != NULL) {
        txt_put_s(&b, "unknown, did you mean ");
        txt_put_s(&b, best);
        txt_put_c(&b, '?');
    } else {
        txt_put_s(&b, lead);
    }
}

/* ---- SET ---- */

static void range_text(why_t *w, const char *lead, double lo, double hi,
                       bool hi_open, const char *unit)
{
    txt_buf_t b;
    txt_buf_init(&b, w->text, sizeof w->text);
    txt_put_s(&b, lead);
    txt_put_s(&b, " [");
    put_decimal(&b, lo);
    txt_put_s(&b, ", ");
    put_decimal(&b, hi);
    txt_put_c(&b, hi_open ? ')' : ']');
    if (unit != NULL && unit[0] != '\0') {
        txt_put_c(&b, ' ');
        txt_put_s(&b, unit);
    }
}

/* "<literal> out of range [lo, hi] unit": a number no double holds is out
 * of every range, and says so (not "not a number"). */
static void beyond_text(why_t *w, const char *literal, double lo, double hi, bool hi_open,
                        const char *unit)
{
    char lead[EVT_TEXT_LEN];
    txt_buf_t b;
    txt_buf_init(&b, lead, sizeof lead);
    txt_put_s(&b, literal);
    txt_put_s(&b, " out of range");
    range_text(w, lead, lo, hi, hi_open, unit);
}

/* s is NAME=VALUE: NAME into name (cap bytes) and into the alert's name,
 * *rhs after the '='. Returns 0, -1 (no NAME =) or -2 (NAME too long). */
static int split_assign(const char *s, why_t *w, char *name, size_t cap, const char **rhs)
{
    const char *eq = strchr(s, '=');
    if (eq == NULL || eq == s) {
        why_name(w, s, strlen(s));
        return -1;
    }
    const ptrdiff_t name_len = eq - s;   /* > 0: eq is after s */
    size_t nl = (size_t)name_len;
    why_name(w, s, nl);
    if (nl >= cap) {
        return -2;
    }
    (void)memcpy(name, s, nl);
    name[nl] = '\0';
    *rhs = eq + 1;
    return 0;
}

static bool cmd_set(const char *s, why_t *w)
{
    char name[32];
    const char *rhs;
    int sr = split_assign(s, w, name, sizeof name, &rhs);
    if (sr != 0) {
        why_text(w, sr == -1 ? "expected SET NAME = VALUE" : "unknown parameter");
        return reject(w, ALERT_INVALID_SET);
    }
    int id = param_lookup(name);
    if (id < 0) {
        suggest_text(w, "unknown parameter", name, false);
        return reject(w, ALERT_INVALID_SET);
    }
    const param_info_t *pi = param_info((param_id_t)id);
    if (!(pi->flags & PARAM_F_SET)) {
        why_text(w, "not settable: parameter file only");
        return reject(w, ALERT_INVALID_SET);
    }
    double v;
    int nr = whole_number(rhs, &v);
    if (nr != 0 && (pi->flags & PARAM_F_ENUM) != 0u &&
        param_enum_parse((param_id_t)id, rhs, &v) == 0) {
        nr = 0;     /* SET NAV_MODE = UNAIDED: the word, or its number */
    }
    if (nr == -ERANGE) {
        beyond_text(w, rhs, pi->min, pi->max, false, pi->unit);
        return reject(w, ALERT_INVALID_SET);
    }
    if (nr != 0) {
        why_text(w, (pi->flags & PARAM_F_ENUM) != 0u ? "expected ALIGNING, AIDED or UNAIDED"
                                                      : "value not a number");
        return reject(w, ALERT_INVALID_SET);
    }
    int sr2 = s_dry ? param_check((param_id_t)id, v) : param_stage(&s_pstage, (param_id_t)id, v);
    if (sr2 != 0) {
        why_value(w, v);
        range_text(w, "out of range", pi->min, pi->max, false, pi->unit);
        return reject(w, ALERT_INVALID_SET);
    }
    post_reply(CMD_REPLY_SHOW, pi->name, "staged (ENTER applies)", true, v);
    return true;
}

/* ---- FAULT ---- */

static const char *const k_enc_name[MSG_ENC_COUNT] = {
    [MSG_ENC_BAM16S] = "BAM16s", [MSG_ENC_BAM16U] = "BAM16u",
    [MSG_ENC_RATE16] = "RATE16", [MSG_ENC_VEL16] = "VEL16",
    [MSG_ENC_BAM32S] = "BAM32s", [MSG_ENC_DIST32] = "DIST32",
    [MSG_ENC_SPEED16] = "SPEED16", [MSG_ENC_TIME32] = "TIME32",
    [MSG_ENC_RAW16] = "RAW16",
};

static uint32_t field_bits(const msg_field_id_t *ids, int n)
{
    uint32_t m = 0;
    for (int i = 0; i < n; i++) {
        m |= (uint32_t)1 << (unsigned)ids[i];
    }
    return m;
}

static bool cmd_fault(const char *s, why_t *w)
{
    char name[32];
    const char *rhs;
    int sr = split_assign(s, w, name, sizeof name, &rhs);
    if (sr != 0) {
        why_text(w, sr == -1 ? "expected FAULT FIELD = VALUE|OFF" : "unknown message field");
        return reject(w, ALERT_INVALID_FAULT);
    }
    bool off = strcmp(rhs, "OFF") == 0;
    if (strcmp(name, "ALL") == 0) {
        if (!off) {
            why_text(w, "FAULT ALL takes only OFF");
            return reject(w, ALERT_INVALID_FAULT);
        }
        if (!s_dry) {
            s_fstage.all_off = 1;
            s_fstage.set_mask = 0;
            s_fstage.off_mask = 0;
        }
        post_reply(CMD_REPLY_SHOW, "ALL", "OFF staged (ENTER applies)", false, 0.0);
        return true;
    }
    msg_field_id_t ids[4];
    int k = msg_field_lookup(name, ids, 4);
    if (k <= 0 || k > 4) {
        suggest_text(w, "unknown message field", name, true);
        return reject(w, ALERT_INVALID_FAULT);
    }
    uint32_t bits = field_bits(ids, k);
    if (off) {
        if (!s_dry) {
            s_fstage.off_mask |= bits;
            s_fstage.set_mask &= ~bits;
        }
        post_reply(CMD_REPLY_SHOW, name, "OFF staged (ENTER applies)", false, 0.0);
        return true;
    }
    double v;
    int nr = whole_number(rhs, &v);
    if (nr == -ERANGE) {
        double lo, hi;
        bool open;
        msg_enc_range(msg_field(ids[0])->enc, &lo, &hi, &open);
        beyond_text(w, rhs, lo, hi, open, NULL);
        return reject(w, ALERT_INVALID_FAULT);
    }
    if (nr != 0) {
        why_text(w, "value not a number or OFF");
        return reject(w, ALERT_INVALID_FAULT);
    }
    for (int i = 0; i < k; i++) {
        msg_enc_t enc = msg_field(ids[i])->enc;
        if (!msg_enc_representable(enc, v)) {
            double lo, hi;
            bool open;
            msg_enc_range(enc, &lo, &hi, &open);
            why_value(w, v);
            bool whole = enc == MSG_ENC_TIME32 || enc == MSG_ENC_RAW16;
            txt_buf_t b;
            char lead[24];
            txt_buf_init(&b, lead, sizeof lead);
            txt_put_s(&b, k_enc_name[enc]);
            txt_put_s(&b, whole ? " holds whole" : " holds");
            range_text(w, lead, lo, hi, open, NULL);
            return reject(w, ALERT_INVALID_FAULT);
        }
    }
    if (!s_dry) {
        for (int i = 0; i < k; i++) {
            s_fstage.value[ids[i]] = v;
        }
        s_fstage.set_mask |= bits;
        s_fstage.off_mask &= ~bits;
    }
    post_reply(CMD_REPLY_SHOW, name, "fault staged (ENTER applies)", true, v);
    return true;
}

static bool fault_stage_empty(void)
{
    return !s_fstage.all_off && s_fstage.set_mask == 0u && s_fstage.off_mask == 0u;
}

static void fault_stage_clear(void)
{
    (void)memset(&s_fstage, 0, sizeof s_fstage);
}

/* ---- ENTER / CANCEL (the database update, spec 3.5) ---- */

static void on_param_change(void *ctx, param_id_t id, double value)
{
    (void)ctx;
    if (id == PARAM_SHIP_COURSE) {
        /* the course is live: the ship takes it now, a turn ends */
        s_app->set_course(value);
    }
    (void)evt_dx_value(DX_EV_PARAM, param_info(id)->name, value);
}

static void on_param_reject(void *ctx, param_id_t id, double value)
{
    (void)ctx;
    const param_info_t *pi = param_info(id);
    why_t w;
    (void)memset(&w, 0, sizeof w);
    (void)txt_copy(w.name, sizeof w.name, pi->name);
    why_value(&w, value);
    range_text(&w, "at ENTER: out of range", pi->min, pi->max, false, NULL);
    post_alert(ALERT_INVALID_SET, &w);
}

/* true when field i is the first field of its name (TIME_TAG and STATUS
 * are two fields each: one record, one count) */
static bool first_of_name(int i)
{
    for (int j = 0; j < i; j++) {
        if (strcmp(msg_field((msg_field_id_t)j)->name,
                   msg_field((msg_field_id_t)i)->name) == 0) {
            return false;
        }
    }
    return true;
}

static void count_text(char *out, size_t cap, int n, const char *what)
{
    txt_buf_t b;
    txt_buf_init(&b, out, cap);
    put_decimal(&b, (double)n);
    txt_put_c(&b, ' ');
    txt_put_s(&b, what);
}

static void apply_faults(void)
{
    msg_faults_t f = s_faults;
    if (s_fstage.all_off != 0) {
        f.active = 0;
        (void)evt_dx(DX_EV_FAULT, "ALL", "OFF");
    }
    f.active &= ~s_fstage.off_mask;
    int names = s_fstage.all_off ? 1 : 0;
    for (int i = 0; i < (int)MSG_F_COUNT; i++) {
        uint32_t bit = (uint32_t)1 << (unsigned)i;
        if ((s_fstage.set_mask & bit) != 0u) {
            f.value[i] = s_fstage.value[i];
            f.active |= bit;
        }
        if (!first_of_name(i)) {
            continue;
        }
        const char *name = msg_field((msg_field_id_t)i)->name;
        if ((s_fstage.set_mask & bit) != 0u) {
            (void)evt_dx_value(DX_EV_FAULT, name, s_fstage.value[i]);
            names++;
        } else if ((s_fstage.off_mask & bit) != 0u) {
            (void)evt_dx(DX_EV_FAULT, name, "OFF");
            names++;
        } else { /* otherwise nothing to do */ }
    }
    s_faults = f;      /* msg_build applies it from the next message */
    char text[EVT_TEXT_LEN];
    count_text(text, sizeof text, names, names == 1 ? "change" : "changes");
    (void)evt_alert(ALERT_FAULT_CHANGES_COMPLETED, NULL, text);
}

static bool cmd_enter(why_t *w)
{
    bool params = !param_stage_empty(&s_pstage);
    bool faults = !fault_stage_empty();
    if (!params && !faults) {
        why_text(w, "nothing staged");
        return reject(w, ALERT_INVALID_ENTER);
    }
    if (params) {
        int n = s_app->commit(&s_pstage, on_param_change, on_param_reject, NULL);
        if (n > 0) {
            char text[EVT_TEXT_LEN];
            count_text(text, sizeof text, n, n == 1 ? "parameter" : "parameters");
            (void)evt_alert(ALERT_PARAM_CHANGES_COMPLETED, NULL, text);
        }
    }
    if (faults) {
        apply_faults();
        fault_stage_clear();
    }
    /* interface.md 6: the runtime BIT latch holds until the next ENTER */
    rtbit_clear_latch();
    return true;
}

static void cmd_cancel(void)
{
    uint16_t p, f;
    cmd_staged(&p, &f);
    param_stage_clear(&s_pstage);
    fault_stage_clear();
    char text[EVT_TEXT_LEN];
    count_text(text, sizeof text, p + f, "staged changes discarded");
    post_reply(CMD_REPLY_SHOW, "CANCEL", text, false, 0.0);
}

/* ---- SHOW ---- */

/* The value SHOW reports: live values for the ship's course and position
 * (the application knows them). */
static double current_value(param_id_t id)
{
    return s_app->value(id);
}

/* SHOW's text: the unit, or an enumerated value's word ("AIDED") */
static const char *show_unit(param_id_t id, double value)
{
    const char *word = param_enum_name(id, value);
    return word != NULL ? word : param_info(id)->unit;
}

/* SHOW LINK: every link counter (linkstat.h), as replies (the line
 * consoles print them) and as the console's link page. Each counter is
 * read masked, one at a time: no copy of the counter sets on the frame's
 * stack (the board's is small); the page itself comes from the snapshot.
 * noinline: its frame adds to cmd_execute's only while it runs. */
__attribute__((noinline)) static void show_link(void)
{
    (void)evt_simple(EVT_CONSOLE, EVT_CON_SHOW_LINK, NULL);
    post_reply(CMD_REPLY_ALL, "LINK", proto_link_name(proto_link_state()), false, 0.0);
    for (int i = 0; i < LINKSTAT_COUNT; i++) {
        port_crit_t c = port_crit_enter();
        linkstat_t st = linkstat_get(proto_counters(), pio_counters(), i);
        port_crit_exit(c);
        post_reply(CMD_REPLY_ALL, st.name, NULL, true, (double)st.value);
    }
}

static bool cmd_show(const char *s, why_t *w)
{
    if (strcmp(s, "LINK") == 0) {
        if (!s_dry) {
            show_link();
        }
        return true;
    }
    const bool all = strcmp(s, "ALL") == 0, nav = strcmp(s, "NAV") == 0;
    const bool errs = strcmp(s, "ERRORS") == 0;
    if (s_dry && (all || nav || errs)) {
        return true;    /* the dry run: valid, and nothing shown */
    }
    /* SHOW ALL: the specification's parameters (Table 1 and the initial
     * conditions); SHOW NAV: the navigation state's. Apart, so that each
     * burst of replies fits the board's event queue (32 events: 29 and 8);
     * SHOW ERRORS: the error model's (13). The full screen draws each as
     * the parameter page (con_screen.c), whose last row is the navigation
     * state. */
    if (all || nav || errs) {
        (void)evt_simple(EVT_CONSOLE, EVT_CON_SHOW_ALL, NULL);
        const int first = all ? 0 : (nav ? (int)PARAM_NAV_MODE : (int)PARAM_ERRORS);
        const int end = all ? (int)PARAM_NAV_MODE : (nav ? (int)PARAM_ERRORS : (int)PARAM_COUNT);
        for (int i = first; i < end; i++) {
            const param_info_t *pi = param_info((param_id_t)i);
            const double v = current_value((param_id_t)i);
            post_reply(CMD_REPLY_ALL, pi->name, show_unit((param_id_t)i, v), true, v);
        }
        return true;
    }
    why_name(w, s, strlen(s));
    if (s[0] == '\0') {
        why_text(w, "expected SHOW NAME, SHOW ALL, SHOW NAV or SHOW LINK");
        return reject(w, ALERT_INVALID_SHOW);
    }
    int id = param_lookup(s);
    if (id < 0) {
        suggest_text(w, "unknown parameter", s, false);
        return reject(w, ALERT_INVALID_SHOW);
    }
    const param_info_t *pi = param_info((param_id_t)id);
    char text[EVT_TEXT_LEN];
    txt_buf_t b;
    txt_buf_init(&b, text, sizeof text);
    const double now = current_value((param_id_t)id);
    txt_put_s(&b, show_unit((param_id_t)id, now));
    if ((s_pstage.mask & ((uint64_t)1 << (unsigned)id)) != 0u) {
        txt_put_s(&b, b.len > 0u ? " (staged " : "(staged ");
        const char *word = param_enum_name((param_id_t)id, s_pstage.v[id]);
        if (word != NULL) {
            txt_put_s(&b, word);
        } else {
            put_decimal(&b, s_pstage.v[id]);
        }
        txt_put_c(&b, ')');
    }
    post_reply(CMD_REPLY_SHOW, pi->name, text, true, now);
    return true;
}

/* ---- TURN, INCREASE / DECREASE SPEED, RESET GYRO ---- */

/* The dry run's checks of motion_turn and motion_speed_change (motion.c),
 * in their order: what does not depend on the ship's state at the time. */
static int dry_turn(double rate_dps, double course_deg)
{
    int rc = 0;
    if (!(rate_dps > 0.0 && rate_dps <= MOTION_TURN_RATE_MAX_DPS)) {
        rc = MOTION_E_RATE;
    } else if (!(course_deg >= 0.0 && course_deg <= 360.0)) {
        rc = MOTION_E_COURSE;
    } else { /* valid */ }
    return rc;
}

static int dry_speed(double kt, double minutes)
{
    int rc = 0;
    if (!(kt >= 0.0 && kt <= MOTION_SPEED_MAX_KT)) {
        rc = MOTION_E_SPEED;
    } else if (!(minutes >= 0.0 && minutes <= MOTION_SPEED_MINUTES_MAX)) {
        rc = MOTION_E_TIME;
    } else { /* valid */ }
    return rc;
}

static bool cmd_turn(const char *s, uint64_t frame, why_t *w)
{
    motion_turn_dir_t dir;
    double rate, course;
    if (take(&s, "TO") != 0) {
        why_text(w, "expected TURN TO PORT|STARBOARD");
        return reject(w, ALERT_INVALID_TURN_COMMAND);
    }
    if (take(&s, "PORT") == 0) {
        dir = MOTION_PORT;
    } else if (take(&s, "STARBOARD") == 0) {
        dir = MOTION_STARBOARD;
    } else {
        why_text(w, "expected PORT or STARBOARD");
        return reject(w, ALERT_INVALID_TURN_COMMAND);
    }
    if (take(&s, "AT") != 0) {
        why_text(w, "expected AT <rate>");
        return reject(w, ALERT_INVALID_TURN_COMMAND);
    }
    if (take_number(&s, &rate) != 0) {
        why_text(w, "rate not a number");
        return reject(w, ALERT_INVALID_TURN_COMMAND);
    }
    if (take(&s, "UNTILCOURSE") != 0) {
        why_text(w, "expected UNTIL COURSE <course>");
        return reject(w, ALERT_INVALID_TURN_COMMAND);
    }
    if (*s == '\0') {
        why_text(w, "course missing");
        return reject(w, ALERT_INVALID_TURN_COMMAND);
    }
    (void)txt_copy(w->name, sizeof w->name, "COURSE");
    if (whole_number(s, &course) != 0) {
        why_text(w, "course not a number");
        return reject(w, ALERT_INVALID_COURSE_CHANGE);
    }
    int rc = s_dry ? dry_turn(rate, course) : s_app->turn(dir, rate, course, frame);
    if (rc == MOTION_E_RATE) {
        (void)txt_copy(w->name, sizeof w->name, "RATE");
        why_value(w, rate);
        why_text(w, "not in (0, 2] deg/s");
        return reject(w, ALERT_INVALID_TURN_COMMAND);
    }
    if (rc != 0) {
        why_value(w, course);
        why_text(w, "not in [0, 360] deg");
        return reject(w, ALERT_INVALID_COURSE_CHANGE);
    }
    return true;
}

static bool cmd_speed(const char *s, motion_speed_dir_t dir, uint64_t frame, why_t *w)
{
    double kt, minutes;
    if (take(&s, "SPEEDTO") != 0) {
        why_text(w, "expected SPEED TO <kt> IN <min>");
        return reject(w, ALERT_INVALID_SPEED_CHANGE);
    }
    if (take_number(&s, &kt) != 0) {
        why_text(w, "speed not a number");
        return reject(w, ALERT_INVALID_SPEED_CHANGE);
    }
    if (take(&s, "IN") != 0) {
        why_text(w, "expected IN <minutes>");
        return reject(w, ALERT_INVALID_SPEED_CHANGE);
    }
    if (whole_number(s, &minutes) != 0) {
        why_text(w, "minutes not a number");
        return reject(w, ALERT_INVALID_SPEED_CHANGE);
    }
    int rc = s_dry ? dry_speed(kt, minutes) : s_app->speed_change(dir, kt, minutes, frame);
    if (rc == 0) {
        return true;
    }
    if (rc == MOTION_E_TIME) {
        (void)txt_copy(w->name, sizeof w->name, "MINUTES");
        why_value(w, minutes);
        why_text(w, "not in [0, 120]");
    } else if (!(kt >= 0.0 && kt <= MOTION_SPEED_MAX_KT)) {
        (void)txt_copy(w->name, sizeof w->name, "SPEED");
        why_value(w, kt);
        why_text(w, "not in [0, 40] kt");
    } else {
        (void)txt_copy(w->name, sizeof w->name, "SPEED");
        why_value(w, kt);
        why_text(w, dir == MOTION_INCREASE ? "INCREASE: below the current speed"
                                           : "DECREASE: above the current speed");
    }
    return reject(w, ALERT_INVALID_SPEED_CHANGE);
}

static void reset_gyro(uint64_t frame)
{
    s_app->reset_gyro(frame);
}

/* ---- NAVSAT FIX [accuracy], EMLOG ON / OFF (the error model, errm.h) ---- */

/* s: "" (the fix at NAVSAT_ACCURACY) or the accuracy in ft. */
static bool cmd_navsat(const char *s, uint64_t frame, why_t *w)
{
    double acc = -1.0;
    bool ok = true;
    if (take(&s, "FIX") != 0) {
        why_text(w, "expected NAVSAT FIX [<accuracy ft>]");
        ok = reject(w, ALERT_INVALID_ENTRY);
    } else if (*s != '\0' && whole_number(s, &acc) != 0) {
        why_text(w, "accuracy not a number");
        ok = reject(w, ALERT_INVALID_ENTRY);
    } else if (*s != '\0' && !(acc >= 0.0 && acc <= ERRM_ACC_MAX_FT)) {
        (void)txt_copy(w->name, sizeof w->name, "ACCURACY");
        why_value(w, acc);
        why_text(w, "not in [0, 32808] ft");
        ok = reject(w, ALERT_INVALID_ENTRY);
    } else if (!s_dry) {
        (void)s_app->navsat_fix(acc, frame);   /* the range was checked above */
    } else { /* the dry run: checked, no effect */ }
    return ok;
}

static bool cmd_emlog(const char *s, why_t *w)
{
    const bool on = strcmp(s, "ON") == 0;
    bool ok = true;
    if (!on && strcmp(s, "OFF") != 0) {
        why_text(w, "expected EMLOG ON or EMLOG OFF");
        ok = reject(w, ALERT_INVALID_ENTRY);
    } else if (!s_dry) {
        s_app->emlog(on);
    } else { /* the dry run: checked, no effect */ }
    return ok;
}

/* ---- DX ON / DX OFF ---- */

static void post_dx_ctrl(evt_dx_ctrl_t what, const char *name)
{
    evt_t e;
    (void)memset(&e, 0, sizeof e);
    e.kind = EVT_DX_CTRL;
    e.code = (uint16_t)what;
    e.has_value = 1;
    e.value = (double)s_dx_session;
    (void)txt_copy(e.text, sizeof e.text, name);
    (void)evt_post(&e);
}

static bool cmd_dx(const char *s, why_t *w)
{
    if (s_dry && strcmp(s, "OFF") == 0) {
        return true;        /* on or off depends on the lines before */
    }
    if (strcmp(s, "OFF") == 0) {
        if (s_dx == CMD_DX_OFF) {
            why_text(w, "already off");
            return reject(w, ALERT_INVALID_DX_REQUEST);
        }
        /* from ERROR too: the operator acknowledges, the state is OFF */
        s_dx = CMD_DX_OFF;
        post_dx_ctrl(EVT_DX_OFF, NULL);
        return true;
    }
    if (take(&s, "ON") != 0) {
        why_text(w, "expected DX ON <file> or DX OFF");
        return reject(w, ALERT_INVALID_DX_REQUEST);
    }
    if (!s_dry && s_dx == CMD_DX_ON) {
        why_text(w, "already on");
        return reject(w, ALERT_INVALID_DX_REQUEST);
    }
    char name[DX_NAME_MAX + 1u];
    if (dx_name_check(s, name, sizeof name) != 0) {
        why_name(w, s, strlen(s));
        why_text(w, "1-32 of A-Z 0-9 _ - . (no path)");
        return reject(w, ALERT_INVALID_DX_FILE);
    }
    if (s_dry) {
        return true;
    }
    s_dx_session++;
    s_dx = CMD_DX_ON;
    post_dx_ctrl(EVT_DX_ON, name);
    return true;
}

/* ---- dispatch ---- */

/* ---- HELP ---- */

/* Each command: its word and its form (a reply: name and text, 23 and 39
 * characters at most). */
typedef struct {
    const char *word;
    const char *form;
    const char *more;
} cmd_help_t;

static const cmd_help_t k_help[] = {
    {"SET", "SET <NAME> = <value>", "stages; ENTER applies"},
    {"FAULT", "FAULT <FIELD> = <value>", "or = OFF, FAULT ALL = OFF; ENTER"},
    {"SHOW", "SHOW <NAME>", "or SHOW ALL, SHOW LINK; RESUME"},
    {"ENTER", "ENTER", "applies what SET and FAULT staged"},
    {"CANCEL", "CANCEL", "discards what is staged"},
    {"TURN", "TURN TO PORT|STARBOARD", "AT <deg/s> UNTIL COURSE <deg>"},
    {"INCREASE", "INCREASE SPEED TO <kt>", "IN <minutes>"},
    {"DECREASE", "DECREASE SPEED TO <kt>", "IN <minutes>"},
    {"RESET", "RESET GYRO", "TGR, velocity integrals to 0"},
    {"NAVSAT", "NAVSAT FIX [<ft>]", "position fix: error to accuracy"},
    {"EMLOG", "EMLOG ON|OFF", "EM-log damps the Schuler loop"},
    {"DX", "DX ON <file>", "or DX OFF: data extraction"},
    {"RESUME", "RESUME", "the status page after SHOW ALL"},
    {"QUIT", "QUIT", "ends the program"},
    {"HELP", "HELP <command>", "its form; HELP: the commands"},
};

#define CMD_HELP_N (sizeof k_help / sizeof k_help[0])

/* buf is the normalized line after HELP: "" or a command word */
static bool cmd_help(const char *s, why_t *w)
{
    if (s[0] == '\0') {
        post_reply(CMD_REPLY_SHOW, "commands:", "SET FAULT SHOW ENTER CANCEL DX TURN", false, 0.0);
        post_reply(CMD_REPLY_SHOW, "INCREASE DECREASE", "RESET GYRO RESUME QUIT; HELP <word>",
                   false, 0.0);
        post_reply(CMD_REPLY_SHOW, "error model:", "NAVSAT FIX, EMLOG ON|OFF", false, 0.0);
        return true;
    }
    for (size_t i = 0; i < CMD_HELP_N; i++) {
        if (strcmp(s, k_help[i].word) == 0 ||
            (strcmp(k_help[i].word, "RESET") == 0 && strcmp(s, "RESETGYRO") == 0)) {
            post_reply(CMD_REPLY_SHOW, k_help[i].form, k_help[i].more, false, 0.0);
            return true;
        }
    }
    why_name(w, s, strlen(s));
    why_text(w, "no such command; HELP lists them");
    return reject(w, ALERT_INVALID_ENTRY);
}

/* An Invalid Entry: the line as typed, and the command word its first word
 * is close to, if any (TRUN TO PORT: did you mean TURN?). */
static void entry_text(why_t *w, const char *line)
{
    char first[16];
    size_t i = 0;
    while (line[i] == ' ' || line[i] == '\t') {
        i++;
    }
    size_t end = i;
    while (line[end] != '\0' && line[end] != ' ' && line[end] != '\t') {
        end++;
    }
    /* upper case; a word too long for any command is near none */
    const int k = txt_normalize(&line[i], end - i, first, sizeof first);
    const char *best = NULL;
    for (size_t j = 0; j < CMD_HELP_N && best == NULL && k > 0; j++) {
        if (near_name(first, k_help[j].word)) {
            best = k_help[j].word;
        }
    }
    if (best == NULL) {
        why_text(w, line);
    } else {
        why_name(w, line, strlen(line));
        txt_buf_t b;
        txt_buf_init(&b, w->text, sizeof w->text);
        txt_put_s(&b, "did you mean ");
        txt_put_s(&b, best);
        txt_put_c(&b, '?');
    }
}

/* The commands without an argument that change state or post events:
 * the dry run accepts them as they are (ENTER's "nothing staged" depends
 * on the lines before). */
static bool dry_word(const char *buf)
{
    return s_dry && (strcmp(buf, "ENTER") == 0 || strcmp(buf, "CANCEL") == 0 ||
                     strcmp(buf, "RESUME") == 0 || strcmp(buf, "QUIT") == 0 ||
                     strcmp(buf, "RESETGYRO") == 0);
}

/* One line: true if accepted (an empty line too), else false with the
 * reason in *w. always_inline: one frame with cmd_execute's on the
 * board's stack, as before the dry run shared it (stack_usage.py). */
__attribute__((always_inline)) static inline bool cmd_execute_line(const char *line, uint64_t frame, why_t *w)
{
    char buf[CMD_LINE_MAX + 2u];
    const int n = txt_normalize(line, strlen(line), buf, sizeof buf);
    bool ok = true;
    const char *s = buf;
    if (n < 0) {
        why_text(w, "line too long");
        ok = reject(w, ALERT_INVALID_ENTRY);
    } else if (n == 0 || dry_word(buf)) {
        /* an empty line is no command; the dry run's words are checked */
    } else if (strcmp(buf, "ENTER") == 0) {
        ok = cmd_enter(w);
    } else if (strcmp(buf, "CANCEL") == 0) {
        cmd_cancel();
    } else if (strcmp(buf, "RESUME") == 0) {
        (void)evt_simple(EVT_CONSOLE, EVT_CON_RESUME, NULL);
    } else if (strcmp(buf, "QUIT") == 0) {
        s_quit = true;
        (void)evt_simple(EVT_CONSOLE, EVT_CON_QUIT, NULL);
    } else if (strcmp(buf, "RESETGYRO") == 0) {
        reset_gyro(frame);
    } else if (take(&s, "SET") == 0) {
        ok = cmd_set(s, w);
    } else if (take(&s, "FAULT") == 0) {
        ok = cmd_fault(s, w);
    } else if (take(&s, "SHOW") == 0) {
        ok = cmd_show(s, w);
    } else if (take(&s, "TURN") == 0) {
        ok = cmd_turn(s, frame, w);
    } else if (take(&s, "INCREASE") == 0) {
        ok = cmd_speed(s, MOTION_INCREASE, frame, w);
    } else if (take(&s, "DECREASE") == 0) {
        ok = cmd_speed(s, MOTION_DECREASE, frame, w);
    } else if (take(&s, "DX") == 0) {
        ok = cmd_dx(s, w);
    } else if (take(&s, "HELP") == 0) {
        ok = cmd_help(s, w);
    } else if (take(&s, "NAVSAT") == 0) {
        ok = cmd_navsat(s, frame, w);
    } else if (take(&s, "EMLOG") == 0) {
        ok = cmd_emlog(s, w);
    } else {
        /* the line as typed is the best description of what is wrong */
        entry_text(w, line);
        ok = reject(w, ALERT_INVALID_ENTRY);
    }
    return ok;
}

int cmd_execute(const char *line, uint64_t frame, alert_id_t *rejected)
{
    why_t w;
    (void)memset(&w, 0, sizeof w);
    int rc = 0;
    if (!cmd_execute_line(line, frame, &w)) {
        post_alert(w.alert, &w);
        if (rejected != NULL) {
            *rejected = w.alert;
        }
        rc = CMD_E_REJECTED;
    }
    return rc;
}

/* "<alert>: <name> = <value> (<reason>)", as the console shows it; ""
 * when accepted. */
static void why_format(const why_t *w, bool ok, char *out, size_t cap)
{
    const char *name = w->name;
    const char *text = w->text;
    const bool named = name[0] != '\0' || w->has_value;
    txt_buf_t b;
    txt_buf_init(&b, out, cap);
    if (!ok) {
        txt_put_s(&b, alert_text(w->alert));
        txt_put_s(&b, named || text[0] != '\0' ? ": " : "");
        txt_put_s(&b, name);
        if (w->has_value) {
            txt_put_s(&b, name[0] != '\0' ? " = " : "");
            put_decimal(&b, w->value);
        }
        if (text[0] != '\0') {
            txt_put_s(&b, named ? " (" : "");
            txt_put_s(&b, text);
            txt_put_s(&b, named ? ")" : "");
        }
    }
}

int cmd_check(const char *line, char *reason, size_t cap)
{
    why_t w;
    (void)memset(&w, 0, sizeof w);
    s_dry = true;
    bool ok = cmd_execute_line(line, 0u, &w);
    s_dry = false;
    if (reason != NULL && cap > 0u) {
        why_format(&w, ok, reason, cap);
    }
    return ok ? 0 : CMD_E_REJECTED;
}

void cmd_init(const cmd_app_t *app)
{
    s_app = app;
    (void)memset(&s_faults, 0, sizeof s_faults);
    s_dx = CMD_DX_OFF;
    s_quit = false;
    param_stage_clear(&s_pstage);
    fault_stage_clear();
    (void)cmd_script_load("", 0, NULL);    /* the empty script: cannot fail */
}

void cmd_frame(uint64_t frame)
{
    if (s_dx == CMD_DX_ON && s_dx_session != 0u && dx_failed_session() == s_dx_session) {
        s_dx = CMD_DX_ERROR;
    }
    cmd_script_run(frame);
}

const msg_faults_t *cmd_faults(void)
{
    return &s_faults;
}

msg_faults_t *cmd_faults_for_test(void)
{
    return &s_faults;
}

cmd_dx_state_t cmd_dx_state(void)
{
    return s_dx;
}

param_stage_t *cmd_param_stage(void)
{
    return &s_pstage;
}

cmd_fault_stage_t *cmd_fault_stage(void)
{
    return &s_fstage;
}

void cmd_staged(uint16_t *params, uint16_t *faults)
{
    uint16_t p = 0, f = s_fstage.all_off ? 1 : 0;
    for (int i = 0; i < (int)PARAM_COUNT; i++) {
        if ((s_pstage.mask & ((uint64_t)1 << (unsigned)i)) != 0u) {
            p++;
        }
    }
    uint32_t m = s_fstage.set_mask | s_fstage.off_mask;
    for (int i = 0; i < (int)MSG_F_COUNT; i++) {
        if (((m & ((uint32_t)1 << (unsigned)i)) != 0u) && first_of_name(i)) {
            f++;
        }
    }
    *params = p;
    *faults = f;
}

uint32_t cmd_dx_session(void)
{
    return s_dx_session;
}

bool cmd_quit_requested(void)
{
    return s_quit;
}
