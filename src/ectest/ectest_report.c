/* ectest_report.c - the acceptance run's report (ectest.h): JUnit XML, the
 * summary table, the list of cases. Background context: it reads results
 * that are final (ectest_finished(), or the frames stopped) and formats with
 * snprintf into a byte sink. */
#include <stdio.h>
#include <string.h>

#include "ectest.h"

static const char *verdict_name(uint8_t v)
{
    switch (v) {
    case ECTEST_PASS: return "PASS";
    case ECTEST_FAIL: return "FAIL";
    case ECTEST_ERROR: return "ERROR";
    default: return "-";
    }
}

static int put(ectest_sink_t sink, void *ctx, const char *s)
{
    return sink(ctx, s, strlen(s));
}

/* s with the five XML entities escaped and control characters other than
 * TAB and LF dropped (XML 1.0 does not allow them) */
static int put_xml(ectest_sink_t sink, void *ctx, const char *s)
{
    char buf[256];
    size_t k = 0;
    for (const unsigned char *p = (const unsigned char *)s; *p != '\0'; p++) {
        const char *rep = NULL;
        char one[2] = {(char)*p, '\0'};
        switch (*p) {
        case '&': rep = "&amp;"; break;
        case '<': rep = "&lt;"; break;
        case '>': rep = "&gt;"; break;
        case '"': rep = "&quot;"; break;
        case '\'': rep = "&apos;"; break;
        default:
            if (*p < 0x20 && *p != '\t' && *p != '\n') {
                continue;
            }
            rep = one;
            break;
        }
        size_t n = strlen(rep);
        if (k + n >= sizeof buf) {
            int rc = sink(ctx, buf, k);
            if (rc != 0) {
                return rc;
            }
            k = 0;
        }
        (void)memcpy(buf + k, rep, n);   /* NOLINT(bugprone-not-null-terminated-result): bytes with a length */
        k += n;
    }
    return k > 0u ? sink(ctx, buf, k) : 0;
}

void ectest_totals(unsigned *run, unsigned *failed, unsigned *errors)
{
    unsigned r = 0, f = 0, e = 0;
    for (unsigned i = 0; i < ectest_count(); i++) {
        const ectest_result_t *res = ectest_result(i);
        if (res->verdict == (unsigned)ECTEST_NOT_RUN) {
            continue;
        }
        r++;
        f += (res->verdict == (unsigned)ECTEST_FAIL) ? 1u : 0u;
        e += (res->verdict == (unsigned)ECTEST_ERROR) ? 1u : 0u;
    }
    *run = r;
    *failed = f;
    *errors = e;
}

#define TRY(x) do { int rc_ = (x); if (rc_ != 0) { return rc_; } } while (0)

/* one <property name="PREFIX.NAME" value="VALUE"/> (PREFIX NULL: NAME alone) */
static int put_property(ectest_sink_t sink, void *ctx, const char *prefix, const char *name,
                        const char *value)
{
    TRY(put(sink, ctx, "    <property name=\""));
    if (prefix != NULL) {
        TRY(put_xml(sink, ctx, prefix));
        TRY(put(sink, ctx, "."));
    }
    TRY(put_xml(sink, ctx, name));
    TRY(put(sink, ctx, "\" value=\""));
    TRY(put_xml(sink, ctx, value));
    return put(sink, ctx, "\"/>\n");
}

/* The Ant schema keeps properties at suite level only: the run's, then
 * each case's clause, checks and assumptions under the case's name. */
static int put_properties(ectest_sink_t sink, void *ctx, const char *link_desc)
{
    TRY(put(sink, ctx, "  <properties>\n"));
    TRY(put_property(sink, ctx, NULL, "link", link_desc != NULL ? link_desc : ""));
    TRY(put_property(sink, ctx, NULL, "interface", "docs/interface.md"));
    TRY(put_property(sink, ctx, NULL, "T_RESP_us", "10240"));
    for (unsigned i = 0; i < ectest_count(); i++) {
        const ectest_case_t *c = ectest_case(i);
        if (ectest_result(i)->verdict == (unsigned)ECTEST_NOT_RUN) {
            continue;
        }
        TRY(put_property(sink, ctx, c->name, "clause", c->clause));
        TRY(put_property(sink, ctx, c->name, "checks", c->title));
        if (c->assumes != NULL) {
            TRY(put_property(sink, ctx, c->name, "assumes", c->assumes));
        }
    }
    return put(sink, ctx, "  </properties>\n");
}

/* One testcase: empty when it passed, else a failure (the EC did not do
 * what the clause asks) or an error (the case could not judge), typed by
 * the clause, the reason as message, the evidence as text. */
static int put_case(ectest_sink_t sink, void *ctx, unsigned i)
{
    const ectest_case_t *c = ectest_case(i);
    const ectest_result_t *r = ectest_result(i);
    char line[512];
    const uint64_t took_us = r->t_end_us - r->t_start_us;
    (void)snprintf(line, sizeof line, "  <testcase classname=\"ec.acceptance\" name=\"%s\" time=\"%.3f\"",
                   c->name, (double)took_us / 1e6);
    TRY(put(sink, ctx, line));
    if (r->verdict != (unsigned)ECTEST_FAIL && r->verdict != (unsigned)ECTEST_ERROR) {
        return put(sink, ctx, "/>\n");
    }
    const char *tag = r->verdict == (unsigned)ECTEST_FAIL ? "failure" : "error";
    (void)snprintf(line, sizeof line, ">\n    <%s type=\"", tag);
    TRY(put(sink, ctx, line));
    TRY(put_xml(sink, ctx, c->clause));
    TRY(put(sink, ctx, "\" message=\""));
    TRY(put_xml(sink, ctx, r->message));
    TRY(put(sink, ctx, "\">"));
    TRY(put_xml(sink, ctx, r->message));
    TRY(put(sink, ctx, "\n"));
    TRY(put_xml(sink, ctx, r->evidence));
    (void)snprintf(line, sizeof line, "</%s>\n  </testcase>\n", tag);
    return put(sink, ctx, line);
}

/* The suite's system-out: each case's verdict, reason and figures under a
 * "[name]" line (the Ant schema has no system-out inside a testcase). */
static int put_figures(ectest_sink_t sink, void *ctx)
{
    TRY(put(sink, ctx, "  <system-out>"));
    for (unsigned i = 0; i < ectest_count(); i++) {
        const ectest_result_t *r = ectest_result(i);
        if (r->verdict == (unsigned)ECTEST_NOT_RUN) {
            continue;
        }
        TRY(put(sink, ctx, "["));
        TRY(put_xml(sink, ctx, ectest_case(i)->name));
        TRY(put(sink, ctx, "] "));
        TRY(put(sink, ctx, verdict_name(r->verdict)));
        TRY(put(sink, ctx, ": "));
        TRY(put_xml(sink, ctx, r->message));
        TRY(put(sink, ctx, "\n"));
        TRY(put_xml(sink, ctx, r->figures));
        TRY(put(sink, ctx, "\n"));
    }
    return put(sink, ctx, "</system-out>\n  <system-err></system-err>\n");
}

int ectest_write_junit(ectest_sink_t sink, void *ctx, const ectest_junit_meta_t *meta)
{
    static const ectest_junit_meta_t none = {NULL, NULL, NULL};
    const ectest_junit_meta_t *m = meta != NULL ? meta : &none;
    unsigned run, failed, errors;
    ectest_totals(&run, &failed, &errors);
    double total = 0.0;
    for (unsigned i = 0; i < ectest_count(); i++) {
        const ectest_result_t *r = ectest_result(i);
        if (r->verdict != (unsigned)ECTEST_NOT_RUN && (double)r->t_end_us > total * 1e6) {
            total = (double)r->t_end_us / 1e6;
        }
    }
    char line[512];
    TRY(put(sink, ctx, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"));
    (void)snprintf(line, sizeof line,
                   "<testsuite name=\"ins-ec-acceptance\" tests=\"%u\" failures=\"%u\" errors=\"%u\" "
                   "skipped=\"0\" time=\"%.3f\" timestamp=\"", run, failed, errors, total);
    TRY(put(sink, ctx, line));
    TRY(put_xml(sink, ctx, m->timestamp != NULL ? m->timestamp : "1970-01-01T00:00:00"));
    TRY(put(sink, ctx, "\" hostname=\""));
    TRY(put_xml(sink, ctx, m->hostname != NULL && m->hostname[0] != '\0' ? m->hostname : "localhost"));
    TRY(put(sink, ctx, "\">\n"));
    TRY(put_properties(sink, ctx, m->link_desc));
    for (unsigned i = 0; i < ectest_count(); i++) {
        if (ectest_result(i)->verdict != (unsigned)ECTEST_NOT_RUN) {
            TRY(put_case(sink, ctx, i));
        }
    }
    TRY(put_figures(sink, ctx));
    return put(sink, ctx, "</testsuite>\n");
}

int ectest_write_summary(ectest_sink_t sink, void *ctx)
{
    char line[512];
    (void)snprintf(line, sizeof line, "%-12s %-6s %8s  %s\n", "case", "result", "time_s", "why");
    TRY(put(sink, ctx, line));
    for (unsigned i = 0; i < ectest_count(); i++) {
        const ectest_case_t *c = ectest_case(i);
        const ectest_result_t *r = ectest_result(i);
        if (r->verdict == (unsigned)ECTEST_NOT_RUN) {
            continue;
        }
        const uint64_t took_us = r->t_end_us - r->t_start_us;
        (void)snprintf(line, sizeof line, "%-12s %-6s %8.3f  %s\n", c->name, verdict_name(r->verdict),
                       (double)took_us / 1e6, r->message);
        TRY(put(sink, ctx, line));
    }
    unsigned run, failed, errors;
    ectest_totals(&run, &failed, &errors);
    (void)snprintf(line, sizeof line, "%u cases: %u passed, %u failed, %u errors\n", run,
                   run - failed - errors, failed, errors);
    return put(sink, ctx, line);
}

int ectest_write_list(ectest_sink_t sink, void *ctx)
{
    char line[640];
    for (unsigned i = 0; i < ectest_count(); i++) {
        const ectest_case_t *c = ectest_case(i);
        (void)snprintf(line, sizeof line, "%-12s %-36s %s\n", c->name, c->clause, c->title);
        TRY(put(sink, ctx, line));
        if (c->assumes != NULL) {
            (void)snprintf(line, sizeof line, "%-12s %-36s assumes: %s\n", "", "", c->assumes);
            TRY(put(sink, ctx, line));
        }
    }
    return 0;
}
