#!/bin/bash
# Board test (c): each initial BIT failure path on the board as on the host.
# For every test, the board image and the host program with the same fault
# run side by side, without and with --ignore-bit; their alert lines
# (text and GMT) and exit statuses must be the same:
#   checksum    ins.elf / ins with one byte of bit_banner (.rodata) inverted
#               on disk (elfcrc --flip): the CRC of the loaded image differs
#   register    ins_bit_register.elf / ins_bitfault_register   } test-only
#   address     ins_bit_address.elf / ins_bitfault_address     } builds with
#   arithmetic  ins_bit_arithmetic.elf / ins_bitfault_arithmetic } a fault
#               (bit/inject/bit_inject.c)
# and the healthy image passes on both. A failing board does not start but
# keeps its console (operator.md 6): it says why, refuses a command, shows
# the next alert on ESC and ends with exit status 4 at QUIT, typed on UART0;
# the host, its stdin not a terminal, prints the alerts and exits 4 at once.
here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ELFCRC="$INS_HOST_DIR/tools/elfcrc"

cp "$INS_ELF" "$tmp/ins_bit_checksum.elf"
cp "$INS_HOST_DIR/ins" "$tmp/ins_bitfault_checksum"
"$ELFCRC" --flip bit_banner "$tmp/ins_bit_checksum.elf" >/dev/null &&
    "$ELFCRC" --flip bit_banner "$tmp/ins_bitfault_checksum" >/dev/null
check "one byte of each checksum copy inverted" test $? -eq 0

# both NAME BOARD_ELF HOST_BIN WANT_RC EXTRA_ARGS [INPUT]: alerts and exit
# status equal; INPUT is typed on the board's UART0
both() {
    local name=$1 elf=$2 bin=$3 want=$4 extra=$5 input=${6:-}
    local args="--duration 0.5 --gmt 12:00:00 --quiet $extra"
    if [ -n "$input" ]; then
        qemu_run_input "$input" "$elf" "$tmp/$name.board" null "$args"
    else
        qemu_run "$elf" "$tmp/$name.board" null "$args"
    fi
    "$bin" --virtual-time --duration 0.5 --gmt 12:00:00 --quiet $extra </dev/null \
        >"$tmp/$name.host" 2>"$tmp/$name.host.err"
    local host_rc=$?
    grep " ALERT " "$tmp/$name.board" >"$tmp/$name.board.alerts"
    grep " ALERT " "$tmp/$name.host" >"$tmp/$name.host.alerts"
    check "$name: board exit $qemu_rc, host exit $host_rc, want $want" \
        test "$qemu_rc" -eq "$want" -a "$host_rc" -eq "$want"
    check "$name: the same alerts on both ($(tr '\n' '|' <"$tmp/$name.board.alerts"))" \
        cmp -s "$tmp/$name.board.alerts" "$tmp/$name.host.alerts"
    if ! cmp -s "$tmp/$name.board.alerts" "$tmp/$name.host.alerts"; then
        diff "$tmp/$name.board.alerts" "$tmp/$name.host.alerts"
    fi
}

both healthy "$INS_ELF" "$INS_HOST_DIR/ins" 0 ""
check "healthy: Initial Bit Test Successful" \
    grep -qx "12:00:00.000 ALERT Initial Bit Test Successful" "$tmp/healthy.board"

for pair in "checksum:Initial Bit Memory Checksum Failure" \
            "register:Initial Bit Register Test Failure" \
            "address:Initial Bit Address Read/Write Failure" \
            "arithmetic:Initial Bit Arithmetic Test Failure"; do
    t=${pair%%:*}
    alert=${pair#*:}
    elf="$INS_BOARD_DIR/ins_bit_$t.elf"
    bin="$INS_HOST_DIR/ins_bitfault_$t"
    if [ "$t" = checksum ]; then
        elf="$tmp/ins_bit_checksum.elf"
        bin="$tmp/ins_bitfault_checksum"
    fi
    both "$t" "$elf" "$bin" 4 "" 'DX ON x.csv\r\033QUIT\r'
    check "$t: the board raised exactly '$alert'" \
        test "$(cat "$tmp/$t.board.alerts")" = "12:00:00.000 ALERT $alert"
    check "$t: the board did not start" \
        grep -q "initial BIT failed; --ignore-bit starts anyway" "$tmp/$t.board"
    check "$t: the board's console says it is stopped, and why" \
        grep -q "^12:00:00.000 SIMULATION STOPPED: Initial BIT failed (BIT_WORD 0x80" \
        "$tmp/$t.board"
    check "$t: a command is refused" grep -qx \
        "12:00:00.000 refused: the simulation is stopped, only QUIT is accepted" "$tmp/$t.board"
    check "$t: ESC removes the alert" \
        grep -qx "12:00:00.000 ESC: $alert removed, 0 pending" "$tmp/$t.board"
    check "$t: no frame ran" bash -c "! grep -q '^executive:' '$tmp/$t.board'"
    grep "^bit: " "$tmp/$t.board"
    both "$t-ignored" "$elf" "$bin" 0 "--ignore-bit"
    check "$t: with --ignore-bit the board starts after the alert" \
        grep -A1 -x "12:00:00.000 ALERT $alert" "$tmp/$t-ignored.board.alerts" |
        grep -q "Parameter Initialization Complete"
done
check "checksum: the board says the image changed" \
    grep -q "^bit: checksum test: code or read-only data differ" "$tmp/checksum.board"
check "register: the board names the pattern" \
    grep -q "^bit: register test: 32-bit walk, bit 7" "$tmp/register.board"
check "address: the board names the word" \
    grep -q "^bit: address test: 2 mismatches, first in test area" "$tmp/address.board"
check "arithmetic: the board names the function" \
    grep -q "^bit: arithmetic test: sin(30 deg) gave 0.515" "$tmp/arithmetic.board"
finish
