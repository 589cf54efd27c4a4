#!/usr/bin/env bash
# tools/tidy.sh - clang-tidy over the firmware (src/*/, bit/, drivers/board/
# and, through them, their include/ folders) with the check set in .clang-tidy; part of
# the README's test command. 0 findings or exit 1. docs/misra.md,
# "clang-tidy", says which checks and why some are left out.
#
#   tools/tidy.sh [FILE.c ...]     (default: every file in scope)
#
# src/ and bit/ are analysed as the host builds them; drivers/board/ as
# the board does (arm-none-eabi, newlib's headers, the board's queue sizes
# from drivers/board/ins_config_board.h), since it only builds there.
set -u
cd "$(dirname "$0")/.."
TIDY=${CLANG_TIDY:-clang-tidy}
command -v "$TIDY" >/dev/null 2>&1 || { echo "tidy: $TIDY not found (tools/prereq.sh)" >&2; exit 1; }

# the board's sizes: its overlay of src/core/include/ins_config.h, as the top
# CMakeLists.txt names it (drivers/board/ins_config_board.h)
BOARD_DEFS='-DINS_CONFIG_OVERLAY="ins_config_board.h"'
ARM_INC=$(arm-none-eabi-gcc -print-sysroot 2>/dev/null)/include
[ -d "$ARM_INC" ] || ARM_INC=/usr/lib/arm-none-eabi/include

if [ $# -gt 0 ]; then files=("$@"); else
    files=(src/*/*.c bit/*.c drivers/board/*.c)
fi
# every public include folder; private headers are found beside the sources
INC_FLAGS=$(for d in include/port src/*/include bit/include; do printf -- '-I%s ' "$d"; done)
export INC_FLAGS
out=$(mktemp); trap 'rm -f "$out"' EXIT
start=$(date +%s)
printf '%s\n' "${files[@]}" | nice -n 10 xargs -P 2 -I{} sh -c '
    f={}
    case $f in
    drivers/board/*) set -- --target=arm-none-eabi -mcpu=cortex-m3 -mthumb \
                            -isystem "$1" -Idrivers/board $2 ;;
    *) set -- ;;
    esac
    "$0" --quiet "$f" -- -std=c11 $INC_FLAGS "$@" 2>/dev/null |
        grep -E "^[^ ].*:[0-9]+:[0-9]+: (warning|error):" || true
' "$TIDY" "$ARM_INC" "$BOARD_DEFS" | sort -u >"$out"
n=$(wc -l <"$out")
cat "$out"
echo "tidy: ${#files[@]} files, $n findings ($(($(date +%s) - start)) s, $("$TIDY" --version | sed -n 's/.*version \([0-9.]*\).*/clang-tidy \1/p'))"
[ "$n" -eq 0 ]
