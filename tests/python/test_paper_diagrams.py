"""The paper's four experiments as shipped diagrams (diagrams/paper/, docs/paper.md): the acceptance
metrics of each, measured from the shipped files.

Metrics, as in docs/paper.md:
- overshoot = (max y - r) / r over the simulated horizon, r the reference step;
- peak time: the largest logged sample (log_steps=True), refined on a 2001-point output grid
  spanning the solver steps either side of it (grid spacing ~1e-7 s in E1, ~1e-6 s in E2/E4);
- 2 % / 5 % settling time: the last time |y - r| leaves the band, linear between logged samples;
- identification by eq. (3): delta = -ln(Mp) / sqrt(pi^2 + ln^2 Mp), w_n = pi / (tp sqrt(1 - delta^2)).
"""
import json
import math
import subprocess

import numpy as np
import pytest

import blocksim
from conftest import ROOT

PAPER = ROOT / "diagrams" / "paper"
DIAGRAMS = sorted(PAPER.glob("*.json"))
SUBSYSTEMS = sorted((PAPER / "subsystems").glob("*.json"))


def load(name, **parameters):
    return blocksim.load(PAPER / name, **parameters)


def peak(d, signal):
    """(t_peak, y_peak, result) of the global maximum of `signal`."""
    r = d.simulate(log_steps=True)
    t, y = r.t, r[signal]
    i = int(np.argmax(y))
    lo, hi = t[max(i - 1, 0)], t[min(i + 1, len(t) - 1)]
    fine = d.simulate(output_times=list(np.linspace(lo, hi, 2001)), log=[signal])
    j = int(np.argmax(fine[signal]))
    return fine.t[j], fine[signal][j], r


def identify(mp, tp):
    """Eq. (3): damping ratio and natural frequency from overshoot (fraction) and peak time."""
    ln = math.log(mp)
    delta = -ln / math.sqrt(math.pi ** 2 + ln ** 2)
    return delta, math.pi / (tp * math.sqrt(1 - delta ** 2))


def settling(t, y, r, band):
    out = np.where(np.abs(y - r) > band * abs(r))[0]
    if len(out) == 0:
        return t[0]
    k = out[-1]
    assert k + 1 < len(t), "still outside the band at the end of the run"
    a, b = abs(y[k] - r) - band * abs(r), abs(y[k + 1] - r) - band * abs(r)
    return t[k] + (t[k + 1] - t[k]) * a / (a - b)


def overshoot(r, signal, ref):
    return (np.max(r[signal]) / ref - 1) * 100


# --- every diagram ---

@pytest.mark.parametrize("path", DIAGRAMS + SUBSYSTEMS, ids=lambda p: p.name)
def test_diagram_is_documented_and_uses_named_parameters(path):
    doc = json.loads(path.read_text())
    assert doc["version"] == 1 and doc["description"] and doc["parameters"]
    if path.parent == PAPER:
        assert "simulation" in doc and "log" in doc
        names = {b["name"] for b in doc["blocks"]}
        assert {"ref", "pid"} <= names
        for panel in ("ref.y", "pid.u"):
            assert panel in doc["log"]


@pytest.mark.parametrize("path", DIAGRAMS, ids=lambda p: p.name)
def test_diagram_validates_with_the_cli(cli, path):
    r = subprocess.run([cli, "validate", str(path)], capture_output=True, text=True, timeout=30)
    assert r.returncode == 0, r.stderr


def test_subsystem_validates_against_the_schema():
    jsonschema = pytest.importorskip("jsonschema")
    schema = json.loads((ROOT / "docs" / "diagram.schema.json").read_text())
    for path in SUBSYSTEMS:
        jsonschema.validate(json.loads(path.read_text()), schema)


# --- E1: DC motor (Section 3) ---

@pytest.fixture(scope="module")
def e1_pid():
    tp, yp, r = peak(load("e1_pid.json"), "motor.y")
    return {"tp": tp, "mp": yp - 1, "ts2": settling(r.t, r["motor.y"], 1, 0.02), "r": r}


def test_e1_pid_overshoot_and_peak_time(e1_pid):
    assert e1_pid["mp"] * 100 == pytest.approx(69.63, abs=0.01)
    assert e1_pid["tp"] == pytest.approx(0.01679, abs=1e-5)


def test_e1_identification_by_eq3_and_the_smc_diagrams_use_it(e1_pid):
    delta, wn = identify(e1_pid["mp"], e1_pid["tp"])
    assert delta == pytest.approx(0.11445, abs=1e-5)
    assert wn == pytest.approx(188.31, abs=0.01)
    for name in ("e1_smc.json", "e1_smc_filtered.json"):
        p = load(name).parameters
        assert p["delta"] == pytest.approx(delta, rel=1e-5) and p["wn"] == pytest.approx(wn, rel=1e-5)


def test_e1_smc_removes_the_overshoot_without_slowing_down(e1_pid):
    r = load("e1_smc.json", t_end=1.0).simulate(log_steps=True)  # longer: no late overshoot
    assert overshoot(r, "motor.y", 1) < 0.5
    assert settling(r.t, r["motor.y"], 1, 0.02) <= e1_pid["ts2"]
    assert np.min(r["smc.u"]) > 0  # with the true velocity u stays positive (docs/paper.md)


def test_e1_smc_filtered_derivative_no_overshoot_but_u_and_v_swing(e1_pid):
    r = load("e1_smc_filtered.json", t_end=1.0).simulate(log_steps=True)
    assert overshoot(r, "motor.y", 1) < 0.5
    assert settling(r.t, r["motor.y"], 1, 0.02) <= e1_pid["ts2"]
    # The documented side effect of tau = 1 ms: u dips below -0.9 and V below -16 V early on.
    assert np.min(r["smc.u"]) < -0.9 and np.min(r["pid.u"]) < -16
    assert np.all(r["smc.u"][r.t > 0.01] > 0)


# --- E2 / E3: hydraulic brake (Section 4) ---

def test_e2_pid_overshoots_and_the_smc_uses_its_identification():
    tp, yp, _ = peak(load("e2_pid.json"), "pressure.y")
    assert (yp / 4 - 1) * 100 > 20
    delta, wn = identify(yp / 4 - 1, tp)
    p = load("e2_smc.json").parameters
    assert p["delta"] == pytest.approx(delta, rel=1e-5) and p["wn"] == pytest.approx(wn, rel=1e-5)
    assert p["x0"] == pytest.approx(3.08382, abs=1e-5)
    assert p["T_max"] == 880


def test_e2_smc_overshoot_below_half_a_percent():
    r = load("e2_smc.json").simulate(log_steps=True)
    assert overshoot(r, "pressure.y", 4) < 0.5
    assert np.max(np.abs(r["pid.u"])) <= 1  # inside the +-1 V limit of record


def e3_errors(name):
    r = load(name).simulate(log_steps=True)
    t, e = r.t, r["error.y"] / 4 * 100  # percent of the reference
    after = t >= 5
    return {"max": np.max(np.abs(e[after])), "end": abs(e[-1]),
            **{dt: abs(np.interp(5 + dt, t, e)) for dt in (0.5, 1, 2)}}


def test_e3_smc_error_after_the_load_step_stays_below_0_6_percent():
    e = e3_errors("e3_smc.json")
    assert e["max"] < 0.6
    assert e["end"] < 0.01


def test_e3_pid_large_transient_error_but_no_steady_error():
    # The paper's "50 %" for PID: here a transient of ~97 % that the integral action removes.
    e = e3_errors("e3_pid.json")
    assert e["max"] > 50 and e[1] > 50
    assert e["end"] < 0.1


# --- E4: input delay ---

def test_e4_pid_with_delay_overshoots_about_50_percent():
    _, yp, _ = peak(load("e4_pid.json"), "pressure.y")
    assert 45 < (yp / 4 - 1) * 100 < 65  # measured 55.8 %


def test_e4_intervals_are_the_identification_at_steps_1_to_6():
    p = load("e4_smc.json").parameters
    td = p["td"]
    for s in range(1, 7):
        tp, yp, _ = peak(load("e4_pid.json", r_step=s), "pressure.y")
        delta, wn = identify(yp / s - 1, tp - td)  # peak time counted from the end of the delay
        assert p["delta_s%d" % s] == pytest.approx(delta, rel=1e-5)
        assert p["wn_s%d" % s] == pytest.approx(wn, rel=1e-5)
    assert p["wn_1"] == p["wn_s1"] and p["wn_2"] == p["wn_s6"]
    assert p["delta_1"] == p["delta_s6"] and p["delta_2"] == p["delta_s1"]
    assert p["wn_hat"] == pytest.approx(math.sqrt(p["wn_1"] * p["wn_2"]))


@pytest.mark.parametrize("name", ["e4_smc.json", "e4_smc_model.json"])
def test_e4_smc_with_the_actuator_model_predictor_overshoot_below_1_percent(name):
    r = load(name).simulate(log_steps=True)
    assert overshoot(r, "pressure.y", 4) < 1
    assert abs(r["pressure.y"][-1] - 4) < 0.01
    t, y = r.t, r["pressure.y"]
    predicted = np.interp(t + 0.2, t, y)[t < t[-1] - 0.2]
    assert np.max(np.abs(predicted - r["predictor/pred.y"][t < t[-1] - 0.2])) < 1e-4


def test_e4_smith_predictor_on_model_4_does_not_settle():
    # Documents the finding of docs/paper.md: a sustained oscillation with V bang-bang at +-1 V.
    r = load("e4_smc_smith.json").simulate(log_steps=True)
    late = r.t > 6
    assert overshoot(r, "pressure.y", 4) > 50
    assert np.ptp(r["pressure.y"][late]) > 1
    assert np.max(r["pid.u"][late]) == 1 and np.min(r["pid.u"][late]) == -1
