#!/bin/bash
# alert_whole - an alert's detail is never cut (issue 26): the headless
# console's alert line and the DX record carry the whole detail of the
# issue's example (once cut at 47 characters: "(DIST32 holds [-26843").
set -euo pipefail
: "${INS_BIN:?}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cd "$tmp"
printf 'DX ON a.csv\nFAULT VEL_INT_NORTH = 300000000\n' |
    "$INS_BIN" --headless --virtual-time --duration 1 --quiet --gmt 10:00:00 >out 2>err \
    || fail "exit status $?"
d='VEL_INT_NORTH = 300000000 \(DIST32 holds \[-268435456, 268435456\)\)'
grep -Eq "^10:00:00\.[0-9]{3} ALERT Invalid Fault Request: $d\$" out || { cat out; fail "console line"; }
grep -Eq "^10:00:00\.[0-9]{3},[0-9.]+,ALERT,Invalid Fault Request,\"$d\"\$" a.csv \
    || { cat a.csv; fail "DX record"; }
echo "PASS alert_whole"
