#!/usr/bin/env bash
# The "done when" of issue 23, end to end (not a ctest case: a day takes
# seconds on the host, minutes under the sanitizers): a 24-h virtual-time
# run of the INS with the error model on and the documented example
# (docs/errors.md 6: 0.01 deg/h on every gyro, 50 micro-g on both
# accelerometers, no noise, no fix), the ship at rest at the equator; the
# trace's error columns (reported - true_) against the closed forms of
# docs/errors.md 1, computed here. Prints the worst difference of each
# against 1 % of the closed form's largest value; exit 1 if beyond.
#   bench/errm_day.sh [BUILD_DIR]
set -euo pipefail
build=${1:-build/host}
ins="$build/ins"
[ -x "$ins" ] || { echo "no $ins: build the host preset first" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat >"$tmp/p" <<'P'
SEA_STATE = 1
ERRORS = 1
GYRO_DRIFT_N = 0.01
GYRO_DRIFT_E = 0.01
GYRO_DRIFT_V = 0.01
ACCEL_BIAS_N = 50
ACCEL_BIAS_E = 50
GYRO_ARW = 0
ACCEL_VRW = 0
P
"$ins" --virtual-time --duration 86400 --params "$tmp/p" --quiet --trace "$tmp/t.csv" \
    --trace-every 15625 --trace-exact 2>"$tmp/err" >/dev/null || { cat "$tmp/err" >&2; exit 1; }
python3 - "$tmp/t.csv" <<'PY'
import math, struct, sys
rows = open(sys.argv[1]).read().split("\n")
head = rows[0].split(",")
col = {n: i for i, n in enumerate(head)}
def val(f):
    return struct.unpack(">d", bytes.fromhex(f))[0]
g, R, W = 32.174, 20925646.3, 7.292115e-5
ws = math.sqrt(g / R)
d2r = math.pi / 180.0
eps, b = 0.01 * d2r / 3600.0, 50e-6 * g
def bias(t): return b / ws**2 * (1 - math.cos(ws * t))
def drift_n(t): return R * eps * (t - math.sin(ws * t) / ws)
def drift_e(t):
    a = -g * eps / W / (ws**2 - W**2)
    return a * (math.sin(W * t) - W / ws * math.sin(ws * t))
def drift_d(t):
    f = -g * eps / W
    return f * (1 - math.cos(ws * t)) / ws**2 - f * (math.cos(W * t) - math.cos(ws * t)) / (ws**2 - W**2)
def hdg(t): return (eps / W * math.sin(W * t) - eps / W * (1 - math.cos(W * t))) / d2r
worst = {"north ft": [0, 0], "east ft": [0, 0], "heading deg": [0, 0]}
n = 0
for line in rows[1:]:
    if not line:
        continue
    f = line.split(",")
    t = val(f[1])
    # the model's state is that of its last step's end; the outputs took it
    # in the step's slices (docs/errors.md 3): the step's time is the one
    # to compare with
    ts = math.floor((t - 0.01) / 1.024) * 1.024 if t > 1.1 else 0.0
    dn = (val(f[col["latitude"]]) - val(f[col["true_latitude"]])) * d2r * R
    de = (val(f[col["longitude"]]) - val(f[col["true_longitude"]])) * d2r * R
    dh = val(f[col["heading"]]) - val(f[col["true_heading"]])
    dh = (dh + 180.0) % 360.0 - 180.0
    for k, got, want in (("north ft", dn, bias(ts) + drift_e(ts) + drift_d(ts)),
                         ("east ft", de, bias(ts) + drift_n(ts)), ("heading deg", dh, hdg(ts))):
        worst[k][0] = max(worst[k][0], abs(got - want))
        worst[k][1] = max(worst[k][1], abs(want))
    n += 1
bad = 0
print(f"{n} trace rows over 24 h (every 40 s)")
for k, (w, m) in worst.items():
    ok = w <= 0.01 * m
    bad += not ok
    print(f"  {k:12s} worst |trace - closed form| {w:.6g} of max {m:.6g} ({100 * w / m:.4f} %) {'ok' if ok else 'BEYOND 1 %'}")
sys.exit(1 if bad else 0)
PY
