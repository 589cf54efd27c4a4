#!/usr/bin/env bash
# e2e: NMEA 0183 out, judged by gpsd. The real ins, in real time, with
# --nmea pty:PATH and --nmea udp:127.0.0.1:PORT at once, traced every
# frame; gpsd (gpsd -N -n -S PORT PTY, a loopback port) reads the pty and
# gpspipe -w -r records gpsd's reports with the sentences that made them.
# Every TPV (lat, lon, speed, track) and ATT (heading, roll, pitch) must
# agree with the trace row of the same GMT within the sentences'
# resolution. The ship, from a parameter file and a script: 40 kt on
# course 010 from 0.0015 S 179.9998 E, so that it crosses the equator
# (S -> N) and the antimeridian (E -> W); at 8 s a turn to port through
# north to 340 (back across 180, W -> E; the track wraps through 0/360);
# GMT from 23:59:45 across midnight (the date in RMC and ZDA, and so in
# gpsd's time, moves on by a day). The UDP copy, caught by socat: one
# datagram per sentence, each a whole sentence with a good checksum. Then
# outputs nobody reads (virtual time: nothing held up, drops counted) and
# bad --nmea / --pcap arguments.
set -u
: "${INS_BIN:?INS_BIN is not set (run through ctest)}"
: "${INS_SOURCE_DIR:?INS_SOURCE_DIR is not set (run through ctest)}"
LIB="$INS_SOURCE_DIR/tests/e2e/nmea_lib.awk"

for prog in gpsd gpspipe socat; do
    if ! command -v "$prog" >/dev/null; then
        echo "FAIL: $prog is not installed (tools/prereq.sh installs gpsd, gpsd-clients, socat)"
        exit 1
    fi
done

WORK=$(mktemp -d "${TMPDIR:-/tmp}/ins-nmea.XXXXXX")
PIDS=()
FAILS=0
cleanup() {
    for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null; done
    sleep 0.2
    for p in "${PIDS[@]}"; do kill -9 "$p" 2>/dev/null; done
    if [ "$FAILS" -eq 0 ] && [ -z "${KEEP_WORK:-}" ]; then
        rm -rf "$WORK"
    else
        echo "(files kept in $WORK)"
    fi
}
trap cleanup EXIT
trap 'exit 1' INT TERM
fail() { echo "FAIL: $*"; FAILS=$((FAILS + 1)); }
pass() { echo "ok: $*"; }
num_check() {
    if awk -v v="$2" -v l="$4" "BEGIN { exit !(v $3 l) }"; then
        pass "$1 = $2 ($3 $4)"
    else
        fail "$1 = $2, want $3 $4"
    fi
}
val() { sed -n "s/^$2 //p" "$1" | tail -1; }

# a free loopback port (nothing answers a TCP connect; the UDP one is
# checked by binding it)
free_port() {
    local p i
    for i in $(seq 1 50); do
        p=$((20000 + RANDOM % 30000))
        if ! (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null; then
            echo "$p"
            return 0
        fi
    done
    return 1
}

cd "$WORK" || exit 1
cat >ship.par <<'PAR'
SEA_STATE = 4
LATITUDE = -0.0015
LONGITUDE = 179.9998
SHIP_COURSE = 10
SPEED = 40
PAR
cat >turn.txt <<'SCR'
@8 TURN TO PORT AT 2 UNTIL COURSE 340
SCR

# the UDP listener first (a datagram before it listens would be refused)
UPORT=
for i in 1 2 3 4 5; do
    UPORT=$(free_port) || break
    socat -u -v "UDP4-RECV:$UPORT,bind=127.0.0.1" "OPEN:$WORK/udp.txt,creat,trunc" 2>"$WORK/udp.log" &
    SOCAT_PID=$!
    sleep 0.3
    kill -0 "$SOCAT_PID" 2>/dev/null && break
    UPORT=
done
[ -n "$UPORT" ] || { fail "socat could not listen on a loopback UDP port"; exit 1; }
PIDS+=("$SOCAT_PID")

"$INS_BIN" --quiet --headless --duration 30 --gmt 23:59:45 --params ship.par --script turn.txt \
    --trace t.csv --trace-every 1 --nmea "pty:$WORK/nmea.pty" --nmea "udp:127.0.0.1:$UPORT" \
    </dev/null >ins.out 2>ins.err &
INS_PID=$!
PIDS+=("$INS_PID")
for i in $(seq 1 100); do
    [ -e "$WORK/nmea.pty" ] && break
    sleep 0.05
done
[ -e "$WORK/nmea.pty" ] || { fail "the INS made no $WORK/nmea.pty"; cat ins.err; exit 1; }

GPORT=
for i in 1 2 3 4 5; do
    GPORT=$(free_port) || break
    gpsd -N -n -S "$GPORT" "$WORK/nmea.pty" >gpsd.out 2>&1 &
    GPSD_PID=$!
    for k in $(seq 1 40); do
        (exec 3<>"/dev/tcp/127.0.0.1/$GPORT") 2>/dev/null && break
        sleep 0.05
    done
    kill -0 "$GPSD_PID" 2>/dev/null && break
    GPORT=
done
[ -n "$GPORT" ] || { fail "gpsd did not start"; cat gpsd.out; exit 1; }
PIDS+=("$GPSD_PID")
gpspipe -w -r "127.0.0.1:$GPORT" >pipe.txt 2>pipe.err &
PIPE_PID=$!
PIDS+=("$PIPE_PID")

wait "$INS_PID"
rc=$?
sleep 0.5
kill "$PIPE_PID" "$GPSD_PID" "$SOCAT_PID" 2>/dev/null
wait "$PIPE_PID" "$GPSD_PID" "$SOCAT_PID" 2>/dev/null
[ "$rc" -eq 0 ] && pass "ins exit status 0" || { fail "ins exit status $rc"; tail -20 ins.err; }
grep '^nmea:' ins.err
grep -q '^nmea: [0-9]* samples, 0 dropped' ins.err && pass "no sample dropped" \
    || fail "samples dropped or no nmea statistics"

# ---- gpsd's verdict ----
awk -f "$LIB" -v mode=gpsd t.csv pipe.txt >gpsd.res
grep '^FAIL' gpsd.res | head -20
grep -v '^FAIL' gpsd.res | tr '\n' ' '
echo
num_check "checks that failed" "$(val gpsd.res fails)" "==" 0
# a sample in the first frame that ran in each 100 ms of GMT (a loaded
# host skips frames; the trace has a row for every frame that ran), the
# second's in the first of each second
samples=$(sed -n 's/^nmea: \([0-9]*\) samples.*/\1/p' ins.err)
read -r want10 want1 <<<"$(awk -F, -v g0=86385000 'NR > 1 {
        ms = g0 + int($2 * 1000 + 0.5); a[int(ms / 100)] = 1; b[int(ms / 1000)] = 1 }
    END { for (k in a) n++; for (k in b) m++; print n, m }' t.csv)"
num_check "samples (the 100 ms of GMT in which a frame ran)" "$samples" "==" "$want10"
sim=$(awk -v n="$samples" 'BEGIN { print n / 10 }')
# gpsd needs a few seconds to lock on to the reporting cycle
num_check "TPV reports with a time" "$(val gpsd.res tpv)" ">=" "$(awk -v s="$sim" 'BEGIN { print int(s - 8) }')"
# ATT with roll and pitch (after PTNTHTM), with the heading (after HDT), ROT
for k in att_ptnthtm att_hdt rot; do
    num_check "$k reports checked" \
        "$(val gpsd.res $k)" ">=" "$(awk -v s="$sim" 'BEGIN { print int((s - 5) * 10) }')"
done
num_check "TPV south of the equator" "$(val gpsd.res lat_s)" ">=" 1
num_check "TPV north of the equator" "$(val gpsd.res lat_n)" ">=" 1
num_check "TPV west of 180 (lon < 0)" "$(val gpsd.res lon_w)" ">=" 1
num_check "TPV east of 180 (lon > 0)" "$(val gpsd.res lon_e)" ">=" 1
num_check "TPV track in (350, 360) (the turn, past north)" "$(val gpsd.res track_hi)" ">=" 1
num_check "TPV track in [0, 10) (the turn, before north)" "$(val gpsd.res track_lo)" ">=" 1
num_check "TPV track in (330, 350) (the end of the turn)" "$(val gpsd.res track_mid)" ">=" 1
num_check "dates in gpsd's times (across midnight)" "$(val gpsd.res dates)" "==" 2
num_check "the date after midnight is later" "$(val gpsd.res dates_ordered)" "==" 1
# the trace agrees that the ship did cross both lines
awk -F, 'NR > 1 { if ($21 < 0) s = 1; else n = 1; if ($22 < 0) w = 1; else e = 1 }
         END { exit !(s && n && w && e) }' t.csv && pass "the trace crosses the equator and 180" \
    || fail "the trace does not cross the equator and 180"

# ---- gpsd's reading of the navigation mode (docs/nmea-pcap.md) ----
# TPV.mode and TPV.status of every TPV ("-": gpsd 3.22 writes "status"
# only above a plain GPS fix). The healthy (AIDED) INS of the run above:
# mode 2 (no altitude: 2D), no status (a GPS fix), a position in every TPV.
tpv_modes() {   # pipe file -> "mode status haslat" per TPV
    grep '^{"class":"TPV"' "$1" | awk '{
        m = "-"; st = "-"; lat = 0
        if (match($0, /"mode":[0-9]+/)) m = substr($0, RSTART + 7, RLENGTH - 7)
        if (match($0, /"status":[0-9]+/)) st = substr($0, RSTART + 9, RLENGTH - 9)
        if ($0 ~ /"lat":/) lat = 1
        print m, st, lat }'
}
judge_tpv() {   # label pipe want-mode want-status want-lat
    local got
    got=$(tpv_modes "$2" | awk -v m="$3" -v s="$4" -v l="$5" '
        { n++; if ($1 == m && $2 == s && $3 == l) ok++; else bad = bad " " $1 "/" $2 "/" $3 }
        END { printf "%d %d%s", n, ok, bad }')
    read -r n ok rest <<<"$got"
    if [ "${n:-0}" -ge 3 ] && [ "$n" -eq "$ok" ]; then
        pass "gpsd, $1: all $n TPV mode $3 status $4 (position: $5)"
    else
        fail "gpsd, $1: $ok of ${n:-0} TPV mode $3 status $4 (position: $5); others:$rest"
    fi
}
judge_tpv "AIDED (the default)" pipe.txt 2 - 1
# UNAIDED and ALIGNING, set by the script at 0 s: gpsd takes no position
# (RMC status V: mode 1), and says dead reckoning (GGA quality 6: status 5)
# or nothing (quality 0)
mode_run() {    # MODE -> pipe_MODE.txt
    printf '@0 SET NAV_MODE = %s\n@0 ENTER\n' "$1" >"mode_$1.txt"
    "$INS_BIN" --quiet --headless --duration 9 --gmt 12:00:00 --params ship.par \
        --script "mode_$1.txt" --nmea "pty:$WORK/mode.pty" </dev/null >"mode_$1.out" 2>&1 &
    local ins=$! port gp k
    PIDS+=("$ins")
    for k in $(seq 1 100); do
        [ -e "$WORK/mode.pty" ] && break
        sleep 0.05
    done
    port=$(free_port)
    gpsd -N -n -S "$port" "$WORK/mode.pty" >"gpsd_$1.out" 2>&1 &
    gp=$!
    PIDS+=("$gp")
    for k in $(seq 1 40); do
        (exec 3<>"/dev/tcp/127.0.0.1/$port") 2>/dev/null && break
        sleep 0.05
    done
    gpspipe -w -r "127.0.0.1:$port" >"pipe_$1.txt" 2>/dev/null &
    local pp=$!
    PIDS+=("$pp")
    wait "$ins"
    sleep 0.3
    kill "$pp" "$gp" 2>/dev/null
    wait "$pp" "$gp" 2>/dev/null
}
mode_run UNAIDED
judge_tpv "UNAIDED (by script)" pipe_UNAIDED.txt 1 5 0
grep -q ',V,.*,E\*' pipe_UNAIDED.txt && pass "UNAIDED: the RMC gpsd read is status V, mode E" \
    || fail "UNAIDED: no RMC with status V and mode E"
mode_run ALIGNING
judge_tpv "ALIGNING (by script)" pipe_ALIGNING.txt 1 - 0

# ---- the UDP copy ----
awk -f "$LIB" -v mode=udp udp.log udp.txt >udp.res
grep '^FAIL' udp.res | head -10
grep -v '^FAIL' udp.res | tr '\n' ' '
echo
num_check "UDP checks that failed" "$(val udp.res fails)" "==" 0
written=$(sed -n 's/.*udp 127.0.0.1:[0-9]*: \([0-9]*\) written.*/\1/p' ins.err)
num_check "UDP datagrams received" "$(val udp.res datagrams)" "==" "${written:-missing}"
# every sample's sentences: four at 10 Hz, five more on the second
for ty in PASHR INHDT INROT PTNTHTM; do
    num_check "UDP $ty sentences (one a sample)" "$(val udp.res "type_$ty")" "==" "$samples"
done
for ty in INGGA INRMC INVTG INZDA INVHW; do
    num_check "UDP $ty sentences (one a second)" "$(val udp.res "type_$ty")" "==" "$want1"
done

# ---- nobody reads: 10 simulated minutes in virtual time, a pty nobody
# opens and a UDP port nobody listens on: every frame runs, nothing is
# lost from the queue, the outputs drop or are refused, counted ----
"$INS_BIN" --virtual-time --duration 600 --gmt 12:00:00 --quiet --nmea "pty:$WORK/lonely.pty" \
    --nmea "udp:127.0.0.1:$(free_port)" </dev/null >lonely.out 2>lonely.err
rc=$?
[ "$rc" -eq 0 ] && pass "no reader: exit status 0" || fail "no reader: exit status $rc"
grep -q '^executive: 234375 frames' lonely.err && pass "no reader: all 234375 frames ran" \
    || fail "no reader: $(grep '^executive' lonely.err)"
grep '^nmea:' lonely.err
grep -q '^nmea: 6000 samples, 0 dropped' lonely.err && pass "no reader: 6000 samples, none dropped" \
    || fail "no reader: samples"
n=$(sed -n 's/.*lonely.pty: [0-9]* written, \([0-9]*\) dropped.*/\1/p' lonely.err)
num_check "no reader: sentences the full pty dropped" "${n:-0}" ">" 20000
n=$(sed -n 's/.* \([0-9]*\) refused (nobody listening).*/\1/p' lonely.err)
num_check "no reader: datagrams refused" "${n:-0}" ">" 10000
[ ! -e "$WORK/lonely.pty" ] && pass "no reader: the pty link removed at exit" || fail "lonely.pty left behind"

# ---- bad specifications: a clear error, nothing runs ----
expect_exit() {     # want-status pattern args...
    local want=$1 pat=$2
    shift 2
    "$INS_BIN" --virtual-time --duration 1 --quiet "$@" </dev/null >bad.out 2>bad.err
    local rc=$?
    if [ "$rc" -eq "$want" ] && grep -q -- "$pat" bad.err && ! grep -q '^executive' bad.err; then
        pass "ins $*: exit $rc, '$(grep -m1 -- "$pat" bad.err)'"
    else
        fail "ins $*: exit $rc (want $want), stderr: $(head -2 bad.err)"
    fi
}
expect_exit 2 "wants pty:PATH or udp:HOST:PORT" --nmea serial:/dev/ttyS0
expect_exit 2 "wants pty:PATH or udp:HOST:PORT" --nmea udp:127.0.0.1
expect_exit 2 "wants pty:PATH or udp:HOST:PORT" --nmea udp:127.0.0.1:70000
expect_exit 2 "wants pty:PATH or udp:HOST:PORT" --nmea pty:
expect_exit 2 "at most 4" --nmea udp:127.0.0.1:1 --nmea udp:127.0.0.1:2 --nmea udp:127.0.0.1:3 \
    --nmea udp:127.0.0.1:4 --nmea udp:127.0.0.1:5
expect_exit 1 "unknown host" --nmea udp:no-such-host.invalid:10110
: >"$WORK/regular"
expect_exit 1 "File exists" --nmea "pty:$WORK/regular"
expect_exit 1 "pcap /nonexistent/x.pcapng: No such file" --pcap /nonexistent/x.pcapng

if [ "$FAILS" -ne 0 ]; then
    echo "$FAILS check(s) failed"
    exit 1
fi
echo "all checks passed"
