#!/usr/bin/env bash
# Virtual-time speed with the INS error model on (issue 23, item 4): the
# 24 h run at sea state 7, ERRORS = 1 with the example errors of
# docs/errors.md (and a NAVSAT fix every hour), median of RUNS runs, beside
# the same run with the model off; without a trace and with the trace every
# 384 frames (its true_ twins). Target: >= 10 000 x real time.
#   bench/errm_vtime.sh [BUILD_DIR] [RUNS]
set -euo pipefail
build=${1:-build/host}
runs=${2:-3}
ins="$build/ins"
[ -x "$ins" ] || { echo "no $ins: build the host preset first" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat >"$tmp/on.params" <<'P'
SEA_STATE = 7
ERRORS = 1
GYRO_DRIFT_N = 0.01
GYRO_DRIFT_E = 0.01
GYRO_DRIFT_V = 0.01
ACCEL_BIAS_N = 50
ACCEL_BIAS_E = 50
GYRO_ARW = 0.001
ACCEL_VRW = 0.001
NAVSAT_INTERVAL = 3600
P
printf 'SEA_STATE = 7\n' >"$tmp/off.params"

median() { sort -g | awk '{ a[NR] = $1 } END { print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2 }'; }

one() {   # label, params, extra args...
    local label=$1 params=$2; shift 2
    : >"$tmp/ratios"; : >"$tmp/walls"
    for i in $(seq 1 "$runs"); do
        "$ins" --virtual-time --duration 86400 --params "$params" --quiet "$@" >/dev/null 2>"$tmp/err"
        sim=$(awk '/ s simulated in /{ print $2 }' "$tmp/err")
        wall=$(awk '/ s simulated in /{ print $6 }' "$tmp/err")
        [ "$sim" = "86400.000" ] || { echo "run did not simulate 86400 s" >&2; cat "$tmp/err" >&2; exit 1; }
        awk -v s="$sim" -v w="$wall" 'BEGIN { printf "%.0f\n", s / w }' >>"$tmp/ratios"
        echo "$wall" >>"$tmp/walls"
    done
    printf '%-44s median %8s x real time (wall median %s s; runs: %s)\n' "$label" \
        "$(median <"$tmp/ratios")" "$(median <"$tmp/walls")" "$(paste -sd' ' "$tmp/ratios")"
}

echo "machine: $(nproc) CPUs, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "ins --virtual-time --duration 86400, sea state 7, $runs runs each (target >= 10000 x)"
one "ERRORS = 0, no trace" "$tmp/off.params"
one "ERRORS = 1, no trace" "$tmp/on.params"
one "ERRORS = 1, --trace-every 384 (true_ twins)" "$tmp/on.params" --trace "$tmp/t.csv" --trace-every 384
head -c 400 "$tmp/t.csv" | head -1 | tr ',' '\n' | grep -c '^true_' | sed 's/^/true_ columns in the trace: /'
