#!/bin/bash
# explain - the programs explain themselves (issue 26): --version (git
# describe of the build, or "<version>-nogit"), -h/--help on ins, ecsim and
# insmon (exit 0, on stdout); a wrong option or a missing value is ONE
# line on stderr naming it with "try --help" (exit 2); --link names what
# it accepts; HELP and "did you mean" over the line console.
set -euo pipefail
: "${INS_BIN:?}" "${INS_BUILD_DIR:?}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
ecsim=$INS_BUILD_DIR/tools/ecsim
insmon=$INS_BUILD_DIR/tools/insmon
for p in "$INS_BIN" "$ecsim" "$insmon"; do
    n=$(basename "$p")
    v=$("$p" --version) || fail "$n --version: exit $?"
    [[ $v =~ ^$n\ [0-9a-zA-Z._+-]+$ ]] || fail "$n --version: '$v'"
    for h in -h --help; do
        "$p" $h >"$tmp/h" 2>"$tmp/e" || fail "$n $h: exit $?"
        grep -q "^usage: $n " "$tmp/h" || fail "$n $h: no usage on stdout"
        grep -q -- '--version' "$tmp/h" || fail "$n $h: no --version"
        [[ ! -s $tmp/e ]] || fail "$n $h: stderr"
    done
    for bad in --bogus -x; do
        st=0
        "$p" $bad >"$tmp/o" 2>"$tmp/e" || st=$?
        (( st == 2 )) || fail "$n $bad: exit $st, want 2"
        [[ $(wc -l <"$tmp/e") == 1 ]] || { cat "$tmp/e"; fail "$n $bad: not one line"; }
        grep -qx "$n: unknown option '$bad'; try --help" "$tmp/e" || { cat "$tmp/e"; fail "$n $bad"; }
    done
done
st=0; "$INS_BIN" --script 2>"$tmp/e" || st=$?
(( st == 2 )) && grep -qx "ins: a value is missing after '--script'; try --help" "$tmp/e" \
    || { cat "$tmp/e"; fail "missing value"; }
st=0; "$INS_BIN" --link tcp:1234 2>"$tmp/e" || st=$?
(( st == 2 )) && grep -qx "ins: --link tcp:1234: wants pty:PATH, fifo:DIR or none" "$tmp/e" \
    || { cat "$tmp/e"; fail "ins --link"; }
st=0; "$ecsim" --link tcp:1234 2>"$tmp/e" || st=$?
(( st == 2 )) && grep -qx "ecsim: --link tcp:1234: wants pty:PATH or fifo:DIR" "$tmp/e" \
    || { cat "$tmp/e"; fail "ecsim --link"; }
# HELP and the suggestions over the line console
printf 'HELP\nHELP TURN\nTRUN TO PORT AT 1 UNTIL COURSE 10\nSET ROL_AMP = 3\n' |
    "$INS_BIN" --headless --virtual-time --duration 1 --quiet >"$tmp/o" 2>/dev/null
for want in ' commands: SET FAULT SHOW ENTER CANCEL DX TURN$' \
            ' INCREASE DECREASE RESET GYRO RESUME QUIT; HELP <word>$' \
            ' TURN TO PORT\|STARBOARD AT <deg/s> UNTIL COURSE <deg>$' \
            'ALERT Invalid Entry: TRUN TO PORT AT 1 UNTIL \(did you mean TURN\?\)$' \
            'ALERT Invalid Set Parameter Change Request: ROL_AMP \(unknown, did you mean ROLL_AMP\?\)$'; do
    grep -Eq "$want" "$tmp/o" || { cat "$tmp/o"; fail "no /$want/"; }
done
echo "PASS explain"
