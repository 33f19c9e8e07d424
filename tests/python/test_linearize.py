"""blocksim.linearize against python-control: the paper's DC-motor plant (E1) and the brake's
quadratic map (E2) at its operating point."""
import numpy as np
import pytest

import blocksim
from conftest import ROOT

control = pytest.importorskip("control")

J, b, L, R, K = 3.2284e-6, 3.5077e-6, 2.75e-6, 4.0, 0.0274
DEN = [J * L, J * R + b * L, b * R + K * K, 0.0]


def plant() -> blocksim.Diagram:
    d = blocksim.Diagram()
    d.add("Constant", "u", value=0)
    d.add("TransferFunction", "motor", num=[K], den=DEN)
    d.connect("u.y", "motor.u")
    return d


def test_the_dc_motor_plant_has_the_transfer_functions_poles_and_gain():
    sys = blocksim.linearize(plant(), ["u.y"], ["motor.y"])
    assert isinstance(sys, control.StateSpace)
    assert sys.input_labels == ["u_y"] and sys.output_labels == ["motor_y"]
    reference = control.ss(control.tf([K], DEN))
    want, got = np.sort_complex(reference.poles()), np.sort_complex(sys.poles())
    assert np.allclose(got, want, rtol=1e-8, atol=1e-8 * np.max(np.abs(want)))
    for w in (1.0, 188.3, 1e4):  # the whole transfer function, not only its poles
        g, g_ref = sys(1j * w), reference(1j * w)
        assert abs(g - g_ref) <= 1e-8 * abs(g_ref)


def test_arrays_without_python_control_and_the_map_slope():
    d = blocksim.Diagram()
    a, b_, c = 1.374, -5.138, 2.778
    x0 = (-b_ + np.sqrt(b_ * b_ - 4 * a * (c - 4))) / (2 * a)  # where the map gives 4 MPa
    d.add("Constant", "position", value=x0)
    d.add("QuadraticMap", "pressure", a=1.374, b=-5.138, c=2.778, lower=0)
    d.connect("position.y", "pressure.x")
    lm = blocksim.linearize(d, ["position.y"], ["pressure.y"], as_statespace=False)
    assert isinstance(lm, blocksim.LinearModel)
    assert lm.A.shape == (0, 0) and lm.D.shape == (1, 1)
    assert lm.D[0, 0] == pytest.approx(2 * a * x0 + b_, rel=1e-12)


def test_bad_points_speak_python():
    with pytest.raises(blocksim.DiagramError, match='did you mean "motor.y"'):
        blocksim.linearize(plant(), ["u.y"], ["motor.yy"])
    with pytest.raises(TypeError, match="lists of signal names"):
        blocksim.linearize(plant(), "u.y", ["motor.y"])


def pi_loop(kp=17.0, ki=200.0) -> blocksim.Diagram:
    d = blocksim.Diagram()
    d.add("Step", "ref", time=0)
    d.add("PID", "pid", kp=kp, ki=ki)
    d.add("TransferFunction", "motor", num=[K], den=DEN)
    d.connect("ref.y", "pid.r")
    d.connect("motor.y", "pid.y")
    d.connect("pid.u", "motor.u")
    return d


def test_an_opened_loop_gives_the_loop_transfer_and_its_margins():
    kp, ki = 17.0, 200.0
    L = blocksim.linearize(pi_loop(kp, ki), ["pid.u"], ["pid.u"], open=["pid.u"])
    want = -control.tf([kp, ki], [1, 0]) * control.tf([K], DEN)
    for w in (0.5, 50.0, 188.3, 3e3):
        assert abs(L(1j * w) - want(1j * w)) <= 1e-8 * abs(want(1j * w))
    _, pm, _, _ = control.margin(-L)
    _, pm_want, _, _ = control.margin(-want)
    assert pm == pytest.approx(pm_want, rel=1e-6)


def test_a_delay_with_pade_matches_python_controls_pade():
    d = blocksim.Diagram()
    d.add("Constant", "u", value=0)
    d.add("TransportDelay", "delay", delay=0.2)
    d.add("TransferFunction", "lag", num=[1.0], den=[0.5, 1.0])
    d.connect("u.y", "delay.u")
    d.connect("delay.y", "lag.u")
    with pytest.raises(blocksim.DiagramError, match="Pade"):
        blocksim.linearize(d, ["u.y"], ["lag.y"])
    sys = blocksim.linearize(d, ["u.y"], ["lag.y"], pade=5)
    num, den = control.pade(0.2, 5)
    want = control.tf(num, den) * control.tf([1.0], [0.5, 1.0])
    for w in (0.1, 5.0, 50.0, 500.0):
        assert abs(sys(1j * w) - want(1j * w)) <= 1e-9 * abs(want(1j * w))


def test_at_a_snapshot_equals_at_the_time():
    d = blocksim.load(ROOT / "diagrams" / "paper" / "e2_pid.json")
    snap = d.simulate(0.3).final_state
    by_time = blocksim.linearize(d, ["pid.u"], ["pressure.y"], at=0.3, as_statespace=False)
    by_snap = blocksim.linearize(d, ["pid.u"], ["pressure.y"], at=snap, as_statespace=False)
    assert by_snap.t == pytest.approx(0.3)
    assert np.allclose(by_snap.A, by_time.A, rtol=1e-12, atol=1e-12)
    assert np.allclose(by_snap.D, by_time.D, rtol=1e-12, atol=1e-12)


def test_the_cli_prints_matrices_and_json(cli, tmp_path):
    import json
    import subprocess
    e1 = str(ROOT / "diagrams" / "paper" / "e1_pid.json")
    text = subprocess.run([cli, "linearize", e1, "--input", "pid.u", "--output", "motor.y",
                           "--open", "pid.u"], capture_output=True, text=True, check=True).stdout
    assert "A (3 x 3)" in text or "A (" in text
    out = tmp_path / "lin.json"
    subprocess.run([cli, "linearize", e1, "--input", "ref.y", "--output", "motor.y", "--out",
                    str(out)], check=True, capture_output=True)
    j = json.loads(out.read_text())
    sys = control.ss(np.array(j["A"]), np.array(j["B"]), np.array(j["C"]), np.array(j["D"]))
    ref = blocksim.linearize(blocksim.load(e1), ["ref.y"], ["motor.y"])
    assert abs(sys(10j) - ref(10j)) <= 1e-12 * abs(ref(10j))
