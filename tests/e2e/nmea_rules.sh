#!/usr/bin/env bash
# e2e: the NMEA output judged by the published rules (tests/e2e/nmea_rules.py:
# NMEA 0183 4.x status / mode / quality agreement, PASHR's NovAtel form -
# signs, accuracies, flags -, field counts and forms, checksums, length,
# time order, the dates at midnight). Virtual time, lossless: one UDP
# datagram per sentence into socat (a receive buffer that holds the whole
# run), every sentence the INS wrote must arrive. 60 s from
# 2026-12-31T23:59:30 (--gmt with a date: midnight and the new year), at
# 40 kt from 0.0015 S 179.9998 E on course 010 (the equator and 180).
# Run 1: the default, a healthy INS (AIDED). Run 2: the script makes it
# UNAIDED at 10 s (and the roll accuracy 0.5 deg), ALIGNING at 40 s.
# First the judge itself: each rule broken once in a good output (the
# checksum rebuilt) must be found.
set -u
: "${INS_BIN:?INS_BIN is not set (run through ctest)}"
: "${INS_SOURCE_DIR:?INS_SOURCE_DIR is not set (run through ctest)}"
RULES="$INS_SOURCE_DIR/tests/e2e/nmea_rules.py"
for prog in socat python3; do
    command -v "$prog" >/dev/null || { echo "FAIL: $prog is not installed"; exit 1; }
done
WORK=$(mktemp -d "${TMPDIR:-/tmp}/ins-nmea-rules.XXXXXX")
FAILS=0
SOCAT_PID=
cleanup() {
    [ -n "$SOCAT_PID" ] && kill "$SOCAT_PID" 2>/dev/null
    if [ "$FAILS" -eq 0 ] && [ -z "${KEEP_WORK:-}" ]; then rm -rf "$WORK"; else echo "(files kept in $WORK)"; fi
}
trap cleanup EXIT
trap 'exit 1' INT TERM
fail() { echo "FAIL: $*"; FAILS=$((FAILS + 1)); }
pass() { echo "ok: $*"; }
val() { sed -n "s/^$2 //p" "$1" | tail -1; }
cd "$WORK" || exit 1
cat >ship.par <<'PAR'
SEA_STATE = 4
LATITUDE = -0.0015
LONGITUDE = 179.9998
SHIP_COURSE = 10
SPEED = 40
PAR
cat >modes.txt <<'SCR'
@10 SET NAV_MODE = UNAIDED
@10 SET NAV_ROLL_SIGMA = 0.5
@10 ENTER
@40 SET NAV_MODE = 0
@40 ENTER
SCR

# one run: $1 the name, the rest the INS's extra options; the sentences in
# $1.nmea, the INS's stderr in $1.err
run() {
    local name=$1 port i
    shift
    for i in 1 2 3 4 5; do
        port=$((20000 + RANDOM % 30000))
        socat -u "UDP4-RECV:$port,bind=127.0.0.1,rcvbuf=4194304" "OPEN:$WORK/$name.nmea,creat,trunc" \
            2>"$name.socat" &
        SOCAT_PID=$!
        sleep 0.3
        kill -0 "$SOCAT_PID" 2>/dev/null && break
        SOCAT_PID=
    done
    [ -n "$SOCAT_PID" ] || { fail "$name: socat could not listen"; return 1; }
    "$INS_BIN" --virtual-time --quiet --duration 60 --gmt 2026-12-31T23:59:30 --params ship.par \
        --nmea "udp:127.0.0.1:$port" "$@" </dev/null >"$name.out" 2>"$name.err"
    local rc=$?
    sleep 0.5
    kill "$SOCAT_PID" 2>/dev/null
    wait "$SOCAT_PID" 2>/dev/null
    SOCAT_PID=
    [ "$rc" -eq 0 ] && pass "$name: ins exit status 0" || fail "$name: ins exit status $rc"
    local written
    written=$(sed -n 's/.*udp 127.0.0.1:[0-9]*: \([0-9]*\) written, 0 dropped.*/\1/p' "$name.err")
    [ "${written:-0}" -eq 2700 ] && pass "$name: 2700 sentences written, none dropped" \
        || fail "$name: written ${written:-?} (want 2700, none dropped): $(grep '^nmea:' "$name.err")"
}

judge() {   # name, then the judge's options
    local name=$1
    shift
    python3 "$RULES" "$@" "$name.nmea" >"$name.res"
    local rc=$?
    grep '^FAIL' "$name.res" | head -20
    grep -v '^FAIL' "$name.res" | tr '\n' ' '
    echo
    [ "$rc" -eq 0 ] && [ "$(val "$name.res" fails)" = 0 ] && pass "$name: every rule holds" \
        || fail "$name: $(val "$name.res" fails) findings"
    [ "$(val "$name.res" sentences)" = 2700 ] && pass "$name: 2700 sentences judged" \
        || fail "$name: $(val "$name.res" sentences) sentences judged, want 2700"
    [ "$(val "$name.res" midnights)" = 1 ] && pass "$name: midnight crossed once" \
        || fail "$name: midnights $(val "$name.res" midnights)"
    [ "$(val "$name.res" lat_hemispheres)" = 2 ] && [ "$(val "$name.res" lon_hemispheres)" = 2 ] \
        && pass "$name: N and S, E and W seen" || fail "$name: the equator or 180 not crossed"
}

run aided
judge aided --expect AIDED --sigmas 0.02,0.02,0.05
[ "$(val aided.res rmc_AA)" = 60 ] && pass "aided: all 60 RMC status A mode A" \
    || fail "aided: RMC status A mode A $(val aided.res rmc_AA) of 60"
[ "$(val aided.res pashr_1)" = 600 ] && pass "aided: all 600 PASHR with the INS flag 1" \
    || fail "aided: PASHR INS flag 1 in $(val aided.res pashr_1) of 600"
grep -aq '^\$INZDA,000000\.[0-9]*,01,01,2027,' <(tr -d '\r' <aided.nmea | tr '$' '\n' | sed 's/^/$/') \
    && pass "aided: ZDA says 2027-01-01 after midnight (--gmt with a date)" \
    || fail "aided: no ZDA of 2027-01-01 at 00:00:00"

python3 "$RULES" --self-test --expect AIDED --sigmas 0.02,0.02,0.05 aided.nmea >self.res
rc=$?
cat self.res
[ "$rc" -eq 0 ] && pass "the judge finds every broken rule" || fail "the judge missed a broken rule"

run scripted --script modes.txt
judge scripted --expect "AIDED@0;UNAIDED@10;ALIGNING@40" --sigmas "0.02,0.02,0.05@0;0.5,0.02,0.05@10"
for k in rmc_AA rmc_VE rmc_VN; do
    n=$(val scripted.res "$k")
    [ "${n:-0}" -ge 9 ] && pass "scripted: $k in $n RMC" || fail "scripted: $k in ${n:-0} RMC"
done

# ---- --gmt: a bad one is refused with the reason and what it accepts ----
for bad in "25:00:00|hours 0-23" "12:60:00|minutes 0-59" "12:00:60|seconds 0-59" \
    "noon|not a time" "2026-02-29T00:00:00|no such day in that month" \
    "2026-13-01T00:00:00|month 01-12" "1969-12-31T23:59:59|year 1970-9999" \
    "2026-12-31T24:00:00|hours 0-23"; do
    arg=${bad%%|*}
    why=${bad#*|}
    "$INS_BIN" --virtual-time --duration 0.1 --quiet --gmt "$arg" </dev/null >gmt.out 2>gmt.err
    rc=$?
    if [ "$rc" -eq 2 ] && grep -qF -- "--gmt $arg: $why; want HH:MM:SS or YYYY-MM-DDTHH:MM:SS" gmt.err \
        && ! grep -q '^executive' gmt.err; then
        pass "--gmt $arg: exit 2, '$why'"
    else
        fail "--gmt $arg: exit $rc, $(head -1 gmt.err)"
    fi
done
# a leap day is a day
"$INS_BIN" --virtual-time --duration 0.1 --quiet --gmt 2028-02-29T12:00:00 </dev/null >gmt.out 2>gmt.err \
    && pass "--gmt 2028-02-29T12:00:00 accepted" || fail "--gmt 2028-02-29T12:00:00: $(head -1 gmt.err)"

if [ "$FAILS" -ne 0 ]; then
    echo "$FAILS check(s) failed"
    exit 1
fi
echo "all checks passed"
