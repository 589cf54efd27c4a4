#!/usr/bin/env bash
# Where the board's instructions go, by function (not a test: prints
# figures). Runs build/board/ins.elf under qemu-system-arm with every
# executed block logged (-d exec,nochain,in_asm: slow, and the log is about
# 50 MB a simulated second) and bench/board_profile.py sums them up.
#   bench/board_profile.sh [--ecsim] [--seconds S] [--under FUNC] [--top N] [BOARD_BUILD_DIR]
# --ecsim: tools/ecsim attached on UART1 with both messages selected (QEMU
#   runs -icount shift=6,align=on; logging makes it slower than real time,
#   so ecsim's own timeout is raised to 1 s: the board's figures do not
#   depend on it).
# --under FUNC (default exec_frame: the frames only; "" for everything).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/.." && pwd)
ecsim=0 secs=4 under=exec_frame top=40 build="$src/build/board"
while [ $# -gt 0 ]; do
    case $1 in
    --ecsim) ecsim=1; shift ;;
    --seconds) secs=$2; shift 2 ;;
    --under) under=$2; shift 2 ;;
    --top) top=$2; shift 2 ;;
    *) build=$1; shift ;;
    esac
done
elf="$build/ins.elf"
[ -f "$elf" ] || { echo "no $elf: cmake --build --preset board" >&2; exit 2; }
tmp=$(mktemp -d)
qpid=""
trap '[ -n "$qpid" ] && kill "$qpid" 2>/dev/null; rm -rf "$tmp"' EXIT
args="--duration $secs --gmt 12:00:00 --quiet --params $src/tests/board/motion.params"
frames=$(awk -v s="$secs" 'BEGIN { printf "%d", s / 0.00256 + 0.5 }')
if [ "$ecsim" = 0 ]; then
    qemu-system-arm -M mps2-an385 -nodefaults -nic none -display none \
        -icount shift=6,sleep=off -semihosting-config enable=on,target=native \
        -serial "file:$tmp/con" -serial null -kernel "$elf" -append "$args" \
        -d exec,nochain,in_asm -D "$tmp/log" 2>/dev/null
else
    qemu-system-arm -M mps2-an385 -nodefaults -nic none -display none \
        -icount shift=6,align=on -semihosting-config enable=on,target=native \
        -serial "file:$tmp/con" -serial pty -kernel "$elf" -append "$args" \
        -d exec,nochain,in_asm -D "$tmp/log" >"$tmp/qemu" 2>&1 &
    qpid=$!
    pty=""
    for _ in $(seq 100); do
        pty=$(sed -n 's/^char device redirected to \(\/dev\/[^ ]*\) (label serial1)$/\1/p' "$tmp/qemu")
        [ -n "$pty" ] && break
        sleep 0.1
    done
    [ -n "$pty" ] || { echo "no pty from QEMU" >&2; exit 1; }
    exec 3<>"$pty"
    sleep 1
    "$build/host/tools/ecsim" --link "pty:$pty" --select both --duration $((secs * 20)) \
        --t-resp 1000 --quiet --summary "$tmp/summary" >/dev/null 2>&1 &
    epid=$!
    wait "$qpid" || true
    qpid=""
    kill "$epid" 2>/dev/null || true
    wait "$epid" 2>/dev/null || true
    exec 3<&-
    echo "ecsim: $(grep -E '^(att_msgs|nav_msgs|state)=' "$tmp/summary" 2>/dev/null | tr '\n' ' ')"
fi
tr -d '\r' <"$tmp/con" | sed -n '/^executive:/,/^timer:/p'
python3 "$here/board_profile.py" "$tmp/log" --frames "$frames" --top "$top" ${under:+--under "$under"}
