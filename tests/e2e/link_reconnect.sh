#!/bin/bash
# e2e: the peer disappears and comes back. ecsim is killed (SIGKILL, no
# ATTN4) while the link is enabled: the INS's transfers time out, two
# messages are dropped and the link goes DOWN; a new ecsim enables it again
# without restarting the INS, and runs clean (or, where the host made an
# end miss a deadline, with every error recovered: check_recovered in
# link_lib.bash). Over a pty and a FIFO pair.
. "$(dirname "$0")/link_lib.bash"

reconnect_case() {
    local kind=$1 spec=$2 path=$3
    echo "--- $kind"
    start_ins "ins_$kind" "$spec" --duration 60
    wait_path "$path" || return
    "${RT[@]}" "$ECSIM" --link "$spec" --quiet >"$WORK/a_$kind.out" 2>&1 &
    local a=$!
    PIDS+=("$a")
    wait_alert "ins_$kind" "EC Communications Enabled" 1 || return
    sleep 1
    kill -9 "$a"
    wait "$a" 2>/dev/null
    wait_alert "ins_$kind" "EC Communications Down" 1 && pass "$kind: link DOWN after the EC vanished"
    [ "$(alert_count "ins_$kind" "Message Retransmission Failed")" -eq 2 ] \
        && pass "$kind: two messages dropped" \
        || tfail "$kind: 'Message Retransmission Failed' raised $(alert_count "ins_$kind" "Message Retransmission Failed") times, want 2"
    sleep 0.5
    run_ecsim "b_$kind" "$spec" --select both --duration 4
    stop_ins "ins_$kind"
    # the vanished EC cost 4 timeouts: two messages, each sent twice
    if [ "$(missed_deadlines "$WORK/b_$kind.sum" "ins_$kind" 4)" -eq 0 ]; then
        if [ "$EC_RC" -eq 0 ]; then
            pass "$kind: second ecsim exit status 0"
        elif [ "$EC_RC" -eq 1 ]; then
            tfail "$kind: second ecsim exit status 1 (anomalies)"
        else
            fail "$kind: second ecsim exit status $EC_RC"
        fi
        check_ec_clean "$WORK/b_$kind.sum"
        check_periods "$WORK/b_$kind.sum"
    else
        REC_TIMEOUTS=4 REC_RETRANS=2 REC_DROPS=2 \
            check_recovered "$WORK/b_$kind.sum" "ins_$kind" 0 3 "$(max_stall_us)"
        check_periods "$WORK/b_$kind.sum" late
    fi
    [ "$(alert_count "ins_$kind" "EC Communications Enabled")" -eq 2 ] \
        && pass "$kind: enabled again without restarting the INS" \
        || tfail "$kind: 'EC Communications Enabled' raised $(alert_count "ins_$kind" "EC Communications Enabled") times, want 2"
    local d
    d=$(ins_counter "ins_$kind" drops)
    [ "$d" = "2" ] && pass "$kind: INS drops = 2" || tfail "$kind: INS drops = $d, want 2"
    d=$(ins_counter "ins_$kind" "link errors")
    [ "$d" = "0" ] && pass "$kind: INS link errors = 0" || fail "$kind: INS link errors = $d, want 0"
}

case_body() {
    reconnect_case pty "pty:$WORK/ins.pty" "$WORK/ins.pty"
    reconnect_case fifo "fifo:$WORK/fifo" "$WORK/fifo/ins2ec"
}

attempt case_body
finish
