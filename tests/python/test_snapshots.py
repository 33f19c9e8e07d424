"""Snapshots from Python and the CLI: continuing the paper's E3 from r.final_state, saved files,
pickling (Dask sends them between processes), x0 overrides, and refusals."""
import pickle
import subprocess

import numpy as np
import pytest

import blocksim
from conftest import ROOT

E3 = ROOT / "diagrams" / "paper" / "e3_pid.json"


def test_continuing_from_final_state_gives_the_whole_run():
    d = blocksim.load(E3)
    whole = d.simulate(8.0, dt=0.01)
    first = d.simulate(3.0, dt=0.01)
    snap = first.final_state
    assert isinstance(snap, blocksim.Snapshot) and snap.t == 3.0
    rest = d.simulate(8.0, dt=0.01, initial_state=snap)  # starts at snap.t
    assert rest.t[0] == pytest.approx(3.0) and rest.t[-1] == pytest.approx(8.0)
    for name in ("pressure.y", "pid.u", "actuator.position"):
        scale = np.max(np.abs(whole[name]))
        assert abs(rest[name][-1] - whole[name][-1]) <= 1e-6 * scale, name
    assert rest.at("pressure.y", 5.5) < rest.at("pressure.y", 4.9) - 0.1  # the load acts


def test_saved_and_pickled_snapshots_continue_identically(tmp_path):
    d = blocksim.load(ROOT / "diagrams" / "paper" / "e4_pid.json")
    snap = d.simulate(0.5, dt=0.01).final_state
    path = tmp_path / "state.json"
    snap.save(str(path))
    by_path = d.simulate(1.0, dt=0.01, initial_state=path)
    by_pickle = d.simulate(1.0, dt=0.01, initial_state=pickle.loads(pickle.dumps(snap)))
    by_object = d.simulate(1.0, dt=0.01, initial_state=snap)
    assert np.array_equal(by_path["pressure.y"], by_object["pressure.y"])
    assert np.array_equal(by_pickle["pressure.y"], by_object["pressure.y"])
    assert set(snap.states) >= {"actuator", "pid"}
    assert snap.to_dict()["format"] == "blocksim-snapshot"


def test_x0_sets_states_by_block_name():
    d = blocksim.Diagram()
    d.add("Constant", "zero", value=0)
    d.add("Integrator", "acc")
    d.connect("zero.y", "acc.u")
    assert d.simulate(1.0, x0={"acc": 2.5})["acc.y"][-1] == 2.5
    with pytest.raises(blocksim.ParamError, match="no block \"ac\""):
        d.simulate(1.0, x0={"ac": 1.0})
    with pytest.raises(blocksim.ParamError, match="expected numbers"):
        d.simulate(1.0, x0={"acc": "one"})


def test_a_snapshot_of_another_diagram_is_refused():
    snap = blocksim.load(E3).simulate(1.0).final_state
    other = blocksim.load(ROOT / "diagrams" / "paper" / "e1_pid.json")
    with pytest.raises(blocksim.DiagramError, match="does not fit this diagram"):
        other.simulate(2.0, initial_state=snap)
    late = blocksim.load(E3).simulate(3.0).final_state
    # The misfit is what is wrong, not the end time before the snapshot's (t_end 2 < t 3).
    for call in (lambda: other.simulate(2.0, initial_state=late),
                 lambda: blocksim.linearize(other, ["pid.u"], ["motor.y"], at=late, t_end=2.0)):
        with pytest.raises(blocksim.DiagramError, match="does not fit this diagram"):
            call()
    with pytest.raises(blocksim.ParamError, match="expected a blocksim.Snapshot"):
        other.simulate(2.0, initial_state=42)


def test_the_cli_saves_and_continues(cli, tmp_path):
    state, out = tmp_path / "e3.state.json", tmp_path / "rest.csv"
    subprocess.run([cli, "run", str(E3), "--t-end", "3", "-q", "--save-state", str(state)],
                   check=True)
    subprocess.run([cli, "run", str(E3), "-q", "--initial-state", str(state), "--out", str(out)],
                   check=True)
    rest = np.genfromtxt(out, delimiter=",", names=True)
    assert rest["t"][0] == pytest.approx(3.0) and rest["t"][-1] == pytest.approx(12.0)
    whole = blocksim.load(E3).simulate()
    assert rest["pressurey"][-1] == pytest.approx(whole["pressure.y"][-1], rel=1e-6)
    bad = subprocess.run([cli, "run", str(ROOT / "diagrams" / "paper" / "e1_pid.json"),
                          "--initial-state", str(state)], capture_output=True, text=True)
    assert bad.returncode == 2 and "does not fit this diagram" in bad.stderr
    x0 = subprocess.run([cli, "run", str(E3), "-q", "--x0", "actuator=[1,2,3]"],
                        capture_output=True, text=True)
    assert x0.returncode == 2 and "states, got 3 values" in x0.stderr
