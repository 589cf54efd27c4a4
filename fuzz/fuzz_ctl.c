/* fuzz_ctl - libFuzzer target for the control port's line parser and JSON
 * writer (src/control/ctl.c; docs/control.md). The input's lines are parsed as a
 * client's (any bytes, any length); each line's bytes also fill an event,
 * the members of a snapshot and the size of the output buffer, and every
 * object written is checked: valid JSON (a strict checker below), one
 * line ending in its newline, printable ASCII only, the length returned;
 * an object that does not fit returns -ENOSPC. The parser's promises: a
 * refusal says why and is CTL_L_ERROR, nothing else is; a line longer
 * than CTL_LINE_MAX is always refused; STEP counts at least one frame;
 * EC TEST names cases of the table, settings in range, a JUnit file
 * that is not a path. */
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ctl.h"
#include "ectest.h"
#include "ins.h"

#define INVARIANT(c)                                                              \
    do {                                                                          \
        if (!(c)) {                                                               \
            fprintf(stderr, "fuzz_ctl: invariant violated: %s (line %d)\n", #c, __LINE__); \
            abort();                                                              \
        }                                                                         \
    } while (0)

/* ---- a strict JSON checker (RFC 8259), recursion bounded ---- */
static const char *ws(const char *p)
{
    while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n') {
        p++;
    }
    return p;
}

static const char *value(const char *p, int depth);

static const char *string(const char *p)
{
    if (*p != '"') {
        return NULL;
    }
    p++;
    while (*p != '"') {
        unsigned char c = (unsigned char)*p;
        if (c < 0x20u || c == 0u) {
            return NULL;
        }
        if (c == '\\') {
            p++;
            if (*p == 'u') {
                for (int i = 1; i <= 4; i++) {
                    if (strchr("0123456789abcdefABCDEF", p[i]) == NULL || p[i] == '\0') {
                        return NULL;
                    }
                }
                p += 4;
            } else if (strchr("\"\\/bfnrt", *p) == NULL || *p == '\0') {
                return NULL;
            }
        }
        p++;
    }
    return p + 1;
}

static const char *number(const char *p)
{
    const char *s = p;
    if (*p == '-') {
        p++;
    }
    if (*p == '0') {
        p++;
    } else if (*p >= '1' && *p <= '9') {
        while (*p >= '0' && *p <= '9') {
            p++;
        }
    } else {
        return NULL;
    }
    if (*p == '.') {
        p++;
        if (!(*p >= '0' && *p <= '9')) {
            return NULL;
        }
        while (*p >= '0' && *p <= '9') {
            p++;
        }
    }
    if (*p == 'e' || *p == 'E') {
        p++;
        if (*p == '+' || *p == '-') {
            p++;
        }
        if (!(*p >= '0' && *p <= '9')) {
            return NULL;
        }
        while (*p >= '0' && *p <= '9') {
            p++;
        }
    }
    return p > s ? p : NULL;
}

static const char *object(const char *p, int depth)
{
    p = ws(p + 1);
    if (*p == '}') {
        return p + 1;
    }
    for (;;) {
        p = string(ws(p));
        if (p == NULL) {
            return NULL;
        }
        p = ws(p);
        if (*p != ':') {
            return NULL;
        }
        p = value(ws(p + 1), depth + 1);
        if (p == NULL) {
            return NULL;
        }
        p = ws(p);
        if (*p == '}') {
            return p + 1;
        }
        if (*p != ',') {
            return NULL;
        }
        p++;
    }
}

static const char *value(const char *p, int depth)
{
    if (depth > 16) {
        return NULL;
    }
    if (*p == '{') {
        return object(p, depth);
    }
    if (*p == '"') {
        return string(p);
    }
    if (strncmp(p, "true", 4) == 0) {
        return p + 4;
    }
    if (strncmp(p, "false", 5) == 0) {
        return p + 5;
    }
    if (strncmp(p, "null", 4) == 0) {
        return p + 4;
    }
    return number(p);
}

/* One object as written: n its length (or -ENOSPC). */
static void check_obj(const char *buf, size_t cap, int n)
{
    if (n == -ENOSPC) {
        return;      /* the error object, when it fit, is checked by the callers' next use */
    }
    INVARIANT(n > 0 && (size_t)n < cap);
    INVARIANT(strlen(buf) == (size_t)n && buf[n - 1] == '\n');
    for (int i = 0; i < n - 1; i++) {
        INVARIANT(buf[i] >= 0x20 && buf[i] < 0x7f);
    }
    INVARIANT(buf[0] == '{');
    const char *end = value(buf, 0);
    INVARIANT(end != NULL && end == &buf[n - 1]);
}

static ins_snapshot_t s_snap;

static void objects(const uint8_t *d, size_t n)
{
    static char buf[CTL_JSON_MAX];
    size_t cap = n > 0u ? ((size_t)d[0] * 17u) % sizeof buf : sizeof buf;
    /* an event of any kind and contents */
    evt_t e;
    memset(&e, 0, sizeof e);
    memcpy(&e, d, n < sizeof e ? n : sizeof e);
    e.name[sizeof e.name - 1u] = '\0';
    e.text[sizeof e.text - 1u] = '\0';
    for (int part = 0; part < 2; part++) {
        uint32_t cls = 0;
        int k = ctl_fmt_event(buf, cap, &e, part, &cls);
        INVARIANT(cls == 0u ? k == 0 : (k > 0 || k == -ENOSPC));
        if (cls != 0u) {
            check_obj(buf, cap, k);
        }
    }
    /* a snapshot whose bytes are the input, repeated */
    uint8_t *sp = (uint8_t *)&s_snap;
    for (size_t i = 0; n > 0u && i < sizeof s_snap; i++) {
        sp[i] = d[i % n];
    }
    check_obj(buf, cap, ctl_fmt_status(buf, cap, &s_snap, (uint32_t)n));
    check_obj(buf, sizeof buf, ctl_fmt_status(buf, sizeof buf, &s_snap, 0u));
    check_obj(buf, sizeof buf, ctl_fmt_params(buf, sizeof buf, &s_snap));
    check_obj(buf, sizeof buf, ctl_fmt_link(buf, sizeof buf, &s_snap));
}

static void line(const char *l, size_t n)
{
    ctl_line_t out;
    int rc = ctl_parse(l, n, &out);
    INVARIANT(rc == 0 || rc == -EINVAL);
    INVARIANT((rc != 0) == (out.kind == CTL_L_ERROR));
    INVARIANT((out.kind == CTL_L_ERROR) == (out.error != NULL));
    INVARIANT(n <= CTL_LINE_MAX || rc != 0);
    INVARIANT(out.kind != CTL_L_STEP || out.frames >= 1u);
    INVARIANT(out.kind != CTL_L_WATCH || (out.watch & ~CTL_W_ALL) == 0u);
    /* EC TEST: STOP, or a mask of the table's cases with the settings in
     * their ranges and a JUnit name that is never a path */
    if (out.kind == CTL_L_EC_TEST) {
        const ctl_ectest_t *e = &out.ect;
        INVARIANT(e->stop ? e->cases == 0u
                          : (e->cases != 0u && (e->cases >> ectest_count()) == 0u));
        INVARIANT(e->wait_s <= 86400u && e->period_s <= 3600u);
        INVARIANT(e->repeat <= ECTEST_REPEAT_MAX && e->repeat_nav <= ECTEST_REPEAT_MAX);
        INVARIANT(strlen(e->junit) <= DX_NAME_MAX && strchr(e->junit, '/') == NULL &&
                  e->junit[0] != '.');
    }
    static char buf[CTL_JSON_MAX];
    const char *why = out.error != NULL ? out.error : "accepted";
    check_obj(buf, sizeof buf, ctl_fmt_error(buf, sizeof buf, why, l, n));
    objects((const uint8_t *)l, n);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    size_t b = 0;
    for (size_t i = 0; i <= size; i++) {
        if (i == size || data[i] == '\n') {
            line((const char *)&data[b], i - b);
            b = i + 1u;
        }
    }
    return 0;
}
