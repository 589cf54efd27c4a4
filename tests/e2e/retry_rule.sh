#!/bin/bash
# e2e (no program run): the one retry rule of the real-time tests,
# tests/common/retry.bash, on made-up cases - a functional failure is never
# retried, whatever the host did; a timing failure is retried only when the
# attempt measured a stall, three attempts at most. Under a second.
set -u
. "$(dirname "$0")/../common/retry.bash"
BASE=$(mktemp -d "${TMPDIR:-/tmp}/ins-retry.XXXXXX")
trap 'rm -rf "$BASE"' EXIT

RESULTS=()
want() {   # want DESC GOT WANT
    if [ "$2" = "$3" ]; then
        RESULTS+=("ok: $1 ($2)")
    else
        RESULTS+=("FAIL: $1: got '$2', want '$3'")
    fi
}

RUNS=0
STALL=no
stalled() { [ "$STALL" = yes ]; }
STALL_CHECK=stalled
# a case: its kinds of failure per attempt, e.g. "t f" = a timing and a
# functional failure in attempt 1; "-" = passes
PLAN=()
case_fn() {
    local k
    RUNS=$((RUNS + 1))
    for k in ${PLAN[$((ATTEMPT_N - 1))]}; do
        case $k in
        t) tfail "made-up timing check" ;;
        f) fail "made-up functional check" ;;
        esac
    done
    [ -d "$WORK" ] || fail "no fresh directory for attempt $ATTEMPT_N"
}

# try DESC STALL "PLAN1" "PLAN2" "PLAN3" WANT_STATUS WANT_RUNS
try() {
    local desc=$1 rc out
    STALL=$2
    PLAN=("$3" "$4" "$5")
    RUNS=0
    out=$(attempt --tag "t$RANDOM" case_fn; echo "rc=$?"; echo "runs=$RUNS")
    rc=$(echo "$out" | sed -n 's/^rc=//p')
    want "$desc: status" "$rc" "$6"
    want "$desc: attempts" "$(echo "$out" | sed -n 's/^runs=//p')" "$7"
    echo "$out" | sed 's/^/    /'
}

try "passes at once" yes "-" "-" "-" 0 1
try "a functional failure on a stalled host: never retried" yes "f" "-" "-" 1 1
try "a functional failure beside a timing one: not retried" yes "t f" "-" "-" 1 1
try "a timing failure on a stalled host: retried, then passes" yes "t" "-" "-" 0 2
try "a timing failure with no stall measured: not retried" no "t" "-" "-" 1 1
try "timing failures three times on a stalled host: fails" yes "t" "t t" "t" 1 3
try "a functional failure in the retry: fails there" yes "t" "f" "-" 1 2

printf '%s\n' "${RESULTS[@]}"
n=$(printf '%s\n' "${RESULTS[@]}" | grep -c '^FAIL')
[ "$n" -eq 0 ] && { echo "all checks passed"; exit 0; }
echo "$n check(s) failed"
exit 1
