#!/bin/bash
# fault_clockjump - the host's real-time clock stepped by an hour during a
# run (issue 25, docs/reliability.md), with Debian's libfaketime preloaded
# (libfaketimeMT: the INS has threads) reading its offset from a file that
# the test rewrites: +0, then +1 h at 1.2 s, back to +0 at 2.4 s, -1 h at
# 3.6 s. FAKETIME_DONT_FAKE_MONOTONIC=1: only CLOCK_REALTIME steps, as an
# operator's `date -s` or an NTP step would. The INS runs in real time with
# the link (ecsim attached), DX (an ALERT record every 50 ms), NMEA over
# UDP and the capture; GMT from the host clock (no --gmt). Checks:
#  - every frame ran to the QUIT (run + skipped = the QUIT frame + 1, a
#    skip only after a hold-up) and the link served the EC cleanly: the
#    frames and the link run on CLOCK_MONOTONIC;
#  - GMT follows the documented rule (operator.md, interface.md 6: GMT is
#    taken from the host clock at frame 0 and then advances with the
#    frames): the first alert's GMT is the host clock at the start, and
#    every DX record's GMT minus its sim_time_s is that same GMT, to the ms;
#  - the DX and NMEA time tags never go backwards and span the run (no
#    step of an hour);
#  - the step really happened: a probe (date under the same preload) reads
#    each offset while the INS runs.
set -u
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=link_lib.bash
. "$here/link_lib.bash"
JUDGE=(python3 "$here/fault_files.py")
FT=""
for f in /usr/lib/*/faketime/libfaketimeMT.so.1 /usr/lib/faketime/libfaketimeMT.so.1; do
    [ -e "$f" ] && FT=$f && break
done
[ -n "$FT" ] || { echo "FAIL: libfaketimeMT.so.1 missing (tools/prereq.sh installs faketime)"; exit 1; }
command -v capinfos >/dev/null || { echo "FAIL: capinfos missing"; exit 1; }
ASAN_LIB=$(ldd "$INS_BIN" | awk '/libasan/ { print $3 }')
SAN_RE='runtime error:|AddressSanitizer|LeakSanitizer|ThreadSanitizer|UndefinedBehaviorSanitizer'

jump_case() {
    local port sp rc t run skipped j g0 start_s probe
    {
        echo "@0 DX ON dx.csv"
        for t in $(seq 0.05 0.05 4.50); do
            echo "@$t ENTER"
        done
        echo "@4.8 QUIT"
    } >"$WORK/s.txt"
    echo "+0" >"$WORK/offset"
    export FAKETIME_TIMESTAMP_FILE="$WORK/offset" FAKETIME_NO_CACHE=1 FAKETIME_DONT_FAKE_MONOTONIC=1
    port=$((20000 + RANDOM % 20000))
    socat -u "UDP-RECV:$port,bind=127.0.0.1" "OPEN:$WORK/nmea.txt,creat,trunc" &
    sp=$!
    PIDS+=("$sp")
    start_s=$(date -u +%s)
    LD_PRELOAD="${ASAN_LIB:+$ASAN_LIB }$FT" \
        "$INS_BIN" --link "pty:$WORK/ins.pty" --quiet "${INS_RT[@]}" --headless \
        --script "$WORK/s.txt" --script-lenient --dx-dir "$WORK" --pcap "$WORK/cap.pcapng" \
        --nmea "udp:127.0.0.1:$port" </dev/null >"$WORK/ins.out" 2>"$WORK/ins.err" &
    INS_PID=$!
    PIDS+=("$INS_PID")
    wait_path "$WORK/ins.pty" || return
    (
        for step in "1.2 +3600" "1.2 +0" "1.2 -3600"; do
            sleep "${step%% *}"
            echo "${step##* }" >"$WORK/offset"
            # what a process under the same preload reads now (s since the epoch)
            echo "${step##* } $(LD_PRELOAD="$FT" date -u +%s) $(date -u +%s)" >>"$WORK/probe"
        done
    ) &
    PIDS+=("$!")
    run_ecsim ec "pty:$WORK/ins.pty" --select both --duration 4
    wait "$INS_PID"
    rc=$?
    unset FAKETIME_TIMESTAMP_FILE FAKETIME_NO_CACHE FAKETIME_DONT_FAKE_MONOTONIC
    sleep 0.2
    kill "$sp" 2>/dev/null
    wait "$sp" 2>/dev/null

    [ "$rc" -eq 0 ] && pass "exit status 0 at QUIT" || fail "exit status $rc"
    if grep -Eq "$SAN_RE" "$WORK/ins.err"; then
        fail "sanitizer report"
        grep -E -A12 "$SAN_RE" "$WORK/ins.err" | head -30
    fi
    # the steps took effect for a process under the preload
    while read -r off faked real; do
        [ $((faked - real - off)) -ge -1 ] && [ $((faked - real - off)) -le 1 ] &&
            pass "the host clock under libfaketime stepped to $off s" ||
            fail "probe: offset $off, faked $faked, real $real"
    done <"$WORK/probe"
    [ "$(wc -l <"$WORK/probe")" -eq 3 ] || fail "only $(wc -l <"$WORK/probe") clock steps made"
    # frames and link: the monotonic clock
    t=$(grep '^timer:' "$WORK/ins.err")
    run=$(sed -n 's/.* run \([0-9]*\),.*/\1/p' <<<"$t")
    skipped=$(sed -n 's/.* skipped \([0-9]*\),.*/\1/p' <<<"$t")
    [ "$((run + skipped))" -eq 1876 ] && pass "every frame to the QUIT (run $run, skipped $skipped)" ||
        fail "frames run ${run:-?} + skipped ${skipped:-?}, want 1876"
    if [ "$(missed_deadlines "$WORK/ec.sum" ins)" -eq 0 ]; then
        check_ec_clean "$WORK/ec.sum"
        check_ins_clean ins
        check_periods "$WORK/ec.sum"
    else
        check_recovered "$WORK/ec.sum" ins 0 4 "$(max_stall_us)"
        check_periods "$WORK/ec.sum" late
    fi
    # GMT: the host clock at frame 0, then the frames
    g0=$(sed -n 's/^\([0-9:.]*\) ALERT Initial Bit Test Successful.*/\1/p' "$WORK/ins.out")
    awk -v g="$g0" -v s="$start_s" 'BEGIN { split(g, a, ":"); ms = ((a[1] * 60 + a[2]) * 60 + a[3]) * 1000
        d = (ms - (s % 86400) * 1000) % 86400000; if (d < 0) d += 86400000; if (d > 43200000) d -= 86400000
        exit !(d >= -1000 && d <= 3000) }' &&
        pass "GMT at frame 0 ($g0) is the host clock at the start" ||
        fail "GMT at frame 0 $g0, the host clock said $(date -u -d "@$start_s" +%T)"
    j=$("${JUDGE[@]}" dx "$WORK/dx.csv") && pass "DX time tags never go backwards (${j//$'\n'/ })" ||
        fail "dx.csv: $j"
    # whole ms, rounded: "19.329" * 1000 is 19328.999... in floating point
    awk -F, -v g="$g0" 'NR > 1 { split($1, a, ":"); ms = int(((a[1] * 60 + a[2]) * 60 + a[3]) * 1000 + 0.5)
            split($2, b, "."); t = b[1] * 1000 + b[2]
            if (z == "") z = ms - t
            if (((ms - t - z) % 86400000) != 0) { print "FAIL: " $0; bad++ }
            n++; last = t }
        END { printf "%d records, the last at %.3f s\n", n, last / 1000; exit bad > 0 || n < 80 || last < 4400 }' \
        "$WORK/dx.csv" >"$WORK/gmtcheck" &&
        pass "every DX record's GMT = GMT at frame 0 + its sim_time_s ($(tail -1 "$WORK/gmtcheck"))" ||
        fail "DX GMT against sim time: $(head -3 "$WORK/gmtcheck")"
    j=$("${JUDGE[@]}" nmea "$WORK/nmea.txt") && pass "NMEA time tags never go backwards (${j//$'\n'/ })" ||
        fail "nmea: $j"
    awk -F, '$1 == "$PASHR" { t = $2; ms = ((substr(t, 1, 2) * 60 + substr(t, 3, 2)) * 60) * 1000 + substr(t, 5) * 1000
            if (first == "") first = ms; last = ms; n++ }
        END { d = (last - first) % 86400000; printf "%d PASHR over %.1f s\n", n, d / 1000; exit !(n >= 40 && d >= 4000 && d <= 5000) }' \
        "$WORK/nmea.txt" >"$WORK/span" && pass "NMEA: $(cat "$WORK/span"), no step" ||
        fail "NMEA span: $(cat "$WORK/span")"
    capinfos -c -M "$WORK/cap.pcapng" >/dev/null 2>&1 && pass "capinfos reads the capture" ||
        fail "capinfos: $(capinfos -c "$WORK/cap.pcapng" 2>&1 | tail -1)"
}

WORK="$BASE/jump"
mkdir -p "$WORK"
jump_case
finish
