#!/bin/bash
# stop_and_dx_files - nothing in the background blocks forever (issue 8):
#  1. DX ON of a FIFO with no reader, a FIFO with a reader, a directory and
#     a symbolic link to /dev/full: each raises "Unable To Open DX File"
#     with its reason at once, the run goes on to its --duration, and a
#     regular file afterwards works;
#  2. SIGTERM ends the program within 1 s: in a plain run, with DX on a full
#     tmpfs, while DX ON of a FIFO is refused, and with the console's
#     terminal stopped (XOFF: every write to it blocks), where the stop
#     thread forces the exit and removes the pty link.
set -euo pipefail
: "${INS_BIN:?}"
tmp=$(mktemp -d)
cleanup() { exec 7>&- 2>/dev/null || true; pkill -P $$ 2>/dev/null || true; rm -rf "$tmp"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }
need() { grep -Eq -- "$1" "$2" || { echo "---- $2"; cat "$2"; fail "no /$1/ in $2"; }; }
now_ms() { date +%s%3N; }

# ---- 1. special files under DX names ----
mkdir "$tmp/dx" "$tmp/dx/sub.csv"
mkfifo "$tmp/dx/fifo.csv" "$tmp/dx/rfifo.csv"
ln -s /dev/full "$tmp/dx/devfull.csv"
exec 7<>"$tmp/dx/rfifo.csv"          # rfifo.csv has a reader (this shell)
cat >"$tmp/s.txt" <<'SCRIPT'
@0.3  DX ON fifo.csv
@0.6  DX ON rfifo.csv
@0.9  DX ON sub.csv
@1.2  DX ON devfull.csv
@1.5  DX ON ok.csv
@1.6  SET ROLL_AMP = 6
@1.6  ENTER
SCRIPT
t0=$(now_ms)
timeout 20 "$INS_BIN" --headless --duration 3 --gmt 07:00:00 --script "$tmp/s.txt" \
    --dx-dir "$tmp/dx" </dev/null >"$tmp/out" 2>"$tmp/err" || fail "exit status $? (hung?)"
t1=$(now_ms)
exec 7>&-
(( t1 - t0 < 6000 )) || fail "a 3 s run took $((t1 - t0)) ms"
need 'ALERT Unable To Open DX File: fifo\.csv: No such device or address$' "$tmp/out"
need 'ALERT Unable To Open DX File: rfifo\.csv: not a regular file$' "$tmp/out"
need 'ALERT Unable To Open DX File: sub\.csv: Is a directory$' "$tmp/out"
need 'ALERT Unable To Open DX File: devfull\.csv: not a regular file$' "$tmp/out"
need 't=3\.00 .* dx ON status 0x' "$tmp/out"
need ',PARAM,ROLL_AMP,6$' "$tmp/dx/ok.csv"
[[ -p "$tmp/dx/fifo.csv" && -d "$tmp/dx/sub.csv" && -L "$tmp/dx/devfull.csv" ]] ||
    fail "a special file was replaced"
echo "ok: DX ON of a FIFO, a FIFO with a reader, a directory, /dev/full: refused at once"

# ---- 2. SIGTERM within 1 s ----
# $1 name; the INS runs in the background as $pid; measure SIGTERM -> exit
term_within() {
    local name=$1 t0 t1 rc=0
    t0=$(now_ms)
    kill -TERM "$pid"
    wait "$pid" || rc=$?
    t1=$(now_ms)
    (( t1 - t0 <= 1000 )) || fail "$name: SIGTERM took $((t1 - t0)) ms to end the program"
    echo "ok: $name: SIGTERM ended it in $((t1 - t0)) ms (exit $rc)"
    last_rc=$rc
}

"$INS_BIN" --headless --gmt 07:00:00 </dev/null >"$tmp/p.out" 2>"$tmp/p.err" &
pid=$!
sleep 1
term_within "plain run"
(( last_rc == 0 )) || fail "plain run: exit $last_rc"
need '^executive: ' "$tmp/p.err"

cat >"$tmp/f.txt" <<'SCRIPT'
@0.2  DX ON fifo.csv
@0.4  DX ON fifo.csv
SCRIPT
"$INS_BIN" --headless --gmt 07:00:00 --script "$tmp/f.txt" --dx-dir "$tmp/dx" \
    </dev/null >"$tmp/f.out" 2>"$tmp/f.err" &
pid=$!
sleep 1
term_within "DX ON of a FIFO"
need 'Unable To Open DX File: fifo\.csv' "$tmp/f.out"

if unshare --mount true 2>/dev/null; then
    cat >"$tmp/full.txt" <<'SCRIPT'
@0.2  DX ON full.csv
@0.3  SET ROLL_AMP = 3
@0.3  ENTER
SCRIPT
    mkdir "$tmp/fulldx"
    unshare --mount bash -c '
        mount -t tmpfs -o size=32k tmpfs "$1/fulldx" || exit 99
        dd if=/dev/zero of="$1/fulldx/filler" bs=4k 2>/dev/null
        exec "$2" --headless --gmt 07:00:00 --script "$1/full.txt" --dx-dir "$1/fulldx" \
            </dev/null >"$1/full.out" 2>"$1/full.err"' _ "$tmp" "$INS_BIN" &
    pid=$!
    sleep 1.5
    term_within "DX on a full disk"
    need 'DX Disk File Write Error: full\.csv: No space left on device' "$tmp/full.out"
else
    fail "unshare --mount refused: no full disk to test on"
fi

# a stopped terminal: the console's stdout is a pty that got XOFF (^S), so
# every write blocks; the link is a pty too, whose symbolic link must go
command -v python3 >/dev/null || fail "python3 is needed for the stopped-terminal case"
python3 - "$INS_BIN" "$tmp" <<'PY' || fail "stopped terminal case"
import os, pty, signal, subprocess, sys, time, termios
ins, tmp = sys.argv[1], sys.argv[2]
master, slave = pty.openpty()
attrs = termios.tcgetattr(slave)
attrs[0] |= termios.IXON                       # ^S stops output
termios.tcsetattr(slave, termios.TCSANOW, attrs)
link = os.path.join(tmp, "ins.pty")
p = subprocess.Popen([ins, "--headless", "--gmt", "07:00:00", "--link", "pty:" + link],
                     stdin=subprocess.DEVNULL, stdout=slave, stderr=slave)
os.close(slave)
time.sleep(1.0)
assert os.path.islink(link), "no pty link"
os.write(master, b"\x13")                      # XOFF: the terminal is stopped
time.sleep(2.5)                                # status lines pile up, the writes block
t0 = time.monotonic()
p.send_signal(signal.SIGTERM)
try:
    rc = p.wait(timeout=5)
except subprocess.TimeoutExpired:
    p.kill()
    print("FAIL: still running 5 s after SIGTERM with the terminal stopped")
    sys.exit(1)
dt = (time.monotonic() - t0) * 1000
if dt > 1000:
    print("FAIL: SIGTERM took %.0f ms with the terminal stopped" % dt)
    sys.exit(1)
if os.path.lexists(link):
    print("FAIL: the pty link outlived the INS")
    sys.exit(1)
print("ok: stopped terminal: SIGTERM ended it in %.0f ms (exit %d), pty link removed" % (dt, rc))
PY
echo "stop_and_dx_files: ok"
