#!/usr/bin/env bash
# Virtual-time speed (issue 2, item 8a): simulation seconds per wall second
# of the 24 h sea state 7 run, median of RUNS runs, without a trace and with
# the trace of the "done when" command (every 384 frames).
#   bench/core_vtime.sh [BUILD_DIR] [RUNS]
set -euo pipefail
build=${1:-build/host}
runs=${2:-5}
ins="$build/ins"
[ -x "$ins" ] || { echo "no $ins: build the host preset first" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

median() { sort -g | awk '{ a[NR] = $1 } END { print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2 }'; }

one() {   # label, extra args...
    local label=$1; shift
    : >"$tmp/ratios"; : >"$tmp/walls"
    for i in $(seq 1 "$runs"); do
        "$ins" --virtual-time --duration 86400 --sea-state 7 --quiet "$@" >/dev/null 2>"$tmp/err"
        # "ins: 86400.000 s simulated in 3.256 s wall (x26535)"
        sim=$(awk '/ s simulated in /{ print $2 }' "$tmp/err")
        wall=$(awk '/ s simulated in /{ print $6 }' "$tmp/err")
        [ "$sim" = "86400.000" ] || { echo "run did not simulate 86400 s" >&2; cat "$tmp/err" >&2; exit 1; }
        awk -v s="$sim" -v w="$wall" 'BEGIN { printf "%.0f\n", s / w }' >>"$tmp/ratios"
        echo "$wall" >>"$tmp/walls"
    done
    printf '%-40s median %8s x real time (wall median %s s; runs: %s)\n' "$label" \
        "$(median <"$tmp/ratios")" "$(median <"$tmp/walls")" "$(paste -sd' ' "$tmp/ratios")"
}

echo "machine: $(nproc) CPUs, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), kernel $(uname -r)"
echo "ins --virtual-time --duration 86400 --sea-state 7, $runs runs each (target >= 10000 x)"
one "no trace"
one "--trace t.csv --trace-every 384" --trace "$tmp/t.csv" --trace-every 384
