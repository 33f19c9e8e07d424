"""Control-design tools from Python (python/blocksim/design.py, python/src/bind_design.cpp):
stepinfo against closed forms and against the CLI, eq. (3), the least-squares fit, the SMC
designs, and deovershoot on the mass-spring-damper PID loop (also through the CLI)."""
import json
import math
import subprocess

import numpy as np
import pytest

import blocksim
from conftest import ROOT

MSD = ROOT / "diagrams" / "mass_spring_damper_pid.json"
ZETA, WN = 0.114449, 188.32


def second_order(zeta=ZETA, wn=WN, t_step=0.0):
    """Step -> y'' = wn^2 (u - y) - 2 zeta wn y'; outputs y.y and ydot.y."""
    d = blocksim.Diagram("second order")
    d.add("Step", "ref", time=t_step)
    d.add("Sum", "err", signs="+-")
    d.add("Gain", "wn2", k=wn * wn)
    d.add("Gain", "damp", k=2 * zeta * wn)
    d.add("Sum", "acc", signs="+-")
    d.add("Integrator", "ydot")
    d.add("Integrator", "y")
    d.connect("ref.y", "err.u1")
    d.connect("y.y", "err.u2")
    d.connect("err.y", "wn2.u")
    d.connect("wn2.y", "acc.u1")
    d.connect("ydot.y", "damp.u")
    d.connect("damp.y", "acc.u2")
    d.connect("acc.y", "ydot.u")
    d.connect("ydot.y", "y.u")
    return d


def closed_form(t, zeta=ZETA, wn=WN, td=0.0):
    tau = np.maximum(np.asarray(t, dtype=float) - td, 0.0)
    b = math.sqrt(1 - zeta * zeta)
    return 1 - np.exp(-zeta * wn * tau) * (np.cos(wn * b * tau) + zeta / b * np.sin(wn * b * tau))


def bisect(f, a, b):
    fa = f(a)
    for _ in range(200):
        m = 0.5 * (a + b)
        if (f(m) > 0) == (fa > 0):
            a, fa = m, f(m)
        else:
            b = m
    return 0.5 * (a + b)


# --- stepinfo ---

def test_stepinfo_second_order_against_closed_form():
    d = second_order(t_step=0.01)
    m = blocksim.stepinfo(d, "y.y", final=1.0, t_step=0.01, derivative="ydot.y", t_end=0.3,
                          dt=3e-3, rtol=1e-10, atol=1e-12)
    b = math.sqrt(1 - ZETA ** 2)
    mp, tp = math.exp(-ZETA * math.pi / b), math.pi / (WN * b)
    t10 = bisect(lambda t: closed_form(t) - 0.1, 0, tp)
    t90 = bisect(lambda t: closed_form(t) - 0.9, 0, tp)
    assert m["overshoot"] == pytest.approx(mp, rel=1e-6)
    assert m["overshoot_percent"] == pytest.approx(100 * mp, rel=1e-6)
    assert m["t_peak"] == pytest.approx(tp, rel=1e-6)
    assert m["rise_time"] == pytest.approx(t90 - t10, rel=1e-6)
    assert m["undershoot"] == 0.0 and m["settled_2"] and m["t_end"] == pytest.approx(0.3)
    assert "stepinfo" not in d.blocks  # the diagram itself is unchanged


def test_stepinfo_first_order_rise_and_settling():
    tau = 0.2
    d = blocksim.Diagram()
    d.add("Step", "ref", time=0.5, final=-2.0)
    d.add("TransferFunction", "lag", num=[1], den=[tau, 1])
    d.connect("ref.y", "lag.u")
    m = blocksim.stepinfo(d, "lag.y", final=-2.0, t_step=0.5, t_end=4, dt=0.01, rtol=1e-10,
                          atol=1e-12)
    assert m["overshoot"] == 0.0
    assert m["rise_time"] == pytest.approx(math.log(9) * tau, rel=1e-6)
    assert m["settling_2"] == pytest.approx(math.log(50) * tau, rel=1e-6)
    assert m["settling_5"] == pytest.approx(math.log(20) * tau, rel=1e-6)


def test_stepinfo_agrees_with_the_cli(cli):
    m = blocksim.stepinfo(str(MSD), "plant.y", final=0.1, t_step=0.5)
    r = subprocess.run([cli, "stepinfo", str(MSD), "--signal", "plant.y", "--final", "0.1",
                        "--json"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    c = json.loads(r.stdout)
    assert c["t_step"] == 0.5  # from the diagram's only Step block
    for k in ("overshoot", "t_peak", "rise_time", "settling_2", "settling_5", "steady_error"):
        assert m[k] == pytest.approx(c[k], rel=1e-12, abs=1e-15), k


def test_stepinfo_errors():
    # (loading the copy reports it as a DiagramError naming the block and the parameter)
    with pytest.raises(blocksim.Error, match="parameter \"final\": must differ from initial = 0"):
        blocksim.stepinfo(str(MSD), "plant.y", final=0.0)
    with pytest.raises(blocksim.DiagramError, match="plant"):
        blocksim.stepinfo(str(MSD), "plant.nope", final=0.1)


# --- identification ---

def test_identify_from_overshoot_inverts_eq_3():
    for zeta in (0.1, 0.4, 0.8):
        b = math.sqrt(1 - zeta ** 2)
        mp, tp = math.exp(-zeta * math.pi / b), 0.2 + math.pi / (10 * b)
        m = blocksim.identify_from_overshoot(mp, tp, dead_time=0.2)
        assert m["zeta"] == pytest.approx(zeta, rel=1e-12)
        assert m["w_n"] == pytest.approx(10.0, rel=1e-12)
        assert m["t_d"] == 0.2
    with pytest.raises(blocksim.ParamError, match=r"\"overshoot\": must be in \(0, 1\)"):
        blocksim.identify_from_overshoot(1.5, 0.1)


def test_fit_second_order_recovers_a_delayed_model_from_numpy_samples():
    t = np.linspace(0, 4, 801)
    y = 0.5 + 2.0 * closed_form(t - 0.3, zeta=0.25, wn=9.0, td=0.2)
    fit = blocksim.fit_second_order(t, y, final=2.5, t_step=0.3, fit_delay=True, initial=0.5)
    assert fit["converged"]
    assert fit["zeta"] == pytest.approx(0.25, rel=1e-6)
    assert fit["w_n"] == pytest.approx(9.0, rel=1e-6)
    assert fit["t_d"] == pytest.approx(0.2, rel=1e-6)
    assert fit["rms"] < 1e-9 and fit["samples"] == 741
    with pytest.raises(blocksim.ParamError, match="one-dimensional"):
        blocksim.fit_second_order(np.zeros((3, 3)), np.zeros(9), final=1.0)


# --- designs ---

def test_design_smc_returns_the_blocks_parameters():
    d = blocksim.design_smc({"zeta": ZETA, "w_n": WN}, settling_time=0.05, disturbance_bound=1.0,
                            boundary=0.5)
    names = {p["name"] for p in blocksim.block_params("SlidingModeController")}
    assert set(d["params"]) == names
    assert d["lambda"] == pytest.approx(math.log(50) / 0.05, rel=1e-15)
    assert d["rho"] == pytest.approx(1.1, rel=1e-15)
    g = blocksim.Diagram()
    g.add("SlidingModeController", "smc", **d["params"])
    with pytest.raises(blocksim.ParamError, match="settling_time"):
        blocksim.design_smc({"zeta": ZETA, "w_n": WN}, 0.0, 1.0, 0.5)


def test_design_delay_robust_smc_from_intervals_and_models():
    d = blocksim.design_delay_robust_smc((150, 230), (0.08, 0.16), lambda_=2, eta=20,
                                         boundary=0.5)
    assert d["w_n_nominal"] == pytest.approx(math.sqrt(150 * 230), rel=1e-15)
    assert d["zeta_nominal"] == pytest.approx(math.sqrt(0.08 * 0.16), rel=1e-15)
    names = {p["name"] for p in blocksim.block_params("DelayRobustSMC")}
    assert set(d["params"]) == names
    models = [blocksim.identify_from_overshoot(mp, 0.5) for mp in (0.3, 0.5, 0.6)]
    dm = blocksim.design_delay_robust_smc(models=models, lambda_=2, eta=20, boundary=0.5)
    assert dm["params"]["zeta_1"] == pytest.approx(min(m["zeta"] for m in models))
    assert dm["params"]["w_n2"] == pytest.approx(max(m["w_n"] for m in models))
    with pytest.raises(blocksim.ParamError, match="either models or"):
        blocksim.design_delay_robust_smc((1, 2), (0.1, 0.2), lambda_=2, eta=20, boundary=0.5,
                                         models=models)


# --- deovershoot ---

def test_deovershoot_mass_spring_damper(tmp_path, cli):
    out = tmp_path / "msd_smc.json"
    new, rep = blocksim.deovershoot(blocksim.load(MSD), "ref", "plant.y", out=out)
    assert rep["before"]["overshoot"] > 0.1
    assert rep["after"]["overshoot"] < 0.005
    assert rep["after"]["settling_2"] <= rep["before"]["settling_2"]
    assert rep["loop_input"] == "pid.r" and rep["smc_block"] == "smc"
    # The written diagram validates (CLI and the live JSON Schema) and, simulated on a 1 ms
    # grid independently of StepInfo, does not overshoot.
    r = subprocess.run([cli, "validate", str(out)], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    jsonschema = pytest.importorskip("jsonschema")
    jsonschema.validate(json.loads(out.read_text()), blocksim.json_schema())
    res = blocksim.load(new).simulate(dt=1e-3)
    assert (res["plant.y"].max() - 0.1) / 0.1 < 0.005
    assert ("smc.u", "pid.r") in blocksim.load(new).connections


def test_deovershoot_cli(cli, tmp_path):
    out = tmp_path / "new.json"
    r = subprocess.run([cli, "deovershoot", str(MSD), "--reference", "ref", "--output", "plant.y",
                        "--out", str(out), "--json"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    rep = json.loads(r.stdout)
    assert rep["after"]["overshoot"] < 0.005
    v = subprocess.run([cli, "validate", str(out)], capture_output=True, text=True, timeout=60)
    assert v.returncode == 0, v.stderr
    bad = subprocess.run([cli, "deovershoot", str(MSD), "--reference", "pid", "--output",
                          "plant.y", "--out", str(out)], capture_output=True, text=True,
                         timeout=60)
    assert bad.returncode == 2 and "is a PID, not a Step" in bad.stderr


def test_deovershoot_option_errors():
    with pytest.raises(blocksim.ParamError, match="unknown deovershoot option"):
        blocksim.deovershoot(str(MSD), "ref", "plant.y", settle=1)
    with pytest.raises(blocksim.ParamError, match="not driven by"):
        blocksim.deovershoot(str(MSD), "ref", "plant.y", loop_input="pid.y")


# --- the C++ design library on any diagram (issue 11: items 1, 2, 8) ---

E1 = ROOT / "diagrams" / "paper" / "e1_pid.json"


class Doubler(blocksim.Block):
    """y = 2 u, written in Python (a block JSON cannot re-create)."""

    def __init__(self):
        super().__init__()
        self.add_input("u")
        self.add_output("y")

    def output(self, ctx, port, y):
        y[0] = 2.0 * ctx.u(0)


def msd_with(gain_block):
    """The mass-spring-damper PID loop with the plant's input gain 2 in a separate block."""
    d = blocksim.Diagram("msd, gain outside the plant")
    d.add("Step", "ref", time=0.5, final=0.1)
    d.add("PID", "pid", kp=32.0, ki=36.0, kd=9.2, n=100, b=1, c=0)
    gain_block(d)
    d.add("TransferFunction", "plant", num=[0.5], den=[1.0, 0.4, 4.0])
    d.connect("ref.y", "pid.r")
    d.connect("plant.y", "pid.y")
    d.connect("pid.u", "dbl.u")
    d.connect("dbl.y", "plant.u")
    d.options.update(t_end=6.0, rtol=1e-8, atol=1e-10, output_step=0.01)
    return d


def test_stepinfo_e1_peak_without_a_derivative_is_exact():
    m = blocksim.stepinfo(str(E1), "motor.y", final=1.0)
    md = blocksim.stepinfo(str(E1), "motor.y", final=1.0, derivative="motor.dy")
    assert m["runs"] == 2 and md["runs"] == 1
    assert f"{m['t_peak']:.6g}" == "0.0167937"
    w_n = blocksim.identify_from_overshoot(m["overshoot"], m["t_peak"])["w_n"]
    assert f"{w_n:.6g}" == "188.307"
    assert m["t_peak"] == pytest.approx(md["t_peak"], rel=2e-7)
    ident = blocksim.identify(str(E1), "motor.y", final=1.0)
    assert ident["eq3"]["w_n"] == pytest.approx(w_n, rel=1e-15)
    assert ident["fit"]["converged"]


def test_stepinfo_with_a_python_block_in_the_loop():
    py = blocksim.stepinfo(msd_with(lambda d: d.add_block("dbl", Doubler())), "plant.y", final=0.1,
                           t_step=0.5)
    cpp = blocksim.stepinfo(msd_with(lambda d: d.add("Gain", "dbl", k=2.0)), "plant.y", final=0.1,
                            t_step=0.5)
    for k in ("overshoot", "t_peak", "rise_time", "settling_2", "undershoot"):
        assert py[k] == pytest.approx(cpp[k], rel=1e-9, abs=1e-12), k
    assert py["runs"] == 2


def test_deovershoot_with_a_python_block_in_the_loop(tmp_path):
    d = msd_with(lambda d: d.add_block("dbl", Doubler()))
    new, rep = blocksim.deovershoot(d, "ref", "plant.y")
    assert isinstance(new, blocksim.Diagram)  # JSON cannot hold the Python block
    assert rep["before"]["overshoot"] > 0.1
    assert rep["after"]["overshoot"] < 0.005
    assert rep["after"]["settling_2"] <= rep["before"]["settling_2"]
    assert ("smc.u", "pid.r") in new.connections and new.block_type("dbl") == "Doubler"
    assert "smc" not in d.blocks  # the given diagram is unchanged
    res = new.simulate(dt=1e-3)
    assert (res["plant.y"].max() - 0.1) / 0.1 < 0.005
    with pytest.raises(blocksim.DiagramError, match="dbl"):
        blocksim.deovershoot(d, "ref", "plant.y", out=tmp_path / "x.json")


def test_options_tables_drive_python_and_cli(cli):
    import inspect
    from blocksim import design
    sig = inspect.signature(blocksim.stepinfo).parameters
    for o in design.STEPINFO_OPTIONS:
        if o["name"] in sig and not o["required"] and o["name"] != "derivative":
            assert sig[o["name"]].default == o["default"], o["name"]
    isig = inspect.signature(blocksim.identify).parameters
    for o in design.IDENTIFY_OPTIONS:
        assert isig[o["name"]].default == o["default"], o["name"]
    for command, tables in (("stepinfo", [design.STEPINFO_OPTIONS]),
                            ("identify", [design.STEPINFO_OPTIONS, design.IDENTIFY_OPTIONS]),
                            ("deovershoot", [design.DEOVERSHOOT_OPTIONS])):
        r = subprocess.run([cli, command, "--help"], capture_output=True, text=True, timeout=60)
        for table in tables:
            for o in table:
                assert o["flag"] in r.stdout, (command, o["flag"])
    # Options of the table by keyword, checked by it.
    m = blocksim.stepinfo(str(MSD), "plant.y", final=0.1, t_step=0.5, band_2=0.05)
    assert m["settling_2"] == pytest.approx(m["settling_5"], rel=1e-12)
    with pytest.raises(blocksim.ParamError, match="band_2"):
        blocksim.stepinfo(str(MSD), "plant.y", final=0.1, band_2=2.0)
    _, rep = blocksim.deovershoot(str(MSD), "ref", "plant.y", boundary=None, fit=False)
    assert rep["fit"] is None


def test_identify_agrees_with_the_cli(cli):
    p = blocksim.identify(str(MSD), "plant.y", final=0.1, t_step=0.5, fit_delay=True)
    r = subprocess.run([cli, "identify", str(MSD), "--signal", "plant.y", "--final", "0.1",
                        "--fit-delay", "--json"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    c = json.loads(r.stdout)
    assert p["eq3"] == c["eq3"]
    assert p["fit"]["w_n"] == pytest.approx(c["fit"]["w_n"], rel=1e-12)
