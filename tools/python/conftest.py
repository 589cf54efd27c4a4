"""conftest.py - pytest fixtures that start the INS (and the EC simulator)
in a temporary directory and yield a control-port client (insctl.Client).
Copy this file and insctl.py beside your tests, or point pytest at this
directory (`python3 -m pytest tools/python`).

    def test_something(ins):
        c = ins(sea_state=6, ec=True)         # ins + ecsim over a pty, real time
        c.wait_link("ENABLED", timeout=10)
        ...

    def test_exact(ins):
        c = ins(lockstep=True)                # --virtual-time --lockstep
        c.step(1000)
        assert c.status()["frame"] == 999

    def test_defaults(ins_ec):                # or ins_lockstep: started, a client
        ins_ec.wait_link("ENABLED", timeout=10)

The programs: $INS_BIN and $ECSIM_BIN, else $INS_BUILD_DIR/{ins,tools/ecsim},
else build/host/ of this checkout, else (installed: share/ins/python) ins
and ecsim on the PATH. Each run's stdout and stderr are in the
test's tmp_path (NAME.out, NAME.err, NAME.ecsim.out, NAME.ecsim.err, NAME.ecsim.summary;
NAME "ins" unless given), kept by pytest.
"""

import os
import pathlib
import shutil
import subprocess
import sys

import pytest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import insctl  # noqa: E402  (beside this file)

_ROOT = pathlib.Path(__file__).resolve().parents[2]


def _program(env, rel):
    if os.environ.get(env):
        return os.environ[env]
    if os.environ.get("INS_BUILD_DIR"):
        return str(pathlib.Path(os.environ["INS_BUILD_DIR"]) / rel)
    built = _ROOT / "build" / "host" / rel
    if built.exists():
        return str(built)
    # installed (share/ins/python): the programs installed beside it, on the PATH
    return shutil.which(os.path.basename(rel)) or str(built)


class InsRun:
    """The processes of one test; stopped (SIGTERM, then killed) at its end."""

    def __init__(self, tmp_path):
        self.dir = tmp_path
        self.procs = []
        self.clients = []

    def start(self, sea_state=None, ec=False, ecsim_args=(), lockstep=False, duration=None,
              args=(), gmt="12:00:00", name="ins"):
        """Start one INS (its files named NAME.*); returns its first client."""
        sock = self.dir / ("%s.ctl" % name)
        cmd = [_program("INS_BIN", "ins"), "--headless", "--quiet", "--control",
               "unix:%s" % sock, "--dx-dir", str(self.dir), "--gmt", gmt]
        if sea_state is not None:
            cmd += ["--sea-state", str(sea_state)]
        if lockstep:
            cmd += ["--virtual-time", "--lockstep"]
        if duration is not None:
            cmd += ["--duration", str(duration)]
        pty = self.dir / ("%s.pty" % name)
        if ec:
            cmd += ["--link", "pty:%s" % pty]
        cmd += list(args)
        self._spawn(name, cmd)
        if ec:
            self._spawn(name + ".ecsim", [_program("ECSIM_BIN", "tools/ecsim"), "--link",
                                          "pty:%s" % pty, "--quiet", "--summary",
                                          str(self.dir / ("%s.ecsim.summary" % name))]
                        + list(ecsim_args))
        c = insctl.Client("unix:%s" % sock, connect_timeout=10)
        self.clients.append(c)
        return c

    def connect(self, name="ins"):
        """One more client of the INS NAME."""
        c = insctl.Client("unix:%s" % (self.dir / ("%s.ctl" % name)))
        self.clients.append(c)
        return c

    def _spawn(self, name, cmd):
        out = open(self.dir / ("%s.out" % name), "w")
        err = open(self.dir / ("%s.err" % name), "w")
        p = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=out, stderr=err,
                             cwd=str(self.dir))
        out.close()
        err.close()
        self.procs.append((name, p))
        return p

    def stop(self):
        """SIGTERM to each (the INS first: ecsim ends when it goes away);
        their exit statuses by name."""
        for c in self.clients:
            c.close()
        self.clients = []
        codes = {}
        for name, p in self.procs:
            if p.poll() is None:
                p.terminate()
            try:
                codes[name] = p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
                codes[name] = p.wait()
        self.procs = []
        return codes

    def stderr(self, name="ins"):
        return (self.dir / ("%s.err" % name)).read_text()


@pytest.fixture
def ins_run(tmp_path):
    """The InsRun of the test (start, connect, stop, stderr)."""
    run = InsRun(tmp_path)
    yield run
    run.stop()


@pytest.fixture
def ins(ins_run):
    """start(...) -> insctl.Client: the INS (and ecsim with ec=True) started."""
    return ins_run.start


@pytest.fixture
def ins_ec(ins_run):
    """The INS with ecsim attached (real time, over a pty), started: its client."""
    yield ins_run.start(ec=True)


@pytest.fixture
def ins_lockstep(ins_run):
    """The INS in lockstep virtual time (paused at frame 0), started: its client."""
    yield ins_run.start(lockstep=True)
