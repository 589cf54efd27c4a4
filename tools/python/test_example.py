"""test_example.py - a harness test of the INS through its control port
(docs/control.md, "A worked harness example"): copy it and the two files
beside it. Run: python3 -m pytest tools/python (ctest: e2e.control_pytest)."""

import pytest

from insctl import CtlError


def test_fault_and_the_ecs_nak(ins, ins_run):
    """Real time, ecsim attached: the scene (sea state 6), the link enabled
    by the EC, a fault injected, the EC's NAK seen as an event."""
    # ecsim answers its 60th input message with a NAK (its scripted fault):
    # the INS raises "NAK Received from EC" and retransmits
    c = ins(sea_state=6, ec=True, ecsim_args=["--fault", "nak@60"])
    c.watch()
    c.wait_link("ENABLED", timeout=20)
    st = c.status()
    assert st["sea_state"] == 6 and st["link"] == "ENABLED"

    r = c.command("FAULT ROLL_RATE = 20")        # staged: nothing held yet
    assert r["ok"] and c.status()["faults_active"] == 0
    r = c.command("ENTER")                       # applied at the frame the REPLY names
    fault_frame = r["frame"]
    done = c.wait_alert("Fault Changes Completed", timeout=5)
    assert done["frame"] == fault_frame

    nak = c.wait_alert("NAK Received from EC", timeout=30)
    assert nak["frame"] > 0
    st = c.status()
    assert st["faults_active"] != 0
    assert st["counters"]["NAK RX"] >= 1
    assert st["counters"]["RETRANSMISSIONS"] >= 1

    with pytest.raises(CtlError) as e:           # a refused line: ok false, why
        c.command("FAULT NO_SUCH_FIELD = 1")
    assert e.value.reply["error"] == "Invalid Fault Request"
    assert ins_run.stop()["ins"] == 0


def scenario(ins, name):
    """Lockstep: 1000 frames, a fault at frame 1000 exactly, then to 10 s."""
    c = ins(lockstep=True, sea_state=6, name=name)
    first = c.status()
    assert first["frame"] == 0
    r = c.step(1000)
    assert (r["frame"], r["frames_run"]) == (999, 1000)
    assert c.command("FAULT ROLL_RATE = 20")["queued"]
    assert c.command("ENTER")["queued"]
    c.step(1)                                    # frame 1000 runs the two lines
    res = [c.result("FAULT ROLL_RATE = 20"), c.result("ENTER")]
    assert [(x["ok"], x["frame"]) for x in res] == [(True, 1000), (True, 1000)]
    r = c.run_until("00:00:10")                  # every frame starting before 10 s
    assert (r["frame"], r["frames_run"]) == (3906, 3907)
    st = c.status()
    assert st["frame"] == 3906 and st["faults_active"] != 0 and st["sea_state"] == 6
    return st


def test_lockstep_exact_frame(ins):
    """Two runs of the same scenario give the same state, bit for bit."""
    a = scenario(ins, "a")
    b = scenario(ins, "b")
    for k in ("attitude", "rates", "velocity", "position", "gmt"):
        assert a[k] == b[k]
    assert a["attitude"]["roll_deg"] != 0.0


def test_the_plain_fixtures(ins_lockstep):
    """ins_lockstep (and ins_ec) start the INS with the defaults and yield a client."""
    assert ins_lockstep.step(384)["sim_s"] == pytest.approx(383 * 0.00256)
    assert ins_lockstep.params()["SEA_STATE"] == 3
