#!/bin/bash
# The board's operator console on UART0: the host's console (src/console/con.c) in
# line mode, as the headless console prints it. Typed lines are echoed and
# go to the frame's command task; a bad line raises Invalid Entry; a turn
# turns the ship (the 1 s status lines show the course); SET / ENTER, SHOW,
# FAULT with their alerts and replies; ESC; DX files written on the host by
# semihosting (--dx-dir), with the open and write errors of the host
# ("Unable To Open DX File" with the host's reason; "DX Disk File Write
# Error" on /dev/full, its reason "I/O error": QEMU does not pass a failed
# write's errno on); QUIT stops the simulation.
here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
run_console() {   # run_console INPUT OUT ARGS
    qemu_run_input "$1" "$INS_ELF" "$2" null "$3"
}
mkdir "$tmp/dx"
run_console 'FOO\r\nturn to starboard at 2 until course 50\rDX ON Run1.CSV\rSET ROLL_AMP = 5\rENTER\rshow roll_amp\rFAULT HEADING = 360\r\033' \
    "$tmp/turn" "--duration 5 --gmt 12:00:00 --params $here/motion.params --dx-dir $tmp/dx"
check "ran 5 s (exit $qemu_rc)" test "$qemu_rc" -eq 0
check "the typed lines are echoed" grep -qx "turn to starboard at 2 until course 50" "$tmp/turn"
# (QEMU hands typed bytes over as its main loop runs: the frame a line
# reaches is not fixed, hence the times as patterns)
check "the console logs each line it submits" \
    grep -Eq "^12:00:00\.[0-9]{3} > turn to starboard at 2 until course 50$" "$tmp/turn"
check "a bad line raises Invalid Entry" \
    grep -Eq "^12:00:00\.[0-9]{3} ALERT Invalid Entry: FOO$" "$tmp/turn"
check "SET is staged" grep -Eq "^12:00:00\.[0-9]{3} ROLL_AMP = 5 staged \(ENTER applies\)$" "$tmp/turn"
check "ENTER applies it" \
    grep -Eq "^12:00:00\.[0-9]{3} ALERT Parameter Changes Completed: 1 parameter$" "$tmp/turn"
check "SHOW answers" grep -Eq "^12:00:00\.[0-9]{3} ROLL_AMP = 5 DEG$" "$tmp/turn"
check "a bad FAULT says why" grep -Eq \
    "^12:00:00\.[0-9]{3} ALERT Invalid Fault Request: HEADING = 360 \(BAM16u holds \[0, 360\)\)$" \
    "$tmp/turn"
check "ESC shows the next alert" \
    grep -Eq "^12:00:00\.[0-9]{3} ESC: Initial Bit Test Successful removed, [0-9]+ pending$" \
    "$tmp/turn"
check "DX ON acknowledged" grep -Eq "^12:00:00\.[0-9]{3} DX ON run1\.csv$" "$tmp/turn"
grep " t=" "$tmp/turn"
check "the status lines are the host's (link, dx, status, navigation mode)" \
    grep -Eq " t=1\.0[0-9] .* link DOWN dx ON status 0x[0-9A-F]{4} nav AIDED$" "$tmp/turn"
check "the ship turned from 45 to 50 degrees" \
    bash -c "grep ' t=' '$tmp/turn' | head -1 | grep -q ' crs 45.0[0-9] ' &&
             grep ' t=' '$tmp/turn' | tail -1 | grep -q ' crs 50.00 '"
check "the last status line (end)" grep -Eq " t=5\.00 .*\(end\)$" "$tmp/turn"
check "the console's summary" \
    grep -q "^console: uart0; lines submitted 7, refused 0; alerts raised 5," "$tmp/turn"
# the line console rings: BEL for 2 s at about four a second after an alert
bells=$(tr -cd '\a' <"$tmp/turn.raw" | wc -c)
check "the bell rang after the alerts ($bells BEL)" test "$bells" -ge 8
csv="$tmp/dx/run1.csv"
check "the DX file is on the host, named in lower case" test -s "$csv"
check "DX: header" bash -c "head -1 '$csv' | grep -qx 'gmt,sim_time_s,event,name,value'"
check "DX: the dataset and the link state first" bash -c \
    "sed -n 2p '$csv' | grep -qx '12:00:00.000,0.000,DATASET,$here/motion.params,5' &&
     sed -n 3p '$csv' | grep -qx '12:00:00.000,0.000,COMMS,,DOWN'"
check "DX: the parameter at its ENTER" \
    grep -Eq "^12:00:00\.[0-9]{3},0\.[0-9]{3},PARAM,ROLL_AMP,5$" "$csv"
check "DX: the alerts with their reasons" \
    grep -q ',ALERT,Invalid Fault Request,"HEADING = 360 (BAM16u holds \[0, 360))"$' "$csv"
check "dx: line at the end" grep -q "^dx: $tmp/dx/run1.csv, state OFF, [0-9]* records written, 0 lost" "$tmp/turn"

# DX errors: a directory that does not exist; a file on a full disk
run_console 'DX ON x.csv\r' "$tmp/nodir" "--duration 1 --gmt 12:00:00 --quiet --dx-dir $tmp/nope"
check "DX ON in a missing directory: Unable To Open DX File (exit $qemu_rc)" grep -Eq \
    "^12:00:00\.[0-9]{3} ALERT Unable To Open DX File: x\.csv: No such file or directory$" \
    "$tmp/nodir"
if [ -w /dev/full ]; then
    ln -s /dev/full "$tmp/dx/full.csv"
    run_console 'DX ON full.csv\r' "$tmp/full" "--duration 2 --gmt 12:00:00 --dx-dir $tmp/dx"
    check "DX on a full disk: DX Disk File Write Error (exit $qemu_rc)" grep -Eq \
        "^12:00:00\.[0-9]{3} ALERT DX Disk File Write Error: full\.csv: I/O error$" \
        "$tmp/full"
    check "DX on a full disk: the status says ERROR" grep -Eq " t=1\.0[0-9] .* dx ERROR " "$tmp/full"
else
    echo "(no writable /dev/full: the write error is not checked)"
fi

run_console 'QUIT\r' "$tmp/quit" "--duration 600 --gmt 12:00:00 --quiet"
check "QUIT stops the board (exit $qemu_rc)" test "$qemu_rc" -eq 0
check "long before 600 s" grep -Eq "^executive: [0-9]{1,3} frames" "$tmp/quit"
finish
