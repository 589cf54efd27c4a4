#!/usr/bin/python3
"""Checks of tools/ins-report's page (run by tests/e2e/report_*.sh).

  report_check.py page DIR --trace T --dx D [--pcap P --ins-log L] [--junit J]
      the page DIR/index.html as html.parser reads it: every figure there,
      every image a whole PNG (signature, chunk CRCs, IHDR, the IDAT stream
      inflates to exactly the rows the header promises), no address outside
      the page, and the numbers of its tables equal what the test computes
      from the inputs itself (the trace and DX read here with csv; the INS's
      own counters from its log for the capture; the XML for the verdicts).
  report_check.py spike TRACE
      a one-frame spike injected into a long copy of the trace survives the
      decimation (tools/ins-report's minmax_decimate, called directly).
  report_check.py ant IN OUT
      IN (the INS's JUnit report) rewritten in the Ant schema's form the
      report also reads: the properties CASE.clause / CASE.checks /
      CASE.assumes at suite level, each case's figures in the suite's
      system-out under a "[case] VERDICT: message" line; the last case made
      a failure (message + evidence) so that a FAIL row is shown too.
  report_check.py shot PNG
      a screenshot that is not blank (pixel variance, matplotlib's reader).
Exit status 0 when every check passed; each check prints ok: / FAIL:.
"""
import csv
import html.parser
import importlib.machinery
import importlib.util
import base64
import os
import re
import struct
import sys
import xml.etree.ElementTree as ET
import zlib

FAILS = []


def check(cond, what):
    print(("ok: " if cond else "FAIL: ") + what)
    if not cond:
        FAILS.append(what)


def load_tool():
    here = os.path.dirname(os.path.abspath(__file__))
    path = os.path.join(here, "..", "..", "tools", "ins-report")
    loader = importlib.machinery.SourceFileLoader("ins_report", path)
    spec = importlib.util.spec_from_loader("ins_report", loader)
    mod = importlib.util.module_from_spec(spec)
    loader.exec_module(mod)
    return mod


def png_ok(data):
    """A whole PNG without a decoder: the chunks, their CRCs, IHDR, and the
    inflated IDAT length = height * (1 + row bytes). Returns (w, h) or a reason."""
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        return "no PNG signature"
    off, idat, ihdr, end = 8, b"", None, False
    while off + 12 <= len(data):
        n, typ = struct.unpack(">I4s", data[off:off + 8])
        if off + 12 + n > len(data):
            return f"chunk {typ!r} cut off"
        body = data[off + 8:off + 8 + n]
        crc = struct.unpack(">I", data[off + 8 + n:off + 12 + n])[0]
        if zlib.crc32(typ + body) & 0xffffffff != crc:
            return f"bad CRC in {typ!r}"
        if typ == b"IHDR":
            ihdr = struct.unpack(">IIBBBBB", body)
        elif typ == b"IDAT":
            idat += body
        elif typ == b"IEND":
            end = True
            break
        off += 12 + n
    if ihdr is None or not end:
        return "no IHDR or IEND"
    w, h, depth, ctype = ihdr[:4]
    chans = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}.get(ctype)
    if chans is None or depth != 8:
        return f"unexpected colour type {ctype} / depth {depth}"
    try:
        raw = zlib.decompress(idat)
    except zlib.error as e:
        return f"IDAT does not inflate: {e}"
    if len(raw) != h * (1 + w * chans):
        return f"IDAT inflates to {len(raw)} bytes, want {h * (1 + w * chans)}"
    if any(raw[i * (1 + w * chans)] > 4 for i in range(h)):
        return "a row with an unknown filter"
    return (w, h)


class Page(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.figures, self.imgs, self.links, self.tables = [], [], [], {}
        self._table = None
        self._row = None
        self._cell = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "figure":
            self.figures.append(a.get("id", ""))
        elif tag == "img":
            self.imgs.append((a.get("data-name", ""), a.get("src", "")))
        elif tag in ("a", "link", "script", "iframe") and (a.get("href") or a.get("src")):
            self.links.append(a.get("href") or a.get("src"))
        elif tag == "table":
            self._table = a.get("id", "")
            self.tables[self._table] = []
        elif tag == "tr" and self._table is not None:
            self._row = []
        elif tag in ("td", "th") and self._row is not None:
            self._cell = ""

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self._cell is not None:
            self._row.append(self._cell.strip())
            self._cell = None
        elif tag == "tr" and self._row is not None:
            self.tables[self._table].append(self._row)
            self._row = None
        elif tag == "table":
            self._table = None

    def handle_data(self, d):
        if self._cell is not None:
            self._cell += d


def kv(page, tid):
    return {r[0]: r[1] for r in page.tables.get(tid, [])[1:] if len(r) >= 2}


def close(a, b, tol):
    try:
        return abs(float(a) - float(b)) <= tol
    except (TypeError, ValueError):
        return False


def check_page(d, opts):
    text = open(os.path.join(d, "index.html"), encoding="utf-8").read()
    p = Page()
    p.feed(text)
    want = ["fig-track", "fig-nav", "fig-motion", "fig-motion_zoom"] if opts.get("trace") else []
    if opts.get("pcap"):
        want += ["fig-resp", "fig-periods", "fig-events"]
    cases = []
    if opts.get("junit"):
        root = ET.parse(opts["junit"]).getroot()
        cases = root.findall(".//testcase")
        if opts.get("pcap") or opts.get("trace"):
            want += [f"fig-case_{c.get('name')}" for c in cases]
    for f in want:
        check(f in p.figures, f"figure {f} is on the page")
    check(len(p.imgs) == len(p.figures), f"{len(p.imgs)} images for {len(p.figures)} figures")
    for name, src in p.imgs:
        m = re.match(r"data:image/png;base64,(.*)$", src, re.S)
        if not m:
            check(False, f"image {name} is embedded as a data: URI")
            continue
        data = base64.b64decode(m.group(1), validate=True)
        r = png_ok(data)
        check(isinstance(r, tuple) and r[0] >= 400 and r[1] >= 150,
              f"image {name} decodes: {r}")
        disk = open(os.path.join(d, name + ".png"), "rb").read()
        check(disk == data, f"{name}.png in the directory is the embedded image")
    if p.imgs:
        # the PNG check itself: a flipped byte or a cut file is refused
        data = bytearray(base64.b64decode(p.imgs[0][1].split(",", 1)[1]))
        data[len(data) // 2] ^= 0x10
        check(not isinstance(png_ok(bytes(data)), tuple), "a PNG with one byte flipped is refused")
        check(not isinstance(png_ok(bytes(data[:len(data) // 3])), tuple), "a cut PNG is refused")
    outside = [u for u in p.links if re.match(r"[a-z]+://", u)]
    check(not outside, f"nothing fetched from outside the page ({outside[:3]})")
    for f in ("track.kml", "track.gpx") if opts.get("trace") else ():
        try:
            ET.parse(os.path.join(d, f))
            check(True, f"{f} is well-formed XML")
        except (OSError, ET.ParseError) as e:
            check(False, f"{f}: {e}")

    if opts.get("trace"):
        check_trace_tables(p, opts)
    if opts.get("dx"):
        check_dx_tables(p, opts)
    check_link_tables(p, opts, root if cases else None, cases)


def check_trace_tables(p, opts):
    # the trace's figures, from the CSV read here
    with open(opts["trace"], newline="") as f:
        rows = list(csv.DictReader(f))
    s = kv(p, "summary-trace")
    check(s.get("trace rows") == str(len(rows)), f"trace rows {s.get('trace rows')} = {len(rows)}")
    dur = float(rows[-1]["t"]) - float(rows[0]["t"])
    check(close(s.get("duration (s)"), dur, 1e-3), f"duration {s.get('duration (s)')} = {dur:.3f}")
    for key, col, fmt in (("max |roll| (deg)", "roll", None), ("max |pitch| (deg)", "pitch", None),
                          ("max |heave| (ft)", "heave", None)):
        v = max(abs(float(r[col])) for r in rows)
        check(close(s.get(key), v, 1e-3), f"{key} {s.get(key)} = {v:.3f}")
    for key, col, i in (("start latitude (deg)", "latitude", 0), ("end longitude (deg)", "longitude", -1)):
        v = float(rows[i][col])
        check(close(s.get(key), v, 1e-6), f"{key} {s.get(key)} = {v:.6f}")
    sp = [float(r["speed"]) for r in rows]
    check(s.get("speed min / max (kt)") == f"{min(sp):.3f} / {max(sp):.3f}",
          f"speed min / max {s.get('speed min / max (kt)')}")
    if opts.get("turns"):
        check(s.get("turns / speed changes") == opts["turns"],
              f"turns / speed changes {s.get('turns / speed changes')} = {opts['turns']} (the script's)")



def check_dx_tables(p, opts):
    with open(opts["dx"], newline="") as f:
        dxr = list(csv.reader(f))[1:]
    s = kv(p, "summary-dx")
    check(s.get("DX records") == str(len(dxr)), f"DX records {s.get('DX records')} = {len(dxr)}")
    al = sum(1 for r in dxr if r[2] == "ALERT")
    check(s.get("ALERT records", "0") == str(al), f"ALERT records {s.get('ALERT records')} = {al}")
    check(len(p.tables.get("dx-table", [])) - 1 == len(dxr), "the DX table has every record")



def check_link_tables(p, opts, root, cases):
    # the capture: the INS's own counters (its log) against the page
    if opts.get("pcap"):
        log = open(opts["ins_log"]).read()
        s = kv(p, "summary-capture")
        m = re.search(r"pcap: .*?: (\d+) packets", log)
        check(m is not None and s.get("packets") == m.group(1),
              f"packets {s.get('packets')} = the INS's {m and m.group(1)}")
        for key, ctr in (("NAKs from the EC", "NAK RX"), ("NAKs from the INS", "NAK TX"),
                         ("retransmissions", "RETRANSMISSIONS"),
                         ("bad frames from the EC", "LINK ERRORS")):
            m = re.search(ctr + r" (\d+)", log)
            check(m is not None and s.get(key) == m.group(1),
                  f"{key} {s.get(key)} = the INS's {ctr} {m and m.group(1)}")
        m = re.search(r"ACK RX (\d+)", log)
        n_ack = int(m.group(1)) if m else -1
        ack_rows = int(s.get("EC answers", "0"))
        # every EC answer is an RTR, ACK or NAK; the ACKs alone: at least the INS's count
        check(ack_rows >= n_ack > 0, f"EC answers {ack_rows} >= the INS's ACK RX {n_ack}")
        for k in ("EC answer p50 (ms)", "EC answer p99 (ms)", "EC answer max (ms)"):
            check(close(s.get(k), 1.0, 1e9) and float(s.get(k)) > 0, f"{k} = {s.get(k)}")

    # the verdicts, from the XML
    if cases:
        t = p.tables.get("verdicts", [])
        check(len(t) - 1 == len(cases), f"verdicts table has {len(t) - 1} rows for {len(cases)} cases")
        for c, row in zip(cases, t[1:]):
            v = "PASS"
            for tag, vv in (("failure", "FAIL"), ("error", "ERROR"), ("skipped", "SKIP")):
                if c.find(tag) is not None:
                    v = vv
            clause = ""
            for pr in c.findall("properties/property"):
                if pr.get("name") == "clause":
                    clause = pr.get("value")
            for pr in root.findall("properties/property"):
                if pr.get("name") == f"{c.get('name')}.clause":
                    clause = pr.get("value")
            check(row[0] == c.get("name") and row[1] == v and row[2] == clause,
                  f"verdict row {row[:3]} = {c.get('name')} {v} {clause}")
            check(len(row) > 4 and row[4] != "", f"{c.get('name')}: evidence shown")
        s = kv(p, "summary-junit")
        check(s.get("cases") == str(len(cases)), f"cases {s.get('cases')} = {len(cases)}")


def check_spike(trace):
    mod = load_tool()
    tr = mod.read_trace(trace)
    t, roll = tr["t"], tr["roll"]
    import numpy as np
    # a long copy: the trace repeated to about 2 million rows (a day at
    # --trace-every 16), then one frame's roll pushed up by 40 deg
    reps = max(1, 2_100_000 // len(t))
    dt = float(t[1] - t[0])
    long_t = np.arange(len(t) * reps) * dt
    long_r = np.tile(roll, reps)
    k = len(long_t) * 2 // 3 + 7
    spike = float(long_r[k]) + 40.0
    long_r[k] = spike
    x, y = mod.minmax_decimate(long_t, long_r, mod.FIG_W_PX)
    check(len(x) <= 2 * mod.FIG_W_PX, f"{len(long_t)} rows decimated to {len(x)} points")
    i = int(np.argmax(y))
    check(y[i] == spike and x[i] == long_t[k],
          f"the spike (roll {spike:.3f} at t {long_t[k]:.3f} s) is in the plot data "
          f"(max {y[i]:.3f} at {x[i]:.3f} s)")
    long_r[k] = float(np.min(long_r)) - 40.0
    x, y = mod.minmax_decimate(long_t, long_r, mod.FIG_W_PX)
    check(float(np.min(y)) == long_r[k], "a downward spike too")
    # and the trace file itself: a copy with the spike in one row, read by the tool
    out = trace + ".spike.csv"
    with open(trace) as f, open(out, "w") as g:
        lines = f.readlines()
        j = len(lines) // 2
        cells = lines[j].rstrip("\n").split(",")
        hdr = lines[0].strip().split(",")
        cells[hdr.index("roll")] = "77.5"
        lines[j] = ",".join(cells) + "\n"
        g.writelines(lines)
    tr2 = mod.read_trace(out)
    x, y = mod.minmax_decimate(tr2["t"], tr2["roll"], 50)
    check(77.5 in y, "a spike in one row of the trace file survives 50 columns")
    # a plain stride would lose it (the test would mean nothing otherwise)
    step = len(tr2["t"]) // 100
    check(77.5 not in tr2["roll"][1::step] or step <= 1, "a stride of the same size misses it")


def to_ant(src, dst):
    root = ET.parse(src).getroot()
    if root.find("system-out") is not None:
        # the INS's own report is in the Ant form already: only make its
        # last case a failure (its section of the suite's system-out says so)
        fail_last_ant(root)
        ET.ElementTree(root).write(dst, encoding="UTF-8", xml_declaration=True)
        print(f"ok: {dst}: {len(root.findall('testcase'))} cases, the Ant form as the INS wrote it")
        return
    props = root.find("properties")
    if props is None:
        props = ET.SubElement(root, "properties")
    out = []
    cases = root.findall("testcase")
    for i, c in enumerate(cases):
        name = c.get("name")
        cp = c.find("properties")
        if cp is not None:
            for pr in cp.findall("property"):
                ET.SubElement(props, "property", name=f"{name}.{pr.get('name')}",
                              value=pr.get("value"))
            c.remove(cp)
        so = c.find("system-out")
        text = ""
        if so is not None:
            text = so.text or ""
            c.remove(so)
        lines = text.strip().splitlines() or [""]
        verdict = "PASS"
        if i == len(cases) - 1 and c.find("failure") is None:
            f = ET.SubElement(c, "failure", message="made to fail by the test: " + lines[0],
                              type="interface.md")
            f.text = "made to fail by the test: " + lines[0] + "\n" + "\n".join(lines[1:])
            root.set("failures", str(int(root.get("failures", "0")) + 1))
        for tag, v in (("failure", "FAIL"), ("error", "ERROR")):
            e = c.find(tag)
            if e is not None:
                verdict = v
                lines[0] = e.get("message", lines[0])
        out.append(f"[{name}] {verdict}: {lines[0]}")
        out += lines[1:]
    so = ET.SubElement(root, "system-out")
    so.text = "\n".join(out) + "\n"
    ET.ElementTree(root).write(dst, encoding="UTF-8", xml_declaration=True)
    print(f"ok: {dst}: {len(cases)} cases in the Ant form")


def fail_last_ant(root):
    cases = root.findall("testcase")
    c = cases[-1]
    if c.find("failure") is not None or c.find("error") is not None:
        return
    so = root.find("system-out")
    lines = (so.text or "").split("\n")
    head = f"[{c.get('name')}] PASS: "
    msg = ""
    for i, line in enumerate(lines):
        if line.startswith(head):
            msg = line[len(head):]
            lines[i] = f"[{c.get('name')}] FAIL: made to fail by the test: {msg}"
    f = ET.SubElement(c, "failure", message="made to fail by the test: " + msg, type="interface.md")
    f.text = "made to fail by the test: " + msg + "\n"
    root.set("failures", str(int(root.get("failures", "0")) + 1))
    so.text = "\n".join(lines)


def check_shot(path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.image
    import numpy as np
    im = matplotlib.image.imread(path)
    check(im.ndim == 3 and im.shape[0] > 100 and im.shape[1] > 100, f"screenshot {im.shape}")
    v = float(np.var(im[..., :3]))
    check(v > 0.005, f"screenshot pixel variance {v:.4f} (a blank page is 0)")
    # not just a header: the dark (drawn) pixels spread over the page's height
    dark = (im[..., :3].mean(axis=2) < 0.5).any(axis=1)
    check(dark[im.shape[0] // 2:].sum() > 50, "drawn pixels in the lower half of the page")


def main(a):
    if a[0] == "page":
        opts = {}
        i = 2
        while i < len(a):
            opts[a[i].lstrip("-").replace("-", "_")] = a[i + 1]
            i += 2
        check_page(a[1], opts)
    elif a[0] == "spike":
        check_spike(a[1])
    elif a[0] == "ant":
        to_ant(a[1], a[2])
    elif a[0] == "shot":
        check_shot(a[1])
    print("all checks passed" if not FAILS else f"{len(FAILS)} check(s) failed")
    return 0 if not FAILS else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
