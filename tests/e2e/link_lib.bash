# link_lib.bash - shared by tests/e2e/link_*.sh (sourced, not a test itself:
# ctest runs tests/e2e/*.sh only). Real time, the real ins and tools/ecsim.
#
# Environment (set by ctest): INS_BIN, INS_BUILD_DIR, INS_SOURCE_DIR.
# The checks use ecsim's summary (key=value) and exit status, and the INS's
# end-of-run statistics line on stderr ("link: ..., link errors N, protocol
# errors N, NAK rx N tx N, timeouts N, retransmissions N, drops N, tx
# overflow N"); never the INS's status line.

set -u

: "${INS_BIN:?INS_BIN is not set (run through ctest)}"
: "${INS_BUILD_DIR:?INS_BUILD_DIR is not set (run through ctest)}"
ECSIM="$INS_BUILD_DIR/tools/ecsim"
[ -x "$ECSIM" ] || { echo "FAIL: $ECSIM not built"; exit 1; }

BASE=$(mktemp -d "${TMPDIR:-/tmp}/ins-e2e.XXXXXX")
WORK=$BASE
PIDS=()
# fail / tfail / pass and attempt(): the one retry rule (functional checks
# never retried; timing checks only when a stall was measured)
. "$(dirname "${BASH_SOURCE[0]}")/../common/retry.bash"
STALL_CHECK=link_stalled
ATTEMPT_CLEANUP=kill_pids

# Real-time priority, where the host grants it (root, CAP_SYS_NICE): the
# link's deadlines are 10 ms, and a shared CI host can hold an ordinary
# process up longer than that. It changes nothing in the protocol.
RT=()
INS_RT=()
if [ -z "${INS_E2E_NO_RT:-}" ] && chrt -f 20 true 2>/dev/null; then
    RT=(chrt -f 20)
    INS_RT=(--rt-priority 30)
fi

# ecsim's warnings that say a 10 ms deadline was missed in transit (below).
DEADLINE_MISS_RE=(-e "while transfer #[0-9]* was open" -e "T_RESP expired"
                  -e "ATTN1 from the INS" -e "our ACK reached the INS late")

cleanup() {
    for p in "${PIDS[@]}"; do
        kill "$p" 2>/dev/null
    done
    sleep 0.2
    for p in "${PIDS[@]}"; do
        kill -9 "$p" 2>/dev/null
    done
    if [ "$TOTAL_FAILS" -eq 0 ] && [ "$FAILS" -eq 0 ] && [ -z "${KEEP_WORK:-}" ]; then
        rm -rf "$BASE"
    else
        echo "(files kept in $BASE)"
    fi
}
trap cleanup EXIT
trap 'exit 1' INT TERM

# kill_pids: what an attempt left running
kill_pids() {
    local p
    for p in "${PIDS[@]}"; do
        kill "$p" 2>/dev/null
    done
    return 0
}

# start_ins NAME LINKSPEC [ins options...]: the INS in the background, its
# stdout in $WORK/NAME.out, stderr in $WORK/NAME.err; pid in INS_PID.
start_ins() {
    local name=$1 link=$2
    shift 2
    "$INS_BIN" --link "$link" --quiet "${INS_RT[@]}" "$@" </dev/null \
        >"$WORK/$name.out" 2>"$WORK/$name.err" &
    INS_PID=$!
    PIDS+=("$INS_PID")
}

# wait_path PATH: until the INS made its pty symlink or FIFOs (5 s at most).
wait_path() {
    local i
    for i in $(seq 1 100); do
        [ -e "$1" ] && return 0
        sleep 0.05
    done
    fail "$1 did not appear"
    return 1
}

# stop_ins NAME: SIGTERM, wait; the INS prints its statistics and exits 0.
stop_ins() {
    local name=$1 rc
    kill -TERM "$INS_PID" 2>/dev/null
    wait "$INS_PID"
    rc=$?
    if [ "$rc" -ne 0 ]; then
        fail "ins ($name) exited with status $rc"
        sed 's/^/  ins: /' "$WORK/$name.err" | tail -20
    fi
}

# key FILE KEY: the value of KEY in a key=value file.
key() {
    sed -n "s/^$2=//p" "$1" | tail -1
}

# ins_counter NAME LABEL: a counter of the INS's "link:" statistics line,
# e.g. ins_counter ins "link errors".
ins_counter() {
    local v
    v=$(grep '^link:' "$WORK/$1.err" | tail -1 | sed -n "s/.*[ ,]$2 \([0-9][0-9]*\).*/\1/p")
    echo "${v:-missing}"
}

# check_ins_clean NAME: every anomaly counter of the INS is zero.
check_ins_clean() {
    local name=$1 c v
    if ! grep -q '^link:' "$WORK/$name.err"; then
        fail "ins ($name): no link statistics line on stderr"
        return
    fi
    # the words' counts: functional
    for c in "link errors" "NAK rx" "tx overflow"; do
        v=$(ins_counter "$name" "$c")
        [ "$v" = "0" ] || fail "ins ($name): $c = $v, want 0"
    done
    # what a deadline missed in transit raises by itself: timing
    for c in "protocol errors" "timeouts" "retransmissions" "drops"; do
        v=$(ins_counter "$name" "$c")
        [ "$v" = "0" ] || tfail "ins ($name): $c = $v, want 0"
    done
    v=$(grep '^link:' "$WORK/$name.err" | tail -1 | sed -n 's/.*NAK rx [0-9]* tx \([0-9]*\).*/\1/p')
    [ "$v" = "0" ] || fail "ins ($name): NAKs sent = ${v:-missing}, want 0"
}

# num_check DESC VALUE OP LIMIT: awk comparison of floats (functional).
num_check() {
    if awk -v v="$2" -v l="$4" "BEGIN { exit !(v $3 l) }"; then
        pass "$1 = $2 ($3 $4)"
    else
        fail "$1 = $2, want $3 $4"
    fi
}

# num_tcheck DESC VALUE OP LIMIT: the same for a timing check (a period, a
# deadline, or a count that a missed deadline changes: retry.bash).
num_tcheck() {
    if awk -v v="$2" -v l="$4" "BEGIN { exit !(v $3 l) }"; then
        pass "$1 = $2 ($3 $4)"
    else
        tfail "$1 = $2, want $3 $4"
    fi
}

# ecsim's error keys that depend on nothing but the words (never on time).
EC_UNTIMED_KEYS="naks_sent naks_received link_errors invalid_msgs drops range_errors
    silences disconnects words_while_disabled unexpected_acks"
# ecsim's error keys that a deadline missed in transit also raises.
EC_TIMED_KEYS="timeouts protocol_errors gaps retransmissions_seen"

# check_ec_clean SUMMARY: the agreed zero-error keys of ecsim.
check_ec_clean() {
    local s=$1 k
    [ "$(key "$s" enabled)" = "1" ] || fail "ecsim: the link was not enabled"
    for k in $EC_UNTIMED_KEYS; do
        [ "$(key "$s" $k)" = "0" ] || fail "ecsim: $k = $(key "$s" $k), want 0"
    done
    for k in $EC_TIMED_KEYS; do
        [ "$(key "$s" $k)" = "0" ] || tfail "ecsim: $k = $(key "$s" $k), want 0"
    done
}

# missed_deadlines SUMMARY NAME [WANT]: the T_RESP expiries of both ends in
# a run (ecsim's summary, the INS run NAME) that the case did not cause: the
# INS's timeouts beyond the WANT (0) the case provokes, plus ecsim's.
missed_deadlines() {
    local a b
    a=$(ins_counter "$2" timeouts)
    b=$(key "$1" timeouts)
    echo $(( ${a//[^0-9]/} + 0 - ${3:-0} + ${b//[^0-9]/} + 0 ))
}

# anomalies_after ERRFILE T timed|untimed: how many of ecsim's warnings
# after T seconds are (timed) or are not (untimed) a deadline missed in
# transit or its consequence (the late words of an abandoned transfer);
# 999 if ecsim suppressed warnings.
anomalies_after() {
    local v=-c
    grep -q "further warnings suppressed" "$1" && { echo 999; return; }
    [ "$3" = untimed ] && v=-vc
    awk -v t="$2" '$1 == "ecsim:" && $2 + 0 > t' "$1" \
        | grep "$v" "${DEADLINE_MISS_RE[@]}" -e "with no transfer open"
}

# check_recovered SUMMARY NAME PE_WANT MAX_MISSES: for a run in which a
# loaded host made one end or the other miss a 10 ms deadline (this VM holds
# whole processes up for 10-20 ms now and then, SCHED_FIFO or not): the
# protocol's own recovery hid it. Every count that depends on the words
# alone stays exact (ecsim's untimed keys, the INS's NAKs and tx
# overflow); the misses are few (<= MAX_MISSES); each cost at most one
# retransmission (two misses in a row: a drop), a late answer or two
# counted as protocol errors by the INS (PE_WANT plus at most 2 a miss), a
# transfer's words counted by ecsim (at most 33 a miss: 32 words and EOM),
# one gap in the periods; and the link stayed up (checked by the caller). REC_TIMEOUTS, REC_RETRANS and
# REC_DROPS: the INS's timeouts, retransmissions and drops that the case
# provokes itself (0 by default).
check_recovered() {
    local s=$1 name=$2 pe_want=$3 max=$4 m k v
    local to0=${REC_TIMEOUTS:-0} rt0=${REC_RETRANS:-0} dr0=${REC_DROPS:-0}
    m=$(missed_deadlines "$s" "$name" "$to0")
    echo "note: $m deadline(s) missed in transit on this host (the INS's frames held" \
         "up for ${5:-?} us at the longest): checking that the protocol recovered"
    [ "$(key "$s" enabled)" = "1" ] || fail "ecsim: the link was not enabled"
    for k in $EC_UNTIMED_KEYS; do
        [ "$(key "$s" $k)" = "0" ] || fail "ecsim: $k = $(key "$s" $k), want 0"
    done
    num_tcheck "deadlines missed (INS and ecsim timeouts)" "$m" "<=" "$max"
    v=$(ins_counter "$name" retransmissions)
    num_tcheck "INS retransmissions beyond the $rt0 the case provokes (at most one a miss)" \
        "$((v - rt0))" "<=" "$m"
    # a drop takes two misses in a row (the message and its retransmission)
    v=$(ins_counter "$name" drops)
    num_tcheck "INS drops beyond the $dr0 the case provokes (one per two misses)" \
        "$((v - dr0))" "<=" "$((m / 2))"
    num_check "INS drops" "$v" ">=" "$dr0"
    for k in "NAK rx" "tx overflow"; do
        v=$(ins_counter "$name" "$k")
        [ "$v" = "0" ] && pass "INS $k = 0" || fail "INS $k = $v, want 0"
    done
    v=$(ins_counter "$name" "protocol errors")
    num_check "INS protocol errors" "$v" ">=" "$pe_want"
    num_tcheck "INS protocol errors beyond the $pe_want expected" "$((v - pe_want))" "<=" "$((2 * m))"
    num_tcheck "ecsim protocol errors" "$(key "$s" protocol_errors)" "<=" "$((33 * m))"
    num_tcheck "ecsim gaps in the periods" "$(key "$s" gaps)" "<=" "$m"
    num_tcheck "ecsim retransmissions seen" "$(key "$s" retransmissions_seen)" "<=" "$m"
}

# check_periods SUMMARY [late]: both messages, counts and periods. One
# period may be off by 15 ms at most; "late": a deadline was missed in
# transit (check_recovered) - a retransmitted message arrives one T_RESP
# (10.24-12.80 ms) late on top of the hold-up: 40 ms. The mean period of k
# intervals is (last arrival - first) / k, so one end held up by the
# largest deviation allowed moves it by that over k: the mean is allowed
# 0.1 ms (attitude) and 1 ms (navigation), or that, whichever is larger
# (a 4 s run has 3 navigation intervals).
check_periods() {
    local s=$1 dev=15 am nm t att nav
    if [ "${2:-}" = late ]; then
        dev=40
    fi
    am=$(awk -v d="$dev" -v k="$(key "$s" att_period_samples)" \
        'BEGIN { m = k > 0 ? d / k : d; print (m > 0.1 ? m : 0.1) }')
    nm=$(awk -v d="$dev" -v k="$(key "$s" nav_period_samples)" \
        'BEGIN { m = k > 0 ? d / k : d; print (m > 1.0 ? m : 1.0) }')
    t=$(key "$s" select_time_s)
    att=$(key "$s" att_msgs)
    nav=$(key "$s" nav_msgs)
    # selected for t seconds: floor(t / period) + 1 messages, +-1 for the ends
    num_tcheck "attitude messages vs expected $(awk -v t="$t" 'BEGIN{printf "%d", t/0.06144+1}')" \
        "$(awk -v t="$t" -v n="$att" 'BEGIN{d=n-(int(t/0.06144)+1); print d<0?-d:d}')" "<=" 1
    num_tcheck "navigation messages vs expected $(awk -v t="$t" 'BEGIN{printf "%d", t/0.98304+1}')" \
        "$(awk -v t="$t" -v n="$nav" 'BEGIN{d=n-(int(t/0.98304)+1); print d<0?-d:d}')" "<=" 1
    num_tcheck "attitude period mean error (ms)" \
        "$(awk -v m="$(key "$s" att_period_mean_ms)" 'BEGIN{d=m-61.44; print d<0?-d:d}')" "<" "$am"
    num_tcheck "navigation period mean error (ms)" \
        "$(awk -v m="$(key "$s" nav_period_mean_ms)" 'BEGIN{d=m-983.04; print d<0?-d:d}')" "<" "$nm"
    num_tcheck "attitude period max deviation (ms)" "$(key "$s" att_period_max_dev_ms)" "<" "$dev"
    num_tcheck "navigation period max deviation (ms)" "$(key "$s" nav_period_max_dev_ms)" "<" "$dev"
}

# run_ecsim NAME LINKSPEC [ecsim options...]: in the foreground; summary in
# $WORK/NAME.sum, output in $WORK/NAME.out/.err; status in EC_RC.
run_ecsim() {
    local name=$1 link=$2
    shift 2
    "${RT[@]}" "$ECSIM" --link "$link" --quiet --summary "$WORK/$name.sum" "$@" \
        >"$WORK/$name.out" 2>"$WORK/$name.err"
    EC_RC=$?
    if [ -s "$WORK/$name.err" ]; then
        sed 's/^/  /' "$WORK/$name.err" | head -20
    fi
}

# The longest the INS's frame thread was held up in this attempt (us), from
# the "release latency ... max X us" of every INS run's statistics.
max_stall_us() {
    cat "$WORK"/*.err 2>/dev/null | sed -n 's/.*release latency mean [0-9.]* us max \([0-9.]*\) us.*/\1/p' \
        | sort -g | tail -1
}

# Signs that a 10 ms deadline was missed in transit in this attempt, as
# ecsim saw it: the INS retransmitted a SOM ecsim had already answered (its
# RTR came too late) or a message ecsim had already ACKed (its ACK came too
# late), ecsim's own T_RESP expired, or the INS timed out on ecsim's words.
# On a loaded host a pty can hold words up that long: the kernel hands them
# over from a worker thread of ordinary priority.
deadline_misses() {
    cat "$WORK"/*.err 2>/dev/null | grep -c "${DEADLINE_MISS_RE[@]}"
}

# link_stalled: this attempt measured a stall - the host held the INS's
# frames up for more than 5 ms (two minor frames), or ecsim saw deadlines
# missed in transit (above): the real-time premise of the 10 ms deadlines
# did not hold (this VM stalls whole processes for ~20 ms now and then,
# SCHED_FIFO or not). Says what it measured.
link_stalled() {
    local stall misses
    stall=$(max_stall_us)
    misses=$(deadline_misses)
    echo "(attempt $ATTEMPT_N: longest hold-up of the INS's frames ${stall:-?} us," \
         "deadline misses in transit seen by ecsim: $misses)"
    [ "$misses" -gt 0 ] || awk -v s="${stall:-0}" 'BEGIN { exit !(s > 5000) }'
}

finish() {
    if [ "$FAILS" -ne 0 ]; then
        echo "$FAILS check(s) failed"
        exit 1
    fi
    if [ "$TOTAL_FAILS" -ne 0 ]; then
        echo "all checks passed (after a retry; see RETRY above)"
    else
        echo "all checks passed"
    fi
    exit 0
}

# wait_alert NAME TEXT COUNT: until the INS printed alert TEXT COUNT times (5 s).
wait_alert() {
    local i
    for i in $(seq 1 100); do
        [ "$(grep -c "ALERT $2" "$WORK/$1.out")" -ge "$3" ] && return 0
        sleep 0.05
    done
    fail "the INS did not raise '$2' (${3}x) within 5 s"
    return 1
}

# alert_count NAME TEXT
alert_count() {
    grep -c "ALERT $2" "$WORK/$1.out"
}

# clean_link_case pty|fifo: the case of link_pty.sh and link_fifo.sh - the
# INS and ecsim over that link: enabling, 10 s of both periodic messages,
# periods checked, zero errors on both sides (or, where the host made an end
# miss a deadline, every error recovered: check_recovered).
clean_link_case() {
    local spec path
    case $1 in
    pty) spec="pty:$WORK/ins.pty"; path="$WORK/ins.pty" ;;
    fifo) spec="fifo:$WORK/fifo"; path="$WORK/fifo/ins2ec" ;;
    *) fail "clean_link_case: no link kind '$1'"; return ;;
    esac
    start_ins ins "$spec" --duration 60
    wait_path "$path" || return
    run_ecsim ec "$spec" --select both --duration 10.5
    # ecsim's closing ATTN4: the INS says so before it is stopped
    wait_alert ins "EC Communications Down" 1
    stop_ins ins

    num_tcheck "time to enable (s)" "$(key "$WORK/ec.sum" enable_time_s)" "<" 0.5
    num_tcheck "selection in force (s)" "$(key "$WORK/ec.sum" select_time_s)" ">" 10
    if [ "$(missed_deadlines "$WORK/ec.sum" ins)" -eq 0 ]; then
        # status 1 is "anomalies seen": the timed ones (gaps) are timing,
        # the untimed ones fail check_ec_clean as functional below
        if [ "$EC_RC" -eq 0 ]; then
            pass "ecsim exit status 0"
        elif [ "$EC_RC" -eq 1 ]; then
            tfail "ecsim exit status 1 (anomalies)"
        else
            fail "ecsim exit status $EC_RC"
        fi
        check_ec_clean "$WORK/ec.sum"
        check_periods "$WORK/ec.sum"
        check_ins_clean ins
    else
        # ecsim's exit status says "anomalies seen": check_recovered weighs them
        check_recovered "$WORK/ec.sum" ins 0 4 "$(max_stall_us)"
        check_periods "$WORK/ec.sum" late
        v=$(ins_counter ins "link errors")
        [ "$v" = "0" ] && pass "INS link errors = 0" || fail "INS link errors = $v, want 0"
        [ "$(alert_count ins "EC Communications Down")" -le 1 ] \
            && pass "the link stayed up (at most one 'Down': the closing ATTN4)" \
            || tfail "'EC Communications Down' raised $(alert_count ins "EC Communications Down") times"
    fi
    grep -q "ALERT EC Communications Enabled" "$WORK/ins.out" && pass "INS alert: EC Communications Enabled" \
        || fail "no 'EC Communications Enabled' alert from the INS"
}
