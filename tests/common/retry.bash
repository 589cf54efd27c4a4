# retry.bash - the one retry rule of the real-time tests (sourced by
# tests/e2e/link_lib.bash, tests/e2e/tresp_timing.sh and tests/board/lib.sh;
# not a test itself). docs/verification.md, "Retries", says why.
#
# A real-time case on a shared host may fail because the host held a
# process up (this VM stalls whole processes for 10-100 ms now and then).
# Such a failure is run again - but only when BOTH hold:
#   - every check that failed is a timing check (tfail / tcheck): a
#     deadline, a period, a response time, or a count that a deadline missed
#     in transit changes by itself (timeouts, retransmissions, drops,
#     re-enablings, the protocol errors of a late answer);
#   - the attempt measured a stall (the caller's STALL_CHECK function: the
#     INS's release latency, timer slips, deadline misses seen in transit).
# A functional check (fail / check: a count of words, NAKs, link errors or
# alerts that no timing changes, a value, a state, an exit status, a file)
# is never retried: one functional failure fails the case at once, whatever
# the host did.
#
# The case function runs with FAILS and TFAILS at 0 and WORK set to a fresh
# directory ($BASE/TAG.N). TOTAL_FAILS sums the failures of every attempt.

FAILS=0
TFAILS=0
TOTAL_FAILS=0
ATTEMPT_N=1
# the function that says whether this attempt measured a stall (exit 0)
STALL_CHECK=${STALL_CHECK:-false}
# run before and after each attempt (e.g. reset a case's own state; stop
# what the case left running)
ATTEMPT_SETUP=${ATTEMPT_SETUP:-true}
ATTEMPT_CLEANUP=${ATTEMPT_CLEANUP:-true}

# fail TEXT: a functional check failed (never retried)
fail() {
    echo "FAIL: $*"
    FAILS=$((FAILS + 1))
}

# tfail TEXT: a timing check failed (retried when a stall was measured)
tfail() {
    echo "FAIL (timing): $*"
    FAILS=$((FAILS + 1))
    TFAILS=$((TFAILS + 1))
}

pass() {
    echo "ok: $*"
}

# attempt [--tag TAG] FUNCTION ARGS...: the case, up to three attempts by the
# rule above; status 0 when an attempt passed.
attempt() {
    local tag=attempt n
    if [ "${1:-}" = --tag ]; then
        tag=$2
        shift 2
    fi
    for n in 1 2 3; do
        ATTEMPT_N=$n
        if [ -n "${BASE:-}" ]; then
            WORK="$BASE/$tag.$n"
            mkdir -p "$WORK"
        fi
        FAILS=0
        TFAILS=0
        "$ATTEMPT_SETUP"
        "$@"
        "$ATTEMPT_CLEANUP"
        [ "$FAILS" -eq 0 ] && return 0
        TOTAL_FAILS=$((TOTAL_FAILS + FAILS))
        if [ "$TFAILS" -lt "$FAILS" ]; then
            echo "not retried: $((FAILS - TFAILS)) functional check(s) of $tag failed" \
                 "(no stall of the host explains a count, a value or a state)"
            return 1
        fi
        if [ "$n" -lt 3 ] && "$STALL_CHECK"; then
            echo "RETRY: $FAILS timing check(s) of $tag failed on a host that missed" \
                 "real-time deadlines (measured above); running the case once more"
            continue
        fi
        [ "$n" -lt 3 ] && echo "not retried: no stall of the host was measured"
        return 1
    done
}
