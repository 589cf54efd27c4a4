#!/bin/bash
# e2e: the acceptance run's JUnit report against the Ant JUnit schema
# (tests/junit/ant-junit.xsd) with xmllint, and its exit status
# (docs/ec-acceptance.md, "Exit status"), for each kind of verdict:
#   - no EC at all on the link: every case an <error> (the run could not
#     judge), exit 7 (inconclusive);
#   - the reference EC: every case passes, exit 0;
#   - an EC that does not answer the INS's first SOM: `enable` a <failure>,
#     exit 1.
# And that the schema has teeth: a report with a testcase's own
# <system-out>, or without its timestamp, is rejected.
. "$(dirname "$0")/ectest_lib.bash"

XSD="${INS_SOURCE_DIR:?INS_SOURCE_DIR is not set (run through ctest)}/tests/junit/ant-junit.xsd"
command -v xmllint >/dev/null || { echo "FAIL: xmllint (libxml2-utils, tools/prereq.sh)"; exit 1; }

valid() {   # valid FILE WHAT
    if xmllint --noout --schema "$XSD" "$1" 2>"$1.lint"; then
        pass "$2: valid against the Ant JUnit schema"
    else
        fail "$2: not valid: $(tail -n 2 "$1.lint" | head -n 1)"
    fi
}

count() {   # count FILE ELEMENT: how many <ELEMENT ...> the report has
    grep -c "<$2[ >]" "$1"
}

schema_has_teeth() {
    local good=$1
    sed 's|</testcase>|<system-out>x</system-out></testcase>|' "$good" >"$BASE/bad1.xml"
    grep -q "<system-out>x</system-out></testcase>" "$BASE/bad1.xml" ||
        sed 's|<testcase \(.*\)/>|<testcase \1><system-out>x</system-out></testcase>|' \
            "$good" >"$BASE/bad1.xml"
    sed 's/ timestamp="[^"]*"//' "$good" >"$BASE/bad2.xml"
    sed 's| hostname="[^"]*"| hostname=""|' "$good" >"$BASE/bad3.xml"
    local f
    for f in bad1 bad2 bad3; do
        if cmp -s "$good" "$BASE/$f.xml"; then
            fail "negative control $f: the mutation changed nothing"
        elif xmllint --noout --schema "$XSD" "$BASE/$f.xml" 2>/dev/null; then
            fail "negative control $f: the schema accepted a report it must reject"
        else
            pass "negative control $f: rejected by the schema"
        fi
    done
}

no_ec() {
    local x="$BASE/noec.xml"
    "$INS_BIN" --link "pty:$BASE/noec.pty" --quiet --ec-test enable,rtr_ack,conduct --ec-wait 1 \
        --junit "$x" </dev/null >"$BASE/noec.out" 2>"$BASE/noec.err"
    local rc=$?
    [ "$rc" -eq 7 ] && pass "no EC: ins exit 7 (inconclusive)" || fail "no EC: ins exit $rc, want 7"
    grep -q '^ectest: INCONCLUSIVE' "$BASE/noec.out" && pass "no EC: the verdict line says INCONCLUSIVE" \
        || fail "no EC: no 'ectest: INCONCLUSIVE' line"
    valid "$x" "no EC"
    [ "$(count "$x" error)" -eq 3 ] && [ "$(count "$x" failure)" -eq 0 ] &&
        pass "no EC: 3 <error>, no <failure>" ||
        fail "no EC: $(count "$x" error) <error> and $(count "$x" failure) <failure>, want 3 and 0"
    grep -q 'timestamp="[0-9]\{4\}-[0-9][0-9]-[0-9][0-9]T[0-9:]\{8\}" hostname="[^"]' "$x" &&
        pass "no EC: the suite has its timestamp and hostname" || fail "no EC: timestamp/hostname"
    schema_has_teeth "$x"
}

clean_ec() {
    ectest_run clean pty 5 enable,rtr_ack,conduct
    junit_check clean --cases 3
    ins_rc_ok 0 "the reference EC"
    valid "$WORK/clean.xml" "the reference EC"
    grep -q '^ectest: PASSED' "$WORK/clean.out" && pass "the verdict line says PASSED" \
        || [ "${HELD:-0}" -gt 0 ] || rfail "no 'ectest: PASSED' line"
}

failing_ec() {
    ectest_run nortr pty 5 enable,conduct nortr@1
    junit_check nortr --cases 2 --fail enable,conduct --evidence "enable: no RTR to the SOM" \
        --evidence "conduct: EC Response Timeout: no RTR"
    ins_rc_ok 1 "an EC that leaves the INS's first SOM unanswered"
    valid "$WORK/nortr.xml" "a failing EC"
    grep -q '^ectest: FAILED' "$WORK/nortr.out" && pass "the verdict line says FAILED" \
        || fail "no 'ectest: FAILED' line"
}

no_ec
FINAL=$FAILS
attempt --tag clean clean_ec || FINAL=$((FINAL + 1))
attempt --tag nortr failing_ec || FINAL=$((FINAL + 1))
FAILS=$FINAL
finish
