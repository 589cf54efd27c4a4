#!/bin/bash
# verdict - ecsim and insmon say pass plainly (issue 26): with no
# --duration they end when the INS ends its run; ecsim's last line is
# `ecsim: ok` (exit 0), insmon's last line on stderr `insmon: ok`; a link
# that never appears is `ecsim: FAILED: the link never appeared` (exit 1).
set -euo pipefail
: "${INS_BIN:?}" "${INS_BUILD_DIR:?}"
ECSIM=$INS_BUILD_DIR/tools/ecsim
INSMON=$INS_BUILD_DIR/tools/insmon
tmp=$(mktemp -d)
pids=()
trap 'kill "${pids[@]}" 2>/dev/null || true; rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
wait_path() { for _ in $(seq 100); do [[ -e $1 ]] && return 0; sleep 0.05; done; return 1; }
cd "$tmp"
# the INS runs 6 s; insmon between; ecsim without --duration
"$INS_BIN" --link "pty:$tmp/ins.pty" --headless --quiet --duration 6 </dev/null >ins.out 2>ins.err &
ins=$!
pids+=("$ins")
wait_path "$tmp/ins.pty" || fail "no INS pty"
"$INSMON" --ins "$tmp/ins.pty" --ec "$tmp/ec.pty" --log mon.log 2>mon.err &
mon=$!
pids+=("$mon")
wait_path "$tmp/ec.pty" || fail "no EC pty from insmon"
st=0
timeout 30 "$ECSIM" --link "pty:$tmp/ec.pty" --quiet >ec.out 2>ec.err || st=$?
wait "$ins" || fail "ins exit status $?"
mst=0
timeout 10 tail --pid="$mon" -f /dev/null || true
wait "$mon" || mst=$?
(( st == 0 )) || { tail -5 ec.out; cat ec.err; fail "ecsim exit status $st"; }
[[ $(tail -1 ec.out) == "ecsim: ok" ]] || { tail -5 ec.out; fail "ecsim's last line"; }
grep -qx 'ecsim: the INS went away: the session ended' ec.out || fail "ecsim: no end of session"
grep -q '^startup_timeouts=' ec.out || fail "no startup_timeouts key"
(( mst == 0 )) || { cat mon.err; fail "insmon exit status $mst"; }
[[ $(tail -1 mon.err) == "insmon: ok" ]] || { cat mon.err; fail "insmon's last line"; }
grep -q 'the INS side closed: the session ended' mon.err || fail "insmon: no end of session"
st=0
"$ECSIM" --link "pty:$tmp/nope.pty" --connect-timeout 0.2 >nope.out 2>/dev/null || st=$?
(( st == 1 )) && [[ $(tail -1 nope.out) == "ecsim: FAILED: the link never appeared" ]] \
    || { cat nope.out; fail "a missing link: status $st"; }
echo "PASS verdict"
