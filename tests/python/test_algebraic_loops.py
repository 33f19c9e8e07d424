"""Algebraic loops from Python: refused by default, solved with algebraic_loops="solve" in
simulate, linearize and ensembles, and a loop without a solution raising SolverError with the
partial result."""
import json
import subprocess

import numpy as np
import pytest

import blocksim


def linear_loop(k=2.0):
    """y = u - k y: y = u / (1 + k)."""
    d = blocksim.Diagram("y = u - k y")
    d.add("Sine", "u", amplitude=1.5, frequency=2.0, bias=0.25)
    d.add("Sum", "sum", signs="+-")
    d.add("Gain", "k", k=k)
    d.connect("u.y", "sum.u1")
    d.connect("sum.y", "k.u")
    d.connect("k.y", "sum.u2")
    return d


def test_refused_by_default():
    with pytest.raises(blocksim.DiagramError, match="algebraic loop: "):
        linear_loop().simulate(1.0, dt=0.1)


def test_solved_to_1e10():
    r = linear_loop(2.0).simulate(5.0, dt=0.01, algebraic_loops="solve", rtol=1e-10, atol=1e-12)
    assert np.max(np.abs(r["sum.y"] - r["u.y"] / 3.0)) < 1e-10


def test_setting_is_in_the_table():
    assert "algebraic_loops" in blocksim.Diagram.simulate.__doc__


def test_linearized_through_the_loop():
    lm = blocksim.linearize(linear_loop(2.0), ["u.y"], ["sum.y"], as_statespace=False,
                            algebraic_loops="solve")
    assert np.asarray(lm.D).ravel()[0] == pytest.approx(1 / 3, rel=1e-9)


def test_from_a_document_with_the_setting():
    doc = {
        "version": 1,
        "blocks": [
            {"name": "u", "type": "Step", "params": {"time": 0}},
            {"name": "sum", "type": "Sum", "params": {"signs": "+-"}},
            {"name": "k", "type": "Gain", "params": {"k": 4}},
        ],
        "connections": [["u.y", "sum.u1"], ["sum.y", "k.u"], ["k.y", "sum.u2"]],
        "simulation": {"t_end": 1, "output_step": 0.1, "algebraic_loops": "solve"},
    }
    r = blocksim.load(doc).simulate()
    np.testing.assert_allclose(r["sum.y"], 0.2, rtol=1e-12)


def test_sweep_of_a_loop():
    res = blocksim.sweep(linear_loop(), {"k.k": [1.0, 3.0]}, final_values=["sum.y", "u.y"],
                         t_end=0.5, algebraic_loops="solve", rtol=1e-10, atol=1e-12)
    assert res.ok
    cols = [c for c in res.table.columns if "sum.y" in c]
    u = [c for c in res.table.columns if "u.y" in c]
    np.testing.assert_allclose(res.table[cols[0]], res.table[u[0]] / np.array([2.0, 4.0]),
                               rtol=1e-9)


def test_loop_without_solution_keeps_partial_result():
    d = blocksim.Diagram("y = y^2 + t")
    d.add("Ramp", "u", slope=1.0)
    d.add("Polynomial", "sq", coeffs=[1.0, 0.0, 0.0])
    d.add("Sum", "sum", signs="++")
    d.connect("sq.y", "sum.u1")
    d.connect("u.y", "sum.u2")
    d.connect("sum.y", "sq.x")
    with pytest.raises(blocksim.SolverError, match="did not converge") as info:
        d.simulate(1.0, dt=0.01, algebraic_loops="solve")
    assert "sq.y -> sum.u1" in str(info.value)
    assert 0.2 < info.value.result.t[-1] < 0.3


def test_compiled_model_follows_the_settings():
    d = linear_loop(2.0)
    d.options["algebraic_loops"] = "solve"
    model = d.compile()
    opts = dict(d.options, t_end=1.0, output_step=0.1)
    r = blocksim._core.simulate_model(model, opts)
    np.testing.assert_allclose(r["sum.y"], r["u.y"] / 3.0, rtol=1e-12, atol=1e-15)


def test_cli_setting_reaches_the_compiler(cli, tmp_path):
    doc = {
        "version": 1,
        "blocks": [
            {"name": "u", "type": "Step", "params": {"time": 0}},
            {"name": "sum", "type": "Sum", "params": {"signs": "+-"}},
            {"name": "k", "type": "Gain", "params": {"k": 4}},
        ],
        "connections": [["u.y", "sum.u1"], ["sum.y", "k.u"], ["k.y", "sum.u2"]],
        "simulation": {"t_end": 1, "output_step": 0.5},
    }
    path = tmp_path / "loop.json"
    path.write_text(json.dumps(doc))
    refused = subprocess.run([cli, "run", str(path), "-q"], capture_output=True, text=True)
    assert refused.returncode == 2 and "algebraic loop: " in refused.stderr
    out = tmp_path / "out.csv"
    solved = subprocess.run([cli, "run", str(path), "-q", "--sim", "algebraic_loops=solve",
                             "--out", str(out)], capture_output=True, text=True)
    assert solved.returncode == 0, solved.stderr
    header, *rows = out.read_text().splitlines()
    col = header.split(",").index("sum.y")
    assert all(abs(float(r.split(",")[col]) - 0.2) < 1e-14 for r in rows)
