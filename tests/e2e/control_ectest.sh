#!/bin/bash
# e2e: the acceptance run started from the control port (EC TEST,
# docs/control.md) while the INS runs with ecsim attached and the link
# already ENABLED: the INS drops the link, ecsim enables again, the cases
# are judged as from the command line, the JUnit report lands in --dx-dir
# and the INS goes on running (a second run, a run stopped); and an EC
# that NAKs valid messages, tested so, never passes. The harness is
# tests/e2e/control_ectest_drive.py (tools/python/insctl.py).
. "$(dirname "$0")/ectest_lib.bash"

DRIVE="$(dirname "$0")/control_ectest_drive.py"
export PYTHONPATH="${INS_SOURCE_DIR:?}/tools/python"

# port_run NAME MODE [ecsim faults...]: ins --control with the link, ecsim
# attached (no selection script: EC TEST here runs no select case), the
# driver in MODE; its lines in $WORK/NAME.drive, the INS's exit in INS_RC.
port_run() {
    local name=$1 mode=$2 f faults=()
    shift 2
    for f in "$@"; do faults+=(--fault "$f"); done
    "${PIN[@]}" "$INS_BIN" --link "pty:$WORK/$name.pty" --control "unix:$WORK/$name.ctl" \
        --dx-dir "$WORK" --quiet --headless "${INS_RT[@]}" --duration 400 </dev/null \
        >"$WORK/$name.out" 2>"$WORK/$name.err" &
    INS_PID=$!
    PIDS+=("$INS_PID")
    wait_path "$WORK/$name.pty" || return 1
    "${PIN[@]}" "${RT[@]}" "$ECSIM" --link "pty:$WORK/$name.pty" --quiet --duration 400 \
        "${faults[@]}" >"$WORK/$name.ec.out" 2>"$WORK/$name.ec.err" &
    local ec=$!
    PIDS+=("$ec")
    timeout 300 python3 "$DRIVE" "unix:$WORK/$name.ctl" "$mode" >"$WORK/$name.drive" 2>&1
    DRIVE_RC=$?
    wait "$INS_PID"
    INS_RC=$?
    kill "$ec" 2>/dev/null
    wait "$ec" 2>/dev/null
    sed 's/^/  /' "$WORK/$name.drive"
}

# has NAME REGEX: the driver printed a line matching REGEX
has() {
    grep -Eq "$2" "$WORK/$1.drive"
}

# done_of NAME RUN: the done line of that run
done_of() {
    sed -n "s/^done: $2 //p" "$WORK/$1.drive"
}

# frames_went_on NAME: after each run the INS's frames still advanced
frames_went_on() {
    local n bad
    n=$(grep -c '^frames:' "$WORK/$1.drive")
    bad=$(awk '/^frames:/ && $3 <= $2' "$WORK/$1.drive" | wc -l)
    if [ "$n" -ge 1 ] && [ "$bad" -eq 0 ]; then
        pass "$1: the INS ran on after the runs ($n checks)"
    else
        fail "$1: the INS's frames did not advance after a run ($n checks, $bad stood still)"
    fi
}

good_case() {
    port_run good good
    [ "$DRIVE_RC" -eq 0 ] && pass "driver ended cleanly" || fail "driver exit $DRIVE_RC"
    [ "$INS_RC" -eq 0 ] && pass "ins exit 0 (a port run does not end the program)" ||
        fail "ins exit $INS_RC, want 0"
    has good '^refused: EC TEST STOP: no acceptance run' && pass "STOP with no run: refused" ||
        fail "STOP with no run not refused"
    has good '^refused: EC TEST all JUNIT \.\./good\.xml: EC TEST: JUNIT wants a file name' &&
        pass "a JUnit path outside --dx-dir: refused" || fail "JUNIT ../good.xml not refused"
    has good '^refused: EC TEST all JUNIT good.pty: EC TEST: JUNIT names something in --dx-dir that is not a regular file' &&
        pass "a JUnit name that is a link: refused" || fail "JUNIT good.pty (a link) not refused"
    has good '^refused: EC TEST all JUNIT rec1.csv: EC TEST: JUNIT names the DX file' &&
        pass "the DX file as the JUnit name: refused" || fail "JUNIT rec1.csv (the DX file) not refused"
    [ "$(head -1 "$WORK/rec1.csv" 2>/dev/null)" = "gmt,sim_time_s,event,name,value" ] &&
        pass "the recording rec1.csv is a DX file still" || fail "rec1.csv is not the DX recording"
    has good '^refused: EC TEST nosuch: EC TEST: an unknown case name' &&
        pass "an unknown case: refused" || fail "EC TEST nosuch not refused"
    has good '^refused: EC TEST all: an acceptance run is going' &&
        pass "a second run while one goes: refused" || fail "a second run was not refused"
    has good '^reply: run_id=1 cases=4 junit=good.xml' && pass "run 1 started: 4 cases" ||
        fail "run 1 did not start as asked"
    # the verdicts of the good EC: read from the reports (a failure only
    # time explains is a timing one: ectest_junit.py, docs/ecsim.md "Retries")
    junit_check good --cases 4
    local d1 d2 d3
    d1=$(done_of good 1)
    case $d1 in
    "PASSED run=4 failed=0 errors=0 junit=good.xml") pass "run 1: $d1" ;;
    *) rfail "run 1: '$d1', want PASSED with the 4 cases and good.xml" ;;
    esac
    junit_check good2 --cases 1
    d2=$(done_of good 2)
    case $d2 in
    "PASSED run=1 failed=0 errors=0 junit=good2.xml") pass "run 2 (again, same INS): $d2" ;;
    *) rfail "run 2: '$d2', want PASSED" ;;
    esac
    # stopped after 1 s: nothing failed, the rest not judged
    d3=$(done_of good 3)
    local n_cases
    n_cases=$("$INS_BIN" --ec-test list | grep -c '^[a-z]')
    case $d3 in
    "INCONCLUSIVE run=$n_cases failed=0 errors="*" junit=-") pass "run 3, stopped: $d3" ;;
    *) fail "run 3 (EC TEST STOP): '$d3', want INCONCLUSIVE, $n_cases cases, none failed" ;;
    esac
    has good "^case: 3 conduct ERROR not run: the run was stopped" &&
        pass "run 3: the cases after the stop are not judged, and say why" ||
        fail "run 3: conduct's ERROR after the stop missing"
    frames_went_on good
    # the console's verdict line is the done event's (whatever it was)
    grep -q "ectest: run 1: ${d1%% *} " "$WORK/good.err" && pass "the console said run 1's verdict" ||
        fail "the console's verdict line of run 1 is not '${d1%% *}'"
}

faulty_case() {
    # from its 100th transfer on, ecsim NAKs every 4th valid message
    port_run faulty faulty "nak@100/4:100000"
    [ "$DRIVE_RC" -eq 0 ] && pass "driver ended cleanly" || fail "driver exit $DRIVE_RC"
    [ "$INS_RC" -eq 0 ] && pass "ins exit 0" || fail "ins exit $INS_RC, want 0"
    local d
    d=$(done_of faulty 1)
    # never PASSED: the verdict users ship on (functional, never retried)
    case $d in
    PASSED*|"") fail "the faulty EC: '$d': it must not pass" ;;
    *) pass "the faulty EC does not pass: $d" ;;
    esac
    # FAILED with the NAK as evidence (a host hold-up can leave a case not
    # judged instead: then only INCONCLUSIVE, timing)
    case $d in
    FAILED*) pass "the faulty EC FAILED" ;;
    *) tfail "the faulty EC: '$d', want FAILED" ;;
    esac
    if xmllint --noout --schema "$INS_SOURCE_DIR/tests/junit/ant-junit.xsd" "$WORK/bad.xml" \
        2>/dev/null; then
        pass "bad.xml validates against the Ant JUnit schema"
    else
        fail "bad.xml missing or invalid"
    fi
    case $d in
    FAILED*)
        grep -q "NAK to EOM, want ACK" "$WORK/bad.xml" &&
            pass "bad.xml's failures show the EC's NAK of a valid message" ||
            fail "bad.xml: FAILED without the NAK as evidence"
        ;;
    esac
    frames_went_on faulty
}

FINAL=0
attempt --tag good good_case || FINAL=$((FINAL + 1))
attempt --tag faulty faulty_case || FINAL=$((FINAL + 1))
FAILS=$FINAL
finish
