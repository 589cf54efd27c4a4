#!/bin/bash
# bit_console - an initial BIT failure without --ignore-bit on a terminal
# (operator.md 6: the simulation does not start, the console and the failed
# alerts remain available). ins_bitfault_register runs in a tmux pane:
#   1. the curses screen: the alert displayed, the status area saying the
#      simulation is stopped by the BIT failure, the frames not running
#      (GMT stays), a command refused, ESC removing the alert, QUIT -> 4;
#   2. the same screen ended by SIGTERM -> 4;
#   3. headless on a terminal: the alert and the STOPPED line, a refusal,
#      a QUIT written oddly (case, blanks) accepted -> 4;
#   4. headless on a terminal ended by the end of input (^D) -> 4, and by
#      SIGINT -> 4;
#   5. headless with stdin not a terminal: the alert, exit 4 at once.
set -euo pipefail
: "${INS_BUILD_DIR:?}"
command -v tmux >/dev/null || { echo "tmux is not installed"; exit 1; }
bin="$INS_BUILD_DIR/ins_bitfault_register"
[[ -x $bin ]] || { echo "FAIL: $bin not built"; exit 1; }

tmp=$(mktemp -d)
n=0
sock="ins-bit-$$-$n"     # one tmux server per run of the program
cleanup() {
    tmux -L "$sock" kill-server 2>/dev/null || true
    rm -rf "$tmp"
}
trap cleanup EXIT

screen() { tmux -L "$sock" capture-pane -t ins -p -J; }   # -J: wrapped lines joined
fail() {
    echo "FAIL: $*"
    echo "---- screen ----"
    screen 2>/dev/null || true
    echo "----------------"
    exit 1
}
wait_for() {     # wait (up to 10 s) until the pane shows the pattern (grep -E)
    local i
    for i in $(seq 1 100); do
        screen | grep -Eq -- "$1" && return 0
        sleep 0.1
    done
    fail "the screen never showed /$1/"
}
typeline() {
    tmux -L "$sock" send-keys -t ins -l -- "$1"
    tmux -L "$sock" send-keys -t ins Enter
}
# start ARGS...: ins_bitfault_register in a fresh 80 x 24 pane; its exit
# status goes to $tmp/exit, its pid to $tmp/pid
start() {
    rm -f "$tmp/exit" "$tmp/pid"
    tmux -L "$sock" kill-server 2>/dev/null || true
    n=$((n + 1))
    sock="ins-bit-$$-$n"
    tmux -L "$sock" -f /dev/null new-session -d -s ins -x 80 -y 24 \
        "cd '$tmp' && echo \$\$ > '$tmp/pid' && TERM=screen exec bash -c '\"$bin\" --gmt 12:00:00 $* 2>\"$tmp/err\"; echo \$? > \"$tmp/exit\"; sleep 60'"
}
# ended WANT: the program ended (within 10 s) with status WANT
ended() {
    local i
    for i in $(seq 1 100); do
        [[ -f $tmp/exit ]] && break
        sleep 0.1
    done
    [[ -f $tmp/exit ]] || fail "the program did not end"
    [[ $(cat "$tmp/exit") == "$1" ]] || fail "exit status $(cat "$tmp/exit"), want $1"
}
# the ins process itself (the child of the pane's bash)
ins_pid() { pgrep -P "$(cat "$tmp/pid")" -x "$(basename "$bin" | cut -c1-15)"; }

# 1. the screen
start ""
wait_for '^-- INPUT'
wait_for '^GMT 12:00:00\.000   SIMULATION STOPPED'
screen | grep -q '^Initial BIT failed (BIT_WORD 0x8001)' || fail "the reason is not shown"
screen | grep -q 'QUIT ends the program' || fail "the way out is not shown"
screen | grep -q -- '--ignore-bit' || fail "the override is not named"
screen | grep -Eq '^12:00:00\.000  Initial Bit Register Test Failure +0 PENDING' ||
    fail "the failed test's alert is not displayed"
sleep 1.2
screen | grep -q '^GMT 12:00:00\.000   SIMULATION STOPPED' || fail "the clock moved: frames ran"
typeline "SET ROLL_AMP = 5"
wait_for '^refused: the simulation is stopped, only QUIT is accepted'
tmux -L "$sock" send-keys -t ins Escape
wait_for '^no alert'
typeline "QUIT"
ended 4
grep -q 'initial BIT failed; --ignore-bit starts anyway' "$tmp/err" || fail "no message on stderr"
echo "ok: the screen, a refusal, ESC, QUIT -> 4"

# 2. SIGTERM ends the stopped screen with status 4
start ""
wait_for 'SIMULATION STOPPED'
kill -TERM "$(ins_pid)"
ended 4
echo "ok: SIGTERM -> 4"

# 3. headless on a terminal: lines; a refusal; QUIT in the language's form
start "--headless"
wait_for '^12:00:00\.000 ALERT Initial Bit Register Test Failure$'
wait_for '^12:00:00\.000 SIMULATION STOPPED: Initial BIT failed \(BIT_WORD 0x8001\)\. Commands are refused; QUIT ends the program\.'
typeline "DX ON x.csv"
wait_for '^12:00:00\.000 refused: the simulation is stopped, only QUIT is accepted$'
tmux -L "$sock" send-keys -t ins Escape Enter
wait_for '^12:00:00\.000 ESC: Initial Bit Register Test Failure removed, 0 pending$'
typeline "q u I t"
ended 4
[[ ! -e $tmp/x.csv ]] || fail "a refused DX ON created a file"
echo "ok: headless on a terminal, a refusal, ESC, 'q u I t' -> 4"

# 4. headless on a terminal: the end of input, and SIGINT
start "--headless"
wait_for 'SIMULATION STOPPED'
tmux -L "$sock" send-keys -t ins C-d
ended 4
echo "ok: end of input (^D) -> 4"
start "--headless"
wait_for 'SIMULATION STOPPED'
kill -INT "$(ins_pid)"
ended 4
echo "ok: SIGINT -> 4"

# 5. headless, stdin not a terminal: nobody to answer, exit at once
# (a FIFO held open here: a pipe that never ends and never says QUIT)
mkfifo "$tmp/fifo"
exec 3<>"$tmp/fifo"
set +e
timeout 10 "$bin" --gmt 12:00:00 <&3 >"$tmp/pipe.out" 2>"$tmp/pipe.err"
rc=$?
set -e
exec 3>&-
[[ $rc == 4 ]] || fail "stdin a pipe: exit $rc, want 4 at once"
grep -qx '12:00:00.000 ALERT Initial Bit Register Test Failure' "$tmp/pipe.out" ||
    fail "stdin a pipe: no alert line"
echo "ok: stdin a pipe -> the alert, 4 at once"
echo "bit_console: ok"
