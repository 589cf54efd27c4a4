#!/usr/bin/env python3
"""ectest_junit.py - read the JUnit report of `ins --ec-test` with
xml.etree and check it (used by tests/e2e/ectest_*.sh, not a test itself).

  ectest_junit.py REPORT [--cases N] [--fail NAME,NAME] [--evidence TEXT]...
                         [--held-ok N] [--stalled-ok N]

Checks that REPORT validates against the Ant JUnit schema
(tests/junit/ant-junit.xsd, with xmllint), that it is a JUnit document (one <testsuite> with integer
tests/failures/errors/skipped and a time; one <testcase> per case with
classname, name and time; <failure>/<error> with a message), that the
counts in the testsuite agree with its testcases, that exactly the cases
--fail names failed (none when it is not given) and none was an error,
and that each --evidence TEXT occurs in the failure text of a failed case
("CASE: TEXT": of that case). With --held-ok N, up to N errors that the INS
reports as not judged because the host held it up when the EC's answers
were due are allowed (noted). With --transit (ecsim saw deadlines missed
in transit), a failure of rtr_ack, periods or conduct that a few such
misses account for is noted instead. With --stalled-ok N, up to N failures
(of cases not named by --fail) during which the INS says the host held it
up for at least two T_RESP (20.48 ms: no response time of the EC can be
judged then) are noted instead. The "held:" line counts the cases so let
pass.
Prints one line per check ("ok: ..." or "FAIL: ...", "FAIL (timing): ..."
for a failure that only time explains: cases that failed on a deadline or
a period, or that the INS marked as run while the host held it up, or
could not judge for it) and, last, the lines "timing: N" and "functional:
N" (how many checks failed of each kind: tests/common/retry.bash retries
only the first, and only on a measured stall) and "stalled: N" - how many non-passing cases the INS marked as run while the
host held it up (the caller's reason to retry). Exit 0 when every check
passed, 1 otherwise.
"""
import os
import re
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

SCHEMA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "junit", "ant-junit.xsd")

STALL_MARK = "[the host held the INS up"
STALL_MS_RE = re.compile(r"\[the host held the INS up ([0-9.]+) ms")
STALL_OK_MS = 2 * 10.24     # two T_RESP
NOT_JUDGED = "not judged: the host held the INS up"
# conduct's lines of the EC's answers that came late or not at all: what a
# deadline missed in transit makes of a good EC
TIMING_DUTIES = ("EC Response Timeout: ", "RTR to the INS's SOM or SOTM later than T_RESP",
                 "ACK or NAK to the INS's EOM later than T_RESP")


def transit_explains(name, text, misses):
    """The failure of a deadline-bound case that a few deadlines missed in
    transit (seen by ecsim) account for, as docs/ecsim.md's check_recovered
    lets the link tests: a few transfers of many (the link stayed up), or
    protocol errors only (answers that came late)."""
    first = text.split("\n")[0]
    if name in ("rtr_ack", "periods"):
        m = re.match(r"(\d+) of (\d+) transfers not answered", first)
        if m and int(m.group(1)) * 20 <= int(m.group(2)):
            return f"{m.group(1)} of {m.group(2)} transfers (at most 5%)"
    if name == "conduct":
        # the counts (not the transfers shown in full under them, "- " and
        # indented lines): protocol errors, and the EC's answers that did not
        # come in time (the duties judged over the whole run)
        lines = [l for l in text.split("\n")[1:]
                 if l.strip() and not l.startswith(("- ", "  "))]
        pe = late = 0
        for l in lines:
            if l.startswith("protocol errors (2, 4.7): "):
                pe += int(l.rsplit(": ", 1)[1])
            elif l.startswith(TIMING_DUTIES):
                late += int(l.rsplit(": ", 1)[1])
            else:
                return None
        # check_recovered: a late answer or two a miss (three here: RTR,
        # the words' answer and the retransmission's)
        if lines and pe <= 3 * misses + 2 and late <= misses:
            return (f"{pe} protocol errors and {late} answers not in time only, at most 3 "
                    f"and 1 for each of the {misses} transfers missed (answers the INS read "
                    "after its T_RESP)")
    return None


def timing_only(name, text, msg):
    """The failure of a case that time alone explains: the INS marked the
    case as run while the host held it up, or it is a deadline-bound case
    whose failure counts only answers that came late or not at all (no
    count of words, NAKs or validity)."""
    if STALL_MARK in msg:
        return True
    first = text.split("\n")[0]
    if name in ("rtr_ack", "periods"):
        return re.match(r"\d+ of \d+ transfers not answered", first) is not None
    if name == "conduct":
        lines = [l for l in text.split("\n")[1:]
                 if l.strip() and not l.startswith(("- ", "  "))]
        return bool(lines) and all(l.startswith(("protocol errors (2, 4.7): ",) + TIMING_DUTIES)
                                   for l in lines)
    return False


def main(argv):
    path = argv[1]
    want_cases = None
    held_ok = 0
    stalled_ok = 0
    transit = False
    want_fail = set()
    evidence = []
    i = 2
    while i < len(argv):
        a = argv[i]
        if a == "--cases":
            want_cases = int(argv[i + 1])
            i += 2
        elif a == "--fail":
            want_fail = {x for x in argv[i + 1].split(",") if x}
            i += 2
        elif a == "--transit":
            transit = True
            i += 1
        elif a == "--held-ok":
            held_ok = int(argv[i + 1])
            i += 2
        elif a == "--stalled-ok":
            stalled_ok = int(argv[i + 1])
            i += 2
        elif a == "--evidence":
            evidence.append(argv[i + 1])
            i += 2
        else:
            print(f"usage error: {a}")
            return 2
    fails = 0
    tfails = 0

    def check(ok, what, timing=False):
        nonlocal fails, tfails
        print(("ok: " if ok else ("FAIL (timing): " if timing else "FAIL: ")) + what)
        if not ok:
            fails += 1
            tfails += 1 if timing else 0

    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as e:
        print(f"FAIL: {path} is not XML: {e}")
        print("stalled: 0")
        return 1
    if shutil.which("xmllint"):
        r = subprocess.run(["xmllint", "--noout", "--schema", SCHEMA, path],
                           capture_output=True, text=True, check=False)
        check(r.returncode == 0, "valid against the Ant JUnit schema (xmllint): " +
              (r.stderr.strip().splitlines() or ["ok"])[-1])
    else:
        check(False, "xmllint (libxml2-utils) to validate the report: not found")
    check(root.tag == "testsuite", f"the root element is <testsuite> ({root.tag})")
    attrs = {}
    for k in ("tests", "failures", "errors", "skipped"):
        try:
            attrs[k] = int(root.get(k))
        except (TypeError, ValueError):
            attrs[k] = None
        check(attrs[k] is not None, f"testsuite {k}={root.get(k)} is a whole number")
    try:
        float(root.get("time"))
        check(True, f"testsuite time={root.get('time')} s")
    except (TypeError, ValueError):
        check(False, f"testsuite time={root.get('time')} is a number")
    cases = root.findall("testcase")
    failed, errored, stalled = set(), set(), 0
    texts = {}
    msgs = {}
    for c in cases:
        name = c.get("name")
        ok = name is not None and c.get("classname") is not None
        try:
            float(c.get("time"))
        except (TypeError, ValueError):
            ok = False
        check(ok, f"testcase {name}: classname, name and time")
        for tag, into in (("failure", failed), ("error", errored)):
            el = c.find(tag)
            if el is not None:
                into.add(name)
                msg = el.get("message") or ""
                check(msg != "", f"testcase {name}: <{tag}> has a message")
                texts[name] = el.text or msg
                msgs[name] = msg
                if STALL_MARK in msg:
                    stalled += 1
        so = root.find("system-out")
        check(so is not None and f"[{name}] " in (so.text or ""),
              f"testcase {name}: its figures in the suite's <system-out>")
    check(attrs["tests"] == len(cases), f"tests={attrs['tests']} = {len(cases)} testcases")
    check(attrs["failures"] == len(failed), f"failures={attrs['failures']} = {len(failed)} "
          "testcases with <failure>")
    check(attrs["errors"] == len(errored), f"errors={attrs['errors']} = {len(errored)} "
          "testcases with <error>")
    if want_cases is not None:
        check(len(cases) == want_cases, f"{len(cases)} cases run, want {want_cases}")
    held = {n for n in errored if NOT_JUDGED in texts.get(n, "")}
    let_pass = 0
    if held and len(held) <= held_ok:
        print(f"note: {len(held)} case(s) not judged: the host held the INS up when the EC's "
              "answers were due: {" + ",".join(sorted(held)) + "}")
        errored = errored - held
        let_pass += len(held)
    if transit:
        # the transfers the deadline cases show as missed
        misses = sum(1 for n in ("rtr_ack", "periods") for line in texts.get(n, "").split("\n")
                     if line.startswith("- "))
        for n in sorted(failed - want_fail):
            why = transit_explains(n, texts.get(n, ""), misses)
            if why:
                print(f"note: {n} failed, as deadlines missed in transit make it: {why}")
                failed = failed - {n}
                let_pass += 1
    if stalled_ok > 0:
        held_up = []
        for n in sorted(failed - want_fail):
            m = STALL_MS_RE.search(msgs.get(n, ""))
            if m and float(m.group(1)) >= STALL_OK_MS:
                held_up.append((n, m.group(1)))
        if held_up and len(held_up) <= stalled_ok:
            for n, ms in held_up:
                print(f"note: {n} failed while the host held the INS up {ms} ms "
                      f"(>= {STALL_OK_MS:.2f} ms, two T_RESP): not judged")
                failed = failed - {n}
                let_pass += 1
    # a case the EC should have failed and passed is never a matter of time;
    # an extra failure is when only time explains it
    extra = failed - want_fail
    check(failed == want_fail, "failed cases: {" + ",".join(sorted(failed)) + "}, want {" +
          ",".join(sorted(want_fail)) + "}",
          timing=not (want_fail - failed) and all(
              timing_only(n, texts.get(n, ""), msgs.get(n, "")) for n in extra))
    check(not errored, "cases that could not judge (errors): {" + ",".join(sorted(errored)) +
          "}", timing=all(NOT_JUDGED in texts.get(n, "") for n in errored))
    for ev in evidence:
        # "CASE: TEXT" looks in that case's failure only, else in any
        case, sep, text = ev.partition(": ")
        names = {c.get("name") for c in cases}
        if sep and case in names:
            ok = text in texts.get(case, "")
            check(ok, f"evidence '{text}' in the failure of {case}")
            continue
        where = [n for n in sorted(failed) if ev in texts.get(n, "")]
        check(bool(where), f"evidence '{ev}' in the failure of " +
              (",".join(where) if where else "no failed case"))
    for n in sorted(failed | errored):
        first = texts.get(n, "").split("\n")[0]
        print(f"  {n}: {first}")
    print(f"timing: {tfails}")
    print(f"functional: {fails - tfails}")
    print(f"stalled: {stalled}")
    print(f"held: {let_pass}")
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
