"""control_flood_test.py - the control port under a flood (docs/reliability.md,
"Control port"): while one client sends garbage as fast as it can and
another never reads what it asked for, a third watches and drives the INS.
The watcher loses no event, every one of its lines is answered in order,
the client that does not read is dropped, and the INS's own frame
statistics show no slip. Run by tests/e2e/control_pytest.sh."""

import os
import random
import re
import socket
import sys
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "tools", "python"))
from conftest import ins, ins_run  # noqa: E402,F401  (the fixtures)

N_LINES = 100
FLOOD_S = 4.0


def garbage_lines(rng):
    """Random bytes: binary lines, over-long lines, broken queries."""
    kinds = [
        lambda: bytes(rng.randrange(256) for _ in range(rng.randrange(1, 300))).replace(b"\n", b"")
        + b"\n",
        lambda: b"?" + bytes(rng.randrange(32, 127) for _ in range(rng.randrange(0, 60))) + b"\n",
        lambda: b"x" * rng.randrange(257, 9000) + b"\n",
        lambda: b"?WATCH={" + b'"alert":' * rng.randrange(1, 40) + b"\n",
        lambda: b"STEP " + str(rng.randrange(-5, 10**12)).encode() + b"\n",
    ]
    while True:
        yield rng.choice(kinds)()


_GARBAGE = []


def garbage():
    """4 MB of garbage lines, made once before any INS starts: making them
    while it runs would load the 2-CPU host the timing check runs on."""
    if not _GARBAGE:
        gen, n = garbage_lines(random.Random(22)), 0
        while n < 4 * 1024 * 1024:
            _GARBAGE.append(next(gen))
            n += len(_GARBAGE[-1])
    return _GARBAGE


def flood(path, stop, sent):
    """Garbage, reading (and discarding) what comes back so as not to be dropped."""
    s = socket.socket(socket.AF_UNIX)
    s.connect(path)
    s.setblocking(False)
    pending = b""
    lines = iter(garbage())
    while not stop.is_set():
        try:
            while True:
                if not s.recv(65536):
                    return
        except BlockingIOError:
            pass
        if not pending:
            pending = next(lines, b"")
            if not pending:
                break                       # all 4 MB sent
        try:
            n = s.send(pending)
            sent[0] += n
            pending = pending[n:]
        except BlockingIOError:
            time.sleep(0.001)
    s.close()


def timer_stats(err):
    m = re.search(r"^timer: released (\d+), run (\d+), slips (\d+), skipped (\d+)", err, re.M)
    assert m, err[-2000:]
    return [int(x) for x in m.groups()]


def one_run(ins, ins_run, attempt):
    garbage()
    name = "flood%d" % attempt
    watcher = ins(name=name)
    path = str(ins_run.dir / ("%s.ctl" % name))
    assert watcher.watch(alert=True)["watch"]["alert"]
    # a client that asks and never reads: dropped when its queue fills
    mute = socket.socket(socket.AF_UNIX)
    mute.connect(path)
    mute.setblocking(False)
    stop, sent = threading.Event(), [0]
    t = threading.Thread(target=flood, args=(path, stop, sent))
    t.start()
    t0 = time.monotonic()
    try:
        for i in range(N_LINES):
            r = watcher.request("SHOW NOPE%d" % i, check=False)
            assert r["ok"] is False and r["line"] == "SHOW NOPE%d" % i
            assert r["error"] == "Invalid Show Parameter Request"
            try:
                mute.send(b"?VERSION\n" * 256)
            except (BlockingIOError, BrokenPipeError, ConnectionResetError):
                pass
        while time.monotonic() - t0 < FLOOD_S:
            try:
                mute.send(b"?VERSION\n" * 256)
            except (BlockingIOError, BrokenPipeError, ConnectionResetError):
                pass
            time.sleep(0.01)
    finally:
        stop.set()
        t.join()
    # every alert of the watcher's lines, once each, in order
    seen = []
    while len(seen) < N_LINES:
        ev = watcher.wait_alert("Invalid Show Parameter Request", timeout=10)
        m = re.search(r"NOPE(\d+)", ev["detail"])
        if m:
            seen.append(int(m.group(1)))
    assert seen == list(range(N_LINES))
    mute.close()
    codes = ins_run.stop()
    err = (ins_run.dir / ("%s.err" % name)).read_text()
    assert codes[name] == 0, err[-2000:]
    m = re.search(r"^control: .*clients (\d+), dropped \(not reading\) (\d+)", err, re.M)
    assert m and int(m.group(1)) == 3 and int(m.group(2)) >= 1, err[-1500:]
    assert re.search(r"^queues: events dropped 0,", err, re.M), err[-1500:]
    assert sent[0] > 100000                      # the flood was a flood
    return timer_stats(err), sent[0]


def test_flood_while_watching(ins, ins_run):
    # the functional checks above hold on every attempt; only the timing
    # (no slip) is tried again, up to three attempts as the link cases do
    # (tests/e2e/link_lib.bash): this shared 2-CPU VM makes a frame or two
    # late now and then with no client at all (bench/control_cost.sh's
    # rounds without clients, docs/performance.md)
    for attempt in range(3):
        (released, run, slips, skipped), sent = one_run(ins, ins_run, attempt)
        print("attempt %d: %d bytes of garbage, frames run %d, slips %d, skipped %d"
              % (attempt, sent, run, slips, skipped))
        if slips == 0 and skipped == 0:
            break
    # (released may exceed run by the tick that came with the stop)
    assert slips == 0 and skipped == 0 and released - run <= 1
