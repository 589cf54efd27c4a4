#!/usr/bin/env bash
# Frame release latency (issue 2, item 8b): the INS frame timer against
# cyclictest on the same machine in the same run, without and with
# SCHED_FIFO, interleaved: cyclictest (SCHED_OTHER), ins (SCHED_OTHER),
# cyclictest -p 80, ins --rt-priority 80; each over SECONDS (default 60).
#   bench/core_latency.sh [BUILD_DIR] [SECONDS] [ROUNDS]
# Needs rt-tests (cyclictest) and root for SCHED_FIFO. Both hold
# /dev/cpu_dma_latency at 0 (cyclictest's default; core_latency --dma-latency0).
set -euo pipefail
build=${1:-build/host}
secs=${2:-60}
rounds=${3:-1}
bin="$build/bench/core_latency"
[ -x "$bin" ] || { echo "no $bin: build the host preset first" >&2; exit 2; }
command -v cyclictest >/dev/null || { echo "cyclictest missing: apt-get install -y rt-tests" >&2; exit 2; }
loops=$(awk -v s="$secs" 'BEGIN { printf "%d", s / 0.00256 + 0.5 }')
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# percentiles of a cyclictest histogram (-h 4096): "us count" lines, and the
# overflows (> 4095 us) counted at the top
cyc_stats() {   # file
    awk '
    /^[0-9]+ [0-9]+$/ { c[$1 + 0] += $2; n += $2 }
    /^# Histogram Overflows:/ { ov = $4 + 0 }
    /^# Max Latencies:/ { mx = $4 + 0 }
    END {
        t = n + ov
        split("0.5 0.99 0.999", q, " ")
        for (k = 1; k <= 3; k++) {
            need = q[k] * t; a = 0; r[k] = ">4095"
            for (i = 0; i < 4096; i++) { a += c[i]; if (a >= need) { r[k] = i; break } }
        }
        printf "%s %s %s %s %d %d\n", r[1], r[2], r[3], mx, t, ov
    }' "$1"
}

ins_stats() {   # file
    awk '{ v[$1] = $2 } END { printf "%s %s %s %s %s %s %s\n", v["p50_us"], v["p99_us"],
          v["p999_us"], v["max_us"], v["samples"], v["slips"], v["skipped"] }' "$1"
}

echo "machine: $(nproc) CPUs, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), kernel $(uname -r)"
echo "each run: $secs s = $loops frames of 2.56 ms; $rounds round(s)"
printf '%-34s %7s %7s %8s %9s %8s %6s\n' "run" "p50_us" "p99_us" "p99.9_us" "max_us" "samples" "slips"
for r in $(seq 1 "$rounds"); do
    for fifo in 0 1; do
        if [ "$fifo" = 1 ]; then
            copt="-p 80"; iopt="--rt-priority 80"; tag="SCHED_FIFO 80"
        else
            copt=""; iopt=""; tag="SCHED_OTHER"
        fi
        # shellcheck disable=SC2086
        cyclictest -m $copt -i 2560 -l "$loops" -h 4096 -q >"$tmp/cyc" 2>&1
        read -r c50 c99 c999 cmax cn cov <<<"$(cyc_stats "$tmp/cyc")"
        printf '%-34s %7s %7s %8s %9s %8s %6s\n' "cyclictest -m ${copt:-(no -p)} -i 2560" \
            "$c50" "$c99" "$c999" "$cmax" "$cn" "-"
        # shellcheck disable=SC2086
        "$bin" --seconds "$secs" $iopt --dma-latency0 >"$tmp/ins"
        read -r i50 i99 i999 imax in_ islip iskip <<<"$(ins_stats "$tmp/ins")"
        printf '%-34s %7s %7s %8s %9s %8s %6s\n' "ins frame timer, $tag" \
            "$i50" "$i99" "$i999" "$imax" "$in_" "$islip"
        grep -q warning "$tmp/ins" && grep warning "$tmp/ins"
        ratio=$(awk -v a="$i99" -v b="$c99" 'BEGIN { if (b + 0 > 0) printf "%.2f", a / b; else print "n/a" }')
        echo "  $tag: ins p99 / cyclictest p99 = $ratio (target <= 1.5); skipped frames $iskip;" \
             "frame CPU mean $(awk '$1=="frame_cpu_mean_us"{print $2}' "$tmp/ins") us" \
             "max $(awk '$1=="frame_cpu_max_us"{print $2}' "$tmp/ins") us"
    done
done
