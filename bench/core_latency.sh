#!/usr/bin/env bash
# Frame release latency (issue 2, item 8b): the INS frame timer against
# cyclictest on the same machine in the same run, without and with
# SCHED_FIFO, each over SECONDS (default 60), ROUNDS times (default 3).
#   bench/core_latency.sh [BUILD_DIR] [SECONDS] [ROUNDS] [MODE]
# MODE "serial" (default): cyclictest, then ins, alternating the policies
#   (cyclictest, ins, cyclictest -p 80, ins --rt-priority 80) in each round.
# MODE "parallel": cyclictest and ins at the same time, so that both see the
#   same noise of a shared or virtual machine.
# Needs rt-tests (cyclictest) and root for SCHED_FIFO. Both hold
# /dev/cpu_dma_latency at 0 (cyclictest's default; core_latency --dma-latency0).
# Prints every run, then the medians over the rounds and their p99 ratio.
set -euo pipefail
build=${1:-build/host}
secs=${2:-60}
rounds=${3:-3}
mode=${4:-serial}
bin="$build/bench/core_latency"
[ -x "$bin" ] || { echo "no $bin: build the host preset first" >&2; exit 2; }
command -v cyclictest >/dev/null || { echo "cyclictest missing: apt-get install -y rt-tests" >&2; exit 2; }
case "$mode" in serial|parallel) ;; *) echo "MODE is serial or parallel" >&2; exit 2 ;; esac
loops=$(awk -v s="$secs" 'BEGIN { printf "%d", s / 0.00256 + 0.5 }')
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# percentiles of a cyclictest histogram (-h 4096): "us count" lines; the
# overflows (> 4095 us) count at the top
cyc_stats() {   # file -> p50 p99 p99.9 max samples
    awk '
    /^[0-9]+ [0-9]+$/ { c[$1 + 0] += $2; n += $2 }
    /^# Histogram Overflows:/ { ov = $4 + 0 }
    /^# Max Latencies:/ { mx = $4 + 0 }
    END {
        t = n + ov
        split("0.5 0.99 0.999", q, " ")
        for (k = 1; k <= 3; k++) {
            need = q[k] * t; a = 0; r[k] = 4096
            for (i = 0; i < 4096; i++) { a += c[i]; if (a >= need) { r[k] = i; break } }
        }
        printf "%s %s %s %s %d\n", r[1], r[2], r[3], mx, t
    }' "$1"
}

ins_stats() {   # file -> p50 p99 p99.9 max samples slips skipped
    awk '{ v[$1] = $2 } END { printf "%s %s %s %s %s %s %s\n", v["p50_us"], v["p99_us"],
          v["p999_us"], v["max_us"], v["samples"], v["slips"], v["skipped"] }' "$1"
}

median() { sort -g | awk '{ a[NR] = $1 } END { print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2 }'; }

row() { printf '%-36s %7s %7s %8s %9s %8s %6s %7s\n' "$@"; }

echo "machine: $(nproc) CPUs, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), kernel $(uname -r), clocksource $(cat /sys/devices/system/clocksource/clocksource0/current_clocksource 2>/dev/null || echo '?')"
echo "each run: $secs s = $loops frames of 2.56 ms; $rounds round(s), $mode; load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo "(p99.9 = 4096 means beyond the 4095 us histograms)"
row "run" "p50_us" "p99_us" "p99.9_us" "max_us" "samples" "slips" "skipped"
for r in $(seq 1 "$rounds"); do
    for fifo in 0 1; do
        if [ "$fifo" = 1 ]; then
            copt="-p 80"; iopt="--rt-priority 80"; tag=fifo
        else
            copt=""; iopt=""; tag=other
        fi
        if [ "$mode" = parallel ]; then
            # shellcheck disable=SC2086
            cyclictest -m $copt -i 2560 -l "$loops" -h 4096 -q >"$tmp/cyc" 2>&1 &
            cpid=$!
            # shellcheck disable=SC2086
            "$bin" --seconds "$secs" $iopt --dma-latency0 >"$tmp/ins"
            wait "$cpid"
        else
            # shellcheck disable=SC2086
            cyclictest -m $copt -i 2560 -l "$loops" -h 4096 -q >"$tmp/cyc" 2>&1
            # shellcheck disable=SC2086
            "$bin" --seconds "$secs" $iopt --dma-latency0 >"$tmp/ins"
        fi
        read -r c50 c99 c999 cmax cn <<<"$(cyc_stats "$tmp/cyc")"
        read -r i50 i99 i999 imax in_ islip iskip <<<"$(ins_stats "$tmp/ins")"
        row "cyclictest -m ${copt:-(no -p)} -i 2560" "$c50" "$c99" "$c999" "$cmax" "$cn" "-" "-"
        row "ins frame timer ${iopt:-(SCHED_OTHER)}" "$i50" "$i99" "$i999" "$imax" "$in_" "$islip" "$iskip"
        grep warning "$tmp/ins" || true
        echo "$c50 $c99 $c999" >>"$tmp/cyc.$tag"
        echo "$i50 $i99 $i999 $islip $iskip" >>"$tmp/ins.$tag"
        awk '$1 ~ /^frame_cpu/ { printf "  %s %s us\n", $1, $2 }' "$tmp/ins"
    done
done
echo
echo "medians over $rounds round(s):"
printf '%-22s %12s %12s %14s %12s %12s\n' "policy" "cyc p50_us" "ins p50_us" "cyc p99_us" "ins p99_us" "ins/cyc p99"
for tag in other fifo; do
    c50=$(cut -d' ' -f1 "$tmp/cyc.$tag" | median); c99=$(cut -d' ' -f2 "$tmp/cyc.$tag" | median)
    i50=$(cut -d' ' -f1 "$tmp/ins.$tag" | median); i99=$(cut -d' ' -f2 "$tmp/ins.$tag" | median)
    ratio=$(awk -v a="$i99" -v b="$c99" 'BEGIN { printf "%.2f", a / b }')
    name=$([ "$tag" = fifo ] && echo "SCHED_FIFO 80" || echo "SCHED_OTHER")
    printf '%-22s %12s %12s %14s %12s %12s   (target <= 1.5)\n' "$name" "$c50" "$i50" "$c99" "$i99" "$ratio"
    echo "  per round p99: cyclictest $(cut -d' ' -f2 "$tmp/cyc.$tag" | paste -sd' '), ins $(cut -d' ' -f2 "$tmp/ins.$tag" | paste -sd' ');" \
         "ins slips $(cut -d' ' -f4 "$tmp/ins.$tag" | paste -sd' '), skipped $(cut -d' ' -f5 "$tmp/ins.$tag" | paste -sd' ')"
done
