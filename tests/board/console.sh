#!/bin/bash
# The board's operator console on UART0 (line mode): typed lines are echoed
# and go to the frame's command task (ins_submit_line); a bad line raises
# Invalid Entry, a turn command turns the ship (the 1 s status lines show
# the course), QUIT stops the simulation.
here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
run_console() {   # run_console INPUT OUT ARGS
    printf "$1" | timeout 120 "$QEMU" -M mps2-an385 -nodefaults -nic none -display none \
        -icount "$BOARD_ICOUNT" -semihosting-config enable=on,target=native \
        -serial stdio -serial null -kernel "$INS_ELF" -append "$3" 2>/dev/null |
        tr -d '\r' >"$2"
    qemu_rc=${PIPESTATUS[1]}
}
run_console 'FOO\r\nturn to starboard at 2 until course 50\r' "$tmp/turn" \
    "--duration 5 --gmt 12:00:00 --params $here/motion.params"
check "ran 5 s (exit $qemu_rc)" test "$qemu_rc" -eq 0
check "the typed lines are echoed" grep -qx "turn to starboard at 2 until course 50" "$tmp/turn"
check "a bad line raises Invalid Entry" grep -qx "12:00:00.000 ALERT Invalid Entry (FOO)" "$tmp/turn"
grep " t=" "$tmp/turn"
check "the ship turned from 45 to 50 degrees" \
    bash -c "grep ' t=' '$tmp/turn' | head -1 | grep -q ' crs 45.00 ' &&
             grep ' t=' '$tmp/turn' | tail -1 | grep -q ' crs 50.00 '"

run_console 'QUIT\r' "$tmp/quit" "--duration 600 --gmt 12:00:00 --quiet"
check "QUIT stops the board (exit $qemu_rc)" test "$qemu_rc" -eq 0
check "long before 600 s" grep -Eq "^executive: [0-9]{1,3} frames" "$tmp/quit"
finish
