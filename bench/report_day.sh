#!/usr/bin/env bash
# The report of a day (issue 24: under 30 s and 1 GB): the demo's voyage
# (docs/voyage.params, docs/voyage.script) for 24 h in virtual time, traced
# every 16 frames (2.1 million rows, about 610 MB), then tools/ins-report
# over the trace, the DX file and the script, timed by /usr/bin/time -v:
# wall time and maximum resident set size.
#   bench/report_day.sh [BUILD_DIR]
set -euo pipefail
build=${1:-build/host}
src=$(cd "$(dirname "$0")/.." && pwd)
ins="$build/ins"
[ -x "$ins" ] || { echo "no $ins: build the host preset first" >&2; exit 2; }
[ -x /usr/bin/time ] || { echo "no /usr/bin/time (Debian package: time)" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ins=$(cd "$(dirname "$ins")" && pwd)/ins
(cd "$tmp" && "$ins" --headless --quiet --virtual-time --duration 86400 --gmt 00:00:00 \
    --params "$src/docs/voyage.params" --script "$src/docs/voyage.script" --dx-dir . \
    --trace day.csv --trace-every 16 >ins.out 2>&1)
echo "trace: $(($(wc -l <"$tmp/day.csv") - 1)) rows, $(($(stat -c %s "$tmp/day.csv") / 1000000)) MB"
/usr/bin/time -v "$src/tools/ins-report" --trace "$tmp/day.csv" --dx "$tmp/demo.csv" \
    --script "$src/docs/voyage.script" -o "$tmp/rep" >"$tmp/rep.out" 2>"$tmp/time.txt"
wall=$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$tmp/time.txt")
rss=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$tmp/time.txt")
echo "ins-report: wall $wall, max RSS $((rss / 1024)) MB ($(cat "$tmp/rep.out"))"
