#!/usr/bin/env bash
# Two host builds side by side in one run (not a test: prints figures):
# the virtual-time speed of bench/core_vtime.sh (24 h at sea state 7, with
# and without the trace every 384 frames), the runs of the two builds
# alternating so that both see the same load, medians of RUNS each; and the
# instructions per frame of bench/core_cpu.sh (callgrind inside ins_frame,
# 60 s at sea state 7), with the motion rows' share.
#   bench/core_compare.sh BEFORE_BUILD_DIR AFTER_BUILD_DIR [RUNS]
set -euo pipefail
before=${1:?before build dir}
after=${2:?after build dir}
runs=${3:-5}
for b in "$before" "$after"; do
    [ -x "$b/ins" ] || { echo "no $b/ins" >&2; exit 2; }
done
command -v valgrind >/dev/null || { echo "valgrind missing" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
median() { sort -g | awk '{ a[NR] = $1 } END { print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2 }'; }

one() {   # build label, extra args... -> ratio on stdout
    local b=$1; shift
    "$b/ins" --virtual-time --duration 86400 --sea-state 7 --quiet "$@" >/dev/null 2>"$tmp/err"
    local sim wall
    sim=$(awk '/ s simulated in /{ print $2 }' "$tmp/err")
    wall=$(awk '/ s simulated in /{ print $6 }' "$tmp/err")
    [ "$sim" = "86400.000" ] || { echo "run did not simulate 86400 s" >&2; cat "$tmp/err" >&2; exit 1; }
    awk -v s="$sim" -v w="$wall" 'BEGIN { printf "%.0f\n", s / w }'
}

echo "machine: $(nproc) CPUs, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), kernel $(uname -r), load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "virtual time, ins --virtual-time --duration 86400 --sea-state 7, $runs runs each, alternating:"
for mode in notrace trace; do
    : >"$tmp/b.$mode"; : >"$tmp/a.$mode"
    for i in $(seq 1 "$runs"); do
        if [ $mode = trace ]; then
            one "$before" --trace "$tmp/t.csv" --trace-every 384 >>"$tmp/b.$mode"
            one "$after" --trace "$tmp/t.csv" --trace-every 384 >>"$tmp/a.$mode"
        else
            one "$before" >>"$tmp/b.$mode"
            one "$after" >>"$tmp/a.$mode"
        fi
    done
    printf '  %-28s before %6s x (%s)   after %6s x (%s)\n' \
        "$([ $mode = trace ] && echo "trace every 384 frames" || echo "no trace")" \
        "$(median <"$tmp/b.$mode")" "$(paste -sd' ' "$tmp/b.$mode")" \
        "$(median <"$tmp/a.$mode")" "$(paste -sd' ' "$tmp/a.$mode")"
done

frames=23438
echo "callgrind, ins --virtual-time --duration 60 --sea-state 7 ($frames frames), instructions per frame:"
for which in before after; do
    b=$before; [ $which = after ] && b=$after
    valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.$which" --toggle-collect=ins_frame \
        "$b/ins" --virtual-time --duration 60 --sea-state 7 --quiet >/dev/null 2>"$tmp/vg.$which"
    grep -q "^executive: $frames frames" "$tmp/vg.$which" || { echo "callgrind run: not $frames frames" >&2; exit 1; }
    ir=$(awk '/^summary:/ { print $2 }' "$tmp/cg.$which")
    awk -v a="$ir" -v f="$frames" -v w="$which" 'BEGIN { printf "  %-6s inside ins_frame %7.0f\n", w, a / f }'
    callgrind_annotate --inclusive=yes --threshold=100 "$tmp/cg.$which" 2>/dev/null |
        awk -v f="$frames" '$2 ~ /^\(/ && $0 ~ /:(exec_frame|ins_task_[a-z_]+|task_motion_ahead|motion_[a-z_]+) / {
            n = $1; gsub(",", "", n); split($0, a, ":"); split(a[2], b, " ");
            printf "           %-28s %8.1f\n", b[1], n / f }'
done
