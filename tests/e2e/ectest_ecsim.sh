#!/bin/bash
# e2e: ins --ec-test (the acceptance run of the EC, docs/ec-acceptance.md)
# against tools/ecsim, the reference EC: every case passes over a pty (the
# whole run, the periods case 60 s) and a subset over a FIFO pair; the
# JUnit report read with xml.etree; the list and the usage errors.
. "$(dirname "$0")/ectest_lib.bash"

N_CASES=$("$INS_BIN" --ec-test list | grep -c '^[a-z]')

usage_cases() {
    local out rc
    out=$("$INS_BIN" --ec-test list)
    rc=$?
    [ "$rc" -eq 0 ] && pass "--ec-test list exits 0" || fail "--ec-test list exit $rc"
    [ "$N_CASES" -ge 17 ] && pass "$N_CASES cases listed" || fail "$N_CASES cases listed, want >= 17"
    [ "$(echo "$out" | grep '^[a-z]' | grep -vc 'interface\.md')" -eq 0 ] \
        && pass "every case cites its clause of interface.md" \
        || fail "a case without its interface.md clause"
    for bad in "--ec-test nosuch --link pty:$BASE/u.pty" "--ec-test all" \
               "--ec-test all --link pty:$BASE/u.pty --virtual-time --duration 1" \
               "--junit $BASE/u.xml" "--ec-test all --link pty:$BASE/u.pty --ec-wait 0" \
               "--ec-test all --link pty:$BASE/u.pty --ec-repeat 0"; do
        # shellcheck disable=SC2086
        "$INS_BIN" $bad </dev/null >"$BASE/u.out" 2>"$BASE/u.err"
        rc=$?
        if [ "$rc" -eq 2 ] && grep -q "^ins: " "$BASE/u.err"; then
            pass "ins $bad: usage error ($(head -1 "$BASE/u.err"))"
        else
            fail "ins $bad: exit $rc, want 2 with a reason"
        fi
    done
    [ ! -e "$BASE/u.xml" ] && pass "no report written on a usage error" || fail "u.xml written"
}

clean_pty() {
    ectest_run all pty 60 all
    junit_check all --cases "$N_CASES"
    ins_rc_ok 0 "--ec-test all"
    if [ "$HELD" -eq 0 ]; then
        grep -q "^$N_CASES cases: $N_CASES passed, 0 failed, 0 errors" "$WORK/all.out" \
            && pass "the summary table: all passed" \
            || rfail "the summary table does not say all passed"
    fi
    grep -q "JUnit report: $WORK/all.xml" "$WORK/all.out" && pass "the report is named" \
        || fail "no 'JUnit report:' line"
    # the whole run with the defaults (--ec-period 60, --ec-repeat 10) under
    # 4 minutes (docs/ec-acceptance.md; about 90 s)
    awk -v s="$RUN_S" 'BEGIN { exit !(s < 240) }' \
        && pass "the whole acceptance run took $RUN_S s (under 4 minutes)" \
        || tfail "the whole acceptance run took $RUN_S s, want under 4 minutes"
}

fifo_subset() {
    local spec=enable,rtr_ack,nak_check,resend,link_drop,conduct
    ectest_run sub fifo 10 "$spec"
    junit_check sub --cases 6
    ins_rc_ok 0 "--ec-test $spec over FIFOs"
}

usage_cases
FINAL=$FAILS
attempt --tag pty clean_pty || FINAL=$((FINAL + 1))
attempt --tag fifo fifo_subset || FINAL=$((FINAL + 1))
FAILS=$FINAL
finish
