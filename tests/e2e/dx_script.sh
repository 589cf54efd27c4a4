#!/bin/bash
# dx_script - the README scenario: a turn and a speed change at sea state 5
# with DX on, in virtual time. Checks the DX file (header, DATASET with the
# parameter file's name, PARAM at the ENTER, COMMS, alerts) and the end state.
set -euo pipefail
: "${INS_BIN:?}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
need() { grep -Eq -- "$1" "$2" || { echo "---- $2"; cat "$2"; fail "no /$1/ in $2"; }; }

cat >"$tmp/scenario.par" <<'PAR'
# sea state 5, a ship under way
SEA_STATE = 5
SPEED = 10
LATITUDE = 36.95
LONGITUDE = -76.33
PAR
cat >"$tmp/scenario.txt" <<'SCRIPT'
@0     DX ON scenario.csv
@1     SET ROLL_AMP = 10
@1     ENTER
@2     TURN TO STARBOARD AT 1 UNTIL COURSE 90
@5     INCREASE SPEED TO 20 IN 1
@100   DX OFF
SCRIPT
cd "$tmp"
"$INS_BIN" --params scenario.par --headless --virtual-time --duration 120 \
    --script scenario.txt --dx-dir "$tmp" --gmt 09:00:00 >out 2>err || fail "exit status $?"
f=scenario.csv
[[ -f $f ]] || fail "no DX file"
head -1 $f | grep -qx 'gmt,sim_time_s,event,name,value' || fail "header"
need '^09:00:00\.000,0\.000,DATASET,scenario\.par,5$' $f
need '^09:00:00\.000,0\.000,COMMS,,DOWN$' $f
need '^09:00:01\.001,1\.001,PARAM,ROLL_AMP,10$' $f
need '^09:00:01\.001,1\.001,ALERT,Parameter Changes Completed,1 parameter$' $f
lines=$(wc -l <$f)
(( lines == 5 )) || { cat $f; fail "expected 5 lines, got $lines"; }
# the end: course 90 reached, speed 20 reached
need 't=120\.00 hdg [0-9.]+ crs 90\.00 spd 20\.00 .* dx OFF status 0x05' out
need '^dx: .*/scenario\.csv, state OFF, 4 records written, 0 lost$' err
echo "dx_script: ok"
