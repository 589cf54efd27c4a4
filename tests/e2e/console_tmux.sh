#!/bin/bash
# console_tmux - the curses console on a real terminal: ins runs in a tmux
# pane (80 x 24), keys go in with send-keys, the screen comes back with
# capture-pane. Checks the four areas, a SET / ENTER round trip, a turn
# seen in the status area, an alert shown and ESC, SHOW, DX ON and its
# file, a too-small terminal and back, and QUIT.
set -euo pipefail
: "${INS_BIN:?}"
command -v tmux >/dev/null || { echo "tmux is not installed"; exit 1; }

tmp=$(mktemp -d)
sock="ins-e2e-$$"
cleanup() {
    tmux -L "$sock" kill-server 2>/dev/null || true
    rm -rf "$tmp"
}
trap cleanup EXIT

fail() {
    echo "FAIL: $*"
    echo "---- screen ----"
    tmux -L "$sock" capture-pane -t ins -p 2>/dev/null || true
    echo "----------------"
    exit 1
}

screen() { tmux -L "$sock" capture-pane -t ins -p; }

# wait (up to 10 s) until the screen shows the pattern (grep -E)
wait_for() {
    local pat=$1 i
    for i in $(seq 1 100); do
        if screen | grep -Eq -- "$pat"; then
            return 0
        fi
        sleep 0.1
    done
    fail "the screen never showed /$pat/"
}

# row n (1-based) of the screen
row() { screen | sed -n "${1}p"; }

typeline() {
    tmux -L "$sock" send-keys -t ins -l -- "$1"
    tmux -L "$sock" send-keys -t ins Enter
}

tmux -L "$sock" -f /dev/null new-session -d -s ins -x 80 -y 24 \
    "cd '$tmp' && TERM=screen '$INS_BIN' --gmt 12:00:00 --sea-state 5 --duration 120 --dx-dir '$tmp'; echo \$? > '$tmp/exit'; sleep 60"

# the four areas
wait_for '^-- INPUT'
wait_for '^GMT 12:00:0[0-9]\.[0-9]{3}   TGR 12:00:00\.000'
screen | grep -q '^HEADING ' || fail "no heading in the status area"
screen | grep -q '^ROLL ' || fail "no roll in the status area"
screen | grep -q '^VEL INTEGRAL' || fail "no velocity integrals in the status area"
screen | grep -q '^-- ALERT' || fail "no alert area"
screen | grep -q '^-- DX / INTERFACE' || fail "no DX and interface area"
screen | grep -q '^DX OFF' || fail "DX not shown OFF"
screen | grep -q '^LINK DOWN' || fail "link state not shown"
[[ $(row 14) == ">"* ]] || fail "input line not on row 14"
[[ $(row 17) == 12:00:00.000*"Initial Bit Test Successful"*"1 PENDING"* ]] ||
    fail "the start-up alert is not displayed"

# SET / ENTER round trip
typeline "SET ROLL_AMP = 10"
wait_for 'ROLL_AMP = 10 staged \(ENTER applies\)'
wait_for 'STAGED 1 SET 0 FAULT'
typeline "ENTER"
wait_for 'Initial Bit Test Successful +2 PENDING'
wait_for 'STAGED none'
typeline "show roll_amp"
wait_for '^ROLL_AMP = 10 DEG'

# ESC: the next alert in priority order, the displayed one removed
tmux -L "$sock" send-keys -t ins Escape
wait_for 'Parameter Initialization Complete +1 PENDING'
tmux -L "$sock" send-keys -t ins Escape
wait_for 'Parameter Changes Completed +0 PENDING'
[[ $(row 18) == *"1 parameter"* ]] || fail "alert detail not shown"

# an invalid command raises its alert (shown at once: none displayed after ESC)
tmux -L "$sock" send-keys -t ins Escape
wait_for '^no alert'
typeline "TURN TO PORT AT 5 UNTIL COURSE 10"
wait_for 'Invalid Turn Command +0 PENDING'
[[ $(row 18) == *"RATE = 5"* ]] || fail "the reason of the rejection is not shown"

# a turn: the status area shows it and the course moves
typeline "TURN TO STARBOARD AT 1 UNTIL COURSE 90"
wait_for '^TURN +TO STARBOARD AT 1\.000 deg/s UNTIL COURSE 90\.000'
c1=$(screen | sed -n 's/.*COURSE *\([0-9.]*\) deg.*/\1/p' | head -1)
sleep 2.5
c2=$(screen | sed -n 's/.*COURSE *\([0-9.]*\) deg.*/\1/p' | head -1)
awk -v a="$c1" -v b="$c2" 'BEGIN { exit !(b > a + 0.5) }' ||
    fail "the course did not move ($c1 -> $c2)"

# DX on: the area shows it, the file appears in the DX directory
typeline "DX ON Tmux.CSV"
wait_for '^DX ON +file tmux\.csv'
[[ -f "$tmp/tmux.csv" ]] || fail "no DX file tmux.csv"

# SHOW ALL and RESUME
typeline "SHOW ALL"
wait_for '^ALL PARAMETERS'
screen | grep -q 'ROLL_AMP *10 DEG' || fail "SHOW ALL lacks ROLL_AMP = 10"
typeline "RESUME"
wait_for '^GMT 12:'

# a smaller terminal: a message; back to 80 x 24: the layout again
tmux -L "$sock" resize-window -t ins -x 60 -y 20
wait_for 'Terminal too small'
tmux -L "$sock" resize-window -t ins -x 80 -y 24
wait_for '^-- INPUT'

# QUIT ends the program, exit status 0, the DX file closed
typeline "DX OFF"
wait_for '^DX OFF +last file tmux\.csv'
typeline "QUIT"
for i in $(seq 1 100); do
    [[ -f "$tmp/exit" ]] && break
    sleep 0.1
done
[[ -f "$tmp/exit" ]] || fail "QUIT did not end the program"
[[ $(cat "$tmp/exit") == 0 ]] || fail "exit status $(cat "$tmp/exit")"
head -1 "$tmp/tmux.csv" | grep -qx 'gmt,sim_time_s,event,name,value' || fail "DX header"
grep -q ',DATASET,defaults,5$' "$tmp/tmux.csv" || fail "no DATASET record"
grep -q ',COMMS,,DOWN$' "$tmp/tmux.csv" || fail "no COMMS record"
echo "console_tmux: ok"
