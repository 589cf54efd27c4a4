#!/bin/bash
# Board test (a): the image boots under qemu-system-arm -M mps2-an385,
# passes initial BIT (stamped checksum included), runs a fixed number of
# frames (60 s, 23438 frames) of a ship under way and prints its motion in
# the exact trace format; the host build of the same sources runs the
# same frames, and board_tracecmp checks every value (a few ulps: glibc's
# and newlib's libm may differ in the last bit) and reports how many are
# bit-identical. The executive's figures of the run are printed too.
here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
params="$here/motion.params"
args="--duration 60 --gmt 12:00:00 --quiet --trace-every 16 --trace-exact --params $params"

check "the image carries a matching BIT stamp" "$INS_HOST_DIR/tools/elfcrc" --check -q "$INS_ELF"
qemu_run "$INS_ELF" "$tmp/console" null "$args"
check "the board ran to the end and exited 0 (got $qemu_rc)" test "$qemu_rc" -eq 0
check "initial BIT passed on the board" grep -qx "12:00:00.000 ALERT Initial Bit Test Successful" "$tmp/console"
check "BIT_WORD 0x8000 (run, nothing failed)" grep -q "BIT_WORD 0x8000$" "$tmp/console"
check "the parameter file was read by semihosting" \
    grep -q "ALERT Parameter Initialization Complete" "$tmp/console"
check "23438 frames run" grep -q "^executive: 23438 frames" "$tmp/console"
check "no trace row lost" grep -Eq "trace dropped 0(,|$)" "$tmp/console"

"$INS_HOST_DIR/ins" --virtual-time ${args/--trace-every/--trace $tmp/host.csv --trace-every} \
    >"$tmp/host.out" 2>&1
host_rc=$?
check "the host ran the same frames (exit $host_rc)" test "$host_rc" -eq 0 -a -s "$tmp/host.csv"
"$INS_HOST_DIR/tests/board/host/board_tracecmp" --max-ulps 4 "$tmp/host.csv" "$tmp/console" \
    | tee "$tmp/cmp"
check "board and host motion agree (same code, same numbers)" test "${PIPESTATUS[0]}" -eq 0

echo "--- the board's executive over the run (-icount $BOARD_ICOUNT):"
sed -n '/^executive:/,/^board:/p' "$tmp/console"
finish
