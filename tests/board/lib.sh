# lib.sh - shared by the board test scripts (sourced).
# Environment (cmake/board.cmake): QEMU, INS_ELF, INS_BOARD_DIR, INS_HOST_DIR,
# INS_SOURCE_DIR.
set -u
: "${QEMU:?}" "${INS_ELF:?}" "${INS_BOARD_DIR:?}" "${INS_HOST_DIR:?}" "${INS_SOURCE_DIR:?}"

# -icount shift=6: every guest instruction advances the virtual clock by
# 2^6 = 64 ns, 15.6 million instructions per second against the 25 MHz
# clock of SysTick: 1.6 cycles an instruction, a rate a Cortex-M3 running
# this soft-float code can sustain (shift=5 would be 31 MIPS, more than one
# instruction per cycle, which the M3 cannot do). sleep=off: when the CPU
# waits (WFI) the virtual clock jumps to the next timer, so a run of N
# frames takes the same instructions however fast the host is.
BOARD_ICOUNT=${BOARD_ICOUNT:-shift=6,sleep=off}

# fail / tfail and attempt(): the one retry rule of the real-time tests
# (functional checks never retried; timing checks only on a measured stall)
. "$INS_SOURCE_DIR/tests/common/retry.bash"
check() {   # check DESCRIPTION COMMAND...: a functional check
    local what=$1; shift
    if "$@"; then echo "ok: $what"; else fail "$what"; fi
}
tcheck() {  # tcheck DESCRIPTION COMMAND...: a timing check (retry.bash)
    local what=$1; shift
    if "$@"; then echo "ok: $what"; else tfail "$what"; fi
}
finish() {
    echo "$FAILS failure(s)"
    test "$FAILS" -eq 0
}
# board_slipped: the board's timer counted slips in this attempt (a SysTick
# handled more than a frame late: the host held QEMU up); reads the
# console file the case named in BOARD_CONSOLE
board_slipped() {
    local slips
    slips=$(sed -n 's/^timer: .* slips \([0-9]*\),.*/\1/p' "$BOARD_CONSOLE" 2>/dev/null | head -1)
    echo "(the board's timer slips in this attempt: ${slips:-?})"
    [ "${slips:-0}" -gt 0 ]
}

if ! command -v "$QEMU" >/dev/null 2>&1; then
    echo "FAIL: $QEMU not found (apt-get install qemu-system-arm)"
    exit 1
fi

# qemu_run ELF CONSOLE_FILE UART1_SPEC ARGS -> $qemu_rc; the console (UART0)
# without carriage returns and bells (BEL, counted in CONSOLE_FILE.raw)
qemu_run() {
    local elf=$1 out=$2 uart1=$3 args=$4
    timeout "${BOARD_TIMEOUT:-300}" "$QEMU" -M mps2-an385 -nodefaults -nic none -display none \
        -icount "$BOARD_ICOUNT" -semihosting-config enable=on,target=native \
        -serial "file:$out.raw" -serial "$uart1" \
        -kernel "$elf" -append "$args" 2>"$out.qemu"
    qemu_rc=$?
    tr -d '\r\a' <"$out.raw" >"$out"
}

# qemu_run_input INPUT ELF CONSOLE_FILE UART1_SPEC ARGS -> $qemu_rc: as
# qemu_run, with INPUT (printf format: \r ends a line, \033 is ESC) typed
# on UART0. QEMU takes the bytes as the UART can receive them, so they
# wait until the firmware reads them.
qemu_run_input() {
    local input=$1 elf=$2 out=$3 uart1=$4 args=$5
    printf "$input" | timeout "${BOARD_TIMEOUT:-300}" "$QEMU" -M mps2-an385 -nodefaults \
        -nic none -display none -icount "$BOARD_ICOUNT" \
        -semihosting-config enable=on,target=native \
        -serial stdio -serial "$uart1" -kernel "$elf" -append "$args" 2>"$out.qemu" >"$out.raw"
    qemu_rc=${PIPESTATUS[1]}
    tr -d '\r\a' <"$out.raw" >"$out"
}

# qemu_start_pty ELF CONSOLE_FILE ARGS: QEMU in the background, in real time,
# UART1 on a new pty. Sets $qemu_pid and $qemu_pty; returns 1 if no pty
# appeared. Real time means no -icount: the guest's clocks (SysTick) follow
# the host's clock, so the EC sees the board's periods as they are; with
# -icount the virtual clock drifts from the host's whenever QEMU runs ahead
# or falls behind (align=on only waits when it is ahead), and the periods the
# EC measures are QEMU's pacing, not the firmware's. BOARD_RT_QEMU_OPTS can
# add options (e.g. -icount shift=6,align=on to compare); the array
# BOARD_RT_PREFIX goes before the command (e.g. chrt -f 20).
qemu_start_pty() {
    local elf=$1 out=$2 args=$3
    # shellcheck disable=SC2086
    ${BOARD_RT_PREFIX[@]+"${BOARD_RT_PREFIX[@]}"} "$QEMU" -M mps2-an385 -nodefaults \
        -nic none -display none ${BOARD_RT_QEMU_OPTS:-} -semihosting-config enable=on,target=native \
        -serial "file:$out.raw" -serial pty \
        -kernel "$elf" -append "$args" >"$out.qemu" 2>&1 &
    qemu_pid=$!
    qemu_pty=""
    for _ in $(seq 100); do
        qemu_pty=$(sed -n 's/^char device redirected to \(\/dev\/[^ ]*\) (label serial1)$/\1/p' \
                   "$out.qemu")
        [ -n "$qemu_pty" ] && return 0
        sleep 0.1
    done
    return 1
}

# qemu_wait SECONDS: wait for the background QEMU to exit (kill it after);
# sets $qemu_rc; the console without carriage returns in $1's file.
qemu_wait() {
    local secs=$1 out=$2
    for _ in $(seq $((secs * 10))); do
        kill -0 "$qemu_pid" 2>/dev/null || break
        sleep 0.1
    done
    if kill -0 "$qemu_pid" 2>/dev/null; then
        kill "$qemu_pid"
        echo "(QEMU did not exit by itself: killed)"
    fi
    wait "$qemu_pid"
    qemu_rc=$?
    tr -d '\r\a' <"$out.raw" >"$out"
}
