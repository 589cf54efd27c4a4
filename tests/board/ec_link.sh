#!/bin/bash
# Board test (b): the EC simulator against the firmware in real time. QEMU
# runs the image in real time (no -icount: SysTick follows the host clock)
# with UART1 on a pty; tools/ecsim --link pty:PATH enables communications,
# selects both periodic messages and receives them for 12 s. ecsim must exit
# 0 (link enabled, every message valid, no timeouts, NAKs or link/protocol
# errors) and its summary must show attitude messages every 61.44 ms and
# navigation messages every 983.04 ms.
#
# Real time on a shared host: a run that failed while the host demonstrably
# held the board up (the board's timer counted slips: a SysTick handled more
# than a frame late) is run again and says so, up to three attempts. A
# failure without that sign, or a third failure, fails. QEMU and ecsim run at normal priority:
# SCHED_FIFO (BOARD_RT=1) made it worse here, the pty's bytes go through an
# ordinary kernel worker that a real-time QEMU starves.
# Skips (exit 77) while tools/ecsim is not part of the build.
here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"
ECSIM="$INS_HOST_DIR/tools/ecsim"
if [ ! -x "$ECSIM" ]; then
    echo "SKIP: $ECSIM not built (tools/ecsim is not in this tree yet)"
    exit 77
fi
RT=()
if [ -n "${BOARD_RT:-}" ] && chrt -f 20 true 2>/dev/null; then
    RT=(chrt -f 20)
fi
BOARD_RT_PREFIX=("${RT[@]}")
tmp=$(mktemp -d)
qemu_pid=""
trap '[ -n "$qemu_pid" ] && kill "$qemu_pid" 2>/dev/null; rm -rf "$tmp"' EXIT

val() { sed -n "s/^$1=//p" "$tmp/summary" | head -1; }
# within TOL of WANT: awk does the arithmetic
near() { awk -v v="$1" -v w="$2" -v t="$3" 'BEGIN { exit !(v != "" && v - w <= t && w - v <= t) }'; }
at_most() { awk -v v="$1" -v m="$2" 'BEGIN { exit !(v != "" && v <= m) }'; }

run_once() {
    rm -f "$tmp/summary" "$tmp/console"*
    check "QEMU gave UART1 a pty" qemu_start_pty "$INS_ELF" "$tmp/console" \
        "--duration 20 --gmt 12:00:00 --quiet"
    echo "UART1 on $qemu_pty"
    # QEMU's pty back end drops the guest's output until its 1 s poll has
    # seen the slave opened: hold it open first, so that the first enabling
    # attempt is not lost in QEMU (which ecsim would rightly count)
    exec 3<>"$qemu_pty"
    sleep 1.5
    ${RT[@]+"${RT[@]}"} "$ECSIM" --link "pty:$qemu_pty" --select both --duration 12 \
        --connect-timeout 10 --quiet --summary "$tmp/summary" >"$tmp/ecsim.out" 2>&1
    ecsim_rc=$?
    exec 3<&-
    cat "$tmp/ecsim.out"
    # ecsim's status 1 is "anomalies": the untimed ones fail below as
    # functional checks, the rest are late answers
    if [ "$ecsim_rc" -eq 1 ]; then
        tcheck "ecsim exit status 0 (got 1: anomalies)" false
    else
        check "ecsim exit status 0 (got $ecsim_rc)" test "$ecsim_rc" -eq 0
    fi
    check "enabled=1" test "$(val enabled)" = 1
    tcheck "attitude messages received ($(val att_msgs), want >= 150 in 12 s)" \
        at_most 150 "$(val att_msgs)"
    tcheck "navigation messages received ($(val nav_msgs), want >= 9)" at_most 9 "$(val nav_msgs)"
    tcheck "attitude period mean $(val att_period_mean_ms) ms (61.44 +- 1)" \
        near "$(val att_period_mean_ms)" 61.44 1.0
    tcheck "navigation period mean $(val nav_period_mean_ms) ms (983.04 +- 10)" \
        near "$(val nav_period_mean_ms)" 983.04 10
    tcheck "attitude period deviation $(val att_period_max_dev_ms) ms (<= 20)" \
        at_most "$(val att_period_max_dev_ms)" 20
    for k in naks_sent naks_received link_errors invalid_msgs; do
        check "$k = 0 ($(val $k))" test "$(val $k)" = 0
    done
    # what a deadline missed in transit raises by itself
    for k in timeouts protocol_errors; do
        tcheck "$k = 0 ($(val $k))" test "$(val $k)" = 0
    done
    qemu_wait 30 "$tmp/console"
    check "the board ran to the end (exit $qemu_rc)" test "$qemu_rc" -eq 0
    check "the board raised EC Communications Enabled" \
        grep -q "ALERT EC Communications Enabled" "$tmp/console"
    sed -n '/^executive:/,/^board:/p' "$tmp/console"
}

BOARD_CONSOLE="$tmp/console"
STALL_CHECK=board_slipped
attempt --tag ec_link run_once
finish
