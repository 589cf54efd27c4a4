#!/bin/bash
# Footprint and frame timing of the board image (not a test: prints figures
# for docs/performance.md). cmake --build --preset board --target board_perf
#  1. flash and RAM use from the ELF's sections, against the budgets (flash
#     128 KiB, RAM 24 KiB: the linker's regions), the worst-case stack from
#     the code (stack_usage.py, with -fstack-usage): tests/board/budgets.sh,
#     also the test board.budgets; and the stack and heap measured in the
#     runs below
#  2. the executive's frame times over 60 s of a ship under way
#     (tests/board/motion.params), at -icount shift=6 (15.6 MIPS, the rate
#     the tests use) and shift=5 (31 MIPS, an optimistic bound), side by side
#  3. the same at shift=6 with the console's status line on (no --quiet:
#     the frame serves a state snapshot once a second)
#  4. with tools/ecsim attached in real time (both messages enabled), when
#     ecsim is part of the build
here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"
: "${INS_ARM_SIZE:=arm-none-eabi-size}"
tmp=$(mktemp -d)
qemu_pid=""
trap '[ -n "$qemu_pid" ] && kill "$qemu_pid" 2>/dev/null; rm -rf "$tmp"' EXIT

# 1. the footprint and the stack rule: the board test board.budgets
. "$here/budgets.sh" || exit 1

args="--duration 60 --gmt 12:00:00 --quiet --params $here/motion.params"
for shift in 6 5; do
    BOARD_ICOUNT="shift=$shift,sleep=off" qemu_run "$INS_ELF" "$tmp/run$shift" null "$args"
done
echo
echo "== frame timing, 60 s (23438 frames), link idle: shift=6 (15.6 MIPS) | shift=5 (31 MIPS)"
paste -d '|' <(sed -n '/^executive:/,/^timer:/p' "$tmp/run6") \
             <(sed -n '/^executive:/,/^timer:/p' "$tmp/run5" | sed 's/^/  /')
grep "^board:" "$tmp/run6"
BOARD_ICOUNT="shift=6,sleep=off" qemu_run "$INS_ELF" "$tmp/runs" null "${args/--quiet /}"
echo "with the status line (a snapshot each second), shift=6:"
grep -E "^executive:|^  snapshot|^timer:|^board:" "$tmp/runs"
grep "^bit: ran" "$tmp/run6" | sed 's/^bit: ran/initial BIT at shift=6: ran/'
grep "^bit: ran" "$tmp/run5" | sed 's/^bit: ran/initial BIT at shift=5: ran/'
"$INS_HOST_DIR/ins" --virtual-time $args >/dev/null 2>"$tmp/host"
echo "host build, same 60 s (virtual time, this machine):"
grep "^executive:" "$tmp/host"

ECSIM="$INS_HOST_DIR/tools/ecsim"
echo
if [ -x "$ECSIM" ]; then
    echo "== frame timing with tools/ecsim attached, both messages, 20 s real time (shift=6,align=on)"
    # the frame times are cycles only with -icount (without it QEMU runs
    # the guest as fast as the host goes): shift=6, kept with the host clock
    if BOARD_RT_QEMU_OPTS="-icount shift=6,align=on" \
       qemu_start_pty "$INS_ELF" "$tmp/ec" "--duration 25 --gmt 12:00:00 --quiet --params $here/motion.params"; then
        exec 3<>"$qemu_pty"     # QEMU drops output until it has seen the pty opened
        sleep 1.5
        "$ECSIM" --link "pty:$qemu_pty" --select both --duration 20 --quiet \
            --summary "$tmp/summary" >/dev/null 2>&1
        echo "ecsim exit $?: $(tr '\n' ' ' <"$tmp/summary")"
        exec 3<&-
        qemu_wait 40 "$tmp/ec"
        sed -n '/^executive:/,/^board:/p' "$tmp/ec"
    fi
else
    echo "== with the EC simulator: not measured ($ECSIM is not built)"
fi
