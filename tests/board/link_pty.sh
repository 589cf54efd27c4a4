#!/bin/bash
# Board link smoke test: UART1 carries word frames both ways through a host
# pty (QEMU -serial pty), the RX interrupt is the link handler, and the
# protocol answers at once. A SOM while communications are not enabled is
# answered with NAK (interface.md 4.1): E5 00 01 1B in, E5 00 06 1C out.
# (The full exchange with the EC simulator is ec_link.sh.)
here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"
tmp=$(mktemp -d)
qemu_pid=""
trap '[ -n "$qemu_pid" ] && kill "$qemu_pid" 2>/dev/null; rm -rf "$tmp"' EXIT

check "QEMU gave UART1 a pty" qemu_start_pty "$INS_ELF" "$tmp/console" \
    "--duration 8 --gmt 12:00:00 --quiet"
echo "UART1 on $qemu_pty"
reply=""
if [ -n "$qemu_pty" ]; then
    stty -F "$qemu_pty" raw -echo
    exec 3<>"$qemu_pty"
    # QEMU notices the opened pty within about a second: send until answered
    for _ in $(seq 12); do
        printf '\xe5\x00\x01\x1b' >&3
        reply=$(timeout 0.5 dd bs=1 count=4 <&3 2>/dev/null | od -An -tx1 | tr -d ' \n')
        [ -n "$reply" ] && break
    done
    exec 3>&-
fi
check "SOM answered with NAK (got '$reply', want e500061c)" test "$reply" = e500061c
qemu_wait 20 "$tmp/console"
check "the board ran to the end (exit $qemu_rc)" test "$qemu_rc" -eq 0
grep "^link:" "$tmp/console"
check "the board counted the NAK it sent" grep -q "NAK rx 0 tx [1-9]" "$tmp/console"
check "no link errors (resynchronisation) on the board" grep -q "link errors 0," "$tmp/console"
finish
