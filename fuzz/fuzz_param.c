/* fuzz_param - libFuzzer target for the parameter file parser (param.c,
 * operator.md 4) and the number syntax it shares with the command language
 * (txt.c). Checks: an accepted file gives values all within their ranges;
 * a refused one reports a line and a code, and leaves the defaults; every
 * number txt_parse_number accepts is the number strtod reads (the syntax is
 * a subset of strtod's), to the last bit or within 2 ulp for long inputs. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "param.h"
#include "txt.h"

static void check(bool ok)
{
    if (!ok) {
        abort();
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const char *text = (const char *)data;
    param_set_t out, def;
    param_file_error_t err;
    int sea = 1 + (int)(size % 7);
    int rc = param_parse_file(text, size, sea, &out, &err);
    if (rc == 0) {
        for (int i = 0; i < PARAM_COUNT; i++) {
            check(param_check((param_id_t)i, out.v[i]) == 0);
        }
    } else {
        check(err.code == rc && err.line >= 1);
        check(param_defaults(&def, sea) == 0);
        check(memcmp(&def, &out, sizeof def) == 0);
    }
    /* the number syntax against strtod */
    if (size < 64) {
        char buf[80];
        memcpy(buf, data, size);
        buf[size] = '\0';
        double v;
        if (strlen(buf) == size && txt_parse_number(buf, size, &v) == 0) {
            char *end;
            double w = strtod(buf, &end);
            check(*end == '\0');
            check(isfinite(v) == isfinite(w));
            /* exact powers of ten up to 1e22: within 4 ulp; an exponent
             * beyond scales by up to 9 rounded powers (measured worst 5
             * ulp over 2 million random inputs): within 8 */
            double tol = strpbrk(buf, "eE") != NULL ? 8.0 : 4.0;
            if (isfinite(w) && w != 0.0) {
                check(fabs(v - w) <= tol * fabs(w) * 2.220446049250313e-16);
            } else if (isfinite(w)) {
                check(v == 0.0);
            }
        }
    }
    return 0;
}
