# nmea_lib.awk - the judge's side of tests/e2e/nmea_gpsd.sh (not a test
# itself: ctest runs tests/e2e/*.sh). mawk-compatible: no bit operations,
# no gensub.
#
#   awk -f nmea_lib.awk -v mode=gpsd TRACE.csv GPSPIPE.txt
#       TRACE: ins --trace --trace-every 1 (a row for every frame, keyed by
#       its GMT hh:mm:ss.mmm); GPSPIPE: gpspipe -w -r, gpsd's JSON reports
#       interleaved with the raw sentences it read, each report right after
#       the sentence that produced it.
#   awk -f nmea_lib.awk -v mode=udp SOCAT.log DATAGRAMS.txt
#       SOCAT.log: socat -v's "length=N" line per datagram; DATAGRAMS: the
#       bytes received, sentence after sentence.
#
# Prints "key value" lines (counts, worst errors, coverage) and one "FAIL
# ..." line per disagreement; the shell script weighs them.

function ord_init(   i) { for (i = 1; i < 128; i++) ORD[sprintf("%c", i)] = i }
function xor8(a, b,   r, bit, i) {
    r = 0; bit = 1
    for (i = 0; i < 8; i++) {
        if ((a % 2) != (b % 2)) r += bit
        a = int(a / 2); b = int(b / 2); bit *= 2
    }
    return r
}
# "$...*HH" (no line end): the checksum is right
function sentence_ok(s,   n, i, x, body, want) {
    n = length(s)
    if (n < 4 || substr(s, 1, 1) != "$" || substr(s, n - 2, 1) != "*") return 0
    body = substr(s, 2, n - 4)
    x = 0
    for (i = 1; i <= length(body); i++) x = xor8(x, ORD[substr(body, i, 1)])
    want = sprintf("%02X", x)
    return want == substr(s, n - 1, 2)
}
function jnum(line, key,   re) {
    re = "\"" key "\":-?[0-9.]+"
    if (!match(line, re)) return ""
    return substr(line, RSTART + length(key) + 3, RLENGTH - length(key) - 3)
}
function jstr(line, key,   re) {
    re = "\"" key "\":\"[^\"]*\""
    if (!match(line, re)) return ""
    return substr(line, RSTART + length(key) + 4, RLENGTH - length(key) - 5)
}
function absd(x) { return x < 0 ? -x : x }
# the difference of two angles, in [0, 180]
function angd(a, b,   d) {
    d = a - b
    while (d >= 180) d -= 360
    while (d < -180) d += 360
    return absd(d)
}
# hhmmss.sss -> hh:mm:ss.sss
function nmea_gmt(t) { return substr(t, 1, 2) ":" substr(t, 3, 2) ":" substr(t, 5, 6) }
function worst(k, v) { if (!(k in W) || v > W[k]) W[k] = v }
function check(k, v, tol, what) {
    worst(k, v)
    if (v > tol) { printf "FAIL %s: %s off by %.10g (> %g)\n", what, k, v, tol; fails++ }
}

BEGIN {
    FS = ","
    ord_init()
    KT = 1852.0 / 3600.0            # gpsd's KNOTS_TO_MPS
    # tolerances: the sentence's resolution (half of it) plus the half
    # resolution of gpsd's JSON, plus the trace's 12 significant digits
    TOL_POS = 0.5e-6 / 60 + 0.5e-9 + 1e-9   # 1e-6 minute; gpsd %.9f
    TOL_SPEED = 0.005 * KT + 0.0005 + 1e-9  # 0.01 kt; gpsd %.3f m/s
    TOL_TRACK = 0.005 + 0.00005 + 1e-9      # 0.01 deg; gpsd %.4f
    TOL_HEAD = 0.005 + 0.0005 + 1e-9        # 0.01 deg; gpsd %.3f
    TOL_RP = 0.005 + 1e-6                   # 0.01 deg; gpsd prints the same 2 decimals
    TOL_ROT = 0.005 + 1e-6                  # 0.01 deg/min
    fails = 0
}

mode == "gpsd" && FNR == NR {
    # frame,t,gmt,roll,pitch,yaw,heading,course,roll_rate,pitch_rate,
    # heading_rate,speed,...,latitude,longitude
    if (FNR == 1) next
    g = $3
    ROLL[g] = $4; PITCH[g] = $5; HEAD[g] = $7; COURSE[g] = $8; HRATE[g] = $11
    SPEED[g] = $12; LAT[g] = $21; LON[g] = $22
    next
}

mode == "gpsd" {
    line = $0
    sub(/\r$/, "", line)
    if (substr(line, 1, 1) == "$") {
        raw++
        if (!sentence_ok(line)) { printf "FAIL bad sentence from the INS: %s\n", line; fails++ }
        split(line, F, ",")
        last = substr(F[1], 2)
        if (last == "PASHR") gmt = nmea_gmt(F[2])
        if (last == "INROT" && gmt in HEAD) {
            rot = F[2] + 0
            check("rot", absd(rot - HRATE[gmt] * 60), TOL_ROT, "ROT at " gmt)
            nrot++
        }
        next
    }
    if (line ~ /"class":"TPV"/) {
        t = jstr(line, "time")
        if (t == "") { tpv_notime++; next }
        # 2026-12-17T00:00:01.102Z
        date = substr(t, 1, 10); tg = substr(t, 12, 12)
        if (!(tg in LAT)) { printf "FAIL TPV at %s: no trace row of that GMT\n", tg; fails++; next }
        ntpv++
        if (!(date in DATES)) { DATES[date] = tg; ndates++ }
        if (substr(tg, 1, 2) == "23") before_midnight[date] = 1; else after_midnight[date] = 1
        mode_ = jnum(line, "mode") + 0
        if (mode_ < 2) { printf "FAIL TPV at %s: mode %d\n", tg, mode_; fails++ }
        la = jnum(line, "lat"); lo = jnum(line, "lon"); sp = jnum(line, "speed"); tr = jnum(line, "track")
        if (la == "" || lo == "" || sp == "" || tr == "") {
            printf "FAIL TPV at %s lacks lat, lon, speed or track: %s\n", tg, line; fails++; next
        }
        check("lat", absd(la - LAT[tg]), TOL_POS, "TPV at " tg)
        check("lon", angd(lo, LON[tg]), TOL_POS, "TPV at " tg)
        check("speed", absd(sp - SPEED[tg] * KT), TOL_SPEED, "TPV at " tg)
        check("track", angd(tr, COURSE[tg]), TOL_TRACK, "TPV at " tg)
        if (la < 0) lat_s++; else lat_n++
        if (lo < 0) lon_w++; else lon_e++
        if (tr + 0 > 350) track_hi++
        if (tr + 0 < 10) track_lo++
        if (tr + 0 > 330 && tr + 0 < 350) track_mid++
        next
    }
    if (line ~ /"class":"ATT"/) {
        if (!(gmt in HEAD)) { att_untimed++; next }
        h = jnum(line, "heading")
        if (h == "") { printf "FAIL ATT at %s without heading\n", gmt; fails++; next }
        check("heading", angd(h, HEAD[gmt]), TOL_HEAD, "ATT (" last ") at " gmt)
        if (last == "PTNTHTM") {
            r = jnum(line, "roll"); pt = jnum(line, "pitch")
            if (r == "" || pt == "") { printf "FAIL ATT (PTNTHTM) at %s lacks roll or pitch\n", gmt; fails++; next }
            check("roll", absd(r - ROLL[gmt]), TOL_RP, "ATT at " gmt)
            check("pitch", absd(pt - PITCH[gmt]), TOL_RP, "ATT at " gmt)
            natt++
            if (!(gmt in ATT_SEEN)) { ATT_SEEN[gmt] = 1; natt_times++ }
        } else {
            nhdt++
        }
        next
    }
}

mode == "udp" && FNR == NR {
    if (match($0, /length=[0-9]+/)) LEN[++nlen] = substr($0, RSTART + 7, RLENGTH - 7) + 0
    next
}

mode == "udp" {
    # one sentence a datagram: the i-th line (with its \n) is the i-th datagram
    line = $0
    n = length(line) + 1
    sub(/\r$/, "", line)
    nd++
    if (!sentence_ok(line)) { printf "FAIL bad sentence over UDP: %s\n", line; fails++ }
    got = "no"
    if (nd <= nlen) got = LEN[nd]
    if (got != n) {
        printf "FAIL datagram %d: %s bytes, sentence %d bytes\n", nd, got, n
        fails++
    }
    split(line, F, ","); TYPES[substr(F[1], 2)]++
    next
}

END {
    if (mode == "gpsd") {
        printf "raw_sentences %d\ntpv %d\ntpv_untimed %d\natt_ptnthtm %d\natt_ptnthtm_times %d\natt_hdt %d\natt_untimed %d\nrot %d\n", \
            raw, ntpv, tpv_notime, natt, natt_times, nhdt, att_untimed, nrot
        printf "dates %d\nlat_s %d\nlat_n %d\nlon_w %d\nlon_e %d\ntrack_hi %d\ntrack_lo %d\ntrack_mid %d\n", \
            ndates, lat_s, lat_n, lon_w, lon_e, track_hi, track_lo, track_mid
        nb = 0; na = 0
        for (d in before_midnight) nb++
        for (d in after_midnight) na++
        # one date before midnight, the next one after
        ok_dates = (ndates == 2)
        for (d in before_midnight) for (e in after_midnight) if (!(e > d)) ok_dates = 0
        printf "dates_ordered %d\n", ok_dates
    } else {
        printf "datagrams %d\nsocat_reads %d\n", nd, nlen
        for (k in TYPES) printf "type_%s %d\n", k, TYPES[k]
    }
    for (k in W) printf "worst_%s %.10g\n", k, W[k]
    printf "fails %d\n", fails
}
