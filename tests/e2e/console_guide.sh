#!/bin/bash
# console_guide - docs/console.md section 9 says what the README scenario
# "prints exactly" and which DX file it writes: run the script of section 8
# with the options section 9 names and compare, line for line, with the two
# blocks of section 9 (issue 26: examples that claim exact output are
# checked).
set -euo pipefail
: "${INS_BIN:?}" "${INS_SOURCE_DIR:?}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
doc=$INS_SOURCE_DIR/docs/console.md
# the n-th indented block (4 blanks) of a section, the indent removed
block() { # section-heading-regex n
    awk -v h="$1" -v want="$2" '
        /^## / { insec = ($0 ~ h) }
        insec && /^    / { if (!inb) { nb++; inb = 1 } if (nb == want) print substr($0, 5); next }
        { inb = 0 }' "$doc"
}
block '^## 8\. Scripts' 1 >"$tmp/scenario.txt"
block '^## 9\. Headless output' 1 >"$tmp/want.out"
block '^## 9\. Headless output' 2 >"$tmp/want.csv"
[[ -s $tmp/scenario.txt && -s $tmp/want.out && -s $tmp/want.csv ]] || fail "blocks not found in $doc"
grep -q 'DX ON scenario.csv' "$tmp/scenario.txt" || fail "section 8's first block is not the scenario"
grep -q -- '--sea-state 5 --headless --virtual-time' "$doc" || fail "section 9's options changed"
cd "$tmp"
"$INS_BIN" --sea-state 5 --headless --virtual-time --duration 120 --gmt 09:00:00 \
    --script scenario.txt >got.out 2>got.err || { cat got.err; fail "exit status $?"; }
diff -u want.out got.out || fail "the output differs from docs/console.md section 9"
diff -u want.csv scenario.csv || fail "the DX file differs from docs/console.md section 9"
echo "PASS console_guide"
