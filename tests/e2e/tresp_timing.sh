#!/bin/bash
# tresp_timing - T_RESP as the EC sees it, in real time (interface.md 4,
# issue 9 item 3): ecsim never answers the first attempt of an attitude
# message (nortr@3/2:210: transfers 3, 5, ... 421), so the INS gives up on
# 210 SOMs and retransmits each once (answered). The INS measures, per
# transfer, the time from writing the SOM to the link to giving up (the
# alert's detail, "no RTR (N us)", and the summary's T_RESP line). Every
# EC must get at least 10.24 ms, and at most 12.80 ms plus this run's
# measured host noise (the frame timer's worst release latency plus the
# worst frame time). A failure on a host that demonstrably stalled the
# frames (slips: frames caught up back to back shorten a frame-counted
# timer) is run again, up to three attempts.
set -uo pipefail
: "${INS_BIN:?}" "${INS_BUILD_DIR:?}"
ECSIM="$INS_BUILD_DIR/tools/ecsim"
tmp=$(mktemp -d)
trap 'pkill -P $$ 2>/dev/null; rm -rf "$tmp"' EXIT
# fail / tfail / pass and attempt(): the one retry rule (timing checks are
# retried only when the frames slipped; functional ones never)
. "$(dirname "$0")/../common/retry.bash"
frames_slipped() {
    echo "(timer slips in this attempt: ${slips:-?})"
    (( ${slips:-0} > 0 ))
}
STALL_CHECK=frames_slipped

run_once() {
    rm -f "$tmp"/*
    "$INS_BIN" --headless --quiet --gmt 09:00:00 --link "pty:$tmp/ins.pty" --duration 17 \
        </dev/null >"$tmp/ins.out" 2>"$tmp/ins.err" &
    local ins=$!
    "$ECSIM" --link "pty:$tmp/ins.pty" --select att --quiet --fault nortr@3/2:210 \
        --duration 15 --summary "$tmp/ec.sum" >"$tmp/ec.out" 2>&1
    wait "$ins" || fail "ins exit status $?"
    # per transfer: the alert's measured time, in us
    sed -n 's/.* ALERT EC Response Timeout: no RTR (\([0-9]*\) us)$/\1/p' "$tmp/ins.out" \
        >"$tmp/us"
    local n min max lat fmax sum_line
    n=$(wc -l <"$tmp/us")
    min=$(sort -n "$tmp/us" | head -1)
    max=$(sort -n "$tmp/us" | tail -1)
    lat=$(sed -n 's/^timer: .* max \([0-9.]*\) us$/\1/p' "$tmp/ins.err")
    fmax=$(sed -n 's/^executive: .* max \([0-9.]*\) us, .*/\1/p' "$tmp/ins.err")
    slips=$(sed -n 's/^timer: .* slips \([0-9]*\),.*/\1/p' "$tmp/ins.err")
    sum_line=$(grep '^link T_RESP' "$tmp/ins.err")
    echo "per-transfer T_RESP: $n transfers, min $min us, max $max us (noise: release" \
         "latency max $lat us, frame max $fmax us, slips $slips)"
    echo "$sum_line"
    (( n >= 200 )) && pass "$n transfers measured (>= 200)" || tfail "$n transfers measured, want >= 200"
    [[ -n $min ]] && (( min >= 10240 )) && pass "min $min us >= 10240" ||
        tfail "min ${min:-?} us < 10240: an EC got less than T_RESP"
    local limit
    limit=$(awk -v l="${lat:-0}" -v f="${fmax:-0}" 'BEGIN { printf "%d", 12800 + l + f + 0.5 }')
    [[ -n $max ]] && (( max <= limit )) && pass "max $max us <= 12800 + noise = $limit" ||
        tfail "max ${max:-?} us > $limit"
    # the summary agrees with the per-transfer log
    [[ $sum_line == *" $n expiries, min $min us,"*"max $max us" ]] &&
        pass "the summary's T_RESP line agrees" || fail "summary: $sum_line"
    # each message arrived once, by its retransmission, and was valid
    local att inj
    att=$(sed -n 's/^att_msgs=//p' "$tmp/ec.sum")
    inj=$(sed -n 's/^faults_injected=//p' "$tmp/ec.sum")
    (( ${inj:-0} == 210 )) && pass "ecsim withheld RTR 210 times" || fail "ecsim faults_injected=$inj"
    (( ${att:-0} >= 200 )) && pass "ecsim received $att attitude messages" ||
        tfail "ecsim received ${att:-0} attitude messages"
    grep -q '^invalid_msgs=0$' "$tmp/ec.sum" && pass "no invalid message" || fail "invalid messages"
}

attempt --tag tresp_timing run_once
(( FAILS == 0 )) && echo "tresp_timing: ok" || { echo "$FAILS failure(s)"; exit 1; }
