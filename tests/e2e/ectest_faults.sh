#!/bin/bash
# e2e: the fault table of docs/ec-acceptance.md ("ecsim's faults and the
# cases they fail"): for every run of the table, ins --ec-test all against
# ecsim with that run's faults (and the selection script); exactly the
# union of the run's cases fails, none is an error, and each row's evidence
# is in the failure of its case. The table is read from the document, so
# the document and the test cannot disagree.
. "$(dirname "$0")/ectest_lib.bash"

DOC="${INS_SOURCE_DIR:?INS_SOURCE_DIR is not set (run through ctest)}/docs/ec-acceptance.md"
N_CASES=$("$INS_BIN" --ec-test list | grep -c '^[a-z]')
# nak_nav's probes a second each: one of each kind here (its K = 3 is
# ectest_ecsim's); no row of the table aims at it
EC_TEST_OPTS=(--ec-repeat-nav 1)

# run|fault|fails|evidence, one line per row of the table
ROWS=$(python3 - "$DOC" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
m = re.search(r"<!-- fault-table: begin -->(.*?)<!-- fault-table: end -->", text, re.S)
if not m:
    sys.exit("no fault table in " + sys.argv[1])
for line in m.group(1).splitlines():
    cells = [c.strip() for c in line.strip().strip("|").split("|")]
    if len(cells) != 4 or cells[0] in ("run", "") or set(cells[0]) <= set("-"):
        continue
    run, fault, fails, ev = cells
    print("|".join([run, fault.strip("`"), fails.replace(" ", ""), ev.strip("`")]))
PY
) || { echo "FAIL: cannot read the fault table of $DOC"; exit 1; }
[ -n "$ROWS" ] || { echo "FAIL: the fault table of $DOC is empty"; exit 1; }
RUNS=$(echo "$ROWS" | cut -d'|' -f1 | awk '!seen[$0]++')
echo "fault table: $(echo "$ROWS" | wc -l) rows in $(echo "$RUNS" | wc -l) runs"

one_run() {
    local run=$1 faults=() fails="" ev=() f c e
    while IFS='|' read -r _ f c e; do
        faults+=("$f")
        fails="$fails,$c"
        ev+=(--evidence "$e")
    done < <(echo "$ROWS" | awk -F'|' -v r="$run" '$1 == r')
    fails=$(echo "$fails" | tr ',' '\n' | awk 'NF && !seen[$0]++' | paste -sd, -)
    echo "--- run $run: ecsim --fault ${faults[*]}; want failed: $fails"
    ectest_run "$run" pty 5 all "${faults[@]}"
    [ "$INS_RC" -eq 1 ] && pass "run $run: ins exit 1 (a case failed)" \
        || fail "run $run: ins exit $INS_RC, want 1"
    junit_check "$run" --cases "$N_CASES" --fail "$fails" "${ev[@]}"
}

FINAL=0
for run in $RUNS; do
    attempt --tag "$run" one_run "$run" || FINAL=$((FINAL + 1))
done
FAILS=$FINAL
finish
