#!/usr/bin/env python3
"""ectest_junit.py - read the JUnit report of `ins --ec-test` with
xml.etree and check it (used by tests/e2e/ectest_*.sh, not a test itself).

  ectest_junit.py REPORT [--cases N] [--fail NAME,NAME] [--evidence TEXT]...
                         [--held-ok N]

Checks that REPORT is a JUnit document (one <testsuite> with integer
tests/failures/errors/skipped and a time; one <testcase> per case with
classname, name and time; <failure>/<error> with a message), that the
counts in the testsuite agree with its testcases, that exactly the cases
--fail names failed (none when it is not given) and none was an error,
and that each --evidence TEXT occurs in the failure text of a failed case
("CASE: TEXT": of that case). With --held-ok N, up to N errors that the INS
reports as not judged because the host held it up when the EC's answers
were due are allowed (noted, and counted on the "held:" line).
Prints one line per check ("ok: ..." or "FAIL: ...") and, last, the line
"stalled: N" - how many non-passing cases the INS marked as run while the
host held it up (the caller's reason to retry). Exit 0 when every check
passed, 1 otherwise.
"""
import sys
import xml.etree.ElementTree as ET

STALL_MARK = "[the host held the INS up"
NOT_JUDGED = "not judged: the host held the INS up"


def main(argv):
    path = argv[1]
    want_cases = None
    held_ok = 0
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
        elif a == "--held-ok":
            held_ok = int(argv[i + 1])
            i += 2
        elif a == "--evidence":
            evidence.append(argv[i + 1])
            i += 2
        else:
            print(f"usage error: {a}")
            return 2
    fails = 0

    def check(ok, what):
        nonlocal fails
        print(("ok: " if ok else "FAIL: ") + what)
        if not ok:
            fails += 1

    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as e:
        print(f"FAIL: {path} is not XML: {e}")
        print("stalled: 0")
        return 1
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
                texts[name] = (el.text or "") + msg
                if STALL_MARK in msg:
                    stalled += 1
        so = c.find("system-out")
        check(so is not None, f"testcase {name}: <system-out> with the figures")
    check(attrs["tests"] == len(cases), f"tests={attrs['tests']} = {len(cases)} testcases")
    check(attrs["failures"] == len(failed), f"failures={attrs['failures']} = {len(failed)} "
          "testcases with <failure>")
    check(attrs["errors"] == len(errored), f"errors={attrs['errors']} = {len(errored)} "
          "testcases with <error>")
    if want_cases is not None:
        check(len(cases) == want_cases, f"{len(cases)} cases run, want {want_cases}")
    check(failed == want_fail, "failed cases: {" + ",".join(sorted(failed)) + "}, want {" +
          ",".join(sorted(want_fail)) + "}")
    held = {n for n in errored if NOT_JUDGED in texts.get(n, "")}
    if held and len(held) <= held_ok:
        print(f"note: {len(held)} case(s) not judged: the host held the INS up when the EC's "
              "answers were due: {" + ",".join(sorted(held)) + "}")
        errored = errored - held
    check(not errored, "cases that could not judge (errors): {" + ",".join(sorted(errored)) +
          "}")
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
    print(f"stalled: {stalled}")
    print(f"held: {len(held) if held and len(held) <= held_ok else 0}")
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
