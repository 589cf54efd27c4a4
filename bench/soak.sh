#!/bin/bash
# bench/soak.sh - the long adversarial soak of the real INS (issue 8, item 5;
# docs/reliability.md). Not a ctest case (tests/e2e/soak_short.sh is the
# shortened one).
#
#   bench/soak.sh asan [--minutes M] [--seed N] [--no-rt] [--no-build] [-- SOAK-OPTIONS]
#   bench/soak.sh tsan [--minutes M] [--seed N] [--no-rt] [--no-build] [-- SOAK-OPTIONS]
#
# asan: the debug preset (build/debug: ASan + UBSan, -fno-sanitize-recover,
#       so a UBSan report ends the INS), 30 minutes by default.
# tsan: ThreadSanitizer: the `tsan` preset if CMakePresets.json has one,
#       else build/tsan configured here (-fsanitize=thread -O2 -g), 10
#       minutes by default. TSan reports do not stop the INS; soak finds
#       them on its stderr and fails.
# Builds what it needs (nice -n 10, -j2) unless --no-build. The soak runs
# under SCHED_FIFO and the INS's frame thread with --rt-priority 30 where
# the host allows it (--no-rt: ordinary priorities). The soak's log and the
# INS's output go to bench/out/soak-<kind>-<date>/ (soak.log, soak.out,
# run/ins.err, run/ins.out); the summary (per-scenario table, periods, the
# INS's counters against the model's) is printed at the end.
set -u
here=$(cd "$(dirname "$0")/.." && pwd)
kind=${1:-}
shift || true
minutes=""
seed=""
rt=1
build=1
extra=()
while [ $# -gt 0 ]; do
    case $1 in
    --minutes) minutes=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --no-rt) rt=0; shift ;;
    --no-build) build=0; shift ;;
    --) shift; extra=("$@"); break ;;
    *) kind=""; break ;;
    esac
done
case $kind in
asan) dir="$here/build/debug"; : "${minutes:=30}" ;;
tsan) dir="$here/build/tsan"; : "${minutes:=10}" ;;
*) echo "usage: $0 asan|tsan [--minutes M] [--seed N] [--no-rt] [--no-build] [-- SOAK-OPTIONS]"
   exit 2 ;;
esac

cd "$here" || exit 1
if [ "$build" -eq 1 ]; then
    if [ "$kind" = asan ]; then
        [ -f "$dir/CMakeCache.txt" ] || nice -n 10 cmake --preset debug || exit 1
    elif cmake --list-presets 2>/dev/null | grep -q '"tsan"'; then
        [ -f "$dir/CMakeCache.txt" ] || nice -n 10 cmake --preset tsan || exit 1
    else
        # no preset yet: the same flags by hand (gcc's -O1 trips
        # -Wmaybe-uninitialized in tools/elfcrc under -Werror; -O2 does not)
        [ -f "$dir/CMakeCache.txt" ] || nice -n 10 cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Debug \
            -DINS_TESTS=OFF "-DCMAKE_C_FLAGS=-fsanitize=thread -O2 -g -fno-omit-frame-pointer" \
            -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread || exit 1
    fi
    nice -n 10 cmake --build "$dir" -j2 --target ins soak || exit 1
fi
ins="$dir/ins"
soak="$dir/tools/soak"
for p in "$ins" "$soak"; do
    [ -x "$p" ] || { echo "$p not built (drop --no-build)"; exit 1; }
done

out="$here/bench/out/soak-$kind-$(date +%Y%m%d-%H%M%S)"
mkdir -p "$out"
pre=()
insrt=()
if [ "$rt" -eq 1 ] && chrt -f 20 true 2>/dev/null; then
    pre=(chrt -f 20)
    insrt=(--ins-arg --rt-priority --ins-arg 30)
fi
seedopt=()
[ -n "$seed" ] && seedopt=(--seed "$seed")
# TSan: report every race (soak fails on the first), keep going
export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=0 second_deadlock_stack=1 history_size=4}
echo "soak ($kind): $minutes min, output in $out; load $(cut -d' ' -f1-3 /proc/loadavg)," \
     "$(nproc) CPUs, $(uname -r)"
"${pre[@]}" "$soak" --ins "$ins" --minutes "$minutes" "${seedopt[@]}" --dx \
    --log "$out/soak.log" --workdir "$out/run" "${insrt[@]}" "${extra[@]}" 2>&1 | tee "$out/soak.out"
rc=${PIPESTATUS[0]}
echo "soak exit status $rc; load after $(cut -d' ' -f1-3 /proc/loadavg)"
exit "$rc"
