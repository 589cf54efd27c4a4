/* ecsim_fault.c - the --fault SPEC syntax of tools/ecsim (docs/ecsim.md).
 *
 *   SPEC := NAME [ '@' WHEN ] [ ':' ARG ]
 *   WHEN := N [ '/' S ]        the N-th transfer from the INS (1-based); with
 *                              S, every S-th from N on (ARG K: K of them)
 *         | T                  seconds after the link was first enabled
 *         | T '-' T '/' T      from, to, every (repeated)
 *   T    := number 's' | number 'ms'
 */
#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ecsim.h"

static const char *const k_names[ECF_COUNT] = {
    [ECF_NORTR] = "nortr",
    [ECF_NOACK] = "noack",
    [ECF_NAK] = "nak",
    [ECF_ATTN1] = "attn1",
    [ECF_BADTYPE] = "badtype",
    [ECF_BADCOUNT] = "badcount",
    [ECF_BADPATTERN] = "badpattern",
    [ECF_BADTEST] = "badtest",
    [ECF_GARBAGE] = "garbage",
    [ECF_RAWGARBAGE] = "rawgarbage",
    [ECF_HALFFRAME] = "halfframe",
    [ECF_FLOOD] = "flood",
    [ECF_EFFLOOD] = "efflood",
    [ECF_ATTN2] = "attn2",
    [ECF_ATTN4] = "attn4",
    [ECF_SELECT0] = "select0",
    [ECF_SELECT] = "select",
    [ECF_SOTM] = "sotm",
    [ECF_STALL] = "stall",
};

const char *ecsim_fault_name(ecsim_fault_kind_t k)
{
    return (unsigned)k < ECF_COUNT ? k_names[k] : "?";
}

int ecsim_parse_select(const char *s)
{
    if (strcmp(s, "att") == 0) {
        return MSG_SEL_ATTITUDE;
    }
    if (strcmp(s, "nav") == 0) {
        return MSG_SEL_NAV;
    }
    if (strcmp(s, "both") == 0) {
        return MSG_SEL_ATTITUDE | MSG_SEL_NAV;
    }
    if (strcmp(s, "none") == 0) {
        return -1;
    }
    char *end;
    errno = 0;
    unsigned long v = strtoul(s, &end, 0);
    if (s[0] == '\0' || *end != '\0' || errno != 0 || v > 0xFFFFu || s[0] == '-') {
        return -2;
    }
    return (int)v;
}

/* A time: "2s", "1.5s", "300ms". Sets *end past it. */
static int parse_time(const char *s, const char **end, double *out)
{
    char *e;
    errno = 0;
    double v = strtod(s, &e);
    if (e == s || errno != 0 || !(v >= 0.0) || v > 1e7) {
        return -1;
    }
    if (strncmp(e, "ms", 2) == 0) {
        v /= 1000.0;
        e += 2;
    } else if (*e == 's') {
        e++;
    } else {
        return -1;
    }
    *out = v;
    *end = e;
    return 0;
}

static int parse_uint(const char *s, const char **end, uint32_t *out)
{
    if (!isdigit((unsigned char)s[0])) {
        return -1;
    }
    char *e;
    errno = 0;
    unsigned long v = strtoul(s, &e, 10);
    if (errno != 0 || v > 100000000ul) {
        return -1;
    }
    *out = (uint32_t)v;
    *end = e;
    return 0;
}

static bool index_kind(ecsim_fault_kind_t k)
{
    return k == ECF_NORTR || k == ECF_NOACK || k == ECF_NAK || k == ECF_ATTN1;
}

static bool time_kind(ecsim_fault_kind_t k)
{
    return !index_kind(k) || k == ECF_ATTN1;
}

/* WHEN after '@' (at p): a transfer number @N[/S] or a time @T[-T1/EVERY].
 * Sets *end past it. 0, or -1 with err. */
static int parse_at(const char *spec, ecsim_fault_t *f, const char *p, const char **end,
                    char *err, size_t errlen)
{
    const char *e;
    uint32_t n;
    double t;
    /* an index is digits not followed by a time unit */
    if (parse_uint(p, &e, &n) == 0 && (*e == '\0' || *e == ':' || *e == '/')) {
        if (!index_kind(f->kind) || n == 0) {
            snprintf(err, errlen, "'%s': %s takes @TIME (e.g. @2s), not a transfer number",
                     spec, k_names[f->kind]);
            return -1;
        }
        f->by_index = true;
        f->index = n;
        f->stride = 1;
        if (*e == '/' && (parse_uint(e + 1, &e, &f->stride) != 0 || f->stride == 0 ||
                          (*e != '\0' && *e != ':'))) {
            snprintf(err, errlen, "'%s': a stride is @N/S with S a positive whole number",
                     spec);
            return -1;
        }
        *end = e;
    } else if (parse_time(p, &e, &t) == 0) {
        if (!time_kind(f->kind)) {
            snprintf(err, errlen, "'%s': %s takes @N, the N-th transfer from the INS",
                     spec, k_names[f->kind]);
            return -1;
        }
        f->by_time = true;
        f->t0_s = t;
        *end = e;
        if (*e == '-') {
            double t1, every;
            if (parse_time(e + 1, &e, &t1) != 0 || *e != '/' ||
                parse_time(e + 1, &e, &every) != 0 || !(every >= 0.0005) || t1 < f->t0_s) {
                snprintf(err, errlen, "'%s': a repetition is @FROM-TO/EVERY, e.g. @2s-12s/10ms "
                         "(EVERY at least 0.5 ms)", spec);
                return -1;
            }
            f->t1_s = t1;
            f->every_s = every;
            *end = e;
        }
    } else {
        snprintf(err, errlen, "'%s': bad WHEN after '@' (a transfer number, or a time "
                 "like 2s or 300ms)", spec);
        return -1;
    }
    return 0;
}

/* WHEN: after '@', or none (each kind's default). *p moves past it. */
static int parse_when(const char *spec, ecsim_fault_t *f, const char **p, char *err,
                      size_t errlen)
{
    if (**p == '@') {
        return parse_at(spec, f, *p + 1, p, err, errlen);
    }
    if (index_kind(f->kind) && f->kind != ECF_ATTN1) {
        snprintf(err, errlen, "'%s': %s needs @N, the N-th transfer from the INS", spec,
                 k_names[f->kind]);
        return -1;
    } else if (f->kind == ECF_ATTN1) {
        snprintf(err, errlen, "'%s': attn1 needs @N (answer that transfer with ATTN1) or @TIME",
                 spec);
        return -1;
    } else if (f->kind != ECF_BADTEST) {
        f->by_time = true;      /* no WHEN: as soon as the link is enabled */
        f->t0_s = 0.0;
    }
    return 0;
}

/* ARG (after ':', NULL if none), as the kind takes it. */
static int parse_arg(const char *spec, ecsim_fault_t *f, const char *arg, char *err,
                     size_t errlen)
{
    switch (f->kind) {
    case ECF_NORTR:
    case ECF_NOACK:
    case ECF_NAK:
    case ECF_ATTN1:
    case ECF_BADTEST:
    case ECF_GARBAGE:
    case ECF_RAWGARBAGE:
    case ECF_FLOOD:
    case ECF_EFFLOOD: {
        uint32_t dflt = (f->kind == ECF_GARBAGE || f->kind == ECF_RAWGARBAGE) ? 64u : (f->kind == ECF_FLOOD ||
                        f->kind == ECF_EFFLOOD) ? 1000u : 1u;
        f->count = dflt;
        if (arg != NULL) {
            const char *e;
            if (parse_uint(arg, &e, &f->count) != 0 || *e != '\0' || f->count == 0) {
                snprintf(err, errlen, "'%s': ARG must be a positive whole number", spec);
                return -1;
            }
        }
        if (f->kind == ECF_ATTN1 && f->by_time && arg != NULL) {
            snprintf(err, errlen, "'%s': attn1@TIME takes no ARG", spec);
            return -1;
        }
        if (f->kind == ECF_BADTEST && f->by_time && arg != NULL) {
            snprintf(err, errlen, "'%s': badtest@TIME takes no ARG", spec);
            return -1;
        }
        break;
    }
    case ECF_ATTN4:
    case ECF_SELECT0:
        if (arg != NULL) {
            const char *e;
            if (parse_time(arg, &e, &f->reenable_s) != 0 || *e != '\0') {
                snprintf(err, errlen, "'%s': ARG is the time after which to enable again, "
                         "e.g. :2s", spec);
                return -1;
            }
        }
        break;
    case ECF_SELECT: {
        int v = arg != NULL ? ecsim_parse_select(arg) : -2;
        if (v < 0) {
            snprintf(err, errlen, "'%s': select needs :att, :nav, :both or :0xNNNN", spec);
            return -1;
        }
        f->sel = (uint16_t)v;
        break;
    }
    default:
        if (arg != NULL) {
            snprintf(err, errlen, "'%s': %s takes no ARG", spec, k_names[f->kind]);
            return -1;
        }
        break;
    }
    return 0;
}

int ecsim_fault_parse(const char *spec, ecsim_fault_t *f, char *err, size_t errlen)
{
    memset(f, 0, sizeof *f);
    f->t1_s = -1.0;
    f->reenable_s = -1.0;
    snprintf(f->text, sizeof f->text, "%s", spec);
    size_t nlen = strcspn(spec, "@:");
    int kind = -1;
    for (int i = 0; i < ECF_COUNT; i++) {
        if (strlen(k_names[i]) == nlen && strncmp(spec, k_names[i], nlen) == 0) {
            kind = i;
        }
    }
    if (kind < 0) {
        snprintf(err, errlen, "unknown fault '%.*s'", (int)nlen, spec);
        return -1;
    }
    f->kind = (ecsim_fault_kind_t)kind;
    const char *p = spec + nlen;
    if (parse_when(spec, f, &p, err, errlen) != 0) {
        return -1;
    }
    f->next_s = f->t0_s;

    /* ARG */
    const char *arg = NULL;
    if (*p == ':') {
        arg = p + 1;
    } else if (*p != '\0') {
        snprintf(err, errlen, "'%s': unexpected '%s'", spec, p);
        return -1;
    }
    return parse_arg(spec, f, arg, err, errlen);
}
