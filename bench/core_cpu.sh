#!/usr/bin/env bash
# CPU per frame (issue 2, item 8c): the executive's mean and max execution
# time per frame in a virtual-time run (median of RUNS) and in a real-time
# run, and instructions per frame from callgrind over a fixed virtual-time
# run, counting only inside ins_frame (--toggle-collect) and the whole program.
#   bench/core_cpu.sh [BUILD_DIR] [RUNS]
set -euo pipefail
build=${1:-build/host}
runs=${2:-5}
ins="$build/ins"
[ -x "$ins" ] || { echo "no $ins: build the host preset first" >&2; exit 2; }
command -v valgrind >/dev/null || { echo "valgrind missing: apt-get install -y valgrind" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
median() { sort -g | awk '{ a[NR] = $1 } END { print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2 }'; }

echo "machine: $(nproc) CPUs, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), kernel $(uname -r)"
# "executive: N frames, frame time mean X us max Y us, Z frames over 2.56 ms"
: >"$tmp/mean"; : >"$tmp/max"
for i in $(seq 1 "$runs"); do
    "$ins" --virtual-time --duration 3600 --sea-state 7 --quiet >/dev/null 2>"$tmp/err"
    awk '/^executive:/ { print $7 }' "$tmp/err" >>"$tmp/mean"
    awk '/^executive:/ { print $10 }' "$tmp/err" >>"$tmp/max"
done
m=$(median <"$tmp/mean")
printf 'virtual time, 1 h sea state 7, %d runs: frame CPU mean %s us (median; %s), max %s us (median of maxima; %s)\n' \
    "$runs" "$m" "$(paste -sd' ' "$tmp/mean")" "$(median <"$tmp/max")" "$(paste -sd' ' "$tmp/max")"
awk -v m="$m" 'BEGIN { printf "  = %.4f %% of the 2.56 ms frame (target < 1 %%)\n", m / 2560 * 100 }'
"$build/bench/core_latency" --seconds 20 >"$tmp/rt"
printf 'real time, 20 s sea state 7 (SCHED_OTHER): frame CPU mean %s us, max %s us\n' \
    "$(awk '$1=="frame_cpu_mean_us"{print $2}' "$tmp/rt")" "$(awk '$1=="frame_cpu_max_us"{print $2}' "$tmp/rt")"

# callgrind: 60 s of simulation = 23438 frames
frames=23438
valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.frame" --toggle-collect=ins_frame \
    "$ins" --virtual-time --duration 60 --sea-state 7 --quiet >/dev/null 2>"$tmp/vg1"
valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.all" \
    "$ins" --virtual-time --duration 60 --sea-state 7 --quiet >/dev/null 2>"$tmp/vg2"
ir_frame=$(awk '/^summary:/ { print $2 }' "$tmp/cg.frame")
ir_all=$(awk '/^summary:/ { print $2 }' "$tmp/cg.all")
grep -q '^executive: 23438 frames' "$tmp/vg1" || { echo "callgrind run: not 23438 frames" >&2; cat "$tmp/vg1" >&2; exit 1; }
awk -v a="$ir_frame" -v b="$ir_all" -v f="$frames" 'BEGIN {
    printf "callgrind, ins --virtual-time --duration 60 --sea-state 7 (%d frames):\n", f
    printf "  inside ins_frame: %d instructions = %.0f per frame\n", a, a / f
    printf "  whole program:    %d instructions = %.0f per frame (start-up, background, trace)\n", b, b / f
}'
echo "  inclusive instructions per frame by function (callgrind_annotate --inclusive=yes):"
callgrind_annotate --inclusive=yes "$tmp/cg.frame" 2>/dev/null |
    awk -v f="$frames" '$2 ~ /^\(/ && $0 ~ /:(ins_frame|exec_frame|ins_task_[a-z_]+|motion_[a-z_]+|proto_frame|rtbit_run) / {
        n = $1; gsub(",", "", n); split($0, a, ":"); split(a[2], b, " ");
        printf "    %-28s %8.1f\n", b[1], n / f }'
