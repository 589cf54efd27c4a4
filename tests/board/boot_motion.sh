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

# the error model on (docs/errors.md): its errors, noise and periodic fixes,
# the reported values and their true_ twins, the same on both
{ cat "$params"; printf 'ERRORS = 1\nGYRO_DRIFT_V = 0.01\nACCEL_BIAS_N = 50\nGYRO_ARW = 0.001\n'
  printf 'ACCEL_VRW = 0.001\nNAVSAT_INTERVAL = 10\n'; } >"$tmp/errors.params"
eargs="--duration 20 --gmt 12:00:00 --quiet --trace-every 16 --trace-exact --params $tmp/errors.params"
qemu_run "$INS_ELF" "$tmp/econsole" null "$eargs"
check "the board ran the error model to the end (exit $qemu_rc)" test "$qemu_rc" -eq 0
check "its trace has the true_ twins" grep -q "^TRACE frame,.*,nav_mode,true_roll,.*,true_longitude" "$tmp/econsole"
"$INS_HOST_DIR/ins" --virtual-time ${eargs/--trace-every/--trace $tmp/ehost.csv --trace-every} \
    >"$tmp/ehost.out" 2>&1
check "the host ran the error model (exit $?)" test -s "$tmp/ehost.csv"
"$INS_HOST_DIR/tests/board/host/board_tracecmp" --max-ulps 0 "$tmp/ehost.csv" "$tmp/econsole" \
    | tee "$tmp/ecmp"
check "board and host error models agree to the bit" test "${PIPESTATUS[0]}" -eq 0
grep -E "^  errm " "$tmp/econsole"
finish
