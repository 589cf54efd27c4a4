#!/bin/bash
# Footprint and frame timing of the board image (not a test: prints figures
# for docs/performance.md). cmake --build --preset board --target board_perf
#  1. flash and RAM use from the ELF's sections, against the budgets (flash
#     128 KiB; RAM 24 KiB of issue 11, the linker's region is issue 5's
#     32 KiB), the worst-case stack from the code (stack_usage.py, with
#     -fstack-usage) and the stack and heap measured in the runs below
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

echo "== footprint of $INS_ELF"
"$INS_ARM_SIZE" -A "$INS_ELF" | awk '
    $1 == ".text" || $1 == ".init_array" || $1 == ".ARM.exidx" { code += $2 }
    $1 == ".data" { data = $2 }
    $1 == ".bss" { bss = $2 }
    $1 == ".heap" { heap = $2 }
    $1 == ".stack" { stack = $2 }
    $1 == ".bit_test_area" { bit = $2 }
    END {
        flash = code + data; ram = data + bss + heap + stack
        printf "flash: %6d bytes (code+rodata %d, .data image %d) of 131072 (%.1f%%)\n",
               flash, code, data, 100 * flash / 131072
        printf "RAM:   %6d bytes (.data %d, .bss %d, heap %d, stack %d) of 24576 (%.1f%%)\n",
               ram, data, bss, heap, stack, 100 * ram / 24576
        printf "BIT test area: %d bytes (besides the RAM budget)\n", bit
    }'
echo "stack, from the code (tests/board/stack_usage.py):"
python3 "$here/stack_usage.py" --su-dir "$INS_BOARD_DIR/CMakeFiles/ins_core.dir" \
    --su-dir "$INS_BOARD_DIR/CMakeFiles/ins.dir" "$INS_ELF" >"$tmp/stack" 2>&1
sed 's/^/  /' "$tmp/stack"
# the stack the linker script reserves must hold the worst case from the code
worst=$(sed -n 's/^stack_usage: worst case \([0-9]*\) bytes$/\1/p' "$tmp/stack")
reserved=$("$INS_ARM_SIZE" -A "$INS_ELF" | awk '$1 == ".stack" { print $2 }')
if [ -z "$worst" ] || [ -z "$reserved" ] || [ "$reserved" -lt "$worst" ]; then
    echo "FAIL: the stack reserved (${reserved:-?} bytes, linker/mps2_an385.ld) is below the worst case (${worst:-?} bytes)"
    exit 1
fi
echo "  the stack reserved, $reserved bytes, holds the worst case, $worst bytes"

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
