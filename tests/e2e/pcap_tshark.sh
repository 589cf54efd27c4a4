#!/usr/bin/env bash
# e2e: the link in Wireshark, judged by tshark. The real ins (--pcap, traced
# every frame), tools/insmon between it and tools/ecsim (insmon --pcap),
# ecsim enabling the link and taking both messages for 10 s, a half frame
# from ecsim at 5 s. Both captures are read by tshark with
# tools/wireshark/inslink.lua and must show: the EF sequence of the
# enabling (interface.md 4.4), the messages in their order and counted by
# type as ecsim counted them, every one valid, the decoded attitude (roll,
# pitch, heading) and navigation (latitude, longitude, speed) equal to the
# trace at their TIME_TAG within half an LSB, the INS's answers within a
# minor frame, the two discarded bytes of the half frame, and the same
# words in both captures. Then a capture that hits its file-size limit
# mid-run (a full disk): the alert, the run goes on, the file stays
# readable up to its last whole packet; and a bad check in a crafted
# capture gets the dissector's expert note.
. "$(dirname "$0")/link_lib.bash"
: "${INS_SOURCE_DIR:?INS_SOURCE_DIR is not set (run through ctest)}"
LUA="$INS_SOURCE_DIR/tools/wireshark/inslink.lua"
INSMON="$INS_BUILD_DIR/tools/insmon"
command -v tshark >/dev/null || { echo "FAIL: tshark is not installed (tools/prereq.sh installs it)"; exit 1; }

# ts FILE [tshark args]: tshark with the dissector; its complaints in $WORK/tshark.err
ts() {
    local f=$1
    shift
    tshark -X "lua_script:$LUA" -r "$f" "$@" 2>>"$WORK/tshark.err"
}

# check_capture NAME FILE: everything tshark must see in one capture
check_capture() {
    local name=$1 f=$2 s="$WORK/ec.sum" got want
    : >"$WORK/tshark.err"
    ts "$f" -T fields -e frame.number >"$WORK/$name.frames"
    if grep -qi "lua\|error\|cut short" "$WORK/tshark.err"; then
        fail "$name: tshark: $(grep -v 'Running as user' "$WORK/tshark.err" | head -3)"
    fi
    num_check "$name: packets read by tshark" "$(wc -l <"$WORK/$name.frames")" ">" 1000

    # the enabling that succeeded (the last EC SOTM before the EC's first
    # SOM, the select): EC test message, INS test message, INS time and
    # status, EC select, each with its RTR, EOM and ACK
    ts "$f" -Y inslink.ef -T fields -e inslink.dir -e inslink.ef_name | tr '\t' ':' >"$WORK/$name.ef"
    got=$(awk '{ e[NR] = $0 } $0 == "1:SOM" && !som { som = NR }
               END { for (i = som; i > 0; i--) if (e[i] == "1:SOTM") break
                     for (k = i; k < i + 16 && k <= NR; k++) printf "%s ", e[k] }' "$WORK/$name.ef")
    want="1:SOTM 2:RTR 1:EOM 2:ACK 2:SOTM 1:RTR 2:EOM 1:ACK 2:SOM 1:RTR 2:EOM 1:ACK 1:SOM 2:RTR 1:EOM 2:ACK "
    [ "$got" = "$want" ] && pass "$name: the EF sequence of the enabling" \
        || tfail "$name: EF sequence '$got', want '$want'"
    got=$(ts "$f" -Y 'inslink.msg.type && inslink.msg.valid' -T fields -e inslink.dir -e inslink.msg.tag \
        | awk '{ m[NR] = $1 ":" $2 } $1 ":" $2 == "1:SELECT" && !sel { sel = NR }
               END { for (i = sel; i > 0; i--) if (m[i] == "1:TEST") break
                     for (k = i; k < i + 5 && k <= NR; k++) printf "%s ", m[k] }')
    want="1:TEST 2:TEST 2:TS 1:SELECT 2:ATT "
    [ "$got" = "$want" ] && pass "$name: the messages of the enabling, in order" \
        || tfail "$name: the enabling's messages '$got', want '$want'"
    got=$(ts "$f" -Y 'inslink.msg.valid == 0' -T fields -e frame.number | wc -l)
    num_check "$name: invalid messages" "$got" "==" 0

    # messages by type: the transfers the EC acknowledged, as ecsim counted
    # them (plus, on a host that made an end miss a deadline, the INS's
    # retransmissions ecsim acknowledged again)
    ts "$f" -Y 'inslink.transfer.result == "ACK"' -T fields -e inslink.dir -e inslink.transfer.msg \
        | sort | uniq -c | awk '{ print $2 "_" $3, $1 }' >"$WORK/$name.acked"
    local rt
    rt=$(key "$s" retransmissions_seen)
    for kv in "1_ATT att_msgs" "1_NAV nav_msgs" "1_TS ts_msgs" "1_TEST test_msgs"; do
        set -- $kv
        got=$(sed -n "s/^$1 //p" "$WORK/$name.acked")
        num_check "$name: $1 messages acknowledged - ecsim's $2 ($(key "$s" "$2"))" \
            "$(( ${got:-0} - $(key "$s" "$2") ))" ">=" 0
        num_check "$name: $1 messages acknowledged - ecsim's $2 - its retransmissions seen ($rt)" \
            "$(( ${got:-0} - $(key "$s" "$2") - rt ))" "<=" 0
    done
    got=$(sed -n "s/^2_SELECT //p" "$WORK/$name.acked")
    num_check "$name: select messages the INS acknowledged (one an enabling)" "${got:-0}" "==" \
        "$(key "$s" enabled_count)"
    # every message the capture completes, by direction and type, as the
    # monitor's own decoder logged it (tools/insmon: "EOM (ATT, 14 words)")
    ts "$f" -Y 'inslink.msg.type' -T fields -e inslink.dir -e inslink.msg.tag | sort | uniq -c \
        | awk '{ print ($2 == 1 ? "E>I" : "I>E"), $3, $1 }' >"$WORK/$name.bytype"
    sed -n 's/^[0-9]* \([IE]>[IE]\) EF 0x0004 EOM (\([A-Z]*\), .*/\1 \2/p' "$WORK/mon.log" | sort | uniq -c \
        | awk '{ print $2, $3, $1 }' >"$WORK/mon.bytype"
    if cmp -s "$WORK/$name.bytype" "$WORK/mon.bytype"; then
        pass "$name: messages by type as insmon's log has them: $(tr '\n' ';' <"$WORK/$name.bytype")"
    else
        fail "$name: messages by type $(tr '\n' ';' <"$WORK/$name.bytype"), insmon's log: $(tr '\n' ';' <"$WORK/mon.bytype")"
    fi

    # decoded fields vs the trace at the message's TIME_TAG
    ts "$f" -Y 'inslink.msg.type == 1' -T fields -e inslink.att.time_tag -e inslink.att.roll \
        -e inslink.att.pitch -e inslink.att.heading >"$WORK/$name.att"
    ts "$f" -Y 'inslink.msg.type == 2' -T fields -e inslink.nav.time_tag -e inslink.nav.latitude \
        -e inslink.nav.longitude -e inslink.nav.speed >"$WORK/$name.nav"
    awk -v out="$WORK/$name.cmp" '
        function hms(ms) { return sprintf("%02d:%02d:%02d.%03d", int(ms / 3600000), int(ms / 60000) % 60,
                                          int(ms / 1000) % 60, ms % 1000) }
        function absd(x) { return x < 0 ? -x : x }
        function angd(a, b,   d) { d = a - b; while (d >= 180) d -= 360; while (d < -180) d += 360; return absd(d) }
        function chk(k, e, tol) { if (e > W[k]) W[k] = e; if (e > tol) bad++ }
        FILENAME ~ /t\.csv$/ {
            if (FNR > 1) { split($0, c, ","); g = c[3]
                           R[g] = c[4]; P[g] = c[5]; H[g] = c[7]; S[g] = c[12]; LA[g] = c[21]; LO[g] = c[22] }
            next }
        FILENAME ~ /\.att$/ {
            split($0, v, "\t"); g = hms(v[1]); if (!(g in R)) { missing++; next }
            natt++
            chk("roll", absd(v[2] - R[g]), 360 / 65536 / 2 + 1e-9)
            chk("pitch", absd(v[3] - P[g]), 360 / 65536 / 2 + 1e-9)
            chk("heading", angd(v[4], H[g]), 360 / 65536 / 2 + 1e-9)
            next }
        FILENAME ~ /\.nav$/ {
            split($0, v, "\t"); g = hms(v[1]); if (!(g in LA)) { missing++; next }
            nnav++
            chk("latitude", absd(v[2] - LA[g]), 360 / 4294967296 / 2 + 1e-9)
            chk("longitude", angd(v[3], LO[g]), 360 / 4294967296 / 2 + 1e-9)
            chk("speed", absd(v[4] - S[g]), 1 / 1024 / 2 + 1e-9)
            next }
        END { printf "att %d nav %d missing %d bad %d", natt, nnav, missing, bad > out
              for (k in W) printf " worst_%s %.6g", k, W[k] > out
              printf "\n" > out }' "$WORK/t.csv" "$WORK/$name.att" "$WORK/$name.nav"
    cat "$WORK/$name.cmp"
    read -r _ natt _ nnav _ missing _ bad _ <"$WORK/$name.cmp"
    num_check "$name: attitude messages decoded and compared with the trace" "$natt" ">=" \
        "$(key "$s" att_msgs)"
    num_check "$name: navigation messages decoded and compared" "$nnav" ">=" "$(key "$s" nav_msgs)"
    num_check "$name: TIME_TAGs with no trace row" "$missing" "==" 0
    num_check "$name: fields off by more than half an LSB" "$bad" "==" 0

    # the half frame: two bytes discarded by the INS's resynchronisation
    got=$(ts "$f" -Y 'inslink.discarded && inslink.dir == 1' -T fields -e frame.len \
        | awk '{ n += $1 } END { print n + 0 }')
    num_check "$name: bytes discarded from the EC" "$got" "==" 2
    got=$(ts "$f" -Y 'inslink.discarded_bytes' -T fields -e frame.number | wc -l)
    num_check "$name: expert notes on discarded bytes" "$got" ">=" 1
    # response times: on every answer that belongs to a transfer
    got=$(ts "$f" -Y 'inslink.transfer && (inslink.ef_name == "RTR" || inslink.transfer.result)' \
        -T fields -e inslink.resp_time | awk '$1 == "" { n++ } { a++ } END { print n + 0, a + 0 }')
    num_check "$name: answers without a response time (of ${got#* })" "${got% *}" "==" 0
    num_check "$name: answers with a response time" "${got#* }" ">" 100
    ts "$f" -Y 'inslink.word' -T fields -e inslink.dir -e inslink.word >"$WORK/$name.words"
}

pcap_case() {
    cat >"$WORK/ship.par" <<'PAR'
LATITUDE = 36.85
LONGITUDE = -75.98
SHIP_COURSE = 45
SPEED = 20
SEA_STATE = 5
PAR
    start_ins ins "pty:$WORK/ins.pty" --duration 60 --gmt 12:00:00 --params "$WORK/ship.par" \
        --pcap "$WORK/ins.pcapng" --trace "$WORK/t.csv" --trace-every 1
    wait_path "$WORK/ins.pty" || return
    "$INSMON" --ins "$WORK/ins.pty" --ec "$WORK/ec.pty" --log "$WORK/mon.log" \
        --pcap "$WORK/mon.pcapng" 2>"$WORK/insmon.err" &
    local mon=$!
    PIDS+=("$mon")
    wait_path "$WORK/ec.pty" || return
    run_ecsim ec "pty:$WORK/ec.pty" --select both --duration 10.5 --fault halfframe@5s
    wait_alert ins "EC Communications Down" 1
    kill -TERM "$mon"
    wait "$mon"
    [ $? -eq 0 ] && pass "insmon exit status 0" || fail "insmon exit status $?"
    stop_ins ins

    [ "$(key "$WORK/ec.sum" enabled)" = "1" ] && pass "ecsim enabled the link" \
        || fail "ecsim did not enable the link"
    echo "note: $(missed_deadlines "$WORK/ec.sum" ins) deadline(s) missed in transit on this host," \
         "$(key "$WORK/ec.sum" retransmissions_seen) retransmission(s), $(key "$WORK/ec.sum" enabled_count)" \
         "enabling(s): the captures must show them as they were"
    [ "$(ins_counter ins "link errors")" = "2" ] && pass "INS link errors = 2 (the half frame)" \
        || fail "INS link errors = $(ins_counter ins "link errors"), want 2"
    grep '^pcap:' "$WORK/ins.err"
    grep -q '^pcap: .* 0 dropped (queue full), 0 lost$' "$WORK/ins.err" && pass "ins: nothing dropped or lost" \
        || fail "ins: capture dropped or lost packets"
    grep 'insmon: pcap' "$WORK/insmon.err"

    check_capture ins "$WORK/ins.pcapng"
    local written
    written=$(sed -n 's/^pcap: [^:]*: \([0-9]*\) packets.*/\1/p' "$WORK/ins.err")
    num_check "ins: packets read vs written" "$(wc -l <"$WORK/ins.frames")" "==" "${written:-missing}"
    # the INS's own answers (its RTR and ACK) within the minor frame
    got=$(ts "$WORK/ins.pcapng" -Y 'inslink.dir == 2 && (inslink.ef_name == "RTR" || inslink.ef_name == "ACK")' \
        -T fields -e inslink.resp_time | sort -g | tail -1)
    num_check "ins: the INS's slowest answer, its own clock (ms)" "${got:-missing}" "<" 2.56

    check_capture insmon "$WORK/mon.pcapng"
    local d
    for d in 1 2; do
        if cmp -s <(awk -v d=$d '$1 == d' "$WORK/ins.words") <(awk -v d=$d '$1 == d' "$WORK/insmon.words"); then
            pass "direction $d: the same $(awk -v d=$d '$1 == d' "$WORK/ins.words" | wc -l) words in both captures"
        else
            fail "direction $d: the captures of ins and insmon differ"
        fi
    done
}

# a capture that hits the file-size limit (4 KiB: SIGXFSZ ignored, write(2)
# fails with EFBIG) while the link runs: the alert, the run goes on to its
# end, the file is readable up to its last whole packet
full_case() {
    ( trap '' XFSZ; ulimit -f 4; exec "$INS_BIN" --link "pty:$WORK/full.pty" --quiet "${INS_RT[@]}" \
        --duration 30 --pcap "$WORK/full.pcapng" </dev/null >"$WORK/full.out" 2>"$WORK/full.err" ) &
    INS_PID=$!
    PIDS+=("$INS_PID")
    wait_path "$WORK/full.pty" || return
    run_ecsim fullec "pty:$WORK/full.pty" --select both --duration 4
    kill -TERM "$INS_PID"
    wait "$INS_PID"
    local rc=$?
    [ "$rc" -eq 1 ] && pass "ins exit status 1 (the capture is incomplete)" || fail "ins exit status $rc, want 1"
    grep -q "ALERT DX Disk File Write Error: pcap: File too large" "$WORK/full.out" \
        && pass "the alert: $(grep -m1 'DX Disk File Write Error' "$WORK/full.out")" \
        || fail "no 'DX Disk File Write Error: pcap: ...' alert"
    grep -q "ins: pcap file incomplete" "$WORK/full.err" && pass "ins says the capture is incomplete" \
        || fail "ins did not say the capture is incomplete"
    # the file fills within the first 0.2 s of the link: what follows is the run going on
    [ "$(key "$WORK/fullec.sum" enabled)" = "1" ] && pass "ecsim enabled the link" \
        || fail "ecsim did not enable the link"
    num_check "ecsim: attitude messages (4 s, the disk full after the first 81 words)" \
        "$(key "$WORK/fullec.sum" att_msgs)" ">" 10
    grep '^pcap:' "$WORK/full.err"
    local written lost
    written=$(sed -n 's/^pcap: [^:]*: \([0-9]*\) packets.*/\1/p' "$WORK/full.err")
    lost=$(sed -n 's/^pcap: .*, \([0-9]*\) lost.*/\1/p' "$WORK/full.err")
    num_check "packets lost after the error" "${lost:-0}" ">" 200
    : >"$WORK/tshark.err"
    num_check "packets tshark reads in the cut file" "$(ts "$WORK/full.pcapng" -T fields -e frame.number | wc -l)" \
        "==" "${written:-missing}"
    grep -qi "cut short\|error" "$WORK/tshark.err" && fail "tshark: $(head -2 "$WORK/tshark.err")" \
        || pass "tshark reads the cut file without complaint"
    num_check "the cut file's size (bytes, limit 4096)" "$(stat -c %s "$WORK/full.pcapng")" "<=" 4096
}

# the dissector's bad-check note: a crafted capture (the header blocks of a
# real one, then one enhanced packet block: D5 12 34 with check 00, want 0C)
badcheck_case() {
    head -c 168 "$WORK/ins.pcapng" >"$WORK/bad.pcapng"
    printf '\x06\x00\x00\x00\x30\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x01\x00\x00\x00'\
'\x04\x00\x00\x00\x04\x00\x00\x00\xd5\x12\x34\x00\x02\x00\x04\x00\x01\x00\x00\x00'\
'\x00\x00\x00\x00\x30\x00\x00\x00' >>"$WORK/bad.pcapng"
    : >"$WORK/tshark.err"
    local got
    got=$(ts "$WORK/bad.pcapng" -Y inslink.bad_check -T fields -e inslink.check_ok -e _ws.expert.message)
    echo "$got"
    case $got in
    *"Bad check 0x00, want 0x0C"*) pass "the bad check's expert note" ;;
    *) fail "no bad-check expert note: '$got'" ;;
    esac
}

run_all() {
    pcap_case
    [ "$FAILS" -eq 0 ] || return
    full_case
    badcheck_case
}
attempt run_all
finish
