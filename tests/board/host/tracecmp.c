/* board_tracecmp - compare the board's motion with the host's, frame by
 * frame: two traces in the exact format of trace.h (each double as its
 * IEEE-754 bits in 16 hex digits).
 *
 *   board_tracecmp [--max-ulps N] HOST.csv BOARD.txt
 *
 * HOST.csv: ins --trace FILE --trace-exact. BOARD.txt: the board's console
 * output; its rows are the lines "TRACE <row>" (a trailing CR is ignored).
 * The header, the number of rows, and frame, t and gmt of every row must
 * be equal, and so must the last column when it is a word (the navigation
 * mode). Each value must be equal within N units in the last place
 * (default 4): the host uses glibc's libm and the board newlib's, whose
 * sin/cos/log/tan may differ in the last bit. A value that crosses zero
 * has tiny ulps, so a difference within N ulps of the largest magnitude of
 * its column also counts as equal. Prints the counts (bit-identical,
 * within N ulps, within N ulps of the column's scale) and the largest
 * difference per column; exit 0 if every value passes, 1 if not, 2 usage. */
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_ROWS 50000
#define MAX_COLS 32
#define LINE 2048

typedef struct {
    char *fixed;             /* frame,t,gmt */
    uint64_t v[MAX_COLS];
    char tail[32];           /* the columns that are words (nav_mode), '|' before each */
} row_t;

typedef struct {
    char header[LINE];
    row_t *rows;
    int nrows, ncols;
} trace_t;

static int parse_row(char *line, row_t *r, int *ncols)
{
    /* the first three fields stay text, the rest are 16 hex digits */
    char *p = line;
    for (int i = 0; i < 3; i++) {
        p = strchr(p, ',');
        if (p == NULL) {
            return -1;
        }
        p++;
    }
    size_t fixed_len = (size_t)(p - line);
    r->fixed = malloc(fixed_len + 1);
    if (r->fixed == NULL) {
        return -1;
    }
    memcpy(r->fixed, line, fixed_len);
    r->fixed[fixed_len] = '\0';
    int n = 0;
    r->tail[0] = '\0';
    while (*p != '\0' && n < MAX_COLS) {
        char *end;
        /* a field that is no 16 hex digits is a word (trace.h: the
         * navigation mode, before the error model's true_ twins), compared
         * as text */
        const char *comma = strchr(p, ',');
        const size_t flen = comma != NULL ? (size_t)(comma - p) : strlen(p);
        if (flen != 16u) {
            const size_t have = strlen(r->tail);
            if (have + flen + 2u > sizeof r->tail) {
                return -1;
            }
            r->tail[have] = '|';
            memcpy(r->tail + have + 1u, p, flen);
            r->tail[have + 1u + flen] = '\0';
            p += flen;
            p += *p == ',' ? 1 : 0;
            continue;
        }
        errno = 0;
        unsigned long long b = strtoull(p, &end, 16);
        if (end != p + 16 || errno != 0 || (*end != ',' && *end != '\0')) {
            return -1;
        }
        r->v[n++] = b;
        p = *end == ',' ? end + 1 : end;
    }
    *ncols = n;
    return 0;
}

static int load(const char *path, const char *prefix, trace_t *t)
{
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        fprintf(stderr, "board_tracecmp: %s: %s\n", path, strerror(errno));
        return -1;
    }
    t->rows = calloc(MAX_ROWS, sizeof *t->rows);
    t->nrows = 0;
    t->ncols = -1;
    t->header[0] = '\0';
    char line[LINE];
    size_t plen = strlen(prefix);
    int have_header = 0, rc = 0;
    while (t->rows != NULL && fgets(line, sizeof line, f) != NULL) {
        line[strcspn(line, "\r\n")] = '\0';
        if (strncmp(line, prefix, plen) != 0) {
            continue;
        }
        char *body = line + plen;
        if (!have_header) {
            snprintf(t->header, sizeof t->header, "%s", body);
            have_header = 1;
            continue;
        }
        int nc;
        if (t->nrows == MAX_ROWS || parse_row(body, &t->rows[t->nrows], &nc) != 0) {
            fprintf(stderr, "board_tracecmp: %s: bad row %d: %.60s\n", path, t->nrows + 1,
                    body);
            rc = -1;
            break;
        }
        if (t->ncols >= 0 && nc != t->ncols) {
            fprintf(stderr, "board_tracecmp: %s: row %d has %d values, not %d\n", path,
                    t->nrows + 1, nc, t->ncols);
            rc = -1;
            break;
        }
        t->ncols = nc;
        t->nrows++;
    }
    fclose(f);
    if (t->rows == NULL) {
        return -1;
    }
    if (!have_header) {
        fprintf(stderr, "board_tracecmp: %s: no trace header\n", path);
        return -1;
    }
    return rc;
}

static double as_double(uint64_t b)
{
    double d;
    memcpy(&d, &b, sizeof d);
    return d;
}

/* Distance in units in the last place: the bit patterns as a monotonic
 * integer line (negative numbers mirrored). */
static uint64_t ulps(uint64_t a, uint64_t b)
{
    const uint64_t sign = 1ull << 63;
    int64_t ia = (a & sign) ? -(int64_t)(a & ~sign) : (int64_t)a;
    int64_t ib = (b & sign) ? -(int64_t)(b & ~sign) : (int64_t)b;
    return ia > ib ? (uint64_t)ia - (uint64_t)ib : (uint64_t)ib - (uint64_t)ia;
}

int main(int argc, char **argv)
{
    unsigned long max_ulps = 4;
    int i = 1;
    if (i + 1 < argc && strcmp(argv[i], "--max-ulps") == 0) {
        max_ulps = strtoul(argv[i + 1], NULL, 10);
        i += 2;
    }
    if (argc - i != 2) {
        fprintf(stderr, "usage: board_tracecmp [--max-ulps N] HOST.csv BOARD.txt\n");
        return 2;
    }
    trace_t h, b;
    if (load(argv[i], "", &h) != 0 || load(argv[i + 1], "TRACE ", &b) != 0) {
        return 1;
    }
    int bad = 0;
    if (strcmp(h.header, b.header) != 0) {
        printf("headers differ:\n  host  %s\n  board %s\n", h.header, b.header);
        bad = 1;
    }
    if (h.nrows != b.nrows || h.ncols != b.ncols || h.nrows == 0) {
        printf("rows: host %d x %d, board %d x %d\n", h.nrows, h.ncols, b.nrows, b.ncols);
        return 1;
    }
    char names[MAX_COLS + 3][32];
    {
        char tmp[LINE];
        snprintf(tmp, sizeof tmp, "%s", h.header);
        int k = 0;
        for (char *tok = strtok(tmp, ","); tok != NULL && k < MAX_COLS + 3;
             tok = strtok(NULL, ",")) {
            snprintf(names[k++], sizeof names[0], "%s", tok);
        }
    }
    double scale[MAX_COLS] = {0};
    for (int r = 0; r < h.nrows; r++) {
        for (int c = 0; c < h.ncols; c++) {
            double x = fabs(as_double(h.rows[r].v[c]));
            if (x > scale[c]) {
                scale[c] = x;
            }
        }
    }
    long values = 0, identical = 0, within_ulps = 0, within_scale = 0, failing = 0;
    uint64_t col_max[MAX_COLS] = {0};
    for (int r = 0; r < h.nrows; r++) {
        if (strcmp(h.rows[r].fixed, b.rows[r].fixed) != 0 ||
            strcmp(h.rows[r].tail, b.rows[r].tail) != 0) {
            if (bad < 10) {
                printf("row %d: frame/t/gmt or the mode differ: host %s%s board %s%s\n",
                       r + 1, h.rows[r].fixed, h.rows[r].tail, b.rows[r].fixed,
                       b.rows[r].tail);
            }
            bad++;
            continue;
        }
        for (int c = 0; c < h.ncols; c++) {
            uint64_t x = h.rows[r].v[c], y = b.rows[r].v[c];
            values++;
            if (x == y) {
                identical++;
                continue;
            }
            double dx = as_double(x), dy = as_double(y);
            uint64_t u = isnan(dx) || isnan(dy) ? UINT64_MAX : ulps(x, y);
            if (u > col_max[c]) {
                col_max[c] = u;
            }
            if (u <= max_ulps) {
                within_ulps++;
            } else if (fabs(dx - dy) <= (double)max_ulps * DBL_EPSILON * scale[c]) {
                within_scale++;
            } else {
                failing++;
                if (failing <= 10) {
                    printf("row %d (%s) %s: host %.17g board %.17g (%llu ulps)\n", r + 1,
                           h.rows[r].fixed, names[3 + c], dx, dy, (unsigned long long)u);
                }
            }
        }
    }
    printf("board_tracecmp: %d rows, %ld values: %ld bit-identical (%.2f%%), %ld within %lu "
           "ulps, %ld within %lu ulps of the column's scale, %ld beyond\n",
           h.nrows, values, identical, values ? 100.0 * (double)identical / (double)values : 0.0,
           within_ulps, max_ulps, within_scale, max_ulps, failing);
    printf("largest difference per column (ulps):");
    for (int c = 0; c < h.ncols; c++) {
        if (col_max[c] != 0) {
            printf(" %s %llu", names[3 + c], (unsigned long long)col_max[c]);
        }
    }
    printf("\n");
    return bad == 0 && failing == 0 ? 0 : 1;
}
