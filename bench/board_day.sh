#!/usr/bin/env bash
# 24 hours of simulation on the board (not a test: prints figures; about an
# hour of one host CPU): build/board/ins.elf under qemu-system-arm
# -icount shift=6,sleep=off (the board's instruction rate, its clocks exact
# whatever the host does), a ship under way (tests/board/motion.params),
# link idle; prints the executive's statistics at the end: frames run, the
# frame time mean and worst, frames over 2.56 ms, per task.
#   bench/board_day.sh [BOARD_BUILD_DIR] [SECONDS]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/.." && pwd)
build=${1:-$src/build/board}
secs=${2:-86400}
elf="$build/ins.elf"
[ -f "$elf" ] || { echo "no $elf: cmake --build --preset board" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
start=$(date +%s)
qemu-system-arm -M mps2-an385 -nodefaults -nic none -display none \
    -icount shift=6,sleep=off -semihosting-config enable=on,target=native \
    -serial "file:$tmp/con" -serial null -kernel "$elf" \
    -append "--duration $secs --gmt 00:00:00 --quiet --params $src/tests/board/motion.params" \
    2>/dev/null
rc=$?
echo "board: $secs s simulated, exit $rc, $(( $(date +%s) - start )) s of host time"
tr -d '\r' <"$tmp/con" | sed -n '/ s simulated in /p;/^executive:/,/^timer:/p;/^board:/p'
