#!/usr/bin/env python3
"""control_ectest_drive.py - the harness side of tests/e2e/control_ectest.sh
(not a test itself): drives a running `ins --control` with an EC attached
through tools/python/insctl.py and prints what it saw, one fact a line,
for the shell test to judge.

  control_ectest_drive.py ADDRESS good|faulty

good: waits for the link ENABLED; checks the refusals (no run going to
stop, a JUnit name that is a path, a second run while one is going);
runs enable,rtr_ack,nak_count,conduct with JUNIT good.xml; runs rtr_ack
again (good2.xml); starts "all" and stops it (EC TEST STOP); QUIT.
faulty: waits until the EC has NAKed a valid message (its fault began),
runs enable,rtr_ack,conduct with JUNIT bad.xml; QUIT.

Lines: "reply: ...", "refused: LINE: ERROR", "case: RUN NAME VERDICT
MESSAGE", "done: RUN VERDICT run=N failed=N errors=N junit=NAME",
"frames: BEFORE AFTER" (the INS kept running after a run).
"""

import sys
import time

from insctl import Client, CtlError


def refused(c, line):
    try:
        r = c.request(line)
        print("accepted: %s: %s" % (line, r))
    except CtlError as e:
        print("refused: %s: %s" % (line, (e.reply or {}).get("error", e)))


def one_run(c, spec, junit, **settings):
    r = c.ec_test(spec, junit=junit, **settings)
    print("reply: run_id=%s cases=%s junit=%s frame=%s" %
          (r["run_id"], r["cases"], r.get("junit"), r["frame"]))
    return r


def collect(c, r, timeout=240):
    done, cases = c.wait_ec_test(r["run_id"], timeout=timeout)
    for name, ev in cases.items():
        print("case: %s %s %s %s" % (done["run_id"], name, ev["verdict"], ev["message"]))
    print("done: %s %s run=%s failed=%s errors=%s junit=%s%s" %
          (done["run_id"], done["verdict"], done["run"], done["failed"], done["errors"],
           done.get("junit", "-"),
           (" junit_error=" + done["junit_error"]) if "junit_error" in done else ""))
    return done


def frames_go_on(c):
    a = c.status()["frame"]
    time.sleep(0.5)
    b = c.status()["frame"]
    print("frames: %d %d" % (a, b))


def good(c):
    c.wait_state(lambda s: s["link"] == "ENABLED", timeout=20)
    refused(c, "EC TEST STOP")
    refused(c, "EC TEST all JUNIT ../good.xml")
    refused(c, "EC TEST all JUNIT good.pty")        # the INS's pty: a symbolic link
    c.command("DX ON rec1.csv")
    refused(c, "EC TEST all JUNIT rec1.csv")        # the recording
    refused(c, "EC TEST nosuch")
    r = one_run(c, "enable,rtr_ack,nak_count,conduct", "good.xml", repeat=3, wait=20)
    refused(c, "EC TEST all")
    collect(c, r)
    frames_go_on(c)
    collect(c, one_run(c, "rtr_ack", "good2.xml"))
    r = one_run(c, "all", None)
    time.sleep(1.0)
    s = c.ec_test_stop()
    print("reply: stop run_id=%s" % s["run_id"])
    collect(c, r, timeout=30)
    frames_go_on(c)


def faulty(c):
    c.wait_state(lambda s: s["counters"]["NAK RX"] >= 1, timeout=40)
    collect(c, one_run(c, "enable,rtr_ack,conduct", "bad.xml", wait=20))
    frames_go_on(c)


def main(argv):
    c = Client(argv[1], timeout=60)
    {"good": good, "faulty": faulty}[argv[2]](c)
    c.request("QUIT")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
