#!/bin/bash
# Board test: T_RESP as the EC sees it, on the board (interface.md 4, issue
# 9 item 3). QEMU in real time with UART1 on a pty; tools/ecsim never
# answers the first attempt of an attitude message (nortr@3/2:210), so the
# firmware gives up on 210 SOMs. The firmware measures each (the SOM
# written to the UART to giving up, its SysTick clock) and prints the
# T_RESP line at the end: at least 10.24 ms every time (the SOM leaves up
# to ~2.3 ms into a heavy frame, which a deadline counted from the frame
# boundary would have eaten), at most 12.80 ms plus the board's measured
# noise (worst release latency and worst frame). A failure while the host
# held the board up (timer slips) is run again, up to three attempts.
here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"
ECSIM="$INS_HOST_DIR/tools/ecsim"
[ -x "$ECSIM" ] || { echo "FAIL: $ECSIM not built"; exit 1; }
tmp=$(mktemp -d)
qemu_pid=""
trap '[ -n "$qemu_pid" ] && kill "$qemu_pid" 2>/dev/null; rm -rf "$tmp"' EXIT
val() { sed -n "s/^$1=//p" "$tmp/summary" | head -1; }

run_once() {
    rm -f "$tmp/summary" "$tmp/console"*
    check "QEMU gave UART1 a pty" qemu_start_pty "$INS_ELF" "$tmp/console" \
        "--duration 22 --gmt 12:00:00 --quiet"
    exec 3<>"$qemu_pty"          # see ec_link.sh: QEMU's pty poll
    sleep 1.5
    "$ECSIM" --link "pty:$qemu_pty" --select att --duration 16 --connect-timeout 10 --quiet \
        --fault nortr@3/2:210 --summary "$tmp/summary" >"$tmp/ecsim.out" 2>&1
    exec 3<&-
    qemu_wait 40 "$tmp/console"
    check "the board ran to the end (exit $qemu_rc)" test "$qemu_rc" -eq 0
    local line n min max lat fmax limit
    line=$(grep '^link T_RESP' "$tmp/console")
    echo "$line"
    n=$(sed -n 's/.*: \([0-9]*\) expiries.*/\1/p' <<<"$line")
    min=$(sed -n 's/.* min \([0-9]*\) us.*/\1/p' <<<"$line")
    max=$(sed -n 's/.* max \([0-9]*\) us$/\1/p' <<<"$line")
    lat=$(sed -n 's/^timer: .* max \([0-9.]*\) us$/\1/p' "$tmp/console")
    fmax=$(sed -n 's/^executive: .* max \([0-9.]*\) us.*/\1/p' "$tmp/console")
    slips=$(sed -n 's/^timer: .* slips \([0-9]*\),.*/\1/p' "$tmp/console" | head -1)
    limit=$(awk -v l="${lat:-0}" -v f="${fmax:-0}" 'BEGIN { printf "%d", 12800 + l + f + 0.5 }')
    echo "noise: release latency max $lat us, frame max $fmax us, slips $slips"
    tcheck "$n transfers measured (>= 200)" test "${n:-0}" -ge 200
    tcheck "min ${min:-?} us >= 10240" test "${min:-0}" -ge 10240
    tcheck "max ${max:-?} us <= 12800 + noise = $limit" test "${max:-999999}" -le "$limit"
    check "ecsim withheld RTR 210 times ($(val faults_injected))" test "$(val faults_injected)" = 210
    check "ecsim: no invalid message" test "$(val invalid_msgs)" = 0
}

BOARD_CONSOLE="$tmp/console"
STALL_CHECK=board_slipped
attempt --tag tresp run_once
finish
