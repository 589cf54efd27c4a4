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
# the firmware's objects (the libraries of src/ and bit/, src/CMakeLists.txt)
# and the image's own (drivers/board/): each must have its -fstack-usage
# file, or stack_usage.py would fall back to counting pushes for it
su_dirs=("$INS_BOARD_DIR/src" "$INS_BOARD_DIR/bit" "$INS_BOARD_DIR/CMakeFiles/ins.dir")
nobj=0 nosu=0
while IFS= read -r o; do
    nobj=$((nobj + 1))
    su=${o%.o}; su=${su%.obj}.su          # alert.c.obj -> alert.c.su
    [ -e "$su" ] || { echo "FAIL: $o has no -fstack-usage file ($su)"; nosu=$((nosu + 1)); }
done < <(find "${su_dirs[@]}" \( -name '*.c.obj' -o -name '*.c.o' \) 2>/dev/null)
if [ "$nobj" -lt 30 ] || [ "$nosu" -ne 0 ]; then
    echo "FAIL: stack figures: $nobj objects of the image found, $nosu without a .su file"
    budget_fails=1
else
    echo "ok: stack figures: $nobj objects of the image, every one with its .su file"
fi
echo "stack, from the code (tests/board/stack_usage.py):"
su_args=()
for d in "${su_dirs[@]}"; do su_args+=(--su-dir "$d"); done
python3 "$here/stack_usage.py" "${su_args[@]}" "$INS_ELF" >"$tmpb/stack" 2>&1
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
