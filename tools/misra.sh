#!/usr/bin/env bash
# tools/misra.sh - MISRA C:2012 check of the firmware with cppcheck's MISRA
# addon; part of the README's test command. docs/misra.md is the
# compliance record; this prints its summary table and exits 1 on any
# finding it does not cover (tools/misra_check.py).
#
#   tools/misra.sh [-o FILE]     FILE: keep cppcheck's raw findings
#
# Scope: src/ (every subsystem folder), bit/, drivers/board/ and the headers
# they include (include/port/, src/*/include/, bit/include/, drivers/board/*.h); drivers/posix/ (host only) is left out. The code is
# seen as the board builds it (a 32-bit ARM, int and pointers of 32 bits),
# with its queue sizes from drivers/board/ins_config_board.h and
# drivers/board/ on the include path. System headers are not analysed.
# Besides the MISRA rules, cppcheck's own checks of severity error and
# warning count as findings too.
set -euo pipefail
cd "$(dirname "$0")/.."
keep=
while [ $# -gt 0 ]; do
    case $1 in
    -o) keep=$2; shift 2 ;;
    *) echo "usage: tools/misra.sh [-o FILE]" >&2; exit 2 ;;
    esac
done
command -v cppcheck >/dev/null 2>&1 || { echo "misra: cppcheck not found (tools/prereq.sh)" >&2; exit 1; }
# the board's sizes: its overlay of src/core/include/ins_config.h, as the top
# CMakeLists.txt names it (INS_BOARD_DEFS: drivers/board/ins_config_board.h)
defs='-DINS_CONFIG_OVERLAY="ins_config_board.h"'
grep -q 'INS_CONFIG_OVERLAY=.*/drivers/board/ins_config_board.h' CMakeLists.txt ||
    { echo "misra: CMakeLists.txt no longer names ins_config_board.h as the overlay" >&2; exit 1; }
# every public include folder (the layers are the compiler's to enforce;
# private headers are found beside their sources)
inc_flags=$(for d in include/port src/*/include bit/include; do printf -- '-I%s ' "$d"; done)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
out=$tmp/findings.txt
python3 tools/misra_check.py --rule-texts >"$tmp/rules.txt"
printf '{ "script": "misra.py", "args": ["--rule-texts=%s"] }\n' "$tmp/rules.txt" >"$tmp/misra.json"
start=$(date +%s)
# shellcheck disable=SC2086
nice -n 10 cppcheck -j2 --addon="$tmp/misra.json" --std=c11 --language=c --platform=arm32-wchar_t4 \
    $inc_flags -Idrivers/board $defs \
    --enable=warning --suppress=missingIncludeSystem \
    --template='{file}:{line}:{column}: {severity}: {id}: {message}' --quiet \
    src bit/*.c drivers/board >"$out" 2>&1 || true
[ -n "$keep" ] && cp "$out" "$keep"
if grep -q -E '^(cppcheck|Bailing|.*: (error|warning): (syntaxError|internalAstError|cppcheckError|preprocessorErrorDirective|internalError))' "$out"; then
    grep -E 'syntaxError|internalAstError|cppcheckError|preprocessorErrorDirective|internalError|^Bailing' "$out" >&2
    echo "misra: cppcheck could not analyse the code (above)" >&2
    exit 1
fi
echo "misra: $(cppcheck --version), MISRA C:2012 addon; src/ bit/ drivers/board/ include/port/ ($(($(date +%s) - start)) s)"
python3 tools/misra_check.py "$out" tools/misra-deviations.txt tools/misra-open.txt
