#!/bin/bash
# e2e: a garbage flood from the EC over a real pty.
#  1. 8 s of garbage (100 kB/s of bytes that never form a frame), half
#     frames, stray data words and unknown EFs between the EC's frames: the
#     INS does not crash, counts exactly every garbage byte as a link error
#     and every unknown EF as a protocol error, and loses no frame - every
#     message arrives on time, no NAK, no timeout, no retransmission. On a
#     host that held either end past a 10 ms deadline (the INS's or ecsim's
#     timeouts say so), the exact counts stay exact and the timeouts are
#     checked to be few and recovered (check_recovered in link_lib.bash).
#  2. 2 s of raw random bytes (line codes included: false frames, broken
#     transfers): the INS does not crash and the link recovers by itself -
#     clean and enabled for the last seconds of the run (a deadline missed
#     then, a host hold-up, is told apart from the flood's doing).
. "$(dirname "$0")/link_lib.bash"

case_body() {
    echo "--- framed garbage"
    start_ins ins "pty:$WORK/ins.pty" --duration 60
    wait_path "$WORK/ins.pty" || return
    run_ecsim ec "pty:$WORK/ins.pty" --select both --duration 10.5 \
        --fault 'garbage@1s-9s/2ms:200' --fault 'halfframe@1.5s-8.5s/250ms' \
        --fault 'flood@2s-8s/1s:1000' --fault 'efflood@5s:50'
    # ecsim's closing ATTN4: the INS says so before it is stopped
    wait_alert ins "EC Communications Down" 1
    stop_ins ins
    g=$(key "$WORK/ec.sum" garbage_bytes)
    num_check "garbage bytes sent" "$g" ">" 700000
    le=$(ins_counter ins "link errors")
    [ "$le" = "$g" ] && pass "INS link errors = garbage bytes sent ($g): no frame lost" \
        || fail "INS link errors = $le, garbage bytes sent = $g"
    if [ "$(missed_deadlines "$WORK/ec.sum" ins)" -eq 0 ]; then
        check_ec_clean "$WORK/ec.sum"
        check_periods "$WORK/ec.sum"
        pe=$(ins_counter ins "protocol errors")
        [ "$pe" = "50" ] && pass "INS protocol errors = 50 unknown EFs" || fail "INS protocol errors = $pe, want 50"
        for c in "NAK rx" "tx overflow"; do
            v=$(ins_counter ins "$c")
            [ "$v" = "0" ] && pass "INS $c = 0" || fail "INS $c = $v, want 0"
        done
        for c in timeouts retransmissions drops; do
            v=$(ins_counter ins "$c")
            [ "$v" = "0" ] && pass "INS $c = 0" || tfail "INS $c = $v, want 0"
        done
    else
        check_recovered "$WORK/ec.sum" ins 50 6 "$(max_stall_us)"
        check_periods "$WORK/ec.sum" late
    fi
    [ "$(alert_count ins "EC Communications Down")" -eq 1 ] \
        && pass "the link stayed up through the flood (one 'Down': the closing ATTN4)" \
        || tfail "'EC Communications Down' raised $(alert_count ins "EC Communications Down") times, want 1"

    echo "--- raw random bytes"
    start_ins ins2 "pty:$WORK/ins2.pty" --duration 60
    wait_path "$WORK/ins2.pty" || return
    run_ecsim ec2 "pty:$WORK/ins2.pty" --select both --duration 8 \
        --fault 'rawgarbage@1s-3s/2ms:200'
    kill -0 "$INS_PID" 2>/dev/null && pass "the INS survived the raw flood" || fail "the INS died"
    stop_ins ins2
    num_check "raw garbage bytes sent" "$(key "$WORK/ec2.sum" rawgarbage_bytes)" ">" 150000
    [ "$(key "$WORK/ec2.sum" state)" = "ENABLED" ] && pass "enabled at the end" \
        || tfail "state at the end $(key "$WORK/ec2.sum" state), want ENABLED"
    la=$(key "$WORK/ec2.sum" last_anomaly_s)
    if awk -v t="$la" 'BEGIN { exit !(t < 5.5) }'; then
        pass "last anomaly seen by ecsim (s) = $la (< 5.5)"
    else
        # a deadline missed later (a host hold-up) is not the flood's doing
        echo "note: ecsim saw an anomaly at $la s, after the flood"
        num_check "ecsim anomalies after 5.5 s but deadline misses" \
            "$(anomalies_after "$WORK/ec2.err" 5.5 untimed)" "==" 0
        num_tcheck "ecsim deadline misses after 5.5 s" "$(anomalies_after "$WORK/ec2.err" 5.5 timed)" "<=" 2
    fi
    num_tcheck "last message received (s)" "$(key "$WORK/ec2.sum" last_msg_s)" ">" 7.8
    le=$(ins_counter ins2 "link errors")
    num_check "INS link errors" "$le" ">" 100000
}

attempt case_body
finish
