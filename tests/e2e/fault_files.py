#!/usr/bin/env python3
"""fault_files.py - the judge of the INS's output files after a fault
(tests/e2e/fault_*.sh; not a test itself: ctest runs tests/e2e/*.sh).

    fault_files.py dx|trace|nmea FILE [--complete OUT]

Reads FILE up to its last complete record (a line ended by its newline);
a torn last line is allowed (and counted), damage before it is not: every
complete record must parse (dx: the CSV header, then 5 RFC 4180 fields with
a GMT and a simulation time; trace: the header, then its fields: numbers, the GMT and the navigation mode's word;
nmea: "$...*HH\\r" with the right checksum). The time tags must never go
backwards (dx: sim_time_s, and the GMT modulo the day; trace: frame; nmea:
the UTC of GGA/RMC/ZDA, modulo the day). --complete OUT writes the complete
records (the trace's, for tools/tracecheck). Prints key=value lines and one
"FAIL: ..." line per problem; exit status 1 if there was one."""
import csv
import io
import re
import sys

DX_HEADER = "gmt,sim_time_s,event,name,value"
GMT_RE = re.compile(r"^(\d\d):(\d\d):(\d\d)\.(\d\d\d)$")
fails = []


def fail(msg):
    fails.append(msg)


def gmt_ms(s):
    m = GMT_RE.match(s)
    if not m:
        return None
    h, mi, se, ms = (int(x) for x in m.groups())
    return ((h * 60 + mi) * 60 + se) * 1000 + ms


def split_complete(data):
    """(complete lines without their newline, torn tail bytes)"""
    end = data.rfind(b"\n")
    if end < 0:
        return [], data
    return data[:end].split(b"\n"), data[end + 1:]


def not_before(prev, now, day_ms=86400000):
    """now is not before prev, modulo the day (a step over midnight wraps)"""
    d = (now - prev) % day_ms
    return d < day_ms // 2


def check_dx(lines):
    if not lines:
        return 0
    if lines[0] != DX_HEADER:
        fail("dx: first line %r is not the header" % lines[0][:80])
    prev_t = prev_g = None
    n = 0
    for i, row in enumerate(csv.reader(io.StringIO("\n".join(lines[1:]) + "\n")), 2):
        if len(row) != 5:
            fail("dx: line %d has %d fields: %r" % (i, len(row), row))
            continue
        g = gmt_ms(row[0])
        try:
            t = float(row[1])
        except ValueError:
            t = None
        if g is None or t is None or not row[2].isupper():
            fail("dx: line %d does not parse: %r" % (i, row))
            continue
        if prev_t is not None and t < prev_t:
            fail("dx: line %d: sim_time_s %s before %s" % (i, t, prev_t))
        if prev_g is not None and not not_before(prev_g, g):
            fail("dx: line %d: GMT %s goes backwards" % (i, row[0]))
        prev_t, prev_g = t, g
        n += 1
    return n


def check_trace(lines):
    if not lines:
        return 0
    if not lines[0].startswith("frame,t,gmt,"):
        fail("trace: first line is not the header")
    prev = None
    n = 0
    # the columns the header names (22 numeric and gmt; nav_mode a word)
    head = lines[0].split(",")
    words = {k for k, name in enumerate(head) if name in ("gmt", "nav_mode")}
    for i, line in enumerate(lines[1:], 2):
        f = line.split(",")
        ok = len(f) == len(head) and gmt_ms(f[2]) is not None
        if ok:
            try:
                frame = int(f[0])
                [float(x) for k, x in enumerate(f) if k not in words]
            except ValueError:
                ok = False
            if "nav_mode" in head and f[head.index("nav_mode")] not in ("ALIGNING", "AIDED", "UNAIDED"):
                ok = False
        if not ok:
            fail("trace: line %d does not parse: %r" % (i, line[:100]))
            continue
        if prev is not None and frame <= prev:
            fail("trace: line %d: frame %d after %d" % (i, frame, prev))
        prev = frame
        n += 1
    return n


def nmea_sum(body):
    x = 0
    for c in body.encode():
        x ^= c
    return x


def check_nmea(lines):
    prev = None
    n = 0
    for i, line in enumerate(lines, 1):
        m = re.match(r"^\$([^*]*)\*([0-9A-F]{2})\r$", line)
        if not m or nmea_sum(m.group(1)) != int(m.group(2), 16):
            fail("nmea: line %d is not a whole sentence: %r" % (i, line[:100]))
            continue
        n += 1
        f = m.group(1).split(",")
        if f[0][2:] in ("GGA", "RMC", "ZDA") or f[0] == "PASHR" and len(f) > 1 and len(f[1]) >= 6:
            t = f[1]
            ms = ((int(t[0:2]) * 60 + int(t[2:4])) * 60) * 1000 + round(float(t[4:]) * 1000)
            if prev is not None and not not_before(prev, ms):
                fail("nmea: line %d: UTC %s goes backwards" % (i, t))
            prev = ms
    return n


def main():
    if len(sys.argv) < 3 or sys.argv[1] not in ("dx", "trace", "nmea"):
        print(__doc__)
        return 2
    kind, path = sys.argv[1], sys.argv[2]
    with open(path, "rb") as fh:
        data = fh.read()
    raw, torn = split_complete(data)
    try:
        lines = [x.decode("ascii") for x in raw]
    except UnicodeDecodeError as e:
        fail("%s: not text: %s" % (kind, e))
        lines = []
    n = {"dx": check_dx, "trace": check_trace, "nmea": check_nmea}[kind](lines)
    if "--complete" in sys.argv:
        with open(sys.argv[sys.argv.index("--complete") + 1], "w") as out:
            out.write("".join(x + "\n" for x in lines))
    print("records=%d" % n)
    print("torn_bytes=%d" % len(torn))
    for f in fails[:20]:
        print("FAIL: " + f)
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
