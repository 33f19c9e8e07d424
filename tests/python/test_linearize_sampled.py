"""Sampled-data linearisation against python-control and scipy: a DC-motor servo (the paper's
plant) driven through a ZeroOrderHold by a discrete PID, linearised at the PID's sample time,
equals python-control's c2d(plant, Ts, 'zoh') closed with the PID's z-domain transfer function;
a discrete transfer function converted to continuous time equals the d2c by the matrix
logarithm (zoh) and by the inverse bilinear transform (tustin), and c2d takes each back."""
import json
import subprocess

import numpy as np
import pytest
import scipy.linalg

import blocksim

control = pytest.importorskip("control")

J, b, L, R, K = 3.2284e-6, 3.5077e-6, 2.75e-6, 4.0, 0.0274
DEN = [J * L, J * R + b * L, b * R + K * K, 0.0]  # the shaft angle: a pole at s = 0
TS = 1e-3
KP, KI, KD, N = 17.0, 200.0, 0.05, 100.0  # N TS = 0.1: the derivative filter's pole z = 0.9


def servo() -> blocksim.Diagram:
    d = blocksim.Diagram()
    d.add("Step", "ref", time=0)
    d.add("PID", "pid", kp=KP, ki=KI, kd=KD, n=N, sample_time=TS)
    d.add("ZeroOrderHold", "zoh", sample_time=TS)
    d.add("TransferFunction", "motor", num=[K], den=DEN)
    d.connect("ref.y", "pid.r")
    d.connect("motor.y", "pid.y")
    d.connect("pid.u", "zoh.u")
    d.connect("zoh.y", "motor.u")
    return d


def pid_z():
    """The discrete PID's update in z (forward Euler, as the block computes it), in state
    space (evaluated near its pole at z = 1 without the cancellation of polynomials):
    u = kp e + ki Ts / (z - 1) e + kd N (z - 1) / (z - 1 + N Ts) e."""
    z = control.tf([1, 0], [1], TS)
    return control.ss(KP + KI * TS / (z - 1) + KD * N * (z - 1) / (z - 1 + N * TS))


def plant_zoh():
    return control.c2d(control.ss(control.tf([K], DEN)), TS, "zoh")


def assert_same_response(sys, reference, points, rtol):
    for v in points:
        g, want = complex(sys(v)), complex(reference(v))
        assert abs(g - want) <= rtol * abs(want), (v, g, want)


def unit_circle(ws):
    return [np.exp(1j * w * TS) for w in ws]


def test_the_sampled_servo_is_c2d_of_the_plant_closed_with_the_pid():
    sys = blocksim.linearize(servo(), ["ref.y"], ["motor.y"], sample_time=TS)
    assert isinstance(sys, control.StateSpace)
    assert sys.dt == TS
    reference = control.feedback(pid_z() * plant_zoh(), 1)
    # The transfer function on the unit circle (bases of the states differ), to 1e-8.
    assert_same_response(sys, reference, unit_circle([0.5, 10.0, 100.0, 1000.0, 3000.0]), 1e-8)
    # Its poles (eigenvalues of A), the motor's electrical one at exp(-R/L Ts) ~ 0 included.
    got, want = np.sort_complex(sys.poles()), np.sort_complex(reference.poles())
    assert got.shape == want.shape == (5,)
    assert np.allclose(got, want, rtol=0, atol=1e-8)
    # Integral action in the loop: a DC gain of 1.
    assert float(np.real(sys.dcgain())) == pytest.approx(1.0, abs=1e-8)
    assert float(np.real(reference.dcgain())) == pytest.approx(1.0, abs=1e-8)


def test_the_sampled_loop_transfer_and_the_plant_alone():
    d = servo()
    loop = blocksim.linearize(d, ["pid.u"], ["pid.u"], open=["pid.u"], sample_time=TS)
    assert_same_response(loop, -pid_z() * plant_zoh(), unit_circle([1.0, 50.0, 500.0]), 1e-8)
    plant = blocksim.linearize(d, ["pid.u"], ["motor.y"], open=["pid.u"], sample_time=TS)
    assert_same_response(plant, plant_zoh(), unit_circle([1.0, 50.0, 500.0]), 1e-8)


def test_the_servo_in_continuous_time_no_longer_has_b_zero():
    """Without sample_time the discrete parts are converted (zoh): the PID by d2c, the hold
    a gain of 1; the old result, the PID's states held and B = 0, can no longer happen."""
    lm = blocksim.linearize(servo(), ["pid.u"], ["motor.y"], open=["pid.u"],
                            as_statespace=False)
    assert lm.sample_time == 0.0 and lm.method == "zoh"
    assert np.abs(lm.B).max() > 0
    closed = blocksim.linearize(servo(), ["ref.y"], ["motor.y"], as_statespace=False)
    assert "pid.xd[0]" in closed.states  # the PID's integral is a state of the model
    sys = closed.to_statespace()
    assert sys.dt == 0
    assert float(np.real(sys.dcgain())) == pytest.approx(1.0, abs=1e-8)
    # The PID alone: its continuous equivalent by zoh is d2c of its z-domain model.
    pid_alone = blocksim.linearize(servo(), ["motor.y"], ["pid.u"], open=["motor.y"])
    d2c = d2c_zoh(control.ss(pid_z()))
    assert_same_response(pid_alone, -d2c, [1j * w for w in (1.0, 30.0, 300.0)], 1e-8)


def d2c_zoh(sys):
    """[Ac Bc; 0 0] = logm([A B; 0 I]) / T (scipy)."""
    n, m = sys.A.shape[0], sys.B.shape[1]
    M = np.block([[sys.A, sys.B], [np.zeros((m, n)), np.eye(m)]])
    Lg = np.real(scipy.linalg.logm(M)) / sys.dt
    return control.ss(Lg[:n, :n], Lg[:n, n:], sys.C, sys.D)


def d2c_tustin(sys):
    """The inverse of the bilinear transform s = (2/T)(z - 1)/(z + 1)."""
    T, I = sys.dt, np.eye(sys.A.shape[0])
    Q = np.linalg.inv(I + sys.A)
    return control.ss(2 / T * Q @ (sys.A - I), 2 / T * Q @ sys.B, 2 * sys.C @ Q,
                      sys.D - sys.C @ Q @ sys.B)


DTF_NUM, DTF_DEN, DTF_T = [0.1, 0.05], [1.0, -1.2, 0.5], 0.05  # complex poles, |z| = 0.71


def discrete_tf() -> blocksim.Diagram:
    d = blocksim.Diagram()
    d.add("Constant", "u", value=0)
    d.add("DiscreteTransferFunction", "g", num=DTF_NUM, den=DTF_DEN, sample_time=DTF_T)
    d.connect("u.y", "g.u")
    return d


@pytest.mark.parametrize("method, d2c", [("zoh", d2c_zoh), ("tustin", d2c_tustin)])
def test_a_discrete_transfer_function_in_continuous_time_is_its_d2c(method, d2c):
    sys = blocksim.linearize(discrete_tf(), ["u.y"], ["g.y"], method=method)
    assert sys.dt == 0
    discrete = control.ss(control.tf(DTF_NUM, DTF_DEN, DTF_T))
    s_points = [1j * w for w in (0.1, 3.0, 30.0, 60.0)]
    assert_same_response(sys, d2c(discrete), s_points, 1e-8)
    # And python-control's c2d by the same method takes it back to the block's z-domain model.
    back = control.c2d(sys, DTF_T, method)
    z_points = [np.exp(1j * w * DTF_T) for w in (0.1, 3.0, 30.0, 60.0)]
    assert_same_response(back, discrete, z_points, 1e-8)


def test_a_block_at_another_rate_is_converted_to_the_sample_time():
    # The transfer function at 0.05 s seen at 0.1 s (two updates per sample, input held) is
    # d2c at 0.05 then c2d at 0.1, both zoh.
    sys = blocksim.linearize(discrete_tf(), ["u.y"], ["g.y"], sample_time=2 * DTF_T)
    assert sys.dt == 2 * DTF_T
    discrete = control.ss(control.tf(DTF_NUM, DTF_DEN, DTF_T))
    want = control.c2d(d2c_zoh(discrete), 2 * DTF_T, "zoh")
    assert_same_response(sys, want, [np.exp(1j * w * 2 * DTF_T) for w in (0.1, 3.0, 20.0)], 1e-8)


def test_what_cannot_be_linearised_names_the_block():
    d = blocksim.Diagram()
    d.add("Constant", "u", value=0.2)
    d.add("Quantizer", "q", interval=0.5)
    d.add("UnitDelay", "delay", sample_time=TS)
    d.connect("u.y", "q.u")
    d.connect("q.y", "delay.u")
    with pytest.raises(blocksim.DiagramError, match=r'block "q" \(type Quantizer\)'):
        blocksim.linearize(d, ["u.y"], ["delay.y"], sample_time=TS)
    e = blocksim.Diagram()
    e.add("Constant", "u", value=0.2)
    e.add("UnitDelay", "delay", sample_time=TS)
    e.connect("u.y", "delay.u")
    with pytest.raises(blocksim.DiagramError, match=r'block "delay" .*pole at z = 0'):
        blocksim.linearize(e, ["u.y"], ["delay.y"])  # zoh has no continuous equivalent
    with pytest.raises(blocksim.ParamError, match="must be zoh or tustin"):
        blocksim.linearize(e, ["u.y"], ["delay.y"], method="bilinear")


def test_the_cli_takes_the_sample_time_and_the_method(cli, tmp_path):
    path = tmp_path / "servo.json"
    servo().save(path)
    r = subprocess.run([cli, "linearize", str(path), "--input", "ref.y", "--output", "motor.y",
                        "--sample-time", str(TS), "--json"], capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout)
    assert out["sample_time"] == TS and out["method"] == "zoh"
    sys = control.ss(np.array(out["A"]), np.array(out["B"]), np.array(out["C"]),
                     np.array(out["D"]), TS)
    reference = control.feedback(pid_z() * plant_zoh(), 1)
    assert_same_response(sys, reference, unit_circle([10.0, 1000.0]), 1e-8)
    r = subprocess.run([cli, "linearize", str(path), "--input", "ref.y", "--output", "motor.y",
                        "--method", "foh"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "must be zoh or tustin" in r.stderr
