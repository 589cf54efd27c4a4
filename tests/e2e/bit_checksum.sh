#!/bin/bash
# Initial BIT memory checksum on the real program: the built ins is stamped
# by elfcrc and passes; a copy with one byte of its read-only data changed
# on disk fails the checksum for real, raises "Initial Bit Memory Checksum
# Failure", does not start (exit 4) unless --ignore-bit; stamping the
# changed copy again makes it pass.
set -u
: "${INS_BIN:?}" "${INS_BUILD_DIR:?}"
ELFCRC="$INS_BUILD_DIR/tools/elfcrc"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
check() {   # check DESCRIPTION COMMAND...
    local what=$1; shift
    if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; fails=$((fails + 1)); fi
}
# stdin from /dev/null: after a BIT failure the program waits at the
# console for QUIT when stdin is a terminal (ctest passes its own on)
run() {     # run BIN ARGS... -> $tmp/out, $tmp/err, $rc
    "$@" --virtual-time --duration 0.5 --quiet --gmt 12:00:00 </dev/null >"$tmp/out" 2>"$tmp/err"
    rc=$?
}

check "the built ins carries a matching stamp" "$ELFCRC" --check -q "$INS_BIN"
run "$INS_BIN"
check "stamped ins starts (exit $rc)" test "$rc" -eq 0
check "stamped ins: Initial Bit Test Successful" \
    grep -q "^12:00:00.000 ALERT Initial Bit Test Successful$" "$tmp/out"

cp "$INS_BIN" "$tmp/ins"
check "one byte of bit_banner (.rodata) inverted on disk" \
    "$ELFCRC" --flip bit_banner "$tmp/ins"
check "elfcrc --check sees the change" \
    bash -c "! '$ELFCRC' --check -q '$tmp/ins' >/dev/null"
run "$tmp/ins"
check "corrupted image does not start (exit $rc, want 4)" test "$rc" -eq 4
check "corrupted image: Initial Bit Memory Checksum Failure" \
    grep -q "^12:00:00.000 ALERT Initial Bit Memory Checksum Failure$" "$tmp/out"
check "corrupted image: no success alert, no other BIT alert" \
    bash -c "! grep -E 'Successful|Register|Address|Arithmetic' '$tmp/out'"
check "corrupted image: says how to override" grep -q -- "--ignore-bit" "$tmp/err"
run "$tmp/ins" --ignore-bit
check "--ignore-bit starts anyway (exit $rc)" test "$rc" -eq 0
check "--ignore-bit: the failure alert, then parameter initialization" \
    bash -c "grep -A1 'ALERT Initial Bit Memory Checksum Failure' '$tmp/out' | grep -q 'Parameter Initialization Complete'"

check "stamping the changed copy again" "$ELFCRC" -q "$tmp/ins"
run "$tmp/ins"
check "restamped copy passes (exit $rc)" test "$rc" -eq 0
grep -q "Initial Bit Test Successful" "$tmp/out" || { echo "FAIL: restamped copy"; fails=$((fails + 1)); }

echo "$fails failure(s)"
test "$fails" -eq 0
