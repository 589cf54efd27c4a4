"""control_protocol_test.py - the control port's rules (docs/control.md):
refusals, the command as the console takes it, the socket's mode, TCP on
loopback only (IPv4 and IPv6), ESC of an alert, the client limit, the END
of a run, QUIT in lockstep. Run by tests/e2e/control_pytest.sh."""

import contextlib
import os
import re
import socket
import stat
import subprocess
import sys
import time

import pytest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "tools", "python"))
import insctl  # noqa: E402
from conftest import _program, ins, ins_run  # noqa: E402,F401  (the fixtures)


def test_refused_lines(ins):
    c = ins(lockstep=True)
    for line, why in [("?NOPE", "unknown query"), ("STEP x", "STEP wants"),
                      ("RUN FOR 5", "RUN FOR wants"), ("x" * 300, "line too long"),
                      ("EC TEST all", "not with --virtual-time"), ("?STATUS now", "no argument"),
                      ("?WATCH={\"nope\":true}", "?WATCH wants"),
                      ("S" * 200, "console's line")]:
        r = c.request(line, check=False)
        assert r["ok"] is False and why in r["error"], (line, r)
    assert c.request("?VERSION")["lockstep"] is True
    assert re.match(r"^\d\d:\d\d:\d\d\.\d\d\d$", c.status()["gmt"])
    # a command with blanks around it, as the console takes it
    r = c.request("   SHOW SEA_STATE" + " " * 150)
    assert r["queued"] and r["line"] == "SHOW SEA_STATE"
    c.step(1)
    assert c.result()["ok"] is True
    # outside a line's rules: blank lines get no reply, the next one does
    c.send("")
    c.send("   ")
    assert c.request("?VERSION")["class"] == "REPLY"


def test_ec_test_needs_a_link(ins):
    # EC TEST judges a real EC: without a link it is refused, and says why
    c = ins(args=["--link", "none"])
    r = c.request("EC TEST all", check=False)
    assert r["ok"] is False and "needs the EC's link" in r["error"], r
    r = c.request("EC TEST STOP", check=False)
    assert r["ok"] is False and "no acceptance run" in r["error"], r
    assert c.request("EC TEST nope", check=False)["error"].startswith("EC TEST: an unknown case")


def test_quit_in_lockstep_and_end(ins, ins_run):
    c = ins(lockstep=True)
    c.step(5)
    assert c.command("QUIT")["queued"]
    for i in range(5):                          # a frame runs 4 typed lines at most
        assert c.command("SHOW SEA_STATE")["queued"]
    r = c.request("STEP 10", check=False)       # QUIT runs at frame 5: the run ends
    assert r["ok"] is False and "ended" in r["error"] and r["frames_run"] == 6
    end = c.wait_event(lambda e: e["class"] == "END", timeout=10)
    assert end["frames_run"] == 6
    res = [e for e in c.events if e["class"] == "RESULT"]
    assert [(e["line"], e["ok"]) for e in res] == \
        [("QUIT", True)] + [("SHOW SEA_STATE", True)] * 3 + [("SHOW SEA_STATE", False)] * 2
    assert all(e["frame"] == 5 for e in res[:4]) and "ended before" in res[5]["error"]
    assert ins_run.stop()["ins"] == 0


def test_esc_of_an_alert(ins, ins_run):
    """ESC from the port is the console's ESC key: the alert displayed is
    removed, the next pending one displayed (one fewer pending)."""
    c = ins()
    c.watch(alert=True)
    for _ in range(2):                          # two alerts: one at least pending
        r = c.command("SET NOPE = 1", check=False)
        assert r["ok"] is False and r["error"] == "Invalid Set Parameter Change Request", r
        c.wait_alert("Invalid Set Parameter Change Request", timeout=10)
    before = c.status()["alerts_pending"]
    assert before >= 1
    first = c.esc()
    assert first["class"] == "REPLY" and first["ok"] is True and first["line"] == "ESC", first
    assert first["removed"] != "" and first["alerts_pending"] == before - 1, (before, first)
    assert c.status()["alerts_pending"] == before - 1
    r = c.request("esc now", check=False)       # the key takes nothing after it
    assert r["ok"] is False and "ESC takes nothing" in r["error"]
    assert c.status()["alerts_pending"] == before - 1
    removed = [first["removed"]]
    for left in range(before - 1, -1, -1):      # the one now shown, each pending one
        r = c.request("  esc ")
        assert r["removed"] != "" and r["alerts_pending"] == max(left - 1, 0), (left, r)
        removed.append(r["removed"])
    assert removed.count("Invalid Set Parameter Change Request") == 2, removed
    r = c.esc()                                 # none displayed any more
    assert r["ok"] is True and r["removed"] == "" and r["alerts_pending"] == 0, r
    ins_run.stop()
    out = (ins_run.dir / "ins.out").read_text()
    assert "ESC: Invalid Set Parameter Change Request removed" in out


def test_socket_mode_and_client_limit(ins, ins_run):
    c = ins(lockstep=True)
    mode = os.stat(ins_run.dir / "ins.ctl").st_mode
    assert stat.S_ISSOCK(mode) and stat.S_IMODE(mode) == 0o600
    more = [ins_run.connect() for _ in range(15)]          # 16 in all
    for k in more:
        assert k.version()["clients_max"] == 16
    extra = socket.socket(socket.AF_UNIX)
    extra.connect(str(ins_run.dir / "ins.ctl"))
    extra.settimeout(5)
    assert b"too many clients" in extra.recv(4096)
    extra.close()
    assert c.version()["ok"]


@contextlib.contextmanager
def _lockstep_on_tcp(ins_bin, tmp_path, host, address):
    """ins in lockstep on tcp:HOST:0; the port it printed read from its
    stdout; a client of ADDRESS % port yielded; ins stopped at the end."""
    proc = subprocess.Popen([ins_bin, "--headless", "--quiet", "--virtual-time", "--lockstep",
                             "--control", "tcp:%s:0" % host], stdin=subprocess.DEVNULL,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            cwd=str(tmp_path))
    try:
        port = None
        deadline = time.monotonic() + 10
        pattern = r"ins: control tcp:%s:(\d+)$" % re.escape(host)
        while port is None and time.monotonic() < deadline:
            m = re.match(pattern, proc.stdout.readline().rstrip("\n"))
            port = int(m.group(1)) if m else None
        assert port
        with insctl.Client(address % port) as c:
            yield c
    finally:
        proc.terminate()
        proc.wait(timeout=10)


def test_tcp_loopback_only(tmp_path):
    ins_bin = _program("INS_BIN", "ins")
    p = subprocess.run([ins_bin, "--headless", "--virtual-time", "--lockstep",
                        "--control", "tcp:0.0.0.0:0"], stdin=subprocess.DEVNULL,
                       capture_output=True, text=True, timeout=20, cwd=str(tmp_path))
    assert p.returncode != 0 and "not a loopback address" in p.stderr
    p = subprocess.run([ins_bin, "--headless", "--virtual-time", "--lockstep"],
                       stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=20)
    assert p.returncode == 2 and "--lockstep needs" in p.stderr
    with _lockstep_on_tcp(ins_bin, tmp_path, "127.0.0.1", "tcp:127.0.0.1:%d") as c:
        assert c.step(3)["frames_run"] == 3
        assert c.status()["frame"] == 2


def _has_ipv6_loopback():
    try:
        with socket.socket(socket.AF_INET6, socket.SOCK_STREAM) as s:
            s.bind(("::1", 0))
        return True
    except OSError:
        return False


def test_tcp_ipv6(tmp_path):
    ins_bin = _program("INS_BIN", "ins")
    # a non-loopback IPv6 address: refused before any bind, with the reason
    for spec in ["tcp:[2001:db8::1]:0", "tcp:[::]:0"]:
        p = subprocess.run([ins_bin, "--headless", "--virtual-time", "--lockstep",
                            "--control", spec], stdin=subprocess.DEVNULL,
                           capture_output=True, text=True, timeout=20, cwd=str(tmp_path))
        assert p.returncode != 0 and "not a loopback address" in p.stderr, (spec, p.stderr)
        assert "--control-any-address allows it" in p.stderr
    # an IPv6 address without its brackets: the port cannot be told from it
    p = subprocess.run([ins_bin, "--headless", "--virtual-time", "--lockstep",
                        "--control", "tcp:::1:0"], stdin=subprocess.DEVNULL,
                       capture_output=True, text=True, timeout=20, cwd=str(tmp_path))
    assert p.returncode != 0 and "goes in brackets" in p.stderr, p.stderr
    if not _has_ipv6_loopback():
        pytest.skip("this machine has no IPv6 loopback (::1 cannot be bound)")
    with _lockstep_on_tcp(ins_bin, tmp_path, "[::1]", "tcp:[::1]:%d") as c:
        assert c._sock.family == socket.AF_INET6
        v = c.version()
        assert v["ok"] is True and v["lockstep"] is True and v["line"] == "?VERSION"


def test_acceptance_run_progress(ins, ins_run):
    """ins --ec-test from the command line: its verdicts stream as ECTEST
    events (EC TEST from the port: tests/e2e/control_ectest.sh)."""
    c = ins(ec=True, args=["--ec-test", "enable,range_field", "--ec-repeat", "2"])
    c.watch(ectest=True)
    cases = []
    while True:
        e = c.wait_event(lambda e: e["class"] == "ECTEST" and "prompt" not in e, timeout=60)
        if e.get("done"):
            break
        cases.append((e["case"], e["verdict"]))
    assert cases == [("enable", "PASS"), ("range_field", "PASS")]
    assert (e["run"], e["failed"], e["errors"]) == (2, 0, 0)
    c.wait_event(lambda e: e["class"] == "END", timeout=10)
    assert ins_run.stop()["ins"] == 0
