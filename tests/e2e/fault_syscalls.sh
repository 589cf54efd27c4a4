#!/bin/bash
# fault_syscalls - failing system calls injected with libfiu (issue 25,
# docs/reliability.md "Faults of the machine"). The INS runs in real time
# with everything on - the link (ecsim attached), DX, the trace, the
# capture, NMEA over UDP (socat listens) and over a pty (socat reads) -
# under libfiu's POSIX wrappers (what `fiu-run -x -f ""` preloads) and
# tests/e2e/fault_shim.c, which arms the case's fault when the frame timer
# starts (start-up is not under test) and adds openat(). Cases:
#   write_eio, write_enospc, write_eintr, write_eagain: write, writev,
#       pwrite, send (NMEA UDP) and fwrite (the trace) fail at P, one errno;
#   write_short: write returns less than asked (libfiu's .../reduce);
#   read_eintr, read_eagain, read_eio: read (the link) fails at 2 %;
#   open_dx: openat fails (EMFILE): two DX ON, two alerts, the run goes on;
#   malloc: malloc, calloc, realloc fail at 5 % after start-up.
# P is drawn from 1-5 % by the seed (printed; FAULT_SEED=N repeats it). For
# each case: the frames all ran (frames run + skipped = the QUIT frame + 1,
# a skip only after a hold-up the statistics show), the link served the EC
# (ecsim: enabled, no error of the words; a deadline missed in transit by a
# held-up host weighed by check_recovered, never retried), each output's
# alert at most once per episode and exactly when the output failed, what
# was dropped counted exactly (capture: packets + lost = words rx + tx; DX:
# the file's records = records written; NMEA: written + dropped + refused
# + errors = sentences, and what the listener got = written), every file
# whole up to its last record (tests/e2e/fault_files.py; capinfos; the
# trace's rows accepted by tools/tracecheck), the documented exit status
# (1 exactly when the trace or the capture is incomplete, else 0), and no
# sanitizer report (run it against the debug build: ctest --preset debug).
# FAULT_CASES="NAME ..." runs only those cases.
set -u
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=link_lib.bash
. "$here/link_lib.bash"
JUDGE=(python3 "$here/fault_files.py")
TRACECHECK="$INS_BUILD_DIR/tools/tracecheck"
SHIM="$INS_BUILD_DIR/tests/libfault_shim.so"
FIU_DIR=/usr/lib/fiu
for f in "$FIU_DIR/fiu_posix_preload.so" "$FIU_DIR/fiu_run_preload.so"; do
    [ -e "$f" ] || { echo "FAIL: $f missing (tools/prereq.sh installs fiu-utils)"; exit 1; }
done
[ -e "$SHIM" ] || { echo "FAIL: $SHIM not built (libfiu-dev missing at configure time?)"; exit 1; }
[ -x "$TRACECHECK" ] || { echo "FAIL: $TRACECHECK not built"; exit 1; }
command -v capinfos >/dev/null || { echo "FAIL: capinfos (tshark's wireshark-common) missing"; exit 1; }

SEED=${FAULT_SEED:-$(( $(date +%s) % 100000 ))}
echo "seed $SEED (FAULT_SEED=$SEED repeats the probabilities and libfiu's draws)"
RANDOM=$SEED
# a sanitizer build's runtime must come first among the preloads
ASAN_LIB=$(ldd "$INS_BIN" | awk '/libasan/ { print $3 }')
SAN_RE='runtime error:|AddressSanitizer|LeakSanitizer|ThreadSanitizer|UndefinedBehaviorSanitizer'
QUIT_S=4
# the INS's frames: 0 .. the one QUIT runs in
FRAMES_WANT=$(awk -v q=$QUIT_S 'BEGIN { f = q / 0.00256; n = int(f); if (n < f) n++; print n + 1 }')

# the script: DX on, then an ENTER with nothing staged every 50 ms (refused:
# --script-lenient; an ALERT record each,
# the motion untouched: the trace stays checkable), QUIT at QUIT_S
make_script() {
    local t
    {
        echo "@0 DX ON dx.csv"
        [ "${1:-}" = open ] && echo "@2 DX ON dx2.csv"
        for t in $(seq 0.20 0.05 3.60); do
            echo "@$t ENTER"
        done
        echo "@$QUIT_S QUIT"
    } >"$WORK/s.txt"
}

stat_line() { grep "^$1" "$WORK/ins.err" | tail -1; }
num() { sed -n "s/.*$1 \([0-9][0-9]*\).*/\1/p" <<<"$2" | head -1; }

# run_case NAME 'FIU COMMANDS' [open]
run_case() {
    local name=$1 cmds=$2 port rc sp1 sp2
    # FAULT_CASES="write_eio open_dx": only those (by hand)
    [ -z "${FAULT_CASES:-}" ] || [[ " $FAULT_CASES " == *" $name "* ]] || return 0
    WORK="$BASE/$name"
    mkdir -p "$WORK"
    FAILS=0
    echo "---- $name: $cmds"
    make_script "${3:-}"
    # gcc makes fprintf(stderr, "constant") an fwrite: where the case fails
    # fwrite, the INS's own diagnostic lines may be lost with it
    DIAG_FWRITE=0
    [[ $cmds == *posix/stdio/rw/fwrite* ]] && DIAG_FWRITE=1
    port=$((20000 + RANDOM % 20000))
    socat -u "UDP-RECV:$port,bind=127.0.0.1" "OPEN:$WORK/nmea_udp.txt,creat,trunc" &
    sp1=$!
    PIDS+=("$sp1")
    LD_PRELOAD="${ASAN_LIB:+$ASAN_LIB }$FIU_DIR/fiu_run_preload.so $FIU_DIR/fiu_posix_preload.so $SHIM" \
    FIU_ENABLE="" FIU_CTRL_FIFO="" INS_FIU_SEED=$SEED INS_FIU_AFTER_START="$cmds" \
        "$INS_BIN" --link "pty:$WORK/ins.pty" --quiet "${INS_RT[@]}" --headless --gmt 06:00:00 \
        --script "$WORK/s.txt" --script-lenient --dx-dir "$WORK" --trace "$WORK/tr.csv" --trace-every 39 \
        --pcap "$WORK/cap.pcapng" --nmea "udp:127.0.0.1:$port" --nmea "pty:$WORK/nmea.pty" \
        </dev/null >"$WORK/ins.out" 2>"$WORK/ins.err" &
    INS_PID=$!
    PIDS+=("$INS_PID")
    # (a start that fails is this case's failure: counted before returning)
    wait_path "$WORK/ins.pty" || { TOTAL_FAILS=$((TOTAL_FAILS + FAILS)); return; }
    wait_path "$WORK/nmea.pty" || { TOTAL_FAILS=$((TOTAL_FAILS + FAILS)); return; }
    socat -u "FILE:$WORK/nmea.pty,raw,echo=0" "OPEN:$WORK/nmea_pty.txt,creat,trunc" 2>/dev/null &
    sp2=$!
    PIDS+=("$sp2")
    run_ecsim ec "pty:$WORK/ins.pty" --select both --duration 3
    wait "$INS_PID"
    rc=$?
    sleep 0.2
    kill "$sp1" "$sp2" 2>/dev/null
    wait "$sp1" "$sp2" 2>/dev/null
    check_case "$name" "$rc" "${3:-}"
    [ "$FAILS" -eq 0 ] && echo "ok: $name" || TOTAL_FAILS=$((TOTAL_FAILS + FAILS))
}

check_frames() {
    local t run skipped lat
    t=$(stat_line "timer:")
    run=$(num "run" "$t")
    skipped=$(num "skipped" "$t")
    lat=$(sed -n 's/.*release latency mean [0-9.]* us max \([0-9]*\).*/\1/p' <<<"$t")
    if [ -z "$run" ]; then
        fail "no timer statistics"
        sed 's/^/  ins: /' "$WORK/ins.err" | tail -20
        return
    fi
    [ "$((run + skipped))" -eq "$FRAMES_WANT" ] && pass "frames run $run + skipped $skipped = $FRAMES_WANT" ||
        fail "frames run $run + skipped $skipped, want $FRAMES_WANT (QUIT at ${QUIT_S} s)"
    # the timer catches up 8 frames: a skip needs a hold-up of more than 8 x 2.56 ms
    [ "$skipped" -eq 0 ] || [ "${lat:-0}" -gt 20480 ] ||
        fail "$skipped frames skipped, but the longest hold-up was only ${lat} us"
}

check_link() {
    local s="$WORK/ec.sum" v
    [ -s "$s" ] || { fail "no ecsim summary"; return; }
    if [ "$(missed_deadlines "$s" ins)" -eq 0 ]; then
        check_ec_clean "$s"
        check_ins_clean ins
    else
        check_recovered "$s" ins 0 4 "$(max_stall_us)"
        v=$(ins_counter ins "link errors")
        [ "$v" = "0" ] || fail "INS link errors = $v, want 0"
    fi
    num_check "attitude messages ecsim got" "$(key "$s" att_msgs)" ">=" 30
    v=$(grep '^link counters:' "$WORK/ins.err" | sed -n 's/.*TX ERRORS \([0-9]*\).*/\1/p')
    echo "note: link writes that failed (kept queued, sent later): ${v:-?}"
    LINK_TX_ERRORS=${v:-0}
}

check_dx() {
    local d j recs alerts written lost
    d=$(stat_line "dx:")
    alerts=$(grep -c "ALERT DX Disk File Write Error: dx\.csv:" "$WORK/ins.out")
    if [ "$1" = open ]; then
        [ "$(grep -c 'ALERT Unable To Open DX File: dx\.csv: Too many open files$' "$WORK/ins.out")" -eq 1 ] &&
        [ "$(grep -c 'ALERT Unable To Open DX File: dx2\.csv: Too many open files$' "$WORK/ins.out")" -eq 1 ] &&
            pass "DX ON refused twice, one 'Unable To Open DX File' each" ||
            fail "want one 'Unable To Open DX File' per DX ON: $(grep -c 'Unable To Open' "$WORK/ins.out")"
        [ ! -e "$WORK/dx.csv" ] && [ ! -e "$WORK/dx2.csv" ] || fail "a DX file was made"
        return
    fi
    [ -e "$WORK/dx.csv" ] || { fail "no dx.csv"; return; }
    j=$("${JUDGE[@]}" dx "$WORK/dx.csv") || fail "dx.csv damaged: $j"
    recs=$(sed -n 's/^records=//p' <<<"$j")
    written=$(sed -n 's/.*, \([0-9]*\) records written, \([0-9]*\) lost.*/\1/p' <<<"$d")
    lost=$(sed -n 's/.*, \([0-9]*\) records written, \([0-9]*\) lost.*/\2/p' <<<"$d")
    [ -n "$written" ] || { fail "no DX statistics: $d"; return; }
    # every record written is in the file, whole; none of a failed buffer is
    [ "$recs" = "$written" ] && pass "dx.csv holds the $recs records written" ||
        fail "dx.csv holds $recs records; the INS says: $d"
    if [ "$alerts" -eq 1 ]; then
        DX_EPISODES=1
        num_check "DX records counted lost at its write error" "$lost" ">=" 1
    elif [ "$alerts" -eq 0 ]; then
        [ "$lost" -eq 0 ] || fail "DX lost records without an alert: $d"
    else
        fail "'DX Disk File Write Error' for dx.csv raised $alerts times in one episode"
    fi
}

check_pcap() {
    local p pk lost drop rx tx alerts n
    p=$(stat_line "pcap:")
    pk=$(sed -n 's/.*: \([0-9]*\) packets.*/\1/p' <<<"$p")
    drop=$(sed -n 's/.*; \([0-9]*\) dropped.*/\1/p' <<<"$p")
    lost=$(sed -n 's/.*, \([0-9]*\) lost.*/\1/p' <<<"$p")
    rx=$(grep '^link:' "$WORK/ins.err" | sed -n 's/.*words rx \([0-9]*\) tx \([0-9]*\).*/\1/p')
    tx=$(grep '^link:' "$WORK/ins.err" | sed -n 's/.*words rx \([0-9]*\) tx \([0-9]*\).*/\2/p')
    [ -n "$pk" ] && [ -n "$rx" ] || { fail "no pcap or link statistics: $p"; return; }
    [ $((pk + lost + drop)) -eq $((rx + tx)) ] &&
        pass "capture: $pk packets + $lost lost + $drop dropped = words rx $rx + tx $tx" ||
        fail "capture: $pk + $lost lost + $drop dropped != words rx $rx + tx $tx"
    n=$(capinfos -c -M "$WORK/cap.pcapng" 2>&1 | sed -n 's/^Number of packets: *//p')
    [ "$n" = "$pk" ] && pass "capinfos reads the $pk packets" ||
        fail "capinfos: ${n:-error} packets, the INS wrote $pk: $(capinfos -c "$WORK/cap.pcapng" 2>&1 | tail -2)"
    alerts=$(grep -c "ALERT DX Disk File Write Error: pcap:" "$WORK/ins.out")
    if [ "$lost" -gt 0 ]; then
        PCAP_FAILED=1
        [ "$alerts" -eq 1 ] && pass "capture failed: one alert, $lost packets counted lost" ||
            fail "capture failed ($lost lost) with $alerts alerts, want 1"
        grep -q "^ins: pcap file incomplete" "$WORK/ins.err" || [ "$DIAG_FWRITE" -eq 1 ] ||
            fail "no 'pcap file incomplete'"
    else
        [ "$alerts" -eq 0 ] || fail "a capture alert with nothing lost"
    fi
}

check_nmea() {
    local l written dropped refused errors sentences got j
    l=$(stat_line "nmea:")
    sentences=$(sed -n 's/.*; \([0-9]*\) sentences.*/\1/p' <<<"$l")
    # udp
    written=$(sed -n 's/.*udp [^:]*:[0-9]*: \([0-9]*\) written.*/\1/p' <<<"$l")
    dropped=$(sed -n 's/.*udp [^:]*:[0-9]*: [0-9]* written, \([0-9]*\) dropped.*/\1/p' <<<"$l")
    refused=$(sed -n 's/.*udp .*, \([0-9]*\) refused.*/\1/p' <<<"$l")
    errors=$(sed -n 's/.*refused (nobody listening), \([0-9]*\) errors.*/\1/p' <<<"$l")
    errors=${errors:-0}
    [ -n "$written" ] || { fail "no NMEA statistics: $l"; return; }
    [ $((written + dropped + refused + errors)) -eq "$sentences" ] &&
        pass "NMEA udp: $written written + $dropped dropped + $refused refused + $errors errors = $sentences" ||
        fail "NMEA udp: $written + $dropped + $refused + $errors != $sentences sentences"
    j=$("${JUDGE[@]}" nmea "$WORK/nmea_udp.txt") || fail "NMEA udp damaged: $j"
    got=$(sed -n 's/^records=//p' <<<"$j")
    [ "$got" = "$written" ] && pass "the UDP listener got the $written sentences written" ||
        fail "the UDP listener got $got sentences, the INS wrote $written"
    # pty: the reader attaches late and the pty may drop at the end: whole sentences only
    j=$("${JUDGE[@]}" nmea "$WORK/nmea_pty.txt") || fail "NMEA pty damaged: $j"
    written=$(sed -n 's/.*pty [^;]*: \([0-9]*\) written.*/\1/p' <<<"$l")
    got=$(sed -n 's/^records=//p' <<<"$j")
    num_check "NMEA pty sentences the reader got, of $written written" "$got" "<=" "$written"
    num_check "NMEA pty sentences the reader got" "$got" ">" 0
}

check_trace() {
    local j recs torn
    j=$("${JUDGE[@]}" trace "$WORK/tr.csv" --complete "$WORK/tr_whole.csv") || fail "trace damaged: $j"
    recs=$(sed -n 's/^records=//p' <<<"$j")
    if grep -q "trace write error\|^ins: trace file incomplete" "$WORK/ins.err" ||
            [ "$recs" -lt $(( (FRAMES_WANT - 1) / 39 + 1 )) ]; then
        TRACE_FAILED=1
        grep -q "^ins: trace file incomplete" "$WORK/ins.err" || [ "$DIAG_FWRITE" -eq 1 ] ||
            fail "no 'trace file incomplete'"
        echo "note: the trace stopped at its write error after $recs rows"
    else
        [ "$recs" -eq $(( (FRAMES_WANT - 1) / 39 + 1 )) ] && pass "trace: all $recs rows" ||
            fail "trace: $recs rows, want $(( (FRAMES_WANT - 1) / 39 + 1 ))"
    fi
    if [ "$recs" -gt 0 ]; then
        "$TRACECHECK" --trace "$WORK/tr_whole.csv" --gmt 06:00:00 --every 39 >"$WORK/tc.out" 2>&1 &&
            pass "tracecheck accepts the $recs rows" ||
            fail "tracecheck: $(tail -2 "$WORK/tc.out")"
    fi
}

check_case() {
    local name=$1 rc=$2 want=0
    PCAP_FAILED=0 TRACE_FAILED=0 DX_EPISODES=0
    if grep -Eq "$SAN_RE" "$WORK/ins.err"; then
        fail "sanitizer report:"
        grep -E -A12 "$SAN_RE" "$WORK/ins.err" | head -30
    fi
    grep -q "^fault_shim: armed" "$WORK/ins.err" || fail "the fault was never armed"
    check_frames
    check_link
    check_dx "$3"
    check_pcap
    check_nmea
    check_trace
    [ "$PCAP_FAILED" -eq 1 ] || [ "$TRACE_FAILED" -eq 1 ] && want=1
    [ "$rc" -eq "$want" ] && pass "exit status $rc at QUIT" ||
        fail "exit status $rc, want $want (capture failed $PCAP_FAILED, trace failed $TRACE_FAILED)"
    SUMMARY+=("$(printf '%-13s link writes failed %4s, capture %s, trace %s, dx %s, exit %s' "$name" \
        "$LINK_TX_ERRORS" "$( [ "$PCAP_FAILED" -eq 1 ] && echo failed || echo whole)" \
        "$( [ "$TRACE_FAILED" -eq 1 ] && echo failed || echo whole)" \
        "$( [ "$DX_EPISODES" -eq 1 ] && echo 'failed (1 alert)' || echo whole)" "$rc")")
}

pct() { awk -v r=$((1 + RANDOM % 5)) 'BEGIN { printf "%.2f", r / 100 }'; }
# write*, every errno of the issue
writes() {
    local p=$1 e=$2 n out=""
    for n in posix/io/rw/write posix/io/rw/writev posix/io/rw/pwrite posix/io/net/send \
             posix/stdio/rw/fwrite; do
        out+="enable_random name=$n,probability=$p,failinfo=$e;"
    done
    echo "${out%;}"
}
SUMMARY=()
LINK_TX_ERRORS=0
for c in eio:5 enospc:28 eintr:4 eagain:11; do
    run_case "write_${c%%:*}" "$(writes "$(pct)" "${c##*:}")"
done
run_case write_short "enable_random name=posix/io/rw/write/reduce,probability=$(pct)"
for c in eintr:4 eagain:11 eio:5; do
    run_case "read_${c%%:*}" "enable_random name=posix/io/rw/read,probability=0.02,failinfo=${c##*:}"
done
run_case open_dx "enable name=posix/io/oc/openat,failinfo=24" open
run_case malloc "enable_random name=libc/mm/*,probability=0.05"
echo "---- summary (seed $SEED)"
printf '%s\n' "${SUMMARY[@]}"
FAILS=$TOTAL_FAILS
TOTAL_FAILS=0
finish
