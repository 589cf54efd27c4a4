#!/bin/bash
# bench/kill9.sh - the full kill -9 loop (issue 25; docs/reliability.md):
# tests/e2e/fault_kill9.sh with 50 runs (the ctest case e2e.fault_kill9
# runs 20). Not a ctest case.
#
#   bench/kill9.sh [RUNS] [--build DIR]     (default 50 runs, build/host)
#
# KILL9_SEED=N repeats the kill instants; KEEP_WORK=1 keeps every run's
# files. Uses the programs of DIR (build/host, or build/debug for ASan).
set -u
here=$(cd "$(dirname "$0")/.." && pwd)
runs=50
build="$here/build/host"
while [ $# -gt 0 ]; do
    case $1 in
    --build) build=$(cd "$2" && pwd); shift 2 ;;
    [0-9]*) runs=$1; shift ;;
    *) echo "usage: bench/kill9.sh [RUNS] [--build DIR]" >&2; exit 2 ;;
    esac
done
[ -x "$build/ins" ] || { echo "kill9: $build/ins not built" >&2; exit 1; }
INS_BIN="$build/ins" INS_BUILD_DIR="$build" INS_SOURCE_DIR="$here" \
    exec bash "$here/tests/e2e/fault_kill9.sh" "$runs"
