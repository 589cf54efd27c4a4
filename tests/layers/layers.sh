#!/usr/bin/env bash
# tests/layers/layers.sh - the layers of docs/architecture.md as the
# compiler sees them. For each library, its include path is the one CMake
# compiles it with (build/.../layers/<lib>.inc, generated from the target's
# INCLUDE_DIRECTORIES with its link closure); the table below is the rule,
# written independently of the CMake wiring it checks:
#   every public header of a library the rule puts BELOW (or the library
#   itself) must be found, every public header of any other library must
#   NOT be found (#include fails: "No such file").
# Then the example of docs/architecture.md, "The layers are enforced": a
# file of src/core including ins.h (src/app) fails to compile with
# ins_core's flags, and the same file including evt.h (its own layer)
# compiles (the control).
#
#   layers.sh CC LAYERS_DIR SOURCE_DIR [matrix|example]
set -u
cc=$1 dir=$2 src=$3 what=${4:-matrix}
cd "$src" || exit 2

# library: folder of its public headers
declare -A hdr=(
  [ins_port_api]=include/port
  [ins_iface]=src/iface/include [ins_core]=src/core/include
  [ins_link]=src/link/include [ins_model]=src/model/include
  [ins_outputs]=src/outputs/include [ins_ectest]=src/ectest/include
  [ins_app]=src/app/include [ins_console]=src/console/include
  [ins_run]=src/run/include [ins_control]=src/control/include [ins_bit]=bit/include)
# library: what it may see (itself and everything below it)
declare -A below=(
  [ins_iface]="ins_iface"
  [ins_core]="ins_core ins_port_api"
  [ins_link]="ins_link ins_core ins_iface ins_port_api"
  [ins_model]="ins_model ins_core ins_port_api"
  [ins_outputs]="ins_outputs ins_model ins_core ins_port_api"
  [ins_ectest]="ins_ectest ins_link ins_core ins_iface ins_port_api"
  [ins_app]="ins_app ins_ectest ins_outputs ins_model ins_link ins_core ins_iface ins_port_api"
  [ins_console]="ins_console ins_app ins_ectest ins_outputs ins_model ins_link ins_core ins_iface ins_port_api"
  [ins_run]="ins_run ins_console ins_app ins_ectest ins_outputs ins_model ins_link ins_core ins_iface ins_port_api"
  [ins_control]="ins_control ins_console ins_app ins_ectest ins_outputs ins_model ins_link ins_core ins_iface ins_port_api"
  [ins_bit]="ins_bit ins_core ins_iface ins_port_api"
  # the ports: their interface and nothing of the firmware above it
  [ins_posix]="ins_port_api ins_iface"
  [ins_testport]="ins_port_api")

tmp=$(mktemp -d "${TMPDIR:-/tmp}/layers.XXXXXX"); trap 'rm -rf "$tmp"' EXIT

flags() {   # the include flags of library $1
    local f=$dir/$1.inc
    [ -s "$f" ] || { echo "layers: $f missing (configure the build)" >&2; exit 2; }
    sed -e '/^$/d' -e 's/^/-I/' "$f"
}

# try LIB HEADER: 0 when HEADER's #include resolves with LIB's flags
try() {
    local -a fl
    mapfile -t fl < <(flags "$1")
    printf '#include "%s"\n' "$2" >"$tmp/probe.c"
    "$cc" -E "${fl[@]}" "$tmp/probe.c" -o /dev/null 2>"$tmp/err"
}

if [ "$what" = matrix ]; then
    fail=0 n=0
    for lib in "${!below[@]}"; do
        for other in "${!hdr[@]}"; do
            want=hidden
            case " ${below[$lib]} " in *" $other "*) want=seen ;; esac
            for h in "${hdr[$other]}"/*.h; do
                n=$((n + 1))
                if try "$lib" "$(basename "$h")"; then got=seen
                elif grep -q "^$tmp/probe.c:1:[0-9]*: fatal error: $(basename "$h"): No such file" \
                        "$tmp/err"; then got=hidden   # the probe's own include, not a nested one
                else got="error: $(head -1 "$tmp/err")"; fi
                if [ "$got" != "$want" ]; then
                    echo "FAIL: $lib: $(basename "$h") ($other) is $got, the rule says $want"
                    fail=$((fail + 1))
                fi
            done
        done
    done
    echo "layers: ${#below[@]} libraries x public headers: $n includes checked, $fail wrong"
    [ "$fail" -eq 0 ] && [ "$n" -gt 100 ]
    exit
fi

# example: src/core/probe.c with ins_core's flags, compiled (-c)
mapfile -t fl < <(flags ins_core)
printf '#include "ins.h"\nint layers_probe(void);\nint layers_probe(void) { return 0; }\n' \
    >"$tmp/wrong.c"
printf '#include "evt.h"\nint layers_probe(void);\nint layers_probe(void) { return 0; }\n' \
    >"$tmp/right.c"
rc=0
if "$cc" -std=c11 -c "${fl[@]}" -Isrc/core "$tmp/wrong.c" -o "$tmp/wrong.o" 2>"$tmp/err"; then
    echo "FAIL: src/core including ins.h (src/app) compiled with ins_core's flags"; rc=1
elif ! grep -q "^$tmp/wrong.c:1:[0-9]*: fatal error: ins.h: No such file" "$tmp/err"; then
    echo "FAIL: src/core including ins.h failed, but not for the layer:"; cat "$tmp/err"; rc=1
else
    echo "ok: src/core including ins.h (src/app) does not compile: $(grep -m1 'No such file' "$tmp/err")"
fi
if "$cc" -std=c11 -c "${fl[@]}" -Isrc/core "$tmp/right.c" -o "$tmp/right.o" 2>"$tmp/err"; then
    echo "ok: src/core including evt.h (its own layer) compiles (the control)"
else
    echo "FAIL: the control (src/core including evt.h) does not compile:"; cat "$tmp/err"; rc=1
fi
exit $rc
