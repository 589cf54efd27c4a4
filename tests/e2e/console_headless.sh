#!/bin/bash
# console_headless - the headless console: commands from stdin, alerts,
# replies and the once-per-second status as lines; QUIT; scripts in virtual
# time give the same output and the same DX file every time; bad scripts and
# a bad DX directory are usage errors (exit 2).
set -euo pipefail
: "${INS_BIN:?}"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
need() { grep -Eq -- "$1" "$2" || { echo "---- $2"; cat "$2"; fail "no /$1/ in $2"; }; }

# 1. real time, commands typed on stdin (a pipe: headless by default)
(sleep 0.5
 printf 'SET ROLL_AMP = 10\nENTER\nshow roll_amp\nbogus\n'
 printf 'TURNTOPORTAT1UNTILCOURSE270\nset foo = 1\nFAULT HEADING = 360\n'
 sleep 2) | "$INS_BIN" --duration 3 --gmt 12:00:00 >"$tmp/out" 2>"$tmp/err" ||
    fail "exit status $?"
need '^ins: link none$' "$tmp/out"
need '^12:00:00\.000 ALERT Parameter Initialization Complete$' "$tmp/out"
need '^12:00:0[0-9.]+ > SET ROLL_AMP = 10$' "$tmp/out"
need ' ROLL_AMP = 10 staged \(ENTER applies\)$' "$tmp/out"
need ' ALERT Parameter Changes Completed: 1 parameter$' "$tmp/out"
need ' ROLL_AMP = 10 DEG$' "$tmp/out"
need ' ALERT Invalid Entry: bogus$' "$tmp/out"
need ' ALERT Invalid Set Parameter Change Request: FOO \(unknown parameter\)$' "$tmp/out"
need ' ALERT Invalid Fault Request: HEADING = 360 \(BAM16u holds \[0, 360\)\)$' "$tmp/out"
n=$(grep -c ' link DOWN dx OFF status 0x' "$tmp/out" || true)
(( n >= 2 )) || fail "expected a status line every second, got $n"
need 'crs [0-9.]+ spd' "$tmp/out"
need '\(end\)$' "$tmp/out"
need '^console: headless; lines submitted 7, refused 0' "$tmp/err"
# the port turn moved the course below 360 (from 0 through 359...)
end=$(grep '(end)$' "$tmp/out")
[[ $end =~ crs\ (3[0-9][0-9]\.[0-9]+) ]] || fail "the turn did not move the course: $end"

# 2. QUIT ends a run that has no duration
timeout 20 bash -c "(sleep 0.5; printf 'QUIT\n') | '$INS_BIN' >'$tmp/q.out' 2>'$tmp/q.err'" ||
    fail "QUIT did not end the program (or it failed)"
need '> QUIT$' "$tmp/q.out"

# 3. a script in virtual time: the same lines and DX file every time
cat >"$tmp/s.txt" <<'SCRIPT'
# comment lines and blank lines are skipped

@0      DX ON repeat.csv
@0.5    SET PITCH_AMP = 2
@0.5    ENTER
@1      FAULT SPEED = 33.5
@1      enter
@2.25   TURN TO STARBOARD AT 2 UNTIL COURSE 45
@3      SHOW SHIP_COURSE
@3      DX ON again.csv
@30     DX OFF
@40     QUIT
SCRIPT
# the refused second DX ON makes the exit status 6 (console.md 8)
for k in 1 2; do
    mkdir -p "$tmp/r$k"
    st=0
    "$INS_BIN" --virtual-time --duration 60 --gmt 08:00:00 --script "$tmp/s.txt" \
        --dx-dir "$tmp/r$k" </dev/null >"$tmp/v$k.out" 2>"$tmp/v$k.err" || st=$?
    [[ $st == 6 ]] || fail "virtual run $k: exit status $st, want 6"
done
need 'the INS refused 1 line as it ran \(the first: DX ON again.csv\)' "$tmp/v1.err"
cmp "$tmp/v1.out" "$tmp/v2.out" || fail "two virtual-time runs printed different lines"
cmp "$tmp/r1/repeat.csv" "$tmp/r2/repeat.csv" || fail "two runs wrote different DX files"
need '^08:00:00\.502 > SET PITCH_AMP = 2$' "$tmp/v1.out"
need '^08:00:01\.001 ALERT Fault Changes Completed: 1 change$' "$tmp/v1.out"
need '^08:00:03\.000 SHIP_COURSE = 1\.4' "$tmp/v1.out"
need '^08:00:03\.000 ALERT Invalid Data Extract Request: already on$' "$tmp/v1.out"
need '^08:00:40\.000 > QUIT$' "$tmp/v1.out"
need 't=40\.00 .*crs 45\.00 .*\(end\)$' "$tmp/v1.out"
need '^08:00:00\.502,0\.502,PARAM,PITCH_AMP,2$' "$tmp/r1/repeat.csv"
need '^08:00:01\.001,1\.001,FAULT,SPEED,33\.5$' "$tmp/r1/repeat.csv"
[[ ! -e "$tmp/r1/again.csv" ]] || fail "a rejected DX ON created a file"

# 4. usage errors
printf '@x SET ROLL_AMP = 1\n' >"$tmp/bad.txt"
set +e
"$INS_BIN" --virtual-time --duration 1 --script "$tmp/bad.txt" </dev/null >/dev/null 2>"$tmp/bad.err"
rc=$?
set -e
[[ $rc == 2 ]] || fail "a bad script gave exit $rc, want 2"
need 'bad.txt:1: time must be a number' "$tmp/bad.err"
printf 'SET ROLL_AMP = 1\n' >"$tmp/bad2.txt"
set +e
"$INS_BIN" --virtual-time --duration 1 --script "$tmp/bad2.txt" </dev/null >/dev/null 2>"$tmp/bad2.err"
rc=$?
"$INS_BIN" --virtual-time --duration 1 --dx-dir "$tmp/nope" </dev/null >/dev/null 2>"$tmp/bad3.err"
rc3=$?
set -e
[[ $rc == 2 ]] || fail "a line without @ gave exit $rc, want 2"
[[ $rc3 == 2 ]] || fail "a missing DX directory gave exit $rc3, want 2"
need 'dx-dir .*No such file or directory' "$tmp/bad3.err"
"$INS_BIN" --help | grep -q -- '--headless' || fail "--help lacks --headless"

# 5. a piped script loses nothing: 3000 lines faster than 4 a frame; the
# console waits for room in the command queue instead of refusing
for i in $(seq 3000); do echo "SHOW ROLL_AMP"; done >"$tmp/many.txt"
"$INS_BIN" --headless --quiet --duration 6 <"$tmp/many.txt" >"$tmp/many.out" 2>"$tmp/many.err" ||
    fail "piped run: exit $?"
n=$(grep -c ' ROLL_AMP = [0-9.]* DEG$' "$tmp/many.out" || true)
(( n == 3000 )) || fail "3000 piped lines gave $n answers"
need '^console: headless; lines submitted 3000, refused 0;' "$tmp/many.err"
! grep -q 'command queue full' "$tmp/many.out" || fail "a piped line was refused"

# 6. the bell on a line console that is a terminal: BEL (0x07) for 2 s at
# about four a second after an alert; none when stdout is a file (above)
! grep -q $'\a' "$tmp/out" || fail "BEL written to a file"
command -v python3 >/dev/null || fail "python3 is needed for the terminal case"
python3 - "$INS_BIN" <<'PY' || fail "bell on a terminal"
import os, pty, select, subprocess, sys, time
ins = sys.argv[1]
master, slave = pty.openpty()
p = subprocess.Popen([ins, "--headless", "--quiet", "--duration", "4"],
                     stdin=subprocess.PIPE, stdout=slave, stderr=subprocess.DEVNULL)
os.close(slave)
time.sleep(0.5)
p.stdin.write(b"bogus\n")                      # Invalid Entry: an alert
p.stdin.flush()
out = b""
end = time.monotonic() + 6
while time.monotonic() < end:
    r, _, _ = select.select([master], [], [], 0.2)
    if r:
        try:
            out += os.read(master, 4096)
        except OSError:
            break
    elif p.poll() is not None:
        break
p.wait()
# the start-up alerts ring too; count the bells after "Invalid Entry"
tail = out[out.find(b"Invalid Entry"):]
bells = tail.count(b"\a")
if not (5 <= bells <= 10):
    print("FAIL: %d BEL after the alert (want about 8 in 2 s)" % bells)
    sys.exit(1)
print("ok: %d BEL in 2 s after the alert" % bells)
PY
echo "console_headless: ok"
