#!/usr/bin/env bash
# e2e: the report page in a real browser, as a reviewer opens it. A short
# virtual-time run (the demo's voyage for 120 s, trace and DX), its report
# (tools/ins-report), then headless Chromium (Debian's chromium):
#  1. --screenshot of the whole page: the PNG is not blank (pixel variance,
#     drawn pixels in its lower half: report_check.py shot);
#  2. --dump-dom after the load event: the page's own check wrote "images
#     loaded: N of N" (each <img> complete with a natural width), N = the
#     figures of the page;
#  3. no console message at all (--enable-logging=stderr prints each as
#     ":CONSOLE"; an error or an uncaught exception would be one), and the
#     same detector does see one on a page made to throw.
set -uo pipefail
: "${INS_BUILD_DIR:?INS_BUILD_DIR is not set (run through ctest)}"
: "${INS_SOURCE_DIR:?INS_SOURCE_DIR is not set (run through ctest)}"
INS="${INS_BIN:-$INS_BUILD_DIR/ins}"
REPORT="$INS_SOURCE_DIR/tools/ins-report"
CHECK="$INS_SOURCE_DIR/tests/e2e/report_check.py"
if ! command -v chromium >/dev/null; then
    echo "FAIL: no chromium (tools/prereq.sh installs it)"
    exit 1
fi
work=$(mktemp -d)
FAILS=0
fail() { echo "FAIL: $*"; FAILS=$((FAILS + 1)); }
pass() { echo "ok: $*"; }
cleanup() { [ "$FAILS" -eq 0 ] && rm -rf "$work" || echo "(files kept in $work)"; }
trap cleanup EXIT
# a private profile and no crash reporter, so that nothing of the user's is touched
browser() {
    HOME="$work/home" nice -n 5 timeout 120 chromium --headless --no-sandbox --disable-gpu \
        --no-first-run --disable-extensions --user-data-dir="$work/profile" "$@"
}

# the voyage of tools/ins-demo (demo.sh checks that it writes these files)
cp "$INS_SOURCE_DIR/docs/voyage.params" "$INS_SOURCE_DIR/docs/voyage.script" "$work/"
(cd "$work" && "$INS" --headless --quiet --virtual-time --duration 120 --gmt 08:00:00 \
    --params voyage.params --script voyage.script --dx-dir . \
    --trace trace.csv --trace-every 16 > voyage.out 2>&1) || fail "the voyage run failed"
"$REPORT" --trace "$work/trace.csv" --dx "$work/demo.csv" --script "$work/voyage.script" \
    -o "$work/rep" || fail "ins-report failed"
url="file://$work/rep/index.html"
nfig=$(grep -o '<figure id=' "$work/rep/index.html" | wc -l)
[ "$nfig" -ge 4 ] && pass "$nfig figures on the page" || fail "$nfig figures on the page"

echo "--- 1. screenshot"
browser --enable-logging=stderr --v=0 --hide-scrollbars --window-size=1200,2400 \
    --screenshot="$work/shot.png" "$url" > "$work/shot.out" 2> "$work/shot.err"
rc=$?
[ "$rc" -eq 0 ] && [ -s "$work/shot.png" ] && pass "chromium wrote the screenshot" \
    || { fail "chromium: exit $rc, no screenshot"; tail -5 "$work/shot.err"; }
[ -s "$work/shot.png" ] && { /usr/bin/python3 "$CHECK" shot "$work/shot.png" || fail "the screenshot's checks"; }

echo "--- 2. every image loaded"
browser --enable-logging=stderr --v=0 --virtual-time-budget=5000 --dump-dom "$url" \
    > "$work/dom.html" 2> "$work/dom.err"
line=$(grep -o '<p id="img-check"[^<]*' "$work/dom.html")
loaded=$(echo "$line" | sed -n 's/.*data-loaded="\([0-9]*\)".*/\1/p')
total=$(echo "$line" | sed -n 's/.*data-total="\([0-9]*\)".*/\1/p')
[ -n "$loaded" ] && [ "$loaded" = "$total" ] && [ "$total" = "$nfig" ] \
    && pass "in the browser: ${line#*>}" || fail "in the browser: '${line}' (figures $nfig)"

echo "--- 3. no console message"
c=$(grep -h ':CONSOLE' "$work/shot.err" "$work/dom.err")
[ -z "$c" ] && pass "no console message" || fail "console: $c"
printf '<!DOCTYPE html><html><body><p>x</p><script>nosuch();</script></body></html>\n' > "$work/bad.html"
browser --enable-logging=stderr --v=0 --dump-dom "file://$work/bad.html" > /dev/null 2> "$work/bad.err"
grep -q ':CONSOLE.*Uncaught' "$work/bad.err" && pass "the detector sees an uncaught error on a bad page" \
    || fail "the console detector saw nothing on a page that throws"

[ "$FAILS" -eq 0 ] && { echo "all checks passed"; exit 0; }
echo "$FAILS check(s) failed"
exit 1
