#!/bin/bash
# fault_kill9 - kill -9 at any moment (issue 25, docs/reliability.md). Runs
# the INS in real time with the link (ecsim attached), DX (an ALERT record
# every 50 ms), the trace (a row every 39 frames), the capture and NMEA
# over UDP all writing, and kills it with SIGKILL at a random instant
# (seeded, printed: KILL9_SEED=N repeats the instants). After each kill
# every file must be usable up to its last complete record
# (tests/e2e/fault_files.py: the CSVs parse to their last whole line, the
# NMEA datagrams are whole sentences; capinfos reads the capture, with at
# most its last block cut short; tools/tracecheck accepts the trace's
# complete rows), and what is lost is bounded (docs/reliability.md):
#   DX, capture, NMEA: nothing older than LOSS_MS before the kill (the
#     background writes what it drained in the same 5 ms pass; LOSS_MS
#     leaves room for a loaded host's hold-ups) beyond their own spacing
#     (DX 50 ms, NMEA 100 ms, the attitude message's words 61.44 ms);
#   the trace: at most its stdio buffer (4096 bytes) more.
# The INS's GMT starts from the host clock (no --gmt), so the kill instant
# and the time tags compare on one clock (real time: the frame clock runs
# with the host's). Usage: fault_kill9.sh [RUNS] (default 20; bench/kill9.sh
# runs 50).
set -u
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=link_lib.bash
. "$here/link_lib.bash"
JUDGE=(python3 "$here/fault_files.py")
TRACECHECK="$INS_BUILD_DIR/tools/tracecheck"
[ -x "$TRACECHECK" ] || { echo "FAIL: $TRACECHECK not built"; exit 1; }
command -v capinfos >/dev/null || { echo "FAIL: capinfos (tshark's wireshark-common) missing"; exit 1; }
RUNS=${1:-${KILL9_RUNS:-20}}
SEED=${KILL9_SEED:-$(( $(date +%s) % 100000 ))}
LOSS_MS=${KILL9_LOSS_MS:-300}
echo "seed $SEED, $RUNS runs (KILL9_SEED=$SEED repeats the kill instants)"
RANDOM=$SEED

{
    echo "@0 DX ON dx.csv"
    for t in $(seq 0.05 0.05 12); do
        echo "@$t ENTER"
    done
} >"$BASE/s.txt"

now_ms() { date +%s%3N; }
# ms of the day of an hh:mm:ss[.mmm] GMT; the lag of it behind the kill (mod the day)
lag_ms() {
    awk -v g="$1" -v k="$2" 'BEGIN { split(g, a, ":"); ms = ((a[1] * 60 + a[2]) * 60 + a[3]) * 1000
        d = ((k % 86400000) - ms) % 86400000; if (d < 0) d += 86400000; if (d > 43200000) d -= 86400000
        printf "%d", d }'
}

worst_dx=0 worst_tr=0 worst_nmea=0 worst_pcap=0 torn=0 cut=0
for run in $(seq 1 "$RUNS"); do
    WORK="$BASE/run$run"
    mkdir -p "$WORK"
    FAILS=0
    delay=$(awk -v r=$((RANDOM % 1700)) 'BEGIN { printf "%.3f", 0.3 + r / 1000 }')
    port=$((20000 + RANDOM % 20000))
    socat -u "UDP-RECV:$port,bind=127.0.0.1" "OPEN:$WORK/nmea.txt,creat,trunc" &
    sp=$!
    PIDS+=("$sp")
    "$INS_BIN" --link "pty:$WORK/ins.pty" --quiet "${INS_RT[@]}" --headless --script "$BASE/s.txt" --script-lenient \
        --dx-dir "$WORK" --trace "$WORK/tr.csv" --trace-every 39 --pcap "$WORK/cap.pcapng" \
        --nmea "udp:127.0.0.1:$port" </dev/null >"$WORK/ins.out" 2>"$WORK/ins.err" &
    INS_PID=$!
    PIDS+=("$INS_PID")
    wait_path "$WORK/ins.pty" || { TOTAL_FAILS=$((TOTAL_FAILS + FAILS)); continue; }
    "$ECSIM" --link "pty:$WORK/ins.pty" --quiet --duration 5 >/dev/null 2>&1 &
    ec=$!
    PIDS+=("$ec")
    sleep "$delay"
    kill -9 "$INS_PID"
    k=$(now_ms)
    { wait "$INS_PID"; } 2>/dev/null
    sleep 0.1
    kill "$sp" "$ec" 2>/dev/null
    wait "$sp" "$ec" 2>/dev/null
    gmt0=$(sed -n 's/^\([0-9:.]*\) ALERT Initial Bit Test Successful.*/\1/p' "$WORK/ins.out")

    j=$("${JUDGE[@]}" dx "$WORK/dx.csv") || fail "run $run: dx.csv: $j"
    [ "$(sed -n 's/^torn_bytes=//p' <<<"$j")" = 0 ] || torn=$((torn + 1))
    last=$(grep -a '^[0-9][0-9]:' "$WORK/dx.csv" | tail -1 | cut -d, -f1)
    lag_dx=$(lag_ms "${last:-$gmt0}" "$k")
    j=$("${JUDGE[@]}" trace "$WORK/tr.csv" --complete "$WORK/tr_whole.csv") || fail "run $run: trace: $j"
    rows=$(sed -n 's/^records=//p' <<<"$j")
    [ "$(sed -n 's/^torn_bytes=//p' <<<"$j")" = 0 ] || torn=$((torn + 1))
    if [ "$rows" -gt 0 ]; then
        "$TRACECHECK" --trace "$WORK/tr_whole.csv" --gmt "$gmt0" --every 39 >"$WORK/tc.out" 2>&1 ||
            fail "run $run: tracecheck: $(tail -2 "$WORK/tc.out")"
        last=$(tail -1 "$WORK/tr_whole.csv" | cut -d, -f3)
    else
        last=$gmt0
    fi
    lag_tr=$(lag_ms "$last" "$k")
    j=$("${JUDGE[@]}" nmea "$WORK/nmea.txt") || fail "run $run: nmea: $j"
    last=$(grep -a '^\$PASHR,' "$WORK/nmea.txt" | tail -1 | cut -d, -f2)
    last=${last:-${gmt0//:/}}
    lag_nm=$(lag_ms "${last:0:2}:${last:2:2}:${last:4}" "$k")
    c=$(capinfos -c -M "$WORK/cap.pcapng" 2>&1)
    if ! grep -q '^Number of packets' <<<"$c"; then
        fail "run $run: capinfos: $c"
    elif grep -qi 'cut short' <<<"$c"; then
        cut=$((cut + 1))
    fi
    lt=$(capinfos -e -S "$WORK/cap.pcapng" 2>/dev/null | sed -n 's/^Last packet time: *\([0-9]*\)\.\([0-9][0-9][0-9]\).*/\1\2/p')
    lag_pc=$(( lt > 0 ? k - lt : 0 ))
    echo "run $run: killed ${delay} s after the pty; lost at most (ms before the kill): dx $lag_dx," \
         "trace $lag_tr, nmea $lag_nm, capture $lag_pc; trace rows $rows"
    [ "$lag_dx" -le $((50 + LOSS_MS)) ] || fail "run $run: DX's last record ${lag_dx} ms before the kill"
    [ "$lag_nm" -le $((100 + LOSS_MS)) ] || fail "run $run: NMEA's last PASHR (10 Hz) ${lag_nm} ms before the kill"
    [ "$lag_pc" -le $((62 + LOSS_MS)) ] || fail "run $run: the capture's last packet ${lag_pc} ms before the kill"
    # the stdio buffer: 4096 bytes, at least 16 rows of >= 250 bytes of 100 ms
    [ "$lag_tr" -le $((4096 / 250 * 100 + 100 + LOSS_MS)) ] ||
        fail "run $run: the trace's last row ${lag_tr} ms before the kill"
    for v in "$lag_dx:dx" "$lag_tr:tr" "$lag_nm:nmea" "$lag_pc:pcap"; do
        eval "[ ${v%%:*} -gt \$worst_${v##*:} ] && worst_${v##*:}=${v%%:*}"
    done
    TOTAL_FAILS=$((TOTAL_FAILS + FAILS))
done
echo "summary (seed $SEED, $RUNS kills): worst lag behind the kill: dx $worst_dx ms, trace" \
     "$worst_tr ms, nmea $worst_nmea ms, capture $worst_pcap ms; torn last lines $torn," \
     "captures with a cut last block $cut"
FAILS=$TOTAL_FAILS
TOTAL_FAILS=0
finish
