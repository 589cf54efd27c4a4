#!/bin/bash
# The board's worst frame with tools/ecsim attached, the error model off and
# on, side by side in one run (issue 23: the worst frame <= 640 us, 25 % of
# the minor frame, with the model on). Not a test: prints figures for
# docs/performance.md. QEMU at -icount shift=6,align=on (the frame times are
# cycles), ecsim enables both messages for 20 s; the runs alternate off/on so
# that the host's load falls on both alike; medians of N rounds.
#
#   bench/board_errm_frame.sh [BUILD_DIR=build/board] [ROUNDS=3]
set -u
src=$(cd "$(dirname "$0")/.." && pwd)
bdir=$(cd "${1:-$src/build/board}" && pwd)
rounds=${2:-3}
export QEMU=${QEMU:-qemu-system-arm} INS_ELF=$bdir/ins.elf INS_BOARD_DIR=$bdir \
       INS_HOST_DIR=$bdir/host INS_SOURCE_DIR=$src
. "$src/tests/board/lib.sh"
ECSIM="$INS_HOST_DIR/tools/ecsim"
[ -x "$ECSIM" ] && [ -f "$INS_ELF" ] || { echo "build the board first (cmake --build --preset board)"; exit 2; }
tmp=$(mktemp -d)
qemu_pid=""
trap '[ -n "$qemu_pid" ] && kill "$qemu_pid" 2>/dev/null; rm -rf "$tmp"' EXIT
params=$src/tests/board/motion.params
cp "$params" "$tmp/off.params"
# the example errors of docs/errors.md with a fix every 10 s (board.boot_motion's)
{ cat "$params"; printf 'ERRORS = 1\nGYRO_DRIFT_V = 0.01\nACCEL_BIAS_N = 50\nGYRO_ARW = 0.001\n'
  printf 'ACCEL_VRW = 0.001\nNAVSAT_INTERVAL = 10\n'; } >"$tmp/on.params"

one() {   # one off|on ROUND: the worst frame (us) of a run, or "?"
    local m=$1 r=$2 out="$tmp/$1.$2"
    BOARD_RT_QEMU_OPTS="-icount shift=6,align=on" \
        qemu_start_pty "$INS_ELF" "$out" "--duration 25 --gmt 12:00:00 --quiet --params $tmp/$m.params" ||
        { echo "?"; return; }
    exec 3<>"$qemu_pty"
    sleep 1.5
    "$ECSIM" --link "pty:$qemu_pty" --select both --duration 20 --quiet --summary "$out.sum" \
        >/dev/null 2>&1
    exec 3<&-
    qemu_wait 40 "$out" >/dev/null
    sed -n 's/^executive: .* max \([0-9.]*\) us.*/\1/p' "$out" | head -1
}
median() { sort -g | awk '{ a[NR] = $1 } END { print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2 }'; }

: >"$tmp/off"; : >"$tmp/on"
for r in $(seq 1 "$rounds"); do
    off=$(one off "$r"); on=$(one on "$r")
    echo "round $r: worst frame, model off $off us | model on $on us   (att_msgs off $(sed -n 's/^att_msgs=//p' "$tmp/off.$r.sum"), on $(sed -n 's/^att_msgs=//p' "$tmp/on.$r.sum"))"
    echo "$off" >>"$tmp/off"; echo "$on" >>"$tmp/on"
    grep -h "^executive:\|^  errm\|^  msg_output\|^timer:" "$tmp/on.$r" | sed 's/^/    on: /'
done
mo=$(median <"$tmp/off"); mn=$(median <"$tmp/on")
echo "median worst frame over $rounds rounds: model off $mo us, model on $mn us (budget 640 us)"
