#!/usr/bin/env bash
# fuzz-smoke.sh [SECONDS] - build the fuzz preset and run every libFuzzer
# target for SECONDS each (default 30), seeded read-only from its committed
# corpus (fuzz/corpus/<name>): new units and any crash go to a temporary
# directory, so a run never changes the repository. Fails (exit 1) on any
# finding (crash, sanitizer report, invariant violation, leak, timeout),
# exit 2 if the build fails. Without clang/libFuzzer it prints one line and
# exits 0. FUZZ_SMOKE_KEEP=1 keeps the temporary directory.
set -u

secs=${1:-30}
case $secs in
'' | *[!0-9]*) echo "usage: $0 [SECONDS]" >&2; exit 2 ;;
esac
src=$(cd "$(dirname "$0")/.." && pwd)
cd "$src" || exit 2

# clang with libFuzzer: compile and link a trivial target
probe=$(mktemp -d)
printf '%s\n' '#include <stdint.h>' '#include <stddef.h>' \
    'int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n);' \
    'int LLVMFuzzerTestOneInput(const uint8_t *d, size_t n) { (void)d; (void)n; return 0; }' \
    >"$probe/p.c"
if ! command -v clang >/dev/null 2>&1 ||
    ! clang -fsanitize=fuzzer,address,undefined "$probe/p.c" -o "$probe/p" >/dev/null 2>&1; then
    rm -rf "$probe"
    echo "fuzz-smoke: SKIPPED: clang with libFuzzer not found (the fuzz targets were not run)"
    exit 0
fi
rm -rf "$probe"

if ! { nice -n 10 cmake --preset fuzz >/dev/null &&
    nice -n 10 cmake --build --preset fuzz -j2 >/dev/null; }; then
    echo "fuzz-smoke: FAIL: the fuzz preset does not build (cmake --preset fuzz && cmake --build --preset fuzz)"
    exit 2
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/fuzz-smoke.XXXXXX")
if [ "${FUZZ_SMOKE_KEEP:-0}" != 1 ]; then
    trap 'rm -rf "$work"' EXIT
fi
bin=build/fuzz/fuzz
failed=0

# name, then its own options
run() {
    local name=$1
    shift
    local corpus=fuzz/corpus/${name#fuzz_}
    local out=$work/$name
    mkdir -p "$out/new" "$out/artifacts"
    if [ ! -x "$bin/$name" ] || [ ! -d "$corpus" ]; then
        echo "fuzz-smoke: FAIL $name: $bin/$name or $corpus missing"
        failed=1
        return
    fi
    # the committed corpus is the second (read-only) directory: libFuzzer
    # writes new units only into the first
    nice -n 10 "$bin/$name" "$@" -max_total_time="$secs" -timeout=30 -print_final_stats=1 \
        -artifact_prefix="$out/artifacts/" "$out/new" "$corpus" >"$out/log" 2>&1
    local rc=$?
    local runs eps cov
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$out/log" | tail -1)
    eps=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$out/log" | tail -1)
    cov=$(grep -o 'cov: [0-9]*' "$out/log" | tail -1 | cut -d' ' -f2)
    local found
    found=$(find "$out/artifacts" -type f | head -1)
    if [ $rc -ne 0 ] || [ -n "$found" ]; then
        failed=1
        echo "fuzz-smoke: FAIL $name (exit $rc) after ${runs:-?} executions; artifact: ${found:-none}"
        grep -E 'invariant violated|ERROR: |runtime error|SUMMARY' "$out/log" | head -5 | sed 's/^/    /'
        if [ -n "$found" ]; then
            mkdir -p build/fuzz/findings
            cp "$found" "build/fuzz/findings/$name-$(basename "$found")"
            echo "    kept as build/fuzz/findings/$name-$(basename "$found"); log: $out/log"
        fi
        trap - EXIT     # keep the log
    else
        echo "fuzz-smoke: ok $name: ${secs} s, ${runs:-?} executions, ${eps:-?} exec/s, coverage ${cov:-?} edges, $(find "$out/new" -type f | wc -l) new units (not kept)"
    fi
}

run fuzz_cmd -dict=fuzz/cmd.dict -max_len=2048
run fuzz_param -max_len=1024
run fuzz_proto -dict=fuzz/proto.dict -max_len=4096
run fuzz_ctl -dict=fuzz/ctl.dict -max_len=4096

if [ $failed -ne 0 ]; then
    echo "fuzz-smoke: FAIL (see above)"
    exit 1
fi
echo "fuzz-smoke: all fuzz targets ok (${secs} s each)"
exit 0
