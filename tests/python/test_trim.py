"""blocksim.trim on the paper's brake: the analytic actuator position at 4 MPa, a clear report
for an unreachable target, the CLI command, and a steady run from the operating point."""
import json
import subprocess

import numpy as np
import pytest

import blocksim
from conftest import ROOT

E2 = ROOT / "diagrams" / "paper" / "e2_pid.json"
A, B, C = 1.374, -5.138, 2.778
X4 = (-B + np.sqrt(B * B - 4 * A * (C - 4))) / (2 * A)  # f(x) = 4 on the upper branch


def test_the_brake_at_4_mpa():
    op = blocksim.trim(blocksim.load(E2), targets={"pressure.y": 4.0}, free=["pid.u"])
    assert op.ok, op
    assert op.x[op.states.index("actuator[0]")] == pytest.approx(X4, abs=1e-9)
    assert op.free == {"pid.u": pytest.approx(0.0, abs=1e-9)}
    assert "actuator[0]" in repr(op)
    run = blocksim.load(E2).simulate(1.0, initial_state=op.operating_point)
    assert np.max(np.abs(run["pressure.y"] - 4.0)) < 1e-8  # it stays there


def test_an_unreachable_target_is_a_result_not_an_exception():
    op = blocksim.trim(blocksim.load(E2), targets={"pressure.y": -1.0}, free=["pid.u"])
    assert not op.ok
    assert any("pressure.y = -1" in u for u in op.unmet)
    with pytest.raises(blocksim.DiagramError, match="trim: free signal"):
        blocksim.trim(blocksim.load(E2), targets={"pressure.y": 4.0}, free=["pid.v"])
    with pytest.raises(TypeError):
        blocksim.trim(blocksim.load(E2), free="pid.u")


def test_the_cli(cli, tmp_path):
    state, out = tmp_path / "op.json", tmp_path / "trim.json"
    ok = subprocess.run([cli, "trim", str(E2), "--target", "pressure.y=4", "--free", "pid.u",
                         "--save-state", str(state), "--out", str(out)],
                        capture_output=True, text=True)
    assert ok.returncode == 0, ok.stderr
    assert "trimmed" in ok.stdout
    j = json.loads(out.read_text())
    assert j["ok"] and j["x"][j["states"].index("actuator[0]")] == pytest.approx(X4, abs=1e-9)
    assert blocksim.Snapshot.load(str(state)).t == 0.0
    bad = subprocess.run([cli, "trim", str(E2), "--target", "pressure.y=-1", "--free", "pid.u"],
                         capture_output=True, text=True)
    assert bad.returncode == 1 and "not met: pressure.y = -1" in bad.stdout
