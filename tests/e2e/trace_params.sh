#!/usr/bin/env bash
# e2e: runs from a parameter file (speed, course, lever arm, list, trim,
# position), their traces checked against the equations by tools/tracecheck:
#  - 600 s at 25 kt, course 087 (yaw swings the heading through 090), from
#    59.5 N 179.95 E across the antimeridian, GMT wrapping at midnight,
#    sampled every 7 frames (between the 16-frame updates);
#  - 120 s at 40 kt towards the pole from 89.985 N: held at 89.99.
# Then the parameter file's errors and the usage errors, with their exit
# codes (0 ok, 2 usage, 3 bad parameter file).
set -euo pipefail
: "${INS_BIN:?}" "${INS_BUILD_DIR:?}"
TC="$INS_BUILD_DIR/tools/tracecheck"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"

fail() { echo "FAIL: $*" >&2; exit 1; }

cat >ship.par <<'PAR'
# a ship file: blanks, case and comments as operator.md 4 allows
SPEED = 25
SHIP_COURSE = 87        # yaw swings the heading through 090
LAC_A = 100
lac_b = -10
	LAC_C	=	15
LIST = 1.5
TRIM = -1
ROLL_AMP = 12.5
LATITUDE = 59.5
LONGITUDE = 179.95
sea_state = 6           # applied first, although it is the last line
PAR
"$INS_BIN" --virtual-time --duration 600 --params ship.par --gmt 23:59:00 \
    --trace p.csv --trace-every 7 >out.txt 2>err.txt || fail "ins exited $?: $(cat err.txt)"
grep -q '^executive: 234375 frames' err.txt || fail "not 234375 frames"
"$TC" --trace p.csv --params ship.par --gmt 23:59:00 --every 7 --frames 234375 --verbose \
    || fail "ship.par trace does not match the equations"
# it did cross 180 and midnight
awk -F, 'NR > 1 && $22 < 0 { w = 1 } END { exit !w }' p.csv || fail "never crossed 180"
awk -F, 'NR > 1 && $3 ~ /^00:/ { w = 1 } END { exit !w }' p.csv || fail "GMT never wrapped"
# the checker sees the lever arm: without it the same trace fails
grep -v -i '^lac_a' ship.par >nolac.par
if "$TC" --trace p.csv --params nolac.par --gmt 23:59:00 >/dev/null 2>&1; then
    fail "tracecheck accepted the trace without the lever arm"
fi

cat >pole.par <<'PAR'
SEA_STATE = 3
LATITUDE = 89.985
LONGITUDE = -30
SPEED = 40
SHIP_COURSE = 10
PAR
"$INS_BIN" --virtual-time --duration 120 --params pole.par --gmt 06:00:00 \
    --trace q.csv --trace-every 508 >out.txt 2>err.txt || fail "ins exited $?: $(cat err.txt)"
"$TC" --trace q.csv --params pole.par --gmt 06:00:00 --every 508 --frames 46875 \
    || fail "pole.par trace does not match the equations"
tail -1 q.csv | awk -F, '{ if ($21 != 89.99) exit 1 }' || fail "latitude not held at 89.99"

# the error model on (docs/errors.md): the trace has the true_ twins, they
# match the equations, the reported columns differ from them
cat >err.par <<'PAR'
SEA_STATE = 4
SPEED = 15
ERRORS = 1
GYRO_DRIFT_V = 0.5
ACCEL_BIAS_N = 500
NAVSAT_INTERVAL = 3600
PAR
"$INS_BIN" --virtual-time --duration 300 --params err.par --gmt 12:00:00 \
    --trace e.csv --trace-every 384 >out.txt 2>err.txt || fail "ins exited $?: $(cat err.txt)"
head -1 e.csv | grep -q ',nav_mode,true_roll,.*,true_longitude$' || fail "no true_ twins"
"$TC" --trace e.csv --params err.par --gmt 12:00:00 --every 384 --frames 117188 \
    || fail "err.par's true_ twins do not match the equations"
# heading (7) against true_heading (26), latitude (21) against true_latitude (33)
tail -1 e.csv | awk -F, '{ d = $7 - $26; if (d < 0) d = -d; if (d < 0.03 || $21 == $33) exit 1 }' \
    || fail "the reported heading or latitude is the truth"

# ---- parameter file errors: exit 3, line number, the parameter named ----
expect_param_error() {   # file-text expected-stderr-pattern
    printf '%b' "$1" >bad.par
    set +e
    "$INS_BIN" --virtual-time --duration 1 --params bad.par >out.txt 2>err.txt
    rc=$?
    set -e
    [ "$rc" -eq 3 ] || fail "bad.par <<$1>>: exit $rc, want 3"
    grep -q -- "$2" err.txt || fail "bad.par <<$1>>: stderr lacks '$2': $(cat err.txt)"
    grep -q 'Invalid Set Parameter Change Request' err.txt out.txt ||
        fail "bad.par <<$1>>: no alert"
    grep -q '^executive:' err.txt && fail "bad.par <<$1>>: the simulation ran"
    return 0
}
expect_param_error 'SPEED = 10\n# c\nROLL_AMP = 40\n' 'bad.par:3: ROLL_AMP: value out of range'
expect_param_error 'ROLL_AMP = 40\n' '(40 not in \[0, 28.6\])'
expect_param_error '\n\nrol_amp = 3\n' 'bad.par:3: ROL_AMP: unknown parameter name'
expect_param_error 'LIST = 1\nTRIM = 1,5\n' 'bad.par:2: TRIM: not a number'
expect_param_error 'SEA_STATE = 8\n' 'bad.par:1: SEA_STATE'
expect_param_error 'LATITUDE 45\n' 'bad.par:1: .*expected NAME = VALUE'
set +e
"$INS_BIN" --virtual-time --duration 1 --params /nonexistent/x.par >/dev/null 2>err.txt
rc=$?
set -e
[ "$rc" -eq 3 ] || fail "missing parameter file: exit $rc, want 3"

# ---- usage: exit 2; --help: exit 0 ----
for args in "--sea-state 9" "--sea-state x" "--bogus" "--virtual-time" \
            "--duration -5 --virtual-time" "--gmt 25:00:00 --virtual-time --duration 1" \
            "--trace-every 0 --virtual-time --duration 1" "extra"; do
    set +e
    # shellcheck disable=SC2086
    "$INS_BIN" $args >/dev/null 2>&1
    rc=$?
    set -e
    [ "$rc" -eq 2 ] || fail "ins $args: exit $rc, want 2"
done
"$INS_BIN" --help | grep -q -- '--virtual-time' || fail "--help"
echo "trace_params: ok"
