#!/usr/bin/env python3
"""tools/misra_check.py - judge cppcheck's MISRA C:2012 findings against the
compliance record (docs/misra.md); run by tools/misra.sh.

  misra_check.py [--print-open] FINDINGS DEVIATIONS OPEN

--print-open prints, instead of the table, what tools/misra-open.txt would
be for the findings that no deviation covers (to lower it after fixes;
docs/misra.md, "Open findings").

FINDINGS    cppcheck's output, one "file:line:col: severity: id: text" per line
DEVIATIONS  tools/misra-deviations.txt: "ID RULE FILES [/REGEX/]" per line;
            a finding of RULE in a file matching the glob FILES (fnmatch, ','
            separates several) is covered by deviation ID if the source line
            it points at matches REGEX (when given). Every ID is explained in
            docs/misra.md, "Deviations".
OPEN        tools/misra-open.txt: "RULE FILE COUNT" per line, findings that
            are neither fixed nor deviated yet (docs/misra.md, "Open"): up to
            COUNT findings of RULE in FILE are covered.

Prints the summary table (rule, category, findings, deviated, open, new)
and every new finding; exits 1 if there is one, or if a deviation id has
no entry in docs/misra.md.
"""
import collections
import fnmatch
import os
import re
import sys

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))

# MISRA C:2012 (with Amendments 1 and 2) categories; every rule not listed
# is Required.
MANDATORY = {"9.1", "12.5", "13.6", "17.3", "17.4", "17.6", "19.1", "21.13", "21.17",
             "21.18", "21.19", "21.20", "22.2", "22.4", "22.5", "22.6"}
ADVISORY = {"1.2", "2.3", "2.4", "2.5", "2.6", "2.7", "4.2", "5.9", "8.7", "8.9", "8.11",
            "8.13", "10.5", "11.4", "11.5", "12.1", "12.3", "12.4", "13.3", "13.4", "15.1",
            "15.4", "15.5", "17.5", "17.8", "18.4", "18.5", "19.2", "20.1", "20.5", "20.10",
            "21.12"}

LINE = re.compile(r"^(?P<file>[^:]+):(?P<line>\d+):(?P<col>\d+): (?P<sev>\w+): "
                  r"(?P<id>[A-Za-z0-9_.-]+): ?(?P<text>.*)$")


# the rules of MISRA C:2012 with Amendments 1 and 2: (chapter, last rule)
CHAPTERS = [(1, 4), (2, 7), (3, 2), (4, 2), (5, 9), (6, 2), (7, 4), (8, 14), (9, 5), (10, 8),
            (11, 9), (12, 5), (13, 6), (14, 4), (15, 7), (16, 7), (17, 8), (18, 8), (19, 2),
            (20, 14), (21, 21), (22, 10)]


def rule_texts():
    """A rule-texts file for the addon: number and category only (the rules'
    own words are the MISRA document's); it makes every finding's message
    name its rule, so that cppcheck does not merge two rules' findings at
    one place."""
    out = ["Appendix A Summary of guidelines", ""]
    for ch, last in CHAPTERS:
        for k in range(1, last + 1):
            r = f"{ch}.{k}"
            out += [f"Rule {r} {category(r)}", f"MISRA C:2012 rule {r} ({category(r)})", ""]
    out.append("Appendix B")
    return "\n".join(out) + "\n"


def category(rule):
    if not re.match(r"^\d+\.\d+$", rule):
        return "cppcheck"
    if rule in MANDATORY:
        return "Mandatory"
    return "Advisory" if rule in ADVISORY else "Required"


def rule_key(rule):
    m = re.match(r"^(\d+)\.(\d+)$", rule)
    return (0, int(m.group(1)), int(m.group(2)), "") if m else (1, 0, 0, rule)


def read_record(path):
    rows = []
    for n, raw in enumerate(open(path), 1):
        s = "" if raw.lstrip().startswith("#") else raw.strip()
        if s:
            rows.append((n, s))
    return rows


STREAMS = re.compile(r"\b(FILE|fopen|fclose|fread|fwrite|fgets|fputs|fputc|fprintf|printf|"
                     r"puts|putchar|getchar|scanf|sscanf|fscanf|perror|fflush|stdin|stdout|"
                     r"stderr|vprintf|vfprintf)\b")


def stdio_streams(devs):
    """R-21.6 holds only while the files it names use no stream of
    <stdio.h>, only its buffer formatters: check that, comments and string
    literals left out."""
    bad = []
    for d in devs:
        if d[1] != "21.6":
            continue
        for g in d[2]:
            p = os.path.join(ROOT, g)
            if not os.path.isfile(p):
                continue
            text = open(p, errors="replace").read()
            text = re.sub(r"/\*.*?\*/", lambda m: re.sub(r"[^\n]", " ", m.group(0)), text, flags=re.S)
            text = re.sub(r'"(\\.|[^"\\\n])*"', '""', text)
            for n, line in enumerate(text.split("\n"), 1):
                m = STREAMS.search(line)
                if m:
                    bad.append(f"{g}:{n}:1: 21.6 ({d[0]} allows the buffer formatters only): {m.group(1)}")
    return bad


def main():
    args = sys.argv[1:]
    if args == ["--rule-texts"]:
        sys.stdout.write(rule_texts())
        return 0
    print_open = bool(args) and args[0] == "--print-open"
    if print_open:
        args = args[1:]
    findings_path, dev_path, open_path = args[:3]
    devs = []
    for n, s in read_record(dev_path):
        m = re.match(r"^(\S+)\s+(\S+)\s+(\S+)(?:\s+/(.*)/)?$", s)
        if not m:
            sys.exit(f"misra: {dev_path}:{n}: bad line: {s}")
        devs.append((m.group(1), m.group(2), m.group(3).split(","),
                     re.compile(m.group(4)) if m.group(4) else None))
    doc = open(os.path.join(ROOT, "docs", "misra.md")).read()
    bad = sorted({d[0] for d in devs if f"**{d[0]}**" not in doc})
    opened = collections.Counter()
    for n, s in read_record(open_path):
        p = s.split()
        if len(p) != 3 or not p[2].isdigit():
            sys.exit(f"misra: {open_path}:{n}: bad line: {s}")
        opened[(p[0], p[1])] += int(p[2])

    seen = set()
    found = collections.Counter()
    deviated = collections.Counter()
    used = collections.Counter()
    inopen = collections.Counter()
    new = []
    src_cache = {}
    for raw in open(findings_path):
        m = LINE.match(raw.rstrip("\n"))
        if not m:
            continue
        f, ln, rid = os.path.normpath(m.group("file")), int(m.group("line")), m.group("id")
        rule = rid[len("misra-c2012-"):] if rid.startswith("misra-c2012-") else rid
        key = (f, ln, m.group("col"), rule)
        if key in seen:
            continue
        seen.add(key)
        found[rule] += 1
        if f not in src_cache:
            try:
                src_cache[f] = open(os.path.join(ROOT, f), errors="replace").read().split("\n")
            except OSError:
                src_cache[f] = []
        text = src_cache[f][ln - 1] if 0 < ln <= len(src_cache[f]) else ""
        dev = next((d for d in devs if d[1] == rule and any(fnmatch.fnmatch(f, g) for g in d[2])
                    and (d[3] is None or d[3].search(text))), None)
        if dev:
            deviated[rule] += 1
            used[dev[0]] += 1
        elif print_open or inopen[(rule, f)] < opened[(rule, f)]:
            inopen[(rule, f)] += 1
        else:
            new.append(f"{f}:{ln}:{m.group('col')}: {rid}: {text.strip()}")

    if print_open:
        for (r, f), v in sorted(inopen.items(), key=lambda kv: (rule_key(kv[0][0]), kv[0][1])):
            print(f"{r:<8} {f:<36} {v}")
        return 0
    print(f"{'rule':<18} {'category':<10} {'findings':>8} {'deviated':>8} {'open':>6} {'new':>5}")
    rules = sorted(set(found) | {r for r, _ in opened}, key=rule_key)
    tot = [0, 0, 0, 0]
    for r in rules:
        o = sum(v for (rr, _), v in inopen.items() if rr == r)
        nw = found[r] - deviated[r] - o
        print(f"{r:<18} {category(r):<10} {found[r]:>8} {deviated[r]:>8} {o:>6} {nw:>5}")
        for i, v in enumerate((found[r], deviated[r], o, nw)):
            tot[i] += v
    print(f"{'total':<18} {'':<10} {tot[0]:>8} {tot[1]:>8} {tot[2]:>6} {tot[3]:>5}")
    by_cat = collections.Counter()
    for r in rules:
        o = sum(v for (rr, _), v in inopen.items() if rr == r)
        by_cat[category(r)] += o
    print("open (recorded, not yet fixed): " +
          ", ".join(f"{c} {by_cat[c]}" for c in ("Mandatory", "Required", "Advisory", "cppcheck")))
    slack = sorted((r, f, opened[(r, f)] - inopen[(r, f)]) for (r, f) in opened
                   if opened[(r, f)] > inopen[(r, f)])
    for r, f, k in slack:
        print(f"misra: note: {k} fewer {r} in {f} than tools/misra-open.txt records: lower it")
    for d in sorted({d[0] for d in devs} - set(used)):
        print(f"misra: note: deviation {d} covers nothing now")
    for d in bad:
        print(f"misra: deviation {d} has no entry (**{d}**) in docs/misra.md")
    for s in stdio_streams(devs):
        new.append(s)
    for s in new:
        print("misra: NEW " + s)
    if new or bad:
        print(f"misra: FAIL: {len(new)} findings not covered by docs/misra.md")
        return 1
    print("misra: OK: every finding is fixed, deviated or recorded open")
    return 0


if __name__ == "__main__":
    sys.exit(main())
