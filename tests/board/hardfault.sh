#!/bin/bash
# Board HardFault path: --fault-test reads 0x30000000, where the AN385 has
# no memory, after start-up: a precise BusFault, escalated to HardFault.
# The handler reports the fault status and the stacked registers on UART0
# and exits QEMU with status 5 (semihosting SYS_EXIT_EXTENDED).
here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
qemu_run "$INS_ELF" "$tmp/console" null "--duration 1 --gmt 12:00:00 --quiet --fault-test"
grep '^\*\*\*' "$tmp/console"
check "QEMU exit status 5 (got $qemu_rc)" test "$qemu_rc" -eq 5
check "HardFault reported" grep -q '^\*\*\* HardFault: vector 0x00000003' "$tmp/console"
check "precise BusFault at 0x30000000 (CFSR 0x8200, BFAR), forced (HFSR bit 30)" \
    grep -q 'CFSR 0x00008200 HFSR 0x40000000 MMFAR 0x00000000 BFAR 0x30000000' "$tmp/console"
pc=$(sed -n 's/^\*\*\* pc \(0x[0-9a-f]*\) .*/\1/p' "$tmp/console")
func=$(arm-none-eabi-addr2line -f -e "$INS_ELF" "$pc" 2>/dev/null | head -1)
check "the stacked pc ($pc) is in the start-up's fault read (b_open: $func)" test "$func" = b_open
finish
