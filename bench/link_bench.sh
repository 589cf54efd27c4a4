#!/bin/bash
# bench/link_bench.sh - the link benchmark (issue 3, item 9). Not a ctest case.
#
#   bench/link_bench.sh [--build DIR] [--seconds N] [--flood SPEC] [--rt]
#
# Over a pty in real time, through tools/insmon (the monitor time-tags every
# word, CLOCK_MONOTONIC us), for N seconds (default 60) twice: nominal, and
# under a garbage flood from the EC (default 'garbage@1s-Ts/1ms:100', 100 kB/s
# of bytes that never form a frame). ecsim selects both messages and re-sends
# its selection every 50 ms (the same selection: ACK, no change) so that the
# INS's SOM -> RTR and EOM -> ACK latencies have samples. Prints, side by
# side: attitude and navigation periods (mean error, p99 and max |deviation|
# from 61.44 / 983.04 ms) and the response latencies (p50, p99, max); and
# whether the INS lost any frame under the flood (its link errors must equal
# the garbage bytes ecsim sent). Beside each run, at the same time, the
# host's own noise: a bare 2.56 ms timer (link_hostjitter) and a bare pty
# round trip every 10 ms (link_ptyecho). --rt runs the INS frame thread
# SCHED_FIFO and insmon, ecsim and the two probes under real-time priority
# (where permitted).
set -u
here=$(cd "$(dirname "$0")/.." && pwd)
build="$here/build/host"
secs=60
flood=""
rt=0
while [ $# -gt 0 ]; do
    case $1 in
    --build) build=$2; shift 2 ;;
    --seconds) secs=$2; shift 2 ;;
    --flood) flood=$2; shift 2 ;;
    --rt) rt=1; shift ;;
    *) echo "usage: $0 [--build DIR] [--seconds N] [--flood SPEC] [--rt]"; exit 2 ;;
    esac
done
[ -n "$flood" ] || flood="garbage@1s-$((secs + 1))s/1ms:100"
ins="$build/ins"; ecsim="$build/tools/ecsim"; insmon="$build/tools/insmon"
stats="$build/bench/link_stats"
jitter="$build/bench/link_hostjitter"
echo_="$build/bench/link_ptyecho"
for p in "$ins" "$ecsim" "$insmon" "$stats" "$jitter" "$echo_"; do
    [ -x "$p" ] || { echo "$p: not built (cmake --build --preset host)"; exit 1; }
done
work=$(mktemp -d /tmp/link-bench.XXXXXX)
pids=()
trap 'for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done' EXIT
RT=(); INS_RT=(); J_RT=()
if [ "$rt" -eq 1 ] && chrt -f 20 true 2>/dev/null; then
    RT=(chrt -f 20); INS_RT=(--rt-priority 30); J_RT=(--rt)
fi

# run NAME [ecsim --fault ...]: ins <- insmon -> ecsim, N + 2 seconds
run() {
    local name=$1
    shift
    local d="$work/$name"
    mkdir -p "$d"
    # the host's own timer noise, at the same time (see link_hostjitter.c)
    "$jitter" --seconds "$secs" --kv "${J_RT[@]}" >"$d/host.kv" &
    local jp=$!
    # and the round trip through a bare pty pair (see link_ptyecho.c)
    "$echo_" --seconds "$secs" --kv "${J_RT[@]}" >"$d/echo.kv" &
    local ep=$!
    "$ins" --link "pty:$d/ins.pty" --quiet "${INS_RT[@]}" </dev/null >"$d/ins.out" 2>"$d/ins.err" &
    local ip=$!
    pids+=("$ip")
    for i in $(seq 100); do [ -e "$d/ins.pty" ] && break; sleep 0.05; done
    "${RT[@]}" "$insmon" --ins "$d/ins.pty" --ec "$d/ec.pty" --log "$d/insmon.log" \
        2>"$d/insmon.err" &
    local mp=$!
    pids+=("$mp")
    for i in $(seq 100); do [ -e "$d/ec.pty" ] && break; sleep 0.05; done
    "${RT[@]}" "$ecsim" --link "pty:$d/ec.pty" --quiet --select both \
        --duration "$((secs + 2))" --summary "$d/ecsim.sum" \
        --fault "select@1s-$((secs + 1))s/50ms:both" "$@" >"$d/ecsim.out" 2>"$d/ecsim.err"
    sleep 0.2
    kill -TERM "$mp" "$ip"
    wait "$mp" "$ip" "$jp" "$ep"
    "$stats" --kv "$d/insmon.log" >"$d/stats.kv"
    grep '^link:' "$d/ins.err" >"$d/ins.link"
    grep '^timer:' "$d/ins.err" >"$d/ins.timer"
}

echo "link benchmark: $secs s per run, pty, through tools/insmon; files in $work"
echo "host: $(nproc) CPUs, load $(cut -d' ' -f1-3 /proc/loadavg), $(uname -r)${RT:+, real-time priorities}"
run nominal
run flood --fault "$flood"

v() { sed -n "s/^$2=//p" "$work/$1/stats.kv"; }
h() { sed -n "s/^$2=//p" "$work/$1/host.kv"; }
x() { sed -n "s/^$2=//p" "$work/$1/echo.kv"; }
e() { sed -n "s/^$2=//p" "$work/$1/ecsim.sum"; }
ic() { sed -n "s/.*[ ,]$2 \([0-9][0-9]*\).*/\1/p" "$work/$1/ins.link"; }
row() { printf "| %-50s | %-26s | %-26s |\n" "$1" "$2" "$3"; }
echo
row "figure" "nominal" "garbage flood"
row "---" "---" "---"
for m in att nav; do
    [ $m = att ] && nm="attitude (61.44 ms)" || nm="navigation (983.04 ms)"
    row "$nm messages / intervals" "$(v nominal ${m}_msgs) / $(v nominal ${m}_periods)" \
        "$(v flood ${m}_msgs) / $(v flood ${m}_periods)"
    row "$nm period mean (ms)" "$(v nominal ${m}_period_mean_ms)" "$(v flood ${m}_period_mean_ms)"
    row "$nm mean error (%)" "$(v nominal ${m}_period_mean_error_pct)" \
        "$(v flood ${m}_period_mean_error_pct)"
    row "$nm |dev| p50 / p99 / max (ms)" \
        "$(v nominal ${m}_dev_p50_ms) / $(v nominal ${m}_dev_p99_ms) / $(v nominal ${m}_dev_max_ms)" \
        "$(v flood ${m}_dev_p50_ms) / $(v flood ${m}_dev_p99_ms) / $(v flood ${m}_dev_max_ms)"
    row "$nm gaps / retransmissions" "$(v nominal ${m}_gaps) / $(v nominal ${m}_retrans)" \
        "$(v flood ${m}_gaps) / $(v flood ${m}_retrans)"
    row "  host timer alone, same interval: |dev| p50/p99/max" \
        "$(h nominal ${m}_dev_p50_ms) / $(h nominal ${m}_dev_p99_ms) / $(h nominal ${m}_dev_max_ms)" \
        "$(h flood ${m}_dev_p50_ms) / $(h flood ${m}_dev_p99_ms) / $(h flood ${m}_dev_max_ms)"
done
for l in som_rtr eom_ack rtr_data; do
    case $l in som_rtr) nm="SOM -> RTR" ;; eom_ack) nm="EOM -> ACK" ;; rtr_data) nm="RTR -> first data word" ;; esac
    row "$nm n" "$(v nominal ${l}_n)" "$(v flood ${l}_n)"
    row "$nm p50 / p99 / max (us)" \
        "$(v nominal ${l}_p50_us) / $(v nominal ${l}_p99_us) / $(v nominal ${l}_max_us)" \
        "$(v flood ${l}_p50_us) / $(v flood ${l}_p99_us) / $(v flood ${l}_max_us)"
done
row "  bare pty round trip, same time: p50/p99/max (us)" \
    "$(x nominal rtt_p50_us) / $(x nominal rtt_p99_us) / $(x nominal rtt_max_us)" \
    "$(x flood rtt_p50_us) / $(x flood rtt_p99_us) / $(x flood rtt_max_us)"
row "garbage bytes sent by ecsim" "$(e nominal garbage_bytes)" "$(e flood garbage_bytes)"
row "INS link errors" "$(ic nominal "link errors")" "$(ic flood "link errors")"
row "INS protocol errors / timeouts" "$(ic nominal "protocol errors") / $(ic nominal timeouts)" \
    "$(ic flood "protocol errors") / $(ic flood timeouts)"
row "INS retransmissions / drops" "$(ic nominal retransmissions) / $(ic nominal drops)" \
    "$(ic flood retransmissions) / $(ic flood drops)"
row "ecsim NAKs / timeouts / protocol errors" \
    "$(e nominal naks_received)+$(e nominal naks_sent) / $(e nominal timeouts) / $(e nominal protocol_errors)" \
    "$(e flood naks_received)+$(e flood naks_sent) / $(e flood timeouts) / $(e flood protocol_errors)"
tl() { sed -n 's/.*slips \([0-9]*\), skipped \([0-9]*\), release latency mean \([0-9.]*\) us max \([0-9.]*\) us.*/\1 slips, max \4 us/p' "$work/$1/ins.timer"; }
row "INS frame release: slips, max latency" "$(tl nominal)" "$(tl flood)"
row "host timer alone: wake-up late p50/p99/max (us)" \
    "$(h nominal lat_p50_us) / $(h nominal lat_p99_us) / $(h nominal lat_max_us)" \
    "$(h flood lat_p50_us) / $(h flood lat_p99_us) / $(h flood lat_max_us)"
row "host timer alone: wake-ups later than 2.56 ms" "$(h nominal slips)" "$(h flood slips)"
echo
ok() { awk -v a="$1" -v b="$2" "BEGIN { exit !(a $3 b) }" && echo "met" || echo "MISSED"; }
abs() { awk -v a="$1" 'BEGIN { print a < 0 ? -a : a }'; }
for r in nominal flood; do
    echo "targets, $r:" \
        "period mean error < 0.01 %: att $(ok "$(abs "$(v $r att_period_mean_error_pct)")" 0.01 "<")," \
        "nav $(ok "$(abs "$(v $r nav_period_mean_error_pct)")" 0.01 "<");" \
        "p99 deviation < 1 ms: att $(ok "$(v $r att_dev_p99_ms)" 1 "<"), nav $(ok "$(v $r nav_dev_p99_ms)" 1 "<");" \
        "latency p99 < 1 ms: SOM->RTR $(ok "$(v $r som_rtr_p99_us)" 1000 "<")," \
        "EOM->ACK $(ok "$(v $r eom_ack_p99_us)" 1000 "<"), RTR->data $(ok "$(v $r rtr_data_p99_us)" 1000 "<")"
done
lost=$(awk -v a="$(ic flood "link errors")" -v b="$(e flood garbage_bytes)" 'BEGIN { print a - b }')
echo "garbage flood: INS link errors - garbage bytes = $lost (0: no frame lost)"
