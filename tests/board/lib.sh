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

board_fails=0
check() {   # check DESCRIPTION COMMAND...
    local what=$1; shift
    if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; board_fails=$((board_fails + 1)); fi
}
finish() {
    echo "$board_fails failure(s)"
    test "$board_fails" -eq 0
}

if ! command -v "$QEMU" >/dev/null 2>&1; then
    echo "FAIL: $QEMU not found (apt-get install qemu-system-arm)"
    exit 1
fi

# qemu_run ELF CONSOLE_FILE UART1_SPEC ARGS -> $qemu_rc; the console (UART0)
# without carriage returns in CONSOLE_FILE.
qemu_run() {
    local elf=$1 out=$2 uart1=$3 args=$4
    timeout "${BOARD_TIMEOUT:-300}" "$QEMU" -M mps2-an385 -nodefaults -nic none -display none \
        -icount "$BOARD_ICOUNT" -semihosting-config enable=on,target=native \
        -serial "file:$out.raw" -serial "$uart1" \
        -kernel "$elf" -append "$args" 2>"$out.qemu"
    qemu_rc=$?
    tr -d '\r' <"$out.raw" >"$out"
}
