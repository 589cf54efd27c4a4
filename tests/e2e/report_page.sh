#!/usr/bin/env bash
# e2e: tools/ins-report (docs/report.md) over what short runs leave:
#  1. the ins-demo voyage (its parameter file and script) for 300 s in
#     virtual time, traced every 16 frames, with its DX file;
#  2. a short acceptance run over a pty with ecsim (enable, rtr_ack,
#     nak_header, resend: about 8 s), captured (--pcap) with its JUnit report;
#  3. the report of all four: report_check.py reads the page with
#     html.parser (every figure, every image a whole PNG, the tables' numbers
#     equal the inputs: the trace and DX read with csv, the capture against
#     the INS's own counters, the verdicts against the XML);
#     the same with the JUnit report rewritten in the Ant schema's form
#     (suite-level properties and system-out), one case made a failure;
#  4. a one-frame spike in a day-long copy of the trace survives the
#     decimation (minmax_decimate called directly).
# The verdicts of run 2 are not judged here (a loaded host may fail a case):
# the report must show whatever the XML says.
set -uo pipefail
: "${INS_BUILD_DIR:?INS_BUILD_DIR is not set (run through ctest)}"
: "${INS_SOURCE_DIR:?INS_SOURCE_DIR is not set (run through ctest)}"
INS="${INS_BIN:-$INS_BUILD_DIR/ins}"
ECSIM="$INS_BUILD_DIR/tools/ecsim"
REPORT="$INS_SOURCE_DIR/tools/ins-report"
CHECK="$INS_SOURCE_DIR/tests/e2e/report_check.py"
if ! /usr/bin/python3 -c 'import matplotlib' 2>/dev/null; then
    echo "FAIL: /usr/bin/python3 has no matplotlib (tools/prereq.sh installs python3-matplotlib)"
    exit 1
fi
work=$(mktemp -d)
FAILS=0
fail() { echo "FAIL: $*"; FAILS=$((FAILS + 1)); }
pass() { echo "ok: $*"; }
cleanup() {
    [ -n "${ins_pid:-}" ] && kill "$ins_pid" 2>/dev/null
    [ -n "${ec_pid:-}" ] && kill "$ec_pid" 2>/dev/null
    [ "$FAILS" -eq 0 ] && rm -rf "$work" || echo "(files kept in $work)"
}
trap cleanup EXIT

# the voyage of tools/ins-demo (demo.sh checks that it writes these files)
cp "$INS_SOURCE_DIR/docs/voyage.params" "$INS_SOURCE_DIR/docs/voyage.script" "$work/"
[ "$(wc -l < "$work/voyage.params")" -ge 5 ] && [ "$(wc -l < "$work/voyage.script")" -ge 6 ] \
    && pass "the demo's voyage: $(wc -l < "$work/voyage.script") script lines" \
    || fail "no voyage in docs/voyage.params, docs/voyage.script"

echo "--- 1. the voyage, 300 s in virtual time"
(cd "$work" && nice -n 5 "$INS" --headless --quiet --virtual-time --duration 300 --gmt 08:00:00 \
    --params voyage.params --script voyage.script --dx-dir . \
    --trace trace.csv --trace-every 16 > voyage.out 2>&1)
rc=$?
[ "$rc" -eq 0 ] && pass "voyage run: exit 0" || { fail "voyage run: exit $rc"; tail "$work/voyage.out"; }
grep -q "Invalid" "$work/demo.csv" && fail "the voyage raised an Invalid alert: $(grep Invalid "$work/demo.csv")" \
    || pass "no command of the voyage refused"

echo "--- 2. a short acceptance run, captured"
nice -n 5 "$INS" --link "pty:$work/x" --headless --quiet --ec-test enable,rtr_ack,nak_header,resend \
    --junit "$work/r.xml" --pcap "$work/r.pcapng" > "$work/ins.log" 2>&1 &
ins_pid=$!
for _ in $(seq 100); do [ -e "$work/x" ] && break; sleep 0.1; done
"$ECSIM" --link "pty:$work/x" > "$work/ec.log" 2>&1 &
ec_pid=$!
wait "$ins_pid"
echo "  acceptance run exit $? (not judged)"
ins_pid=
kill "$ec_pid" 2>/dev/null; wait "$ec_pid" 2>/dev/null; ec_pid=
[ -s "$work/r.xml" ] && [ -s "$work/r.pcapng" ] && pass "JUnit report and capture written" \
    || fail "no JUnit report or capture"

echo "--- 3. the report"
start=$(date +%s.%N)
"$REPORT" --trace "$work/trace.csv" --dx "$work/demo.csv" --script "$work/voyage.script" \
    --pcap "$work/r.pcapng" --junit "$work/r.xml" -o "$work/rep" > "$work/rep.out" 2>&1
rc=$?
cat "$work/rep.out"
[ "$rc" -eq 0 ] && pass "ins-report: exit 0 in $(echo "$(date +%s.%N) - $start" | bc) s" \
    || fail "ins-report: exit $rc"
# the voyage: three turns, two speed changes (the script's)
/usr/bin/python3 "$CHECK" page "$work/rep" --trace "$work/trace.csv" --dx "$work/demo.csv" \
    --pcap "$work/r.pcapng" --ins-log "$work/ins.log" --junit "$work/r.xml" --turns "3 / 2" \
    || fail "the page's checks"

echo "--- the JUnit report as the INS writes it (the Ant schema's form), its last case made a failure"
/usr/bin/python3 "$CHECK" ant "$work/r.xml" "$work/ant.xml" || fail "the Ant form"
"$REPORT" --junit "$work/ant.xml" --pcap "$work/r.pcapng" --trace "$work/trace.csv" \
    --dx "$work/demo.csv" -o "$work/rep-ant" > /dev/null 2>&1 || fail "ins-report on the Ant form"
/usr/bin/python3 "$CHECK" page "$work/rep-ant" --trace "$work/trace.csv" --dx "$work/demo.csv" \
    --pcap "$work/r.pcapng" --ins-log "$work/ins.log" --junit "$work/ant.xml" \
    || fail "the page of the Ant form"
grep -q '<span class="FAIL">FAIL</span>' "$work/rep-ant/index.html" &&
    grep -q 'made to fail by the test' "$work/rep-ant/index.html" &&
    pass "the failed case: FAIL with its message" || fail "no FAIL row with its message"

echo "--- verdicts with a trace and no capture: their windows in the trace"
"$REPORT" --junit "$work/r.xml" --trace "$work/trace.csv" --dx "$work/demo.csv" \
    -o "$work/rep-trace" > /dev/null 2>&1 || fail "ins-report: junit + trace"
/usr/bin/python3 "$CHECK" page "$work/rep-trace" --trace "$work/trace.csv" --dx "$work/demo.csv" \
    --junit "$work/r.xml" || fail "the page of junit + trace"

echo "--- bad input: a clear error, exit 1"
printf 'not,a,trace\n1,2,3\n' > "$work/bad.csv"
out=$("$REPORT" --trace "$work/bad.csv" -o "$work/bad" 2>&1); rc=$?
[ "$rc" -eq 1 ] && echo "$out" | grep -q "bad.csv: line 1" && pass "a bad trace: exit 1, '$out'" \
    || fail "a bad trace: exit $rc, '$out'"
# a trace torn inside the last number of a row (a stop): that row is left out
n=$(head -101 "$work/trace.csv" | wc -c)
head -c $((n - 4)) "$work/trace.csv" > "$work/torn.csv"
out=$("$REPORT" --trace "$work/torn.csv" -o "$work/torn-t" 2>&1); rc=$?
[ "$rc" -eq 0 ] && echo "$out" | grep -q "last row skipped" &&
    grep -q '<td>trace rows</td><td>99</td>' "$work/torn-t/index.html" &&
    pass "a torn trace: 99 whole rows ('$(echo "$out" | head -1)')" ||
    fail "a torn trace: exit $rc, '$out'"
head -c 1002 "$work/r.pcapng" > "$work/torn.pcapng"     # as a full disk leaves it
out=$("$REPORT" --pcap "$work/torn.pcapng" -o "$work/torn" 2>&1); rc=$?
[ "$rc" -eq 0 ] && echo "$out" | grep -q "torn last block" \
    && pass "a torn capture: its whole blocks reported ('$(echo "$out" | head -1)')" \
    || fail "a torn capture: exit $rc, '$out'"
head -c 64 /dev/zero > "$work/zero.pcapng"
out=$("$REPORT" --pcap "$work/zero.pcapng" -o "$work/zero" 2>&1); rc=$?
[ "$rc" -eq 1 ] && echo "$out" | grep -q "not a pcapng file" && pass "not a capture: exit 1, '$out'" \
    || fail "not a capture: exit $rc, '$out'"

echo "--- 4. a one-frame spike and the decimation"
/usr/bin/python3 "$CHECK" spike "$work/trace.csv" || fail "the spike checks"

[ "$FAILS" -eq 0 ] && { echo "all checks passed"; exit 0; }
echo "$FAILS check(s) failed"
exit 1
