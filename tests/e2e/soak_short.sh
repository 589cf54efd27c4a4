#!/bin/bash
# e2e: the adversarial soak of the real INS over a real pty, shortened
# (tools/soak, docs/reliability.md). Every scenario kind runs once, in an
# order the seed decides, then random ones until the 30 s budget is spent;
# after each, a well-behaved EC enables the link and receives both periodic
# messages for 3 s (periods, time tags, validity); at the end the INS stops
# on SIGTERM within 2 s and its exit counters equal the reference model's
# exactly (link errors = bad bytes sent, words rx = good words sent). Any
# sanitizer report on the INS's stderr fails. About 70-90 s.
#
# The seed is printed; SOAK_SEED=N replays its choices. soak exits 3 when
# the only failure was the periods, in windows where the host visibly held
# an end up (the 10 ms deadlines of the link do not survive a stalled
# host): the case is then run once more with a new seed, up to three
# attempts (tests/common/retry.bash's attempt()).
set -u

: "${INS_BIN:?INS_BIN is not set (run through ctest)}"
: "${INS_BUILD_DIR:?INS_BUILD_DIR is not set (run through ctest)}"
SOAK="$INS_BUILD_DIR/tools/soak"
[ -x "$SOAK" ] || { echo "FAIL: $SOAK not built"; exit 1; }

BASE=$(mktemp -d "${TMPDIR:-/tmp}/ins-soak.XXXXXX")

# Real-time priority where the host grants it (as link_lib.bash): the
# link's deadlines are 10 ms. It changes nothing in the protocol.
RT=()
INS_RT=()
if [ -z "${INS_E2E_NO_RT:-}" ] && chrt -f 20 true 2>/dev/null; then
    RT=(chrt -f 20)
    INS_RT=(--ins-arg --rt-priority --ins-arg 30)
fi

# fail / tfail and attempt(): the one retry rule (tests/common/retry.bash).
# soak's status 3 is a timing failure on a measured stall (soak measured it
# itself, in the windows it judged); every other status is functional.
. "$(dirname "$0")/../common/retry.bash"
soak_measured_stall() {
    [ "$rc" -eq 3 ]
}
STALL_CHECK=soak_measured_stall
rc=1
soak_once() {
    local seed
    seed=${SOAK_SEED:-$(( $(date +%s%N) % 4294967296 ))}
    echo "--- attempt $ATTEMPT_N, seed $seed"
    "${RT[@]}" "$SOAK" --ins "$INS_BIN" --seconds 30 --check-seconds 3 --scenario-seconds 1.5 \
        --seed "$seed" --log "$SOAK_BASE/soak$ATTEMPT_N.log" --workdir "$SOAK_BASE/run$ATTEMPT_N" "${INS_RT[@]}"
    rc=$?
    if [ "$rc" -ne 0 ]; then
        echo "--- the INS's stderr (last lines):"
        tail -n 30 "$SOAK_BASE/run$ATTEMPT_N/ins.err" | sed 's/^/  ins: /'
        echo "--- the soak log's failures and retries (last ones):"
        grep -E "FAIL|RETRY" "$SOAK_BASE/soak$ATTEMPT_N.log" | tail -n 10 | cut -c1-400 | sed 's/^/  /'
    fi
    case $rc in
    0) ;;
    3) tfail "soak: only the periods failed, on a host that held an end up (status 3)" ;;
    *) fail "soak exit status $rc" ;;
    esac
}
# attempt() makes $BASE/TAG.N for each attempt; soak keeps its own files
SOAK_BASE=$BASE
BASE=
attempt --tag soak soak_once
BASE=$SOAK_BASE
if [ "$FAILS" -eq 0 ]; then
    rm -rf "$BASE"
    echo "all checks passed"
    exit 0
fi
echo "FAIL: soak exit status $rc (files kept in $BASE)"
exit 1
