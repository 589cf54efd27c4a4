#!/bin/bash
# fault_diskfull - a disk that fills in the middle of a run (issue 25,
# docs/reliability.md). In a private mount namespace (unshare --mount,
# root) the test makes a 128 KiB tmpfs for DX, the trace (a row every frame:
# about 100 KB/s) and the capture, and a second tmpfs, the spare disk. The
# INS runs in real time with the link (ecsim attached) and NMEA over UDP;
# its own outputs fill the small disk within about a second. Then:
#  - each file output raises its alert once ("DX Disk File Write Error"
#    with dx.csv: and with pcap:, the trace's "trace write error" notice),
#  - the others go on: every frame runs, ecsim is served cleanly, every
#    NMEA sentence is sent and received,
#  - nothing written before is damaged: DX and the trace parse to their
#    last whole line, tracecheck accepts the trace's rows, capinfos reads
#    the capture (its torn block cut off),
#  - DX ON restarts extraction on the spare disk: DX ON takes a name in
#    --dx-dir only (operator.md), so the DX directory holds spare.csv, a
#    symbolic link to a file on the spare disk (a regular file: accepted),
#  - the exit status at QUIT is 1 (trace and capture incomplete).
set -u
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=link_lib.bash
. "$here/link_lib.bash"
JUDGE=(python3 "$here/fault_files.py")
TRACECHECK="$INS_BUILD_DIR/tools/tracecheck"
[ -x "$TRACECHECK" ] || { echo "FAIL: $TRACECHECK not built"; exit 1; }
command -v capinfos >/dev/null || { echo "FAIL: capinfos missing"; exit 1; }
unshare --mount true 2>/dev/null ||
    { echo "FAIL: unshare --mount is refused here (needs root or CAP_SYS_ADMIN)"; exit 1; }

full_case() {
    local port sp rc
    mkdir -p "$WORK/small" "$WORK/spare" "$WORK/out"
    {
        echo "@0 DX ON dx.csv"
        for t in $(seq 0.05 0.05 3.95); do
            echo "@$t ENTER"
        done
        echo "@3.3 DX ON spare.csv"     # the small disk is full by about 2.6 s
        echo "@4.5 QUIT"
    } >"$WORK/s.txt"
    port=$((20000 + RANDOM % 20000))
    socat -u "UDP-RECV:$port,bind=127.0.0.1" "OPEN:$WORK/nmea.txt,creat,trunc" &
    sp=$!
    PIDS+=("$sp")
    # in the namespace: the two disks, the INS; the files copied out at the end
    unshare --mount bash -c '
        w=$1; shift
        mount -t tmpfs -o size=128k tmpfs "$w/small" || exit 99
        mount -t tmpfs -o size=1m tmpfs "$w/spare" || exit 99
        ln -s "$w/spare/spare.csv" "$w/small/spare.csv"
        rc=0
        "$@" --dx-dir "$w/small" --trace "$w/small/tr.csv" --pcap "$w/small/cap.pcapng" \
            </dev/null >"$w/ins.out" 2>"$w/ins.err" || rc=$?
        df -k "$w/small" >"$w/df.txt"
        cp "$w/small/dx.csv" "$w/small/tr.csv" "$w/small/cap.pcapng" "$w/spare/spare.csv" "$w/out/"
        exit $rc' _ "$WORK" "$INS_BIN" --link "pty:$WORK/ins.pty" --quiet "${INS_RT[@]}" --headless \
        --gmt 06:00:00 --script "$WORK/s.txt" --script-lenient --trace-every 1 --nmea "udp:127.0.0.1:$port" &
    INS_PID=$!
    PIDS+=("$INS_PID")
    wait_path "$WORK/ins.pty" || return
    run_ecsim ec "pty:$WORK/ins.pty" --select both --duration 3.6
    wait "$INS_PID"
    rc=$?
    sleep 0.2
    kill "$sp" 2>/dev/null
    wait "$sp" 2>/dev/null
    check_full "$rc"
}

check_full() {
    local rc=$1 n j t d run skipped l w s
    sed -n '2p' "$WORK/df.txt" | awk '{ print "note: the small disk at the end: " $3 " of " $2 " KiB used" }'
    [ "$rc" -eq 1 ] && pass "exit status 1 at QUIT (trace and capture incomplete)" ||
        fail "exit status $rc, want 1"
    n=$(grep -c 'ALERT DX Disk File Write Error: dx\.csv: No space left on device$' "$WORK/ins.out")
    [ "$n" -eq 1 ] && pass "DX: one 'DX Disk File Write Error' (ENOSPC)" || fail "DX write error alerts: $n, want 1"
    n=$(grep -c 'ALERT DX Disk File Write Error: pcap: No space left on device$' "$WORK/ins.out")
    [ "$n" -eq 1 ] && pass "capture: one 'DX Disk File Write Error' (ENOSPC)" || fail "capture alerts: $n, want 1"
    n=$(grep -c '^ins: trace write error: No space left on device' "$WORK/ins.err")
    [ "$n" -eq 1 ] && pass "trace: one write error notice" || fail "trace write error notices: $n, want 1"
    # the others went on
    t=$(grep '^timer:' "$WORK/ins.err")
    run=$(sed -n 's/.* run \([0-9]*\),.*/\1/p' <<<"$t")
    skipped=$(sed -n 's/.* skipped \([0-9]*\),.*/\1/p' <<<"$t")
    [ "$((run + skipped))" -eq 1759 ] && pass "every frame to the QUIT (run $run, skipped $skipped)" ||
        fail "frames run ${run:-?} + skipped ${skipped:-?}, want 1759"
    if [ "$(missed_deadlines "$WORK/ec.sum" ins)" -eq 0 ]; then
        check_ec_clean "$WORK/ec.sum"
        check_ins_clean ins
    else
        check_recovered "$WORK/ec.sum" ins 0 4 "$(max_stall_us)"
    fi
    l=$(grep '^nmea:' "$WORK/ins.err")
    s=$(sed -n 's/.*; \([0-9]*\) sentences.*/\1/p' <<<"$l")
    w=$(sed -n 's/.*: \([0-9]*\) written.*/\1/p' <<<"$l")
    j=$("${JUDGE[@]}" nmea "$WORK/nmea.txt") || fail "NMEA: $j"
    [ -n "$s" ] && [ "$w" = "$s" ] && [ "$(sed -n 's/^records=//p' <<<"$j")" = "$s" ] &&
        pass "NMEA: all $s sentences written and received" || fail "NMEA: $l; received: $j"
    # nothing written before is damaged
    # the failed buffer's records are counted lost, and none is left torn
    j=$("${JUDGE[@]}" dx "$WORK/out/dx.csv") && j=${j//$'\n'/ } && [[ $j == *"torn_bytes=0" ]] &&
        pass "dx.csv whole to its last record, nothing torn ($j)" || fail "dx.csv: $j"
    j=$("${JUDGE[@]}" trace "$WORK/out/tr.csv" --complete "$WORK/tr_whole.csv") ||
        fail "tr.csv: $j"
    "$TRACECHECK" --trace "$WORK/tr_whole.csv" --gmt 06:00:00 --every 1 >"$WORK/tc.out" 2>&1 &&
        pass "tracecheck accepts the trace's $(sed -n 's/^records=//p' <<<"$j") whole rows" ||
        fail "tracecheck: $(tail -2 "$WORK/tc.out")"
    d=$(capinfos -c -M "$WORK/out/cap.pcapng" 2>&1)
    grep -q '^Number of packets' <<<"$d" && ! grep -qi 'cut short\|error' <<<"$d" &&
        pass "capinfos reads the capture: $(sed -n 's/^Number of packets: *//p' <<<"$d") packets" ||
        fail "capinfos: $d"
    # DX restarted on the spare disk
    grep -q 'spare\.csv, state OFF, [0-9]* records written, 0 lost$' "$WORK/ins.err" &&
        pass "DX ON spare.csv: $(sed -n 's/^dx: .*spare\.csv, state OFF, //p' "$WORK/ins.err")" ||
        fail "DX on the spare disk: $(grep '^dx:' "$WORK/ins.err")"
    j=$("${JUDGE[@]}" dx "$WORK/out/spare.csv") && j=${j//$'\n'/ } && [[ $j == *"torn_bytes=0" ]] &&
        grep -q ',ALERT,DX Disk File Write Error,pcap: No space left on device$\|,ALERT,Invalid Enter' "$WORK/out/spare.csv" &&
        pass "spare.csv whole ($j)" || fail "spare.csv: $j"
}

WORK="$BASE/full"
mkdir -p "$WORK"
full_case
finish
