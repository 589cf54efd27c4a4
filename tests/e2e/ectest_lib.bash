# ectest_lib.bash - shared by tests/e2e/ectest_*.sh (sourced, not a test
# itself): ins --ec-test against tools/ecsim in real time, the JUnit report
# read by ectest_junit.py (Python's xml.etree). Builds on link_lib.bash.
. "$(dirname "$0")/link_lib.bash"
# named here too, for cmake/ins_groups.cmake (it reads one sourced file deep)
ECSIM="$INS_BUILD_DIR/tools/ecsim"

JUNIT_PY="$(dirname "$0")/ectest_junit.py"
command -v python3 >/dev/null || { echo "FAIL: python3 is needed to read the JUnit report"; exit 1; }

# The selections the select case waits for, as ecsim's script (docs/ec-acceptance.md):
# attitude only, navigation only, both, then select 0 and enabling again.
SELECT_SCRIPT=(--fault select@1s:att --fault select@2s:nav --fault select@3s:both
               --fault select0@4s:500ms)

# The INS and ecsim on one CPU (the last), where taskset works and
# INS_E2E_NO_PIN is not set: on this VM one vCPU is now and then held up
# for up to 100 ms while the other runs; on one CPU both are held up
# together, the INS sees it (its frames fall apart) and does not judge the
# EC by answers that could not come (docs/ec-acceptance.md, "Verdicts"),
# instead of blaming the EC for a hold-up of its CPU alone.
PIN=()
if [ -z "${INS_E2E_NO_PIN:-}" ] && taskset -c "$(($(nproc) - 1))" true 2>/dev/null; then
    PIN=(taskset -c "$(($(nproc) - 1))")
fi

# ecsim's warnings that a 10 ms deadline was missed in transit and that no
# case of the acceptance run provokes (it withholds answers on purpose, so
# "T_RESP expired awaiting", "ATTN1 from the INS" and "our ACK reached the
# INS late" are expected; these two are not): the INS sent a SOM again
# although ecsim had answered it, or ecsim's input timed out on the INS.
EC_MISS_RE=(-e "while transfer #[0-9]* was open" -e "T_RESP expired after")

# ins_rc_ok WANT WHAT: the INS's exit status is WANT (1 or 7 also allowed
# when cases were let pass as not judged, HELD: 1 a failure, 7 inconclusive).
ins_rc_ok() {
    if [ "$INS_RC" -eq "$1" ] || { [ "${HELD:-0}" -gt 0 ] && { [ "$INS_RC" -eq 1 ] || [ "$INS_RC" -eq 7 ]; }; }; then
        pass "$2: ins exit $INS_RC"
    else
        rfail "$2: ins exit $INS_RC, want $1"
    fi
}

# rfail TEXT: a check that follows the verdicts of the last report read
# (junit_check): timing when every failure of that report was (JUNIT_TIMING
# 1), else functional.
rfail() {
    if [ "${JUNIT_TIMING:-0}" -eq 1 ]; then
        tfail "$*"
    else
        fail "$*"
    fi
}

# More options of the INS's acceptance run (a test sets them before ectest_run).
EC_TEST_OPTS=()

# ectest_run NAME pty|fifo PERIOD_S SPEC [ecsim faults...]: the INS with
# --ec-test SPEC and ecsim (with the selection script) until the INS ends;
# its exit status in INS_RC, the report in $WORK/NAME.xml, the wall time in
# RUN_S.
ectest_run() {
    local name=$1 kind=$2 period=$3 spec=$4 lspec path t0 f
    shift 4
    case $kind in
    pty) lspec="pty:$WORK/$name.pty"; path="$WORK/$name.pty" ;;
    fifo) lspec="fifo:$WORK/$name.fifo"; path="$WORK/$name.fifo/ins2ec" ;;
    esac
    local faults=()
    for f in "$@"; do faults+=(--fault "$f"); done
    t0=$(date +%s.%N)
    "${PIN[@]}" "$INS_BIN" --link "$lspec" --quiet "${INS_RT[@]}" "${EC_TEST_OPTS[@]}" --ec-test "$spec" \
        --junit "$WORK/$name.xml" --ec-period "$period" --ec-wait 20 </dev/null \
        >"$WORK/$name.out" 2>"$WORK/$name.err" &
    INS_PID=$!
    PIDS+=("$INS_PID")
    wait_path "$path" || return 1
    "${PIN[@]}" "${RT[@]}" "$ECSIM" --link "$lspec" --quiet --duration 600 "${SELECT_SCRIPT[@]}" \
        "${faults[@]}" >"$WORK/$name.ec.out" 2>"$WORK/$name.ec.err" &
    local ec=$!
    PIDS+=("$ec")
    wait "$INS_PID"
    INS_RC=$?
    kill "$ec" 2>/dev/null
    wait "$ec" 2>/dev/null
    RUN_S=$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
    sed -n '/^--- EC acceptance/,$p' "$WORK/$name.out"
    echo "acceptance run: $RUN_S s wall"
}

# junit_check NAME ARGS...: ectest_junit.py on $WORK/NAME.xml; STALLED set
# to the cases the INS marked as held up by the host, HELD to the cases not
# judged for it that were let pass. In the last attempt only (ATTEMPT_N 3):
# at most 2 cases not judged, and - when ecsim saw deadlines missed in
# transit - failures of rtr_ack, periods or conduct that a few such misses
# account for, and up to 3 failures during which the INS says the host held
# it up for two T_RESP or more, are noted and let pass (the convention of docs/ecsim.md "The
# end-to-end tests", check_recovered: a failure the host caused is retried;
# what remains after that is said, not hidden).
junit_check() {
    local name=$1 out held=()
    shift
    if [ "${ATTEMPT_N:-1}" -ge 3 ]; then
        held=(--held-ok 2 --stalled-ok 3)
        [ "$(cat "$WORK"/*.ec.err 2>/dev/null | grep -c "${EC_MISS_RE[@]}")" -gt 0 ] &&
            held+=(--transit)
    fi
    out=$(python3 "$JUNIT_PY" "$WORK/$name.xml" "$@" "${held[@]}")
    local rc=$?
    echo "$out" | sed 's/^/  /'
    local tf ff
    tf=$(echo "$out" | sed -n 's/^timing: //p')
    ff=$(echo "$out" | sed -n 's/^functional: //p')
    JUNIT_TIMING=0
    [ "${tf:-0}" -gt 0 ] && [ "${ff:-1}" -eq 0 ] && JUNIT_TIMING=1
    STALLED=$(echo "$out" | sed -n 's/^stalled: //p')
    STALLED=${STALLED:-0}
    HELD=$(echo "$out" | sed -n 's/^held: //p')
    HELD=${HELD:-0}
    if [ "$rc" -eq 0 ]; then
        pass "JUnit report $name.xml"
    else
        rfail "JUnit report $name.xml"
    fi
}

# host_stalled: signs that the real-time premise did not hold in this
# attempt (the INS's frames released over 5 ms late, a case the INS marked
# as held up, or a deadline ecsim saw missed in transit that no case provokes).
host_stalled() {
    local stall misses
    stall=$(max_stall_us)
    misses=$(cat "$WORK"/*.ec.err 2>/dev/null | grep -c "${EC_MISS_RE[@]}")
    echo "(longest hold-up of the INS's frames ${stall:-?} us, cases marked held up:" \
         "${STALLED:-0}, deadline misses in transit seen by ecsim: $misses)"
    [ "${STALLED:-0}" -gt 0 ] || [ "$misses" -gt 0 ] ||
        awk -v s="${stall:-0}" 'BEGIN { exit !(s > 5000) }'
}

# The retries are link_lib.bash's attempt() (tests/common/retry.bash): a
# case runs again only when every failed check was a timing one and the
# attempt measured a stall (host_stalled); each attempt starts with no case
# marked held up.
ectest_setup() {
    STALLED=0
    JUNIT_TIMING=0
}
STALL_CHECK=host_stalled
ATTEMPT_SETUP=ectest_setup
