"""blocksim.linearize against python-control: the paper's DC-motor plant (E1) and the brake's
quadratic map (E2) at its operating point."""
import numpy as np
import pytest

import blocksim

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
