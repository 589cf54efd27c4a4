#!/usr/bin/env bash
# e2e: the 24 h virtual-time run of issue 2's "done when", its trace checked
# row by row against the equations by tools/tracecheck (which computes its
# own references), and the executive's statistics at the end.
set -euo pipefail
: "${INS_BIN:?}" "${INS_BUILD_DIR:?}"
TC="$INS_BUILD_DIR/tools/tracecheck"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"

fail() { echo "FAIL: $*" >&2; exit 1; }

"$INS_BIN" --virtual-time --duration 86400 --sea-state 7 --trace t.csv --trace-every 384 \
    >out.txt 2>err.txt || fail "ins exited $? ($(tail -3 err.txt))"
cat err.txt

# the frames of 24 h and a header plus one row per 384 frames
grep -q '^ins: 86400.000 s simulated' err.txt || fail "not 86400 s simulated"
grep -q '^executive: 33750000 frames' err.txt || fail "executive did not run 33750000 frames"
grep -q 'trace dropped 0' err.txt || fail "trace samples dropped"
rows=$(($(wc -l <t.csv) - 1))
[ "$rows" -eq 87891 ] || fail "$rows trace rows, want 87891"

# every row against the equations; GMT0 is read from the frame-0 row
"$TC" --trace t.csv --sea-state 7 --every 384 --frames 33750000 --verbose \
    || fail "trace does not match the equations"

# the checker is not blind: one changed digit in one row fails it...
awk -F, -v OFS=, 'NR == 40000 { $16 = $16 + 1e-6 } { print }' t.csv >bad.csv
if "$TC" --trace bad.csv --sea-state 7 --every 384 --frames 33750000 >/dev/null 2>&1; then
    fail "tracecheck accepted a changed v_n"
fi
# ...a missing row fails it...
sed '500d' t.csv >gap.csv
if "$TC" --trace gap.csv --sea-state 7 --every 384 --frames 33750000 >/dev/null 2>&1; then
    fail "tracecheck accepted a missing row"
fi
# ...and so does checking against the wrong sea state
if "$TC" --trace t.csv --sea-state 6 >/dev/null 2>&1; then
    fail "tracecheck accepted sea state 6 for a sea state 7 run"
fi
echo "trace_day: ok"
