"""insctl.py - a client of the INS's control port (docs/control.md), standard
library only.

    from insctl import Client
    with Client("unix:/tmp/ins.ctl") as c:
        c.watch()                          # stream every event class
        c.command("FAULT ROLL_RATE = 20")  # the console's language
        c.command("ENTER")
        c.wait_alert("Fault Changes Completed", timeout=5)
        print(c.status()["attitude"]["roll_deg"])

Every line sent gets exactly one reply object, in order (class REPLY, or
STATUS / PARAMS / LINK for those queries); every other object is an event
(ALERT, LINK_STATE, DX, SELECT, ANSWER, ECTEST, RESULT, END, ERROR), kept
in Client.events in arrival order until a wait takes it.

The acceptance run of the EC attached, from the harness:

        r = c.ec_test("enable,rtr_ack,conduct", junit="acc.xml")
        done, cases = c.wait_ec_test(r["run_id"], timeout=120)
        assert done["verdict"] == "PASSED", cases
"""

import json
import socket
import time

REPLY_CLASSES = ("REPLY", "STATUS", "PARAMS", "LINK")


class CtlError(Exception):
    """A reply with "ok": false (its object in .reply), or a lost connection."""

    def __init__(self, message, reply=None):
        super().__init__(message)
        self.reply = reply


class Client:
    """One connection to `ins --control ADDRESS` (unix:PATH, tcp:HOST:PORT or
    tcp:[ADDR6]:PORT)."""

    def __init__(self, address, connect_timeout=10.0, timeout=30.0):
        self.address = address
        self.timeout = timeout
        self.events = []
        self._buf = b""
        self._sock = self._connect(address, connect_timeout)

    @staticmethod
    def _connect(address, connect_timeout):
        if address.startswith("unix:"):
            family, target = socket.AF_UNIX, address[5:]
        elif address.startswith("tcp:"):
            host, _, port = address[4:].rpartition(":")
            if host.startswith("[") and host.endswith("]"):     # tcp:[::1]:PORT, IPv6
                family, target = socket.AF_INET6, (host[1:-1], int(port))
            else:
                family, target = socket.AF_INET, (host, int(port))
        else:
            raise ValueError("address wants unix:PATH, tcp:HOST:PORT or tcp:[ADDR6]:PORT: " +
                             address)
        deadline = time.monotonic() + connect_timeout
        while True:
            s = socket.socket(family, socket.SOCK_STREAM)
            try:
                s.connect(target)
                return s
            except OSError:
                s.close()
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.05)

    def close(self):
        if self._sock is not None:
            self._sock.close()
            self._sock = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # ---- objects in ----

    def _read_obj(self, deadline):
        """The next object, or None at the deadline."""
        while b"\n" not in self._buf:
            left = deadline - time.monotonic()
            if left <= 0:
                return None
            self._sock.settimeout(left)
            try:
                data = self._sock.recv(65536)
            except socket.timeout:
                return None
            if not data:
                raise CtlError("the INS closed the control connection")
            self._buf += data
        line, self._buf = self._buf.split(b"\n", 1)
        return json.loads(line.decode("utf-8"))

    def _reply(self, timeout):
        deadline = time.monotonic() + (self.timeout if timeout is None else timeout)
        while True:
            obj = self._read_obj(deadline)
            if obj is None:
                raise CtlError("no reply within the timeout")
            if obj.get("class") in REPLY_CLASSES:
                return obj
            self.events.append(obj)

    # ---- lines out ----

    def send(self, line):
        """Send one line without waiting (pair it with reply())."""
        if "\n" in line:
            raise ValueError("one line at a time")
        self._sock.sendall(line.encode("utf-8") + b"\n")

    def reply(self, timeout=None, check=True):
        """The reply to the oldest line sent and not yet answered."""
        r = self._reply(timeout)
        if check and r.get("ok") is False:
            raise CtlError("%s: %s" % (r.get("line"), r.get("error")), r)
        return r

    def request(self, line, timeout=None, check=True):
        self.send(line)
        return self.reply(timeout, check)

    def command(self, line, timeout=None, check=True):
        """A console command; its REPLY (in lockstep: queued, see result())."""
        return self.request(line, timeout, check)

    def status(self):
        return self.request("?STATUS")

    def params(self):
        return self.request("?PARAMS")["params"]

    def link(self):
        return self.request("?LINK")

    def version(self):
        return self.request("?VERSION")

    def esc(self):
        """ESC, the console's key: removes the alert displayed (its text in
        "removed", "" when none was) and displays the next pending one
        ("alerts_pending": how many still wait)."""
        return self.request("ESC")

    def watch(self, enable=True, **classes):
        """?WATCH: every class when none is named, else e.g. alert=True, link=True."""
        obj = {"enable": bool(enable)}
        obj.update({k: bool(v) for k, v in classes.items()})
        return self.request("?WATCH=" + json.dumps(obj, separators=(",", ":")))

    # ---- lockstep ----

    def step(self, frames=1, timeout=None):
        return self.request("STEP %d" % frames, timeout)

    def run_until(self, hhmmss, timeout=None):
        return self.request("RUN UNTIL " + hhmmss, timeout)

    def run_for(self, seconds, timeout=None):
        return self.request("RUN FOR %s s" % seconds, timeout)

    # ---- events ----

    def wait_event(self, match, timeout=None):
        """The first event (kept or arriving) for which match(obj) is true;
        it alone is taken from self.events (the others stay for later waits)."""
        deadline = time.monotonic() + (self.timeout if timeout is None else timeout)
        while True:
            for i, ev in enumerate(self.events):
                if match(ev):
                    del self.events[i]
                    return ev
            obj = self._read_obj(deadline)
            if obj is None:
                raise CtlError("no such event within the timeout")
            if obj.get("class") in REPLY_CLASSES:
                raise CtlError("a reply while waiting for an event (a line not answered): %r" % obj)
            self.events.append(obj)

    def wait_alert(self, text, timeout=None):
        return self.wait_event(lambda e: e.get("class") == "ALERT" and e.get("alert") == text,
                               timeout)

    def wait_link(self, state, timeout=None):
        return self.wait_event(lambda e: e.get("class") == "LINK_STATE" and e.get("state") == state,
                               timeout)

    def result(self, line=None, timeout=None):
        """Lockstep: the RESULT of a queued command (the next one, or of that line)."""
        return self.wait_event(lambda e: e.get("class") == "RESULT" and
                               (line is None or e.get("line") == line), timeout)

    # ---- the acceptance run of the EC (EC TEST) ----

    def ec_test(self, cases="all", junit=None, wait=None, period=None, repeat=None,
                repeat_nav=None, timeout=None):
        """EC TEST: start an acceptance run of the EC attached (cases: "all"
        or names, comma separated, or a list); its REPLY once the INS started
        it (run_id, frame, cases, junit). Progress and the end follow as
        ECTEST events (this client gets its run's without ?WATCH)."""
        if not isinstance(cases, str):
            cases = ",".join(cases)
        line = "EC TEST " + cases
        for key, val in (("JUNIT", junit), ("WAIT", wait), ("PERIOD", period),
                         ("REPEAT", repeat), ("REPEAT_NAV", repeat_nav)):
            if val is not None:
                line += " %s %s" % (key, val)
        return self.request(line, timeout)

    def ec_test_stop(self, timeout=None):
        """EC TEST STOP: the run going ends (what was left is not judged)."""
        return self.request("EC TEST STOP", timeout)

    def wait_ec_test(self, run_id=None, timeout=None):
        """The ECTEST events of a run until its end: (done, cases), done the
        event with the verdict ("PASSED", "FAILED", "INCONCLUSIVE"), the
        totals and the JUnit file's name, cases {name: event} of each case
        judged (verdict PASS, FAIL or ERROR, message)."""
        cases = {}
        deadline = time.monotonic() + (self.timeout if timeout is None else timeout)

        def ours(e):
            return e.get("class") == "ECTEST" and (run_id is None or e.get("run_id") == run_id)
        while True:
            ev = self.wait_event(ours, max(0.0, deadline - time.monotonic()))
            if ev.get("done"):
                return ev, cases
            if "case" in ev:
                cases[ev["case"]] = ev

    def wait_state(self, predicate, timeout=None, poll=0.05):
        """?STATUS until predicate(status) is true; returns that status."""
        deadline = time.monotonic() + (self.timeout if timeout is None else timeout)
        while True:
            st = self.status()
            if predicate(st):
                return st
            if time.monotonic() > deadline:
                raise CtlError("state not reached within the timeout", st)
            time.sleep(poll)
