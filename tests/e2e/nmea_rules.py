#!/usr/bin/env python3
"""nmea_rules.py - the INS's NMEA 0183 output judged by the published rules.

    nmea_rules.py [--expect MODE[@SECONDS][;MODE@SECONDS...]]
                  [--sigmas ROLL,PITCH,HEADING[@SECONDS][;...]] FILE

FILE holds the sentences as they came (one UDP datagram each, run
together). Every sentence is checked on its own - framing, checksum,
length, printable characters, field count, the form of every field - and
in its context: the time never goes back (midnight wraps to the next day,
and the dates of RMC and ZDA move on by exactly one day there), and the
validity fields follow the navigation mode the run was given by ONE table,
the INS's (docs/nmea-pcap.md, the navigation state), checked against the
NMEA 0183 4.x rules:

  - RMC status A only with FAA mode A or D; mode N or E with status V
  - GGA quality agrees with RMC's mode of the same second (A 1, D 2, E 6,
    N 0) and VTG's mode is RMC's
  - PASHR (NovAtel form): roll, pitch and heave always signed (+/-),
    accuracies 0.000-9.999 with three decimals, the GNSS quality flag
    0/1/2 and the INS status flag 0/1 as the mode says
  - ROT status A when the INS is aligned, V when not

--expect gives the mode from SECONDS after the first sample (default 0);
a sample within 0.2 s after a change may still carry the old mode (the
script line runs in the frame of its second). --sigmas likewise gives the
accuracies PASHR must carry. Prints "ok: ..." or "FAIL: ..." lines and the
counts "name value"; exit status 0 when nothing failed.

Python 3 standard library only.
"""
import re
import sys

# the mode table of docs/nmea-pcap.md, "The navigation state": RMC status, FAA mode (RMC, VTG),
# GGA quality, PASHR GNSS flag, PASHR INS flag, ROT status
TABLE = {
    "ALIGNING": ("V", "N", "0", "0", "0", "V"),
    "AIDED": ("A", "A", "1", "1", "1", "A"),
    "UNAIDED": ("V", "E", "6", "0", "1", "A"),
}
# NMEA 0183 4.x: the GGA quality each FAA mode implies
FAA_TO_GGA = {"A": "1", "D": "2", "E": "6", "N": "0", "M": "7", "S": "8"}
FIELDS = {"PASHR": 12, "INGGA": 15, "INRMC": 13, "INVTG": 10, "INZDA": 7,
          "INVHW": 9, "INHDT": 3, "INROT": 3, "PTNTHTM": 9}
TIME = r"\d{6}\.\d{3}"
LAT = r"\d{4}\.\d{6}"
LON = r"\d{5}\.\d{6}"
ANGLE = r"\d{1,3}\.\d{2}"
NUM = r"-?\d+\.\d{2}"
SIGNED = r"[+-]\d+\.\d{2}"
SIGMA = r"\d\.\d{3}"
# the form of every field (None: anything, "" must be null)
FORM = {
    "PASHR": [TIME, ANGLE, "T", SIGNED, SIGNED, SIGNED, SIGMA, SIGMA, SIGMA,
              "[012]", "[01]"],
    "INGGA": [TIME, LAT, "[NS]", LON, "[EW]", "[0-8]", r"\d\d", "", "", "M", "",
              "M", "", ""],
    "INRMC": [TIME, "[AV]", LAT, "[NS]", LON, "[EW]", r"\d+\.\d{2}", ANGLE,
              r"\d{6}", "", "", "[ADEMNS]"],
    "INVTG": [ANGLE, "T", "", "M", r"\d+\.\d{2}", "N", r"\d+\.\d{2}", "K",
              "[ADEMNS]"],
    "INZDA": [TIME, r"\d\d", r"\d\d", r"\d{4}", "00", "00"],
    "INVHW": [ANGLE, "T", "", "M", r"\d+\.\d{2}", "N", r"\d+\.\d{2}", "K"],
    "INHDT": [ANGLE, "T"],
    "INROT": [NUM, "[AV]"],
    "PTNTHTM": [ANGLE, "N", NUM, "N", NUM, "N", "", ""],
}


class Judge:
    def __init__(self, quiet=False):
        self.fails = 0
        self.counts = {}
        self.quiet = quiet

    def fail(self, what):
        self.fails += 1
        if self.fails <= 40 and not self.quiet:
            print("FAIL: " + what)

    def count(self, name, n=1):
        self.counts[name] = self.counts.get(name, 0) + n


def parse_schedule(text, conv):
    """'A@0;B@10' -> [(0.0, conv(A)), (10.0, conv(B))]"""
    out = []
    for part in text.split(";"):
        what, _, at = part.partition("@")
        out.append((float(at) if at else 0.0, conv(what)))
    return sorted(out)


def civil(y, m, d):
    """days since 1970-01-01"""
    y -= m <= 2
    era = (y if y >= 0 else y - 399) // 400
    yoe = y - era * 400
    doy = (153 * (m + (-3 if m > 2 else 9)) + 2) // 5 + d - 1
    doe = yoe * 365 + yoe // 4 - yoe // 100 + doy
    return era * 146097 + doe - 719468


def ms_of(t):
    return ((int(t[0:2]) * 60 + int(t[2:4])) * 60 + int(t[4:6])) * 1000 + int(t[7:10])


def split(raw, j):
    """the sentences of the file: each "$...*HH\\r\\n" """
    out = []
    for piece in raw.split(b"\r\n"):
        if piece == b"":
            continue
        s = piece + b"\r\n"
        if len(s) > 82:
            j.fail("longer than 82 characters: %r" % s[:90])
        if any(c < 0x20 or c > 0x7e for c in piece):
            j.fail("a character that is not printable ASCII: %r" % piece)
            continue
        text = piece.decode("ascii")
        m = re.fullmatch(r"\$([^*$]*)\*([0-9A-F]{2})", text)
        if m is None:
            j.fail("not $BODY*HH: %r" % text)
            continue
        cs = 0
        for c in m.group(1):
            cs ^= ord(c)
        if cs != int(m.group(2), 16):
            j.fail("checksum %s, want %02X: %s" % (m.group(2), cs, text))
            continue
        out.append(m.group(1))
    return out


def check_form(j, body):
    f = body.split(",")
    name = f[0]
    if name not in FIELDS:
        j.fail("unknown sentence %s" % body)
        return None
    if len(f) != FIELDS[name]:
        j.fail("%s: %d fields, want %d: %s" % (name, len(f), FIELDS[name], body))
        return None
    for i, (v, form) in enumerate(zip(f[1:], FORM[name]), start=1):
        if form is None:
            continue
        if not re.fullmatch(form, v) if form else v != "":
            j.fail("%s field %d %r is not %s: %s" % (name, i, v, form or "null", body))
            return None
    return f


def expected(sched, t, window=0.2):
    """the values a sample t s after the first may carry: the one in force,
    and inside the window after a change also the one before"""
    allowed = {0: sched[0][1]}
    for k, (at, what) in enumerate(sched):
        if t >= at:
            allowed = {k: what}
            if k > 0 and t < at + window:
                allowed[k - 1] = sched[k - 1][1]
    return list(allowed.values())


def judge(raw, modes, sigmas, quiet=False):
    j = Judge(quiet)
    bodies = split(raw, j)
    if not bodies:
        j.fail("no sentence at all")
        return j
    day = 0
    last_ms = None          # of the sentences' times, with the day added
    first_ms = None
    last_pashr = None
    second = {}             # the current second's RMC / GGA / VTG
    dates = {}
    seen_lat = set()
    seen_lon = set()
    for body in bodies:
        f = check_form(j, body)
        if f is None:
            continue
        name = f[0]
        j.count("type_" + name)
        tfield = f[1] if name in ("PASHR", "INGGA", "INRMC", "INZDA") else None
        if tfield is not None:
            ms = ms_of(tfield)
            if last_ms is not None and ms + day * 86400000 < last_ms:
                if last_ms - (ms + day * 86400000) > 43200000:
                    day += 1        # midnight
                    j.count("midnights")
                else:
                    j.fail("time goes back: %s after %d ms of day" % (body, last_ms % 86400000))
            now = ms + day * 86400000
            last_ms = now
            if first_ms is None:
                first_ms = now
        t = (last_ms - first_ms) / 1000.0 if last_ms is not None else 0.0
        allowed = expected(modes, t)
        rows = [TABLE[m] for m in allowed]
        if name == "PASHR":
            if last_pashr is not None and not 0 < now - last_pashr <= 103:
                j.fail("PASHR %d ms after the one before (10 Hz)" % (now - last_pashr))
            last_pashr = now
            if not 0.0 <= float(f[2]) < 360.0:
                j.fail("PASHR heading %s" % f[2])
            for k in (7, 8, 9):
                if not 0.0 <= float(f[k]) <= 9.999:
                    j.fail("PASHR accuracy %s" % f[k])
            got = [float(x) for x in f[7:10]]
            if sigmas and got not in expected(sigmas, t):
                j.fail("PASHR accuracies %s, want %s at %.1f s" % (f[7:10],
                                                                   expected(sigmas, t), t))
            if (f[10], f[11]) not in {(r[3], r[4]) for r in rows}:
                j.fail("PASHR flags %s,%s in mode %s at %.1f s" % (f[10], f[11], allowed, t))
            j.count("pashr_" + f[11])
        elif name == "INGGA":
            second = {"GGA": f[6]}
            seen_lat.add(f[3])
            seen_lon.add(f[5])
            if f[6] not in {r[2] for r in rows}:
                j.fail("GGA quality %s in mode %s at %.1f s" % (f[6], allowed, t))
        elif name == "INRMC":
            status, mode = f[2], f[12]
            if status == "A" and mode not in ("A", "D"):
                j.fail("RMC status A with mode %s (NMEA 4.x: A only with A or D)" % mode)
            if mode in ("N", "E") and status != "V":
                j.fail("RMC mode %s with status %s (want V)" % (mode, status))
            if "GGA" in second and FAA_TO_GGA.get(mode) != second["GGA"]:
                j.fail("GGA quality %s and RMC mode %s disagree" % (second["GGA"], mode))
            second["RMC"] = mode
            if (status, mode) not in {(r[0], r[1]) for r in rows}:
                j.fail("RMC %s,%s in mode %s at %.1f s" % (status, mode, allowed, t))
            j.count("rmc_" + status + mode)
            d = f[9]
            dates.setdefault(civil(2000 + int(d[4:6]), int(d[2:4]), int(d[0:2])) - day, set()).add(d)
            seen_lat.add(f[4])
            seen_lon.add(f[6])
        elif name == "INVTG":
            if second.get("RMC") is not None and f[9] != second["RMC"]:
                j.fail("VTG mode %s, RMC's %s" % (f[9], second["RMC"]))
            if f[9] not in {r[1] for r in rows}:
                j.fail("VTG mode %s in mode %s" % (f[9], allowed))
        elif name == "INZDA":
            d = civil(int(f[4]), int(f[3]), int(f[2]))
            dates.setdefault(d - day, set()).add("%s%s%s" % (f[2], f[3], f[4][2:]))
        elif name == "INROT":
            if f[2] not in {r[5] for r in rows}:
                j.fail("ROT status %s in mode %s" % (f[2], allowed))
    # the date of frame 0 is one day: RMC and ZDA give the same, and it
    # moves on at midnight by exactly one day
    if len(dates) != 1:
        j.fail("the dates less the midnights passed are %s, want one day" % sorted(dates))
    for name in FIELDS:
        if j.counts.get("type_" + name, 0) == 0:
            j.fail("no %s sentence" % name)
    j.count("sentences", len(bodies))
    j.count("lat_hemispheres", len(seen_lat))
    j.count("lon_hemispheres", len(seen_lon))
    j.counts.setdefault("midnights", 0)
    return j


def body_of(sentence):
    return sentence[1:sentence.index("*")]


def with_checksum(body):
    cs = 0
    for c in body:
        cs ^= ord(c)
    return ("$%s*%02X\r\n" % (body, cs)).encode("ascii")


def self_test(raw, modes, sigmas):
    """The judge must reject each of these changes to a good output (each
    sentence rebuilt with a right checksum, so that the rule at stake is
    what fails). Returns the number of changes it let pass."""
    text = raw.decode("ascii")
    sentences = [s + "\r\n" for s in text.split("\r\n") if s]
    mutations = [
        ("RMC status A with mode E", "INRMC", lambda b: b[:-1] + "E"),
        ("GGA quality 6 beside RMC mode A", "INGGA", lambda b: b.replace(",E,1,00,", ",E,6,00,")
         .replace(",W,1,00,", ",W,6,00,")),
        ("VTG mode E beside RMC mode A", "INVTG", lambda b: b[:-1] + "E"),
        ("PASHR roll without its sign", "PASHR", lambda b: ",".join(
            f.lstrip("+") if i == 4 else f for i, f in enumerate(b.split(",")))),
        ("PASHR accuracies null", "PASHR", lambda b: ",".join(
            "" if i in (7, 8, 9) else f for i, f in enumerate(b.split(",")))),
        ("PASHR IMU flag 0 (not aligned)", "PASHR", lambda b: b[:-1] + "0"),
        ("a field too many", "INHDT", lambda b: b + ","),
        ("longer than 82", "INHDT", lambda b: b.replace(",T", "0" * 80 + ",T")),
        ("time going back", "INZDA", lambda b: b.replace(b.split(",")[1], "000000.000")),
    ]
    missed = 0
    for what, name, change in mutations:
        out = []
        done = False
        for s in sentences:
            b = body_of(s)
            # the third of its kind: the change is inside the run
            if not done and b.split(",")[0] == name:
                k = sum(1 for x in out if body_of(x.decode()).split(",")[0] == name)
                if k == 2:
                    out.append(with_checksum(change(b)))
                    done = True
                    continue
            out.append(s.encode("ascii"))
        j2 = judge(b"".join(out), modes, sigmas, quiet=True) if done else None
        if j2 is None or j2.fails == 0:
            print("FAIL: self-test: the judge let pass: %s" % what)
            missed += 1
        else:
            print("ok: self-test: rejected: %s (%d findings)" % (what, j2.fails))
    return missed


def main(argv):
    modes = [(0.0, "AIDED")]
    sigmas = []
    path = None
    selftest = False
    i = 1
    while i < len(argv):
        a = argv[i]
        if a == "--self-test":
            selftest = True
            i += 1
        elif a == "--expect" and i + 1 < len(argv):
            modes = parse_schedule(argv[i + 1], lambda m: m if m in TABLE else sys.exit(
                "nmea_rules: no mode %s" % m))
            i += 2
        elif a == "--sigmas" and i + 1 < len(argv):
            sigmas = parse_schedule(argv[i + 1], lambda s: [float(x) for x in s.split(",")])
            i += 2
        else:
            path = a
            i += 1
    if path is None:
        print(__doc__)
        return 2
    with open(path, "rb") as fh:
        raw = fh.read()
    if selftest:
        return 0 if self_test(raw, modes, sigmas) == 0 else 1
    j = judge(raw, modes, sigmas)
    for k in sorted(j.counts):
        print(k, j.counts[k])
    print("fails", j.fails)
    return 0 if j.fails == 0 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
