#!/bin/bash
# e2e: scripted EC faults against the real INS over a pty, one ecsim run
# each against the same INS (each run enables the link anew), checking the
# INS's reaction (its alerts) and ecsim's view of it.
. "$(dirname "$0")/link_lib.bash"

case_body() {
    start_ins ins "pty:$WORK/ins.pty" --duration 120
    wait_path "$WORK/ins.pty" || return

    # phase NAME DURATION FAULT...: one ecsim run; alerts counted before/after
    phase() {
        local name=$1 dur=$2
        shift 2
        local args=()
        for f in "$@"; do args+=(--fault "$f"); done
        echo "--- $name: $*"
        snap_before=$(cat "$WORK/ins.out")
        run_ecsim "$name" "pty:$WORK/ins.pty" --select both --duration "$dur" "${args[@]}"
        sleep 0.2
        S="$WORK/$name.sum"
        NEW=$(diff <(echo "$snap_before") "$WORK/ins.out" | sed -n 's/^> //p')
    }
    new_alerts() {
        echo "$NEW" | grep -c "ALERT $1"
    }
    # an alert or a count that a deadline missed in transit changes by
    # itself (a retransmission, a drop, a re-enabling, a timeout) is a
    # timing check (tests/common/retry.bash); every other is functional
    timed_alert() {
        case $1 in
        "Message Retransmission Failed"|"EC Communications Down"|"EC Communications Enabled"|\
        "EC Response Timeout") return 0 ;;
        esac
        return 1
    }
    timed_key() {
        case $1 in
        retransmissions_seen|enabled_count|silences|enable_attempts|protocol_errors|state) return 0 ;;
        esac
        return 1
    }
    want_alerts() {
        local n f=fail
        timed_alert "$1" && f=tfail
        n=$(new_alerts "$1")
        [ "$n" -eq "$2" ] && pass "INS raised '$1' ${2}x" || $f "INS raised '$1' ${n}x, want $2"
    }
    want_key() {
        local f=fail
        timed_key "$1" && f=tfail
        [ "$(key "$S" "$1")" = "$2" ] && pass "ecsim $1 = $2" || $f "ecsim $1 = $(key "$S" "$1"), want $2"
    }

    phase nak 2.5 nak@5
    want_alerts "NAK Received from EC" 1
    want_alerts "Message Retransmission Failed" 0
    want_key naks_sent 1
    want_key retransmissions_seen 1
    want_key enabled_count 1

    phase drop 2.5 nak@5:2
    want_alerts "NAK Received from EC" 2
    want_alerts "Message Retransmission Failed" 1
    want_alerts "EC Communications Down" 1      # the closing ATTN4 only
    want_key enabled_count 1
    want_key silences 0

    phase down 3 nak@5:4
    want_alerts "Message Retransmission Failed" 2
    want_alerts "EC Communications Down" 2      # two drops in a row, then ATTN4
    want_key silences 1
    want_key enabled_count 2

    phase nortr 2.5 nortr@5
    want_alerts "EC Response Timeout" 1
    want_alerts "Message Retransmission Failed" 0
    want_key enabled_count 1

    phase invalid 3 badtype@1s badcount@1.5s badpattern@2s
    want_alerts "Invalid Message Type in Message" 1
    want_alerts "Invalid Number of Words in Message" 1
    want_alerts "Invalid Test Pattern Received" 1
    want_key naks_expected 3
    want_key unexpected_acks 0
    want_key state ENABLED

    phase badtest 3 badtest
    want_alerts "Invalid Test Pattern Received" 1
    want_alerts "EC Communications Enabled" 1
    want_key enable_attempts 2
    want_key naks_expected 1

    phase attn 3.5 attn4@1s:0.5s attn2@2.2s
    want_alerts "EC Communications Down" 3      # ATTN4, ATTN2, the closing ATTN4
    want_alerts "EC Communications Enabled" 3
    want_key words_while_disabled 0
    want_key enabled_count 3

    phase select 3 select@1s:att
    want_alerts "Select Message Received from EC" 2
    want_key data_id 0x0001

    stop_ins ins
    for ph in nak drop down nortr invalid badtest attn select; do
        for k in link_errors protocol_errors invalid_msgs range_errors words_while_disabled; do
            f=fail
            timed_key "$k" && f=tfail
            [ "$(key "$WORK/$ph.sum" $k)" = "0" ] || $f "$ph: ecsim $k = $(key "$WORK/$ph.sum" $k)"
        done
    done
}

attempt case_body
finish
