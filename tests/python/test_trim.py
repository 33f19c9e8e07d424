"""blocksim.trim on the paper's brake: the analytic actuator position at 4 MPa, a clear report
for an unreachable target, the CLI command, and a steady run from the operating point; a PI
loop whose freed output holds (the integrator solved, no jump at t = 0), a vehicle at constant
speed (derivatives=), a free signal that cannot hold (inconsistent)."""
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


def pi_loop(u_max=float("inf")):
    """y' = (0.06 (u - 700) - y) / 0.5 under a PI (kp 3, ki 5) to r = 2: at rest u = 733.33."""
    d = blocksim.Diagram()
    d.add("Constant", "r", value=2.0)
    d.add("PID", "pi", kp=3.0, ki=5.0, u_max=u_max)
    d.add("Constant", "offset", value=700.0)
    d.add("Sum", "e", signs="+-")
    d.add("TransferFunction", "plant", num=[0.06], den=[0.5, 1.0])
    for a, b in [("r.y", "pi.r"), ("plant.y", "pi.y"), ("pi.u", "e.u1"), ("offset.y", "e.u2"),
                 ("e.y", "plant.u")]:
        d.connect(a, b)
    return d


def test_a_freed_pi_output_holds_in_a_run_from_the_point():
    u = 700 + 2 / 0.06
    op = blocksim.trim(pi_loop(), targets={"plant.y": 2.0}, free=["pi.u"])
    assert op.ok, op
    assert op.free["pi.u"] == pytest.approx(u, abs=1e-9)
    assert op.x[op.states.index("pi")] == pytest.approx(u, abs=1e-9)  # not 0
    assert op.inconsistent == [] and np.max(np.abs(op.start_dx)) < 1e-12
    run = pi_loop().simulate(3.0, initial_state=op.operating_point, dt=0.01, rtol=1e-10,
                             atol=1e-12)
    assert run["pi.u"][0] == pytest.approx(u, abs=1e-9)  # no jump to 0 at t = 0
    for s in ("pi.u", "plant.y"):
        assert np.max(np.abs(run[s] - run[s][0])) < 1e-9, s


def test_a_saturated_driver_is_inconsistent():
    op = blocksim.trim(pi_loop(u_max=500.0), targets={"plant.y": 2.0}, free=["pi.u"])
    assert not op.ok
    assert len(op.inconsistent) == 1 and op.inconsistent[0].startswith(
        'pi.u: held at 733.333, but block "pi" (type PID) computes 0 there; no continuous '
        'state moves its output toward it (none drives it, or it saturates)')
    assert "would not start at rest" in op.message
    assert "inconsistent: pi.u" in repr(op)


def test_a_vehicle_at_constant_speed():
    d = blocksim.Diagram()
    d.add("Constant", "r", value=20.0)
    d.add("PID", "pi", kp=2.0, ki=1.0)
    d.add("TransferFunction", "vehicle", num=[1.0], den=[100.0, 0.4])
    d.add("Integrator", "position")
    for a, b in [("r.y", "pi.r"), ("vehicle.y", "pi.y"), ("pi.u", "vehicle.u"),
                 ("vehicle.y", "position.u")]:
        d.connect(a, b)
    assert not blocksim.trim(d, targets={"vehicle.y": 20.0}).ok
    op = blocksim.trim(d, targets={"vehicle.y": 20.0}, derivatives={"position": 20.0})
    assert op.ok, op
    assert op.start_dx[op.states.index("position")] == pytest.approx(20.0, abs=1e-12)
    run = d.simulate(2.0, initial_state=op.operating_point, dt=0.5, rtol=1e-10, atol=1e-12)
    x0 = op.x[op.states.index("position")]
    assert np.max(np.abs(run["position.y"] - (x0 + 20.0 * run.t))) < 1e-8
    with pytest.raises(blocksim.DiagramError, match='did you mean "position"'):
        blocksim.trim(d, targets={"vehicle.y": 20.0}, derivatives={"positon": 20.0})


def test_the_cli_derivative_flag(cli, tmp_path):
    out = tmp_path / "trim.json"
    ok = subprocess.run([cli, "trim", str(E2), "--target", "pressure.y=4", "--free", "pid.u",
                         "--derivative", "actuator[1]=0", "--json", "--out", str(out)],
                        capture_output=True, text=True)
    assert ok.returncode == 0, ok.stderr
    j = json.loads(out.read_text())
    assert j["ok"] and j["inconsistent"] == [] and len(j["start_dx"]) == len(j["states"])
    bad = subprocess.run([cli, "trim", str(E2), "--target", "pressure.y=4",
                          "--derivative", "actuator=1"], capture_output=True, text=True)
    assert bad.returncode == 2 and 'did you mean "actuator[0]"' in bad.stderr, bad.stderr
