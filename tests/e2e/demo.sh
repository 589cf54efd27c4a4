#!/usr/bin/env bash
# e2e: the README's run command, tools/ins-demo (the INS with ecsim attached
# over a pty), without a terminal, so the INS runs headless:
#  1. --duration 4: exit status 0, and ecsim's summary shows the link
#     enabled and both messages flowing with no error;
#     The ship is under way (the voyage: a parameter file off Cape Henry
#     and a script): the trace starts at 36.93 N 75.95 W at 16 kt, the
#     script's first turn began (the course moves), no command was refused;
#     at the end the report is made (tools/ins-report, when /usr/bin/python3
#     has matplotlib) and its path printed: index.html with its figures;
#  2. no --duration, SIGTERM to ins-demo after 3 s (as when its terminal
#     closes): it stops the INS, prints ecsim's summary and leaves no ecsim
#     running;
#  3. --stopped: the INS's own start (latitude 0, stopped), no report.
set -uo pipefail
: "${INS_BUILD_DIR:?INS_BUILD_DIR is not set (run through ctest)}"
: "${INS_SOURCE_DIR:?INS_SOURCE_DIR is not set (run through ctest)}"
DEMO="$INS_BUILD_DIR/tools/ins-demo"
work=$(mktemp -d)
FAILS=0
fail() { echo "FAIL: $*"; FAILS=$((FAILS + 1)); }
pass() { echo "ok: $*"; }
cleanup() {
    pkill -f "$work" 2>/dev/null
    [ "$FAILS" -eq 0 ] && rm -rf "$work" || echo "(files kept in $work)"
}
trap cleanup EXIT

# the demo's own directory, from its last line ("full summary and logs in D")
demo_dir() { sed -n 's/.*full summary and logs in \(.*\)$/\1/p' "$1" | tail -1; }
# key FILE KEY: a key=value of ecsim's summary
key() { sed -n "s/^$2=//p" "$1" | tail -1; }

echo "--- ins-demo --duration 9"
TMPDIR=$work "$DEMO" --duration 9 --no-progress </dev/null >"$work/a.out" 2>&1
rc=$?
[ "$rc" -eq 0 ] && pass "exit status 0" || { fail "exit status $rc"; tail -20 "$work/a.out"; }
d=$(demo_dir "$work/a.out")
if [ -n "$d" ] && [ -f "$d/ecsim.summary" ]; then
    s="$d/ecsim.summary"
    [ "$(key "$s" enabled)" = "1" ] && pass "ecsim: link enabled" || fail "ecsim: link not enabled"
    a=$(key "$s" att_msgs)
    n=$(key "$s" nav_msgs)
    # about 8.9 s selected: 144 attitude and 9 navigation messages
    [ "${a:-0}" -ge 130 ] && pass "ecsim: $a attitude messages (>= 130)" \
        || fail "ecsim: ${a:-no} attitude messages, want >= 130"
    [ "${n:-0}" -ge 8 ] && pass "ecsim: $n navigation messages (>= 8)" \
        || fail "ecsim: ${n:-no} navigation messages, want >= 8"
    for k in naks_sent naks_received link_errors invalid_msgs range_errors; do
        [ "$(key "$s" $k)" = "0" ] && pass "ecsim: $k = 0" || fail "ecsim: $k = $(key "$s" $k)"
    done
else
    fail "no ecsim summary (demo directory '${d}')"
fi
grep -q "ins-demo: ecsim's summary" "$work/a.out" && pass "the summary was printed" \
    || fail "ins-demo printed no summary"
# the voyage: trace columns t, latitude, longitude, speed, course
tcol() { awk -F, -v c="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == c) k = i; next }
                            { v = $k } NR == 2 { print $k; exit }' "$1"; }
tlast() { awk -F, -v c="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == c) k = i; next }
                             { v = $k } END { print v }' "$1"; }
cmp -s "$d/voyage.params" "$INS_SOURCE_DIR/docs/voyage.params" &&
    cmp -s "$d/voyage.script" "$INS_SOURCE_DIR/docs/voyage.script" &&
    pass "the voyage written is docs/voyage.params and docs/voyage.script" ||
    fail "the demo's voyage differs from docs/voyage.params, docs/voyage.script"
tr="$d/trace.csv"
if [ -s "$tr" ]; then
    [ "$(tcol "$tr" latitude)" = "36.93" ] && [ "$(tcol "$tr" longitude)" = "-75.95" ] \
        && pass "under way off Cape Henry: $(tcol "$tr" latitude) $(tcol "$tr" longitude)" \
        || fail "start position $(tcol "$tr" latitude) $(tcol "$tr" longitude), want 36.93 -75.95"
    [ "$(tcol "$tr" speed)" = "16" ] && pass "speed 16 kt from the start" \
        || fail "start speed $(tcol "$tr" speed), want 16"
    c=$(tlast "$tr" course)
    awk -v c="$c" 'BEGIN { exit !(c > 80.5 && c < 135) }' && pass "the script's turn: course $c at the end" \
        || fail "course $c at the end: the turn at 6 s did not run"
else
    fail "no trace in $d"
fi
grep -q ',ALERT,Invalid' "$d/demo.csv" && fail "a command of the voyage was refused: $(grep ',ALERT,Invalid' "$d/demo.csv")" \
    || pass "no command of the voyage refused (DX $(($(wc -l < "$d/demo.csv") - 1)) records)"
if /usr/bin/python3 -c 'import matplotlib' 2>/dev/null; then
    r=$(sed -n 's/^ins-demo: report: //p' "$work/a.out")
    [ -n "$r" ] && [ -s "$r" ] && [ "$(grep -o '<figure id=' "$r" | wc -l)" -ge 7 ] \
        && pass "the report: $r, $(grep -o '<figure id=' "$r" | wc -l) figures" \
        || { fail "no report printed or written ('$r')"; grep "ins-demo: .*report" "$work/a.out"; }
else
    grep -q "ins-demo: no report" "$work/a.out" && pass "no matplotlib: 'no report' said" \
        || fail "no matplotlib and no word about the report"
fi

echo "--- SIGTERM to ins-demo"
TMPDIR=$work "$DEMO" --no-progress </dev/null >"$work/b.out" 2>&1 &
pid=$!
sleep 3
kill -TERM "$pid"
for _ in $(seq 1 100); do
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
done
if kill -0 "$pid" 2>/dev/null; then
    fail "ins-demo still running 10 s after SIGTERM"
    kill -9 "$pid"
fi
wait "$pid"
grep -q "ins-demo: ecsim's summary" "$work/b.out" && pass "the summary was printed" \
    || { fail "ins-demo printed no summary"; tail -20 "$work/b.out"; }
d=$(demo_dir "$work/b.out")
[ -n "$d" ] && [ "$(key "$d/ecsim.summary" enabled)" = "1" ] && pass "ecsim: link was enabled" \
    || fail "ecsim: no enabled link in its summary"

echo "--- ins-demo --stopped"
TMPDIR=$work "$DEMO" --stopped --duration 2 --no-progress </dev/null >"$work/c.out" 2>&1
rc=$?
[ "$rc" -eq 0 ] && pass "--stopped: exit 0" || fail "--stopped: exit $rc"
d=$(demo_dir "$work/c.out")
[ -n "$d" ] && [ ! -e "$d/trace.csv" ] && ! grep -q "report" "$work/c.out" \
    && pass "--stopped: no voyage, no report" || fail "--stopped still made a voyage or report"
left=$(pgrep -f "$work" | tr '\n' ' ')
[ -z "$left" ] && pass "no ecsim or INS left running" || fail "still running: $left"

[ "$FAILS" -eq 0 ] && { echo "all checks passed"; exit 0; }
echo "$FAILS check(s) failed"
exit 1
