#!/usr/bin/env bash
# tools/coverage-report.sh - line and branch coverage of src/ and bit/ by
# the unit and conformance suites, from the counters of the last run of the
# coverage preset, checked against the thresholds of tools/coverage.conf:
#
#   cmake --workflow --preset coverage && tools/coverage-report.sh
#
#   tools/coverage-report.sh [--missing] [--build DIR] [--html DIR]
#     --missing    list, per file, the lines never run and the lines with a
#                  branch never taken (always listed for a file that fails)
#     --build DIR  the coverage build (default build/coverage)
#     --html DIR   also write gcovr's annotated HTML report into DIR
#
# Prints a per-file table (lines, branches: covered/total and per cent) and
# exits 1 when src/ + bit/ are below COV_MIN_LINES_TOTAL % of lines or
# COV_MIN_BRANCHES_TOTAL % of branches, or any one file is below
# COV_MIN_BRANCHES_FILE % of branches, or a file of src/ or bit/ has no
# coverage data at all; 2 on a usage or tool error, or when there are no
# counters or they are older than the build. Needs gcovr (Debian
# package gcovr) and python3. Branches are gcc's (-O0): each outcome of each
# condition, short-circuit operands included.
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck source=tools/coverage.conf
. tools/coverage.conf

build=build/coverage
missing=0
html=
while [ $# -gt 0 ]; do
    case $1 in
    --missing) missing=1 ;;
    --build) build=${2:?--build needs a directory}; shift ;;
    --html) html=${2:?--html needs a directory}; shift ;;
    -h | --help) sed -n '2,21p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "coverage-report: unknown argument '$1'" >&2; exit 2 ;;
    esac
    shift
done

for p in gcovr python3; do
    if ! command -v "$p" >/dev/null 2>&1; then
        echo "coverage-report: $p is missing (Debian package $p)" >&2
        exit 2
    fi
done
if [ -z "$(find "$build" -name '*.gcda' -print -quit 2>/dev/null)" ] ||
    [ ! -e "$build/coverage.stamp" ]; then
    echo "coverage-report: no counters in $build: run 'cmake --workflow --preset coverage' first" >&2
    exit 2
fi
# counters of a test run older than the build (a failed build or test step
# after a change) would be reported against the new code
if [ -n "$(find "$build" -name '*.gcno' -newer "$build/coverage.stamp" -print -quit)" ]; then
    echo "coverage-report: $build was rebuilt after its last test run: run" \
         "'cmake --workflow --preset coverage' again" >&2
    exit 2
fi

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
args=(-r . --object-directory "$build" -j 2)
for d in $COV_DIRS; do
    args+=(-f "$d/")
done
for f in $COV_EXCLUDE_FILES; do
    args+=(-e "$f")
done
gcovr "${args[@]}" --json -o "$tmp/cov.json" 2>"$tmp/gcovr.err" || {
    cat "$tmp/gcovr.err" >&2
    echo "coverage-report: gcovr failed" >&2
    exit 2
}
if [ -n "$html" ]; then
    mkdir -p "$html"
    gcovr "${args[@]}" --html-details -o "$html/index.html" 2>/dev/null
    echo "coverage-report: HTML report in $html/index.html"
fi

# every .c of COV_DIRS, and whether the coverage build compiled it (a .gcno:
# a file without executable code, a table, has no lines in gcovr's report)
expected=()
find "$build" -name '*.gcno' >"$tmp/gcno"
for d in $COV_DIRS; do
    for f in "$d"/*.c; do
        skip=0
        for x in $COV_EXCLUDE_FILES; do [ "$f" = "$x" ] && skip=1; done
        [ $skip -eq 1 ] && continue
        # the object lies under its library's directory (src/CMakeFiles/
        # ins_app.dir/app/ins_sched.c.gcno): matched by the file's name,
        # which is unique in src/ and bit/ (one module, one name)
        if grep -q "/$(basename "$f")\.gcno\$" "$tmp/gcno"; then
            expected+=("$f")
        else
            expected+=("!$f")
        fi
    done
done

python3 - "$tmp/cov.json" "$missing" "$COV_MIN_LINES_TOTAL" "$COV_MIN_BRANCHES_TOTAL" \
    "$COV_MIN_BRANCHES_FILE" "${expected[@]}" <<'PY'
import json, sys

path, show_missing = sys.argv[1], sys.argv[2] == "1"
min_lines, min_br, min_br_file = (float(x) for x in sys.argv[3:6])
compiled = {e for e in sys.argv[6:] if not e.startswith("!")}
expected = [e.lstrip("!") for e in sys.argv[6:]]
files = {f["file"]: f for f in json.load(open(path))["files"]}

def ranges(nums):
    out, nums = [], sorted(nums)
    i = 0
    while i < len(nums):
        j = i
        while j + 1 < len(nums) and nums[j + 1] == nums[j] + 1:
            j += 1
        out.append(str(nums[i]) if i == j else "%d-%d" % (nums[i], nums[j]))
        i = j + 1
    return ",".join(out)

def pct(c, t):
    return "%6.1f" % (100.0 * c / t) if t else "     -"

def below(c, t, minimum):
    return t > 0 and c * 100.0 < minimum * t

rows, failures = [], []
tl = tlc = tb = tbc = 0
for name in sorted(set(expected) | set(files)):
    f = files.get(name)
    if f is None and name in compiled:
        f = {"lines": []}            # compiled, no executable code (a table)
    if f is None:
        failures.append("%s: not compiled in the coverage build: no coverage data" % name)
        continue
    lines = [l for l in f["lines"] if not l["gcovr/noncode"] and not l["gcovr/excluded"]]
    lc = sum(1 for l in lines if l["count"] > 0)
    br = [(l["line_number"], b["count"]) for l in lines for b in l["branches"]]
    bc = sum(1 for _, c in br if c > 0)
    tl += len(lines); tlc += lc; tb += len(br); tbc += bc
    bad = below(bc, len(br), min_br_file)
    if bad:
        failures.append("%s: branches %.1f %% < %g %%" % (name, 100.0 * bc / len(br), min_br_file))
    rows.append((name, lc, len(lines), bc, len(br), bad,
                 [l["line_number"] for l in lines if l["count"] == 0],
                 sorted({n for n, c in br if c == 0})))

w = max([len(r[0]) for r in rows] + [5])
print()
print("Coverage of %s by the unit and conformance suites (gcc --coverage -O0)" %
      " + ".join(sorted({e.split("/")[0] + "/" for e in expected})))
print("%-*s %15s %7s %15s %7s" % (w, "file", "lines", "%", "branches", "%"))
print("-" * (w + 48))
for name, lc, lt, bc, bt, bad, ml, mb in rows:
    print("%-*s %7d / %5d %s %7d / %5d %s%s" % (w, name, lc, lt, pct(lc, lt), bc, bt, pct(bc, bt),
                                               "   < %g %%" % min_br_file if bad else ""))
print("-" * (w + 48))
print("%-*s %7d / %5d %s %7d / %5d %s" % (w, "total", tlc, tl, pct(tlc, tl), tbc, tb, pct(tbc, tb)))
print("thresholds: total >= %g %% lines, >= %g %% branches; every file >= %g %% branches" %
      (min_lines, min_br, min_br_file))
if below(tlc, tl, min_lines):
    failures.append("total: lines %.1f %% < %g %%" % (100.0 * tlc / tl, min_lines))
if below(tbc, tb, min_br):
    failures.append("total: branches %.1f %% < %g %%" % (100.0 * tbc / tb, min_br))

listed = [r for r in rows if (show_missing or r[5]) and (r[6] or r[7])]
if listed:
    print()
    print("not run (line numbers) / a branch never taken (line numbers):")
    for name, lc, lt, bc, bt, bad, ml, mb in listed:
        print("  %s: lines %s; branches %s" % (name, ranges(ml) or "-", ranges(mb) or "-"))
if failures:
    print()
    for m in failures:
        print("coverage: FAIL: " + m)
    sys.exit(1)
print("coverage: ok")
PY
