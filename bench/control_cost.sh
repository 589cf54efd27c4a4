#!/usr/bin/env bash
# The control port's cost to the frames (issue 22, item 6): two INS in real
# time at the same time, side by side on the same machine so that both see
# the same noise, each with --control; one has 8 clients watching every
# event class (one of them also sending a refused command 20 times a second,
# so that every watcher gets an alert and each asks ?STATUS 10 times a
# second), the other none. Each INS's own release latency histogram
# (the "control: frame release latency" line of its statistics) gives p50,
# p99 and p99.9; ROUNDS rounds of SECONDS each, then the medians and the
# ratio of the p99s.
#   bench/control_cost.sh [BUILD_DIR] [SECONDS] [ROUNDS]
set -euo pipefail
build=${1:-build/host}
secs=${2:-30}
rounds=${3:-3}
ins="$build/ins"
[ -x "$ins" ] || { echo "no $ins: build the host preset first" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$tmp"' EXIT

clients() {     # SOCKET SECONDS: 8 watching clients, python3 stdlib only
    python3 - "$1" "$2" <<'PY'
import json, socket, sys, threading, time
path, secs = sys.argv[1], float(sys.argv[2])
stop = time.monotonic() + secs
counts = [0] * 8
def client(i):
    s = socket.socket(socket.AF_UNIX)
    for _ in range(200):
        try:
            s.connect(path); break
        except OSError:
            time.sleep(0.05)
    f = s.makefile("rwb")
    def send(l):
        f.write(l.encode() + b"\n"); f.flush()
    send('?WATCH={"enable":true}')
    def reader():
        for line in f:
            json.loads(line); counts[i] += 1
    t = threading.Thread(target=reader, daemon=True); t.start()
    k = 0
    while time.monotonic() < stop:
        if i == 0 and k % 5 == 0:
            send("SHOW NOPE")      # a refused command: an alert to all 8
        if k % 10 == 0:
            send("?STATUS")
        k += 1
        time.sleep(0.01)
    time.sleep(0.3)
    print("client %d: %d objects" % (i, counts[i]), file=sys.stderr)
ts = [threading.Thread(target=client, args=(i,)) for i in range(8)]
[t.start() for t in ts]; [t.join() for t in ts]
print(sum(counts))
PY
}

stat_of() {     # ERRFILE -> p50 p99 p99.9 slips
    local lat slips
    lat=$(sed -n 's/^control: frame release latency p50 \([0-9]*\) us, p99 \([0-9]*\) us, p99.9 \([0-9]*\) us.*/\1 \2 \3/p' "$1")
    slips=$(sed -n 's/^timer: .* slips \([0-9]*\),.*/\1/p' "$1")
    echo "${lat:-? ? ?} ${slips:-?}"
}

printf '%-6s %-10s %8s %8s %9s %6s %10s\n' round clients p50_us p99_us p99.9_us slips objects
for r in $(seq 1 "$rounds"); do
    for side in none eight; do
        "$ins" --headless --quiet --duration "$secs" --control "unix:$tmp/$side.ctl" \
            </dev/null >"$tmp/$side.out" 2>"$tmp/$side.err" &
    done
    objs=$(clients "$tmp/eight.ctl" "$((secs - 2))" 2>"$tmp/clients.err")
    wait
    for side in none eight; do
        read -r p50 p99 p999 slips <<<"$(stat_of "$tmp/$side.err")"
        printf '%-6s %-10s %8s %8s %9s %6s %10s\n' "$r" "$side" "$p50" "$p99" "$p999" "$slips" \
            "$([ $side = eight ] && echo "$objs" || echo 0)"
        echo "$p99" >>"$tmp/p99.$side"
    done
done
med() { sort -n "$1" | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }
a=$(med "$tmp/p99.none")
b=$(med "$tmp/p99.eight")
echo "median p99: none $a us, 8 clients $b us, ratio $(awk -v a="$a" -v b="$b" 'BEGIN { printf "%.2f", (a > 0 ? b / a : 0) }')"
