#!/bin/bash
# board.budgets: the board image's footprint against its budgets, as a test
# (docs/board.md, "Budgets"). The linker script's regions are the budgets
# (linker/mps2_an385.ld: FLASH 128 KiB, RAM 24 KiB beside the BIT test area),
# so an image over either does not link; this test prints the figures and
# checks what the linker cannot: that the stack it reserves holds the worst
# case computed from the code (tests/board/stack_usage.py over the
# compiler's -fstack-usage files and the call graph), and that the
# sections the budgets count add up to no more than each region.
# Also sourced by board_perf.sh for its footprint section.
here=$(cd "$(dirname "$0")" && pwd)
: "${INS_ELF:?INS_ELF is not set (run through ctest)}"
: "${INS_BOARD_DIR:?INS_BOARD_DIR is not set (run through ctest)}"
: "${INS_ARM_SIZE:=arm-none-eabi-size}"
FLASH_BUDGET=131072
RAM_BUDGET=24576
tmpb=$(mktemp -d)
trap 'rm -rf "$tmpb"' EXIT
budget_fails=0

echo "== footprint of $INS_ELF"
"$INS_ARM_SIZE" -A "$INS_ELF" >"$tmpb/size" || { echo "FAIL: $INS_ARM_SIZE -A $INS_ELF"; exit 1; }
awk -v fb="$FLASH_BUDGET" -v rb="$RAM_BUDGET" '
    $1 == ".text" || $1 == ".init_array" || $1 == ".ARM.exidx" { code += $2 }
    $1 == ".data" { data = $2 }
    $1 == ".bss" { bss = $2 }
    $1 == ".heap" { heap = $2 }
    $1 == ".stack" { stack = $2 }
    $1 == ".bit_test_area" { bit = $2 }
    END {
        flash = code + data; ram = data + bss + heap + stack
        printf "flash: %6d bytes (code+rodata %d, .data image %d) of %d (%.1f%%)\n",
               flash, code, data, fb, 100 * flash / fb
        printf "RAM:   %6d bytes (.data %d, .bss %d, heap %d, stack %d) of %d (%.1f%%)\n",
               ram, data, bss, heap, stack, rb, 100 * ram / rb
        printf "BIT test area: %d bytes (besides the RAM budget)\n", bit
        printf "sums %d %d\n", flash, ram
    }' "$tmpb/size" >"$tmpb/figures"
grep -v '^sums ' "$tmpb/figures"
read -r _ flash ram < <(grep '^sums ' "$tmpb/figures")
case "${flash:-x}${ram:-x}" in
*[!0-9]*) echo "FAIL: no footprint read from $INS_ELF"; exit 1 ;;
esac
if [ -z "${flash:-}" ] || [ "$flash" -gt "$FLASH_BUDGET" ]; then
    echo "FAIL: flash ${flash:-?} bytes over the budget of $FLASH_BUDGET"; budget_fails=1
else
    echo "ok: flash within its budget ($((FLASH_BUDGET - flash)) bytes left)"
fi
if [ -z "${ram:-}" ] || [ "$ram" -gt "$RAM_BUDGET" ]; then
    echo "FAIL: RAM ${ram:-?} bytes over the budget of $RAM_BUDGET"; budget_fails=1
else
    echo "ok: RAM within its budget ($((RAM_BUDGET - ram)) bytes left)"
fi
echo "stack, from the code (tests/board/stack_usage.py):"
python3 "$here/stack_usage.py" --su-dir "$INS_BOARD_DIR/CMakeFiles/ins_core.dir" \
    --su-dir "$INS_BOARD_DIR/CMakeFiles/ins.dir" "$INS_ELF" >"$tmpb/stack" 2>&1
sed 's/^/  /' "$tmpb/stack"
# the stack the linker script reserves must hold the worst case from the code
worst=$(sed -n 's/^stack_usage: worst case \([0-9]*\) bytes$/\1/p' "$tmpb/stack")
reserved=$(awk '$1 == ".stack" { print $2 }' "$tmpb/size")
if [ -z "$worst" ] || [ -z "$reserved" ] || [ "$reserved" -lt "$worst" ]; then
    echo "FAIL: the stack reserved (${reserved:-?} bytes, linker/mps2_an385.ld) is below the worst case (${worst:-?} bytes)"
    budget_fails=1
else
    echo "ok: the stack reserved, $reserved bytes, holds the worst case, $worst bytes"
fi
# sourced (board_perf.sh): hand the verdict back; run: exit with it
if [ "${BASH_SOURCE[0]}" != "$0" ]; then
    trap - EXIT
    rm -rf "$tmpb"
    return "$budget_fails"
fi
[ "$budget_fails" -eq 0 ] && echo "budgets: ok" || echo "budgets: FAILED"
exit "$budget_fails"
