#!/bin/bash
# dx_full - a DX write error on a really full disk: a 64 KiB tmpfs filled
# up (in a private mount namespace: unshare --mount, root), the alert "DX
# Disk File Write Error", the ERROR state (STATUS bit 6 clear), the
# simulation going on to its end, and DX ON working again once there is
# room. Real time, so that the frame context hears of the failure before
# the next command.
set -euo pipefail
: "${INS_BIN:?}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
need() { grep -Eq -- "$1" "$2" || { echo "---- $2"; cat "$2"; fail "no /$1/ in $2"; }; }
command -v unshare >/dev/null || fail "unshare (util-linux) is needed for a private full tmpfs"
unshare --mount true 2>/dev/null ||
    fail "unshare --mount is refused here (needs root or CAP_SYS_ADMIN): cannot make a full disk"

mkdir "$tmp/dx"
cat >"$tmp/s.txt" <<'SCRIPT'
@0.5  DX ON full.csv
@0.5  SET ROLL_AMP = 4
@0.6  ENTER
@2.5  DX ON ok.csv
@2.6  SET ROLL_AMP = 5
@2.6  ENTER
SCRIPT
# in the namespace: mount, fill, run; free the room at 2 s; copy the files out
unshare --mount bash -c '
    set -e
    mount -t tmpfs -o size=64k tmpfs "$1/dx"
    dd if=/dev/zero of="$1/dx/filler" bs=4k 2>/dev/null || true
    (sleep 2; rm -f "$1/dx/filler") &
    rc=0
    "$2" --headless --duration 4 --gmt 06:00:00 --script "$1/s.txt" --dx-dir "$1/dx" \
        </dev/null >"$1/out" 2>"$1/err" || rc=$?
    wait
    cp "$1/dx/"*.csv "$1/" 2>/dev/null || true
    exit $rc' _ "$tmp" "$INS_BIN" || fail "exit status $?"
need 'ALERT DX Disk File Write Error: full\.csv: No space left on device$' "$tmp/out"
# a status line in the ERROR window: dx ERROR, STATUS bit 6 (0x0040) clear
line=$(grep ' t=[12]\.[0-9]* .* dx ERROR status 0x' "$tmp/out" | head -1)
[[ -n $line ]] || { cat "$tmp/out"; fail "no status line with dx ERROR"; }
st=$(sed 's/.*status 0x\([0-9A-F]*\).*/\1/' <<<"$line")
(( (16#$st & 0x40) == 0 )) || fail "STATUS bit 6 set in the ERROR state: $line"
# the simulation went on to the end, and the second DX ON worked
need 't=4\.00 .* dx ON status 0x' "$tmp/out"
line=$(grep '(end)$' "$tmp/out")
st=$(sed 's/.*status 0x\([0-9A-F]*\).*/\1/' <<<"$line")
(( (16#$st & 0x40) != 0 )) || fail "STATUS bit 6 clear with DX on again: $line"
[[ -f "$tmp/ok.csv" ]] || fail "no ok.csv"
need ',PARAM,ROLL_AMP,5$' "$tmp/ok.csv"
! grep -q 'Invalid Data Extract Request' "$tmp/out" || fail "the retry was refused"
need '^dx: .*ok\.csv, state OFF, [0-9]+ records written, 0 lost$' "$tmp/err"
echo "dx_full: ok"
