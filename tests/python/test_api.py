"""The Python API: building, simulating, NumPy results, errors, partial results, threads,
Python-defined blocks, JSON round trips, and agreement with python-control."""
import json
import threading

import numpy as np
import pytest

import blocksim
from conftest import ROOT

J, B, L, R, K = 3.2284e-6, 3.5077e-6, 2.75e-6, 4.0, 0.0274
DC_DEN = [J * L, J * R + B * L, B * R + K * K, 0.0]


def dc_motor(kp=17.0, ki=200.0):
    d = blocksim.Diagram("DC motor PI loop")
    d.add("Step", "ref", time=0)
    d.add("PID", "pid", kp=kp, ki=ki)
    d.add("TransferFunction", "motor", num=[K], den=DC_DEN)
    d.connect("ref.y", "pid.r")
    d.connect("motor.y", "pid.y")
    d.connect("pid.u", "motor.u")
    return d


def test_dc_motor_matches_python_control_to_1e6():
    control = pytest.importorskip("control")
    t = np.linspace(0, 0.5, 501)
    plant = control.tf([K], DC_DEN)
    pi = control.tf([17.0, 200.0], [1.0, 0.0])
    closed = control.feedback(pi * plant, 1)
    ref = control.forced_response(closed, T=t, U=np.ones_like(t)).outputs
    r = dc_motor().simulate(0.5, dt=1e-3, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(r.t, t, atol=1e-15)
    assert np.max(np.abs(r["motor.y"] - ref)) < 1e-6


def test_results_are_numpy_views_without_copies():
    r = dc_motor().simulate(0.05, dt=1e-3)
    y = r["motor.y"]
    assert isinstance(y, np.ndarray) and y.shape == (51,) and not y.flags["OWNDATA"]
    assert np.shares_memory(y, r["motor.y"])
    assert r.t[0] == 0 and r.t[-1] == pytest.approx(0.05)
    assert set(r.keys()) == {"ref.y", "pid.u", "motor.y"}
    assert "motor.y" in r and len(r) == 51
    assert r.stats["steps"] > 0 and r.ok and r.error == ""
    del r  # the view keeps the result alive
    assert y[-1] > 0


def test_vector_signals_have_two_dimensions():
    d = blocksim.Diagram()
    d.add("Constant", "c", value=[1.0, 2.0, 3.0])
    d.add("Integrator", "i", x0=[0, 0, 0])
    d.connect("c.y", "i.u")
    r = d.simulate(1.0, dt=0.5)
    assert r["i.y"].shape == (3, 3)
    np.testing.assert_allclose(r["i.y"][-1], [1, 2, 3], rtol=1e-6)


def test_errors_map_to_python_exceptions_with_the_cli_messages():
    d = blocksim.Diagram()
    with pytest.raises(blocksim.DiagramError, match=r'unknown block type "Gian".*did you mean "Gain"'):
        d.add("Gian", "g")
    with pytest.raises(blocksim.ParamError, match=r'parameter "kk": unknown parameter'):
        d.add("Gain", "g", kk=2)
    assert issubclass(blocksim.DiagramError, ValueError)
    assert issubclass(blocksim.ParamError, ValueError)
    assert issubclass(blocksim.SolverError, RuntimeError)
    assert issubclass(blocksim.SolverError, blocksim.Error)
    d.add("Gain", "g")
    with pytest.raises(blocksim.DiagramError, match="input g.u is not connected"):
        d.simulate(1.0)
    with pytest.raises(blocksim.ParamError, match='parameter "t_end": must be > t_start'):
        dc_motor().simulate(-1.0)
    with pytest.raises(TypeError, match="cannot use a value of type object"):
        d.add("Gain", "h", k=object())


def test_failed_run_exposes_the_partial_result():
    d = blocksim.Diagram()
    d.add("Constant", "one")
    d.add("Step", "den", time=0.5, initial=1, final=0)
    d.add("Product", "q", ops="*/")
    d.connect("one.y", "q.u1")
    d.connect("den.y", "q.u2")
    with pytest.raises(blocksim.SolverError) as info:
        d.simulate(2.0, dt=0.1)
    e = info.value
    assert 'block "q" (type Product)' in str(e) and e.time == pytest.approx(0.5)
    assert isinstance(e.result, blocksim.Result) and not e.result.ok
    assert e.result.t[-1] == pytest.approx(0.4) and np.all(e.result["q.y"] == 1.0)


def test_threads_run_concurrently_and_match_serial_runs():
    diagrams = [dc_motor(kp=kp) for kp in (5, 10, 17, 25)]
    serial = [d.simulate(0.5, dt=1e-3)["motor.y"].copy() for d in diagrams]
    results = [None] * len(diagrams)

    def work(i):
        results[i] = diagrams[i].simulate(0.5, dt=1e-3)["motor.y"].copy()

    threads = [threading.Thread(target=work, args=(i,)) for i in range(len(diagrams))]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    for a, b in zip(serial, results):
        np.testing.assert_array_equal(a, b)


class Lag(blocksim.Block):
    """y' = (u - y) / tau, written in Python."""

    def __init__(self, tau):
        super().__init__()
        self.tau = tau
        self.add_input("u")
        self.add_output("y", feedthrough=False)
        self.add_states([0.0])

    def output(self, ctx, port, y):
        y[0] = ctx.x[0]

    def derivatives(self, ctx, dx):
        dx[0] = (ctx.u(0) - ctx.x[0]) / self.tau


class Counter(blocksim.Block):
    """Counts rising crossings of u through 0.5 (a zero crossing and a discrete state)."""

    def __init__(self):
        super().__init__()
        self.add_input("u")
        self.add_output("n", feedthrough=False)
        self.add_discrete_states([0.0])
        self.add_zero_crossing("half", direction=1)

    def output(self, ctx, port, y):
        y[0] = ctx.xd[0]

    def zero_crossings(self, ctx, g):
        g[0] = ctx.u(0) - 0.5

    def on_zero_crossing(self, i, rising, ctx, x, xd):
        xd[0] += 1


def test_python_defined_blocks_match_closed_forms():
    d = blocksim.Diagram()
    d.add("Step", "s", time=0)
    d.add_block("lag", Lag(0.5))
    d.add_block("count", Counter())
    d.connect("s.y", "lag.u")
    d.connect("lag.y", "count.u")
    r = d.simulate(2.0, dt=0.25, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(r["lag.y"], 1 - np.exp(-r.t / 0.5), atol=1e-8)
    (t_cross, block, what), = r.events
    assert block == "count" and t_cross == pytest.approx(0.5 * np.log(2), abs=1e-8)
    assert r["count.n"][-1] == 1


def test_python_block_errors_surface_as_solver_errors():
    class Broken(blocksim.Block):
        def __init__(self):
            super().__init__()
            self.add_output("y", feedthrough=False)
            self.add_states([0.0])

        def output(self, ctx, port, y):
            y[0] = ctx.x[0]

        def derivatives(self, ctx, dx):
            raise ValueError("model blew up")

    d = blocksim.Diagram()
    d.add_block("b", Broken())
    with pytest.raises(blocksim.SolverError, match="model blew up"):
        d.simulate(1.0)


def test_load_dict_file_overrides_and_round_trip(tmp_path):
    path = ROOT / "diagrams" / "dc_motor_pi.json"
    d = blocksim.load(path)
    assert d.parameters["Kp"] == 17 and d.options["t_end"] == 0.5
    base = d.simulate()
    faster = blocksim.load(path, Kp=30).simulate()
    assert faster["pid.u"][0] == pytest.approx(30.0)
    same = d.simulate(params={"pid.kp": 30})
    np.testing.assert_array_equal(same["pid.u"], faster["pid.u"])
    saved = tmp_path / "saved.json"
    d.save(saved)
    again = blocksim.load(saved).simulate()
    np.testing.assert_array_equal(again["motor.y"], base["motor.y"])
    from_dict = blocksim.load(json.loads(path.read_text()))
    np.testing.assert_array_equal(from_dict.simulate()["motor.y"], base["motor.y"])
    built = dc_motor()
    built.save(tmp_path / "built.json")
    np.testing.assert_array_equal(blocksim.load(tmp_path / "built.json").simulate(0.5, dt=1e-3)["motor.y"],
                                  built.simulate(0.5, dt=1e-3)["motor.y"])


def test_subsystems_from_python():
    lag = blocksim.Diagram()
    lag.add("Inport", "u")
    lag.add("TransferFunction", "f", num=[1], den=[1, 1])
    lag.add("Outport", "y")
    lag.connect("u.y", "f.u")
    lag.connect("f.y", "y.u")
    d = blocksim.Diagram()
    d.add("Step", "s", time=0)
    d.add_subsystem("a", lag)
    d.add_subsystem("b", lag)
    d.connect("s.y", "a.u")
    d.connect("a.y", "b.u")
    r = d.simulate(3.0, dt=0.5, rtol=1e-10, atol=1e-12, log=["b/f.y"])
    np.testing.assert_allclose(r["b/f.y"], 1 - np.exp(-r.t) * (1 + r.t), atol=1e-8)


def test_describe_block_types_pandas_plot_and_notebook_display():
    assert "PID" in blocksim.block_types() and "TransportDelay" in blocksim.block_types()
    assert "kp" in blocksim.describe("PID")
    assert {p["name"] for p in blocksim.block_params("Gain")} == {"k", "width"}
    r = dc_motor().simulate(0.05, dt=1e-3)
    df = r.to_pandas()
    assert list(df.columns) == r.keys() and df.index.name == "t"
    import matplotlib
    matplotlib.use("Agg")
    ax = r.plot(["motor.y"])
    assert ax.get_lines()[0].get_label() == "motor.y"
    assert "<table>" in r._repr_html_() and "samples" in repr(r)
    svg = dc_motor()._repr_svg_()
    assert svg is None or "<svg" in svg


def test_solver_choice_and_stats():
    adams = dc_motor().simulate(0.05, dt=1e-3, solver="adams")
    bdf = dc_motor().simulate(0.05, dt=1e-3, solver="bdf")
    assert np.max(np.abs(adams["motor.y"] - bdf["motor.y"])) < 1e-4
    with pytest.raises(blocksim.ParamError, match="must be one of bdf, adams"):
        dc_motor().simulate(0.05, solver="rk45")


def test_every_setting_of_the_table_is_a_keyword_and_checked_alike():
    d = blocksim.Diagram()
    d.add("Constant", "c")
    r = d.simulate(1, dt=0.5, min_event_gap=1e-12, log=["c.y"])
    assert list(r.keys()) == ["c.y"] and len(r) == 3
    with pytest.raises(blocksim.ParamError, match='"output_step": must be >= 0, got -0.5'):
        d.simulate(1, dt=-0.5)  # the CLI's --sim output_step=-0.5 gives the same message
    with pytest.raises(blocksim.ParamError, match='did you mean "min_event_gap"'):
        d.simulate(1, min_event_gaps=1e-12)


def test_set_params_in_place_and_params_with_python_blocks(tmp_path):
    class Twice(blocksim.Block):
        def __init__(self):
            super().__init__()
            self.add_input("u")
            self.add_output("y")

        def output(self, ctx, port, y):
            y[0] = 2 * ctx.u(0)

    d = blocksim.Diagram()
    d.add("Constant", "c", value=1.0)
    d.add_block("twice", Twice())
    d.add("Integrator", "i")
    d.connect("c.y", "twice.u")
    d.connect("twice.y", "i.u")
    assert abs(d.simulate(1, dt=0.5)["i.y"][-1] - 2) < 1e-9
    # Block parameters on a copy, Python block shared: the original is untouched.
    assert abs(d.simulate(1, dt=0.5, params={"c.value": 3.0})["i.y"][-1] - 6) < 1e-9
    assert d.block_params("c")["value"] == [1.0]
    d.set_params("c", value=0.5)
    assert abs(d.simulate(1, dt=0.5)["i.y"][-1] - 1) < 1e-9
    with pytest.raises(blocksim.DiagramError, match="width mismatch"):
        d.set_params("c", value=[1.0, 2.0])
    with pytest.raises(blocksim.DiagramError, match="needs a diagram loaded from a file"):
        d.simulate(1, params={"Kp": 1})


def test_params_reevaluate_the_parsed_document_without_reading_the_file(tmp_path):
    src = json.loads((ROOT / "diagrams" / "dc_motor_pi.json").read_text())
    path = tmp_path / "dc.json"
    path.write_text(json.dumps(src))
    d = blocksim.load(path)
    base = d.simulate()
    path.unlink()  # gone: params= must not need it
    changed = d.simulate(params={"Kp": 2 * src["parameters"]["Kp"]})
    assert not np.array_equal(changed["motor.y"], base["motor.y"])
    again = blocksim.load(ROOT / "diagrams" / "dc_motor_pi.json", Kp=2 * src["parameters"]["Kp"])
    assert np.array_equal(again.simulate()["motor.y"], changed["motor.y"])
