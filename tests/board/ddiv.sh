#!/bin/bash
# Board test: the firmware's double division (drivers/board/ddiv_board.c,
# wrapped in for __aeabi_ddiv) gives libgcc's bits for every operand class
# (tests/board/ddiv_test.c runs both on the board and counts differences),
# and the image links the firmware's calls to it.
here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"
: "${INS_DDIV_TEST_ELF:?}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

qemu_run "$INS_DDIV_TEST_ELF" "$tmp/out" null ""
cat "$tmp/out"
check "the test image exited 0 (got $qemu_rc): no division differs" test "$qemu_rc" -eq 0
check "it ran the divisions" grep -q "^ddiv: [0-9]* divisions, 0 differ" "$tmp/out"
# the firmware divides through the wrapper: its calls of __aeabi_ddiv were
# redirected (the libgcc routine is still linked, for the special cases)
objdump=${INS_ARM_SIZE%size}objdump
"$objdump" -d "$INS_ELF" >"$tmp/dis"
check "simtime_s calls the wrapper" \
    sh -c "sed -n '/<simtime_s>:/,/^\$/p' '$tmp/dis' | grep -q 'bl.*<__wrap___aeabi_ddiv>'"
finish
