#!/usr/bin/env bash
# e2e: the README's run command, tools/ins-demo (the INS with ecsim attached
# over a pty), without a terminal, so the INS runs headless:
#  1. --duration 4: exit status 0, and ecsim's summary shows the link
#     enabled and both messages flowing with no error;
#  2. no --duration, SIGTERM to ins-demo after 3 s (as when its terminal
#     closes): it stops the INS, prints ecsim's summary and leaves no ecsim
#     running.
set -uo pipefail
: "${INS_BUILD_DIR:?INS_BUILD_DIR is not set (run through ctest)}"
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

echo "--- ins-demo --duration 4"
TMPDIR=$work "$DEMO" --duration 4 --no-progress </dev/null >"$work/a.out" 2>&1
rc=$?
[ "$rc" -eq 0 ] && pass "exit status 0" || { fail "exit status $rc"; tail -20 "$work/a.out"; }
d=$(demo_dir "$work/a.out")
if [ -n "$d" ] && [ -f "$d/ecsim.summary" ]; then
    s="$d/ecsim.summary"
    [ "$(key "$s" enabled)" = "1" ] && pass "ecsim: link enabled" || fail "ecsim: link not enabled"
    a=$(key "$s" att_msgs)
    n=$(key "$s" nav_msgs)
    # about 3.9 s selected: 63 attitude and 4 navigation messages
    [ "${a:-0}" -ge 55 ] && pass "ecsim: $a attitude messages (>= 55)" \
        || fail "ecsim: ${a:-no} attitude messages, want >= 55"
    [ "${n:-0}" -ge 3 ] && pass "ecsim: $n navigation messages (>= 3)" \
        || fail "ecsim: ${n:-no} navigation messages, want >= 3"
    for k in naks_sent naks_received link_errors invalid_msgs range_errors; do
        [ "$(key "$s" $k)" = "0" ] && pass "ecsim: $k = 0" || fail "ecsim: $k = $(key "$s" $k)"
    done
else
    fail "no ecsim summary (demo directory '${d}')"
fi
grep -q "ins-demo: ecsim's summary" "$work/a.out" && pass "the summary was printed" \
    || fail "ins-demo printed no summary"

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
left=$(pgrep -f "$work" | tr '\n' ' ')
[ -z "$left" ] && pass "no ecsim or INS left running" || fail "still running: $left"

[ "$FAILS" -eq 0 ] && { echo "all checks passed"; exit 0; }
echo "$FAILS check(s) failed"
exit 1
