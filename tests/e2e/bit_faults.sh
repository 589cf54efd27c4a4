#!/bin/bash
# Initial BIT register, address and arithmetic failures on the real program:
# ins_bitfault_<test> is ins with the test-only injector of
# bit/inject/bit_inject.c (a stuck bit in the register test's working
# variable, a cell of the test area that does not hold what the march
# wrote, a wrong arithmetic input). Each raises exactly its own alert, does
# not start (exit 4; stdin not a terminal: at once), and starts with
# --ignore-bit.
set -u
: "${INS_BUILD_DIR:?}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
check() {
    local what=$1; shift
    if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; fails=$((fails + 1)); fi
}
for pair in "register:Initial Bit Register Test Failure" \
            "address:Initial Bit Address Read/Write Failure" \
            "arithmetic:Initial Bit Arithmetic Test Failure"; do
    t=${pair%%:*}
    alert=${pair#*:}
    bin="$INS_BUILD_DIR/ins_bitfault_$t"
    check "$t: variant built" test -x "$bin"
    # stdin not a terminal: the alerts, then exit 4 at once (on a terminal
    # the console would wait for QUIT: tests/e2e/bit_console.sh)
    "$bin" --virtual-time --duration 0.5 --quiet --gmt 12:00:00 </dev/null >"$tmp/out" 2>"$tmp/err"
    rc=$?
    check "$t: does not start (exit $rc, want 4)" test "$rc" -eq 4
    check "$t: raises '$alert'" grep -qx "12:00:00.000 ALERT $alert" "$tmp/out"
    n=$(grep -c "ALERT Initial Bit" "$tmp/out")
    check "$t: and no other BIT alert ($n)" test "$n" -eq 1
    "$bin" --virtual-time --duration 0.5 --quiet --gmt 12:00:00 --ignore-bit </dev/null \
        >"$tmp/out" 2>"$tmp/err"
    rc=$?
    check "$t: --ignore-bit starts (exit $rc)" test "$rc" -eq 0
    check "$t: --ignore-bit keeps the alert" grep -qx "12:00:00.000 ALERT $alert" "$tmp/out"
    check "$t: --ignore-bit runs the parameter initialization" \
        grep -q "ALERT Parameter Initialization Complete" "$tmp/out"
done
echo "$fails failure(s)"
test "$fails" -eq 0
