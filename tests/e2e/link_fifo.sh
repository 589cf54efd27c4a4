#!/bin/bash
# e2e: the real ins and tools/ecsim over a FIFO pair: enabling, 10 s of both
# periodic messages, periods checked, zero errors on both sides.
. "$(dirname "$0")/link_lib.bash"

case_body() {
    start_ins ins "fifo:$WORK/fifo" --duration 60
    wait_path "$WORK/fifo/ins2ec" || return
    run_ecsim ec "fifo:$WORK/fifo" --select both --duration 10.5
    stop_ins ins

    [ "$EC_RC" -eq 0 ] && pass "ecsim exit status 0" || fail "ecsim exit status $EC_RC"
    check_ec_clean "$WORK/ec.sum"
    num_check "time to enable (s)" "$(key "$WORK/ec.sum" enable_time_s)" "<" 0.5
    num_check "selection in force (s)" "$(key "$WORK/ec.sum" select_time_s)" ">" 10
    check_periods "$WORK/ec.sum"
    check_ins_clean ins
    grep -q "ALERT EC Communications Enabled" "$WORK/ins.out" && pass "INS alert: EC Communications Enabled" \
        || fail "no 'EC Communications Enabled' alert from the INS"
}

attempt case_body
finish
