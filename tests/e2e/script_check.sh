#!/bin/bash
# script_check - ins --script checks every line at load (docs/console.md 8):
# a bad command stops the start (exit status 2) naming the file, the line and
# the reason, and nothing runs; a line the INS refuses as it runs gives exit
# status 6 at the end, or 0 with --script-lenient; a good script exits 0.
set -euo pipefail
: "${INS_BIN:?}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cd "$tmp"
run() { # expected status, then the options
    local want=$1 st=0
    shift
    "$INS_BIN" --headless --virtual-time --duration 3 --quiet "$@" >out 2>err </dev/null || st=$?
    (( st == want )) || { cat out err; fail "$* : exit status $st, want $want"; }
}
printf '# the issue'"'"'s typo\n@0.5 SET ROLL_AMP = 5\n@1 SETT ROLL_AMP = 5\n' >typo.txt
run 2 --script typo.txt
grep -qx 'ins: typo.txt:3: Invalid Set Parameter Change Request: TROLL_AMP (unknown, did you mean ROLL_AMP?)' err \
    || { cat err; fail "typo: the reason"; }
[[ ! -s out ]] || { cat out; fail "typo: the INS started"; }
printf '@1 TURN TO PORT AT 3 UNTIL COURSE 10\n' >rate.txt
run 2 --script rate.txt
grep -qx 'ins: rate.txt:1: Invalid Turn Command: RATE = 3 (not in (0, 2\] deg/s)' err \
    || { cat err; fail "rate: the reason"; }
printf '@x ENTER\n' >time.txt
run 2 --script time.txt
grep -qx 'ins: time.txt:1: time must be a number of seconds >= 0' err || { cat err; fail "time"; }
# refused as it runs: ENTER with nothing staged
printf '@1 ENTER\n@1.5 SET ROLL_AMP = 5\n@2 ENTER\n' >state.txt
run 6 --script state.txt
grep -q 'ALERT Invalid Enter Command: nothing staged' out || { cat out; fail "no alert"; }
grep -q 'Parameter Changes Completed' out || { cat out; fail "the script stopped at the refusal"; }
grep -qx 'ins: state.txt: the INS refused 1 line as it ran (the first: ENTER); exit status 6 (--script-lenient: 0)' err \
    || { cat err; fail "state: the message"; }
run 0 --script state.txt --script-lenient
grep -q 'the INS refused 1 line as it ran (the first: ENTER)$' err || { cat err; fail "lenient"; }
printf '@1 SET ROLL_AMP = 5\n@1 ENTER\n@2 SHOW ROLL_AMP\n' >good.txt
run 0 --script good.txt
grep -q 'ROLL_AMP = 5' out || { cat out; fail "good: no SHOW reply"; }
! grep -q 'the INS refused' err || { cat err; fail "good: a refusal"; }
echo "PASS script_check"
