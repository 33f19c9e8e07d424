"""Runs that must stop and settings that must be refused, the same way from Python and the CLI:
Ctrl-C (blocksim.Interrupted, exit 130), the wall-clock timeout, max_samples, and every bad
simulation setting as a ParamError / exit 2 naming it."""
import json
import math
import os
import signal
import subprocess
import threading
import time

import pytest

import blocksim
from conftest import ROOT

LONG_RUN = ROOT / "tests" / "python" / "data" / "long_run.json"


def endless():
    """The diagram of data/long_run.json, built in Python: it runs for minutes."""
    d = blocksim.Diagram()
    d.add("Sine", "src", frequency=1000.0)
    d.add("TransferFunction", "lag", num=[1], den=[1, 1])
    d.connect("src.y", "lag.u")
    return d


ENDLESS = dict(t_end=1e4, dt=0.01, rtol=1e-10, atol=1e-12, timeout=30)  # timeout: a safety net


def sigint_after(seconds):
    """Sends SIGINT to this process after `seconds`; returns a list that receives the send time."""
    sent = []

    def fire():
        sent.append(time.perf_counter())
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(seconds, fire)
    timer.start()
    return timer, sent


def check_partial(result, stop_time):
    assert result is not None and not result.ok
    assert len(result) > 10
    assert result.t[-1] <= stop_time
    assert result["lag.y"].shape == result.t.shape


# --- A. Ctrl-C and the wall-clock budget ---

def test_ctrl_c_stops_simulate_within_0_2_s_as_keyboard_interrupt_with_partial_result():
    timer, sent = sigint_after(0.3)
    caught = None
    try:
        try:
            endless().simulate(**ENDLESS)
        except blocksim.SolverError:  # must not swallow Ctrl-C
            pytest.fail("Ctrl-C became a SolverError")
        except Exception:  # nor may a generic handler
            pytest.fail("Ctrl-C became an Exception")
    except KeyboardInterrupt as e:
        stopped = time.perf_counter()
        caught = e
    finally:
        timer.join()
    assert caught is not None, "simulate() returned instead of being interrupted"
    latency = stopped - sent[0]
    print(f"Ctrl-C -> blocksim.Interrupted: {latency * 1e3:.1f} ms")
    assert latency < 0.2
    assert type(caught) is blocksim.Interrupted
    assert not isinstance(caught, blocksim.Error)
    assert str(caught).startswith("interrupted at t = ")
    assert caught.time == pytest.approx(float(str(caught).split("= ")[1]))
    check_partial(caught.result, caught.time)
    assert caught.result.error == str(caught)


def test_ctrl_c_in_a_run_with_a_python_block_is_interrupted_too():
    class Lag(blocksim.Block):  # Python code runs at every evaluation: the handler may run there
        def __init__(self):
            super().__init__()
            self.add_input("u")
            self.add_output("y", feedthrough=False)
            self.add_states([0.0])

        def output(self, ctx, port, y):
            y[0] = ctx.x[0]

        def derivatives(self, ctx, dx):
            dx[0] = ctx.u(0) - ctx.x[0]

    d = blocksim.Diagram()
    d.add("Sine", "src", frequency=1000.0)
    d.add_block("lag", Lag())
    d.connect("src.y", "lag.u")
    timer, sent = sigint_after(0.3)
    try:
        with pytest.raises(blocksim.Interrupted, match="interrupted at t = ") as info:
            d.simulate(**ENDLESS)
        latency = time.perf_counter() - sent[0]
    finally:
        timer.join()
    print(f"Ctrl-C with a Python block -> blocksim.Interrupted: {latency * 1e3:.1f} ms")
    assert latency < 0.2
    check_partial(info.value.result, info.value.time)


def test_an_exception_from_a_custom_sigint_handler_propagates_as_is():
    class Stop(Exception):
        pass

    def handler(signum, frame):
        raise Stop("custom handler")

    previous = signal.signal(signal.SIGINT, handler)
    try:
        timer, _ = sigint_after(0.2)
        with pytest.raises(Stop, match="custom handler"):
            endless().simulate(**ENDLESS)
        timer.join()
    finally:
        signal.signal(signal.SIGINT, previous)


def test_a_handler_that_does_not_raise_lets_the_run_continue():
    hits = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: hits.append(signum))
    try:
        timer, _ = sigint_after(0.1)
        with pytest.raises(blocksim.SolverError, match="wall-clock timeout of 0.4 s"):
            endless().simulate(**{**ENDLESS, "timeout": 0.4})
        timer.join()
    finally:
        signal.signal(signal.SIGINT, previous)
    assert hits == [signal.SIGINT]


def test_timeout_from_python_is_a_solver_error_with_partial_result():
    t0 = time.perf_counter()
    with pytest.raises(blocksim.SolverError) as info:
        endless().simulate(**{**ENDLESS, "timeout": 0.3})
    elapsed = time.perf_counter() - t0
    assert 0.3 <= elapsed < 1.5  # compile + copy of the partial result; margin for a loaded CI
    assert not isinstance(info.value, KeyboardInterrupt)
    msg = str(info.value)
    assert msg.startswith("wall-clock timeout of 0.3 s reached at t = ")
    assert 'Hint: raise "timeout"' in msg
    check_partial(info.value.result, info.value.time)


def test_timeout_round_trips_through_saved_diagrams(tmp_path):
    d = blocksim.load(LONG_RUN)
    assert d.options["timeout"] == 60
    assert blocksim._core.default_options()["timeout"] == 0  # every setting, 0: none
    d.options["timeout"] = 0.2
    d.save(tmp_path / "saved.json")
    saved = json.loads((tmp_path / "saved.json").read_text())
    assert saved["simulation"]["timeout"] == 0.2
    with pytest.raises(blocksim.SolverError, match="wall-clock timeout of 0.2 s"):
        blocksim.load(tmp_path / "saved.json").simulate()


def start_cli(cli, *args):
    return subprocess.Popen([cli, "run", str(LONG_RUN), *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


def test_cli_sigint_writes_partial_results_and_exits_130(cli, tmp_path):
    out = tmp_path / "partial.csv"
    p = start_cli(cli, "--out", str(out), "-q")
    try:
        time.sleep(0.5)
        assert p.poll() is None, p.communicate()
        sent = time.perf_counter()
        p.send_signal(signal.SIGINT)
        _, err = p.communicate(timeout=10)
        latency = time.perf_counter() - sent
    finally:
        if p.poll() is None:
            p.kill()
    print(f"CLI: SIGINT -> exit: {latency * 1e3:.1f} ms")
    assert p.returncode == 130, err
    assert "interrupted at t = " in err and "simulation failed" not in err
    t_stop = float(err.split("interrupted at t = ")[1].split()[0])
    rows = out.read_text().splitlines()
    assert rows[0] == "t,src.y,lag.y"
    assert f"wrote the {len(rows) - 1} samples logged before the interruption to {out}" in err
    assert len(rows) > 10
    assert float(rows[-1].split(",")[0]) <= t_stop * (1 + 1e-9)  # printed to 10 digits
    assert latency < 0.5


def test_cli_timeout_from_the_command_line_and_from_the_file(cli, tmp_path):
    out = tmp_path / "r.csv"
    t0 = time.perf_counter()
    r = subprocess.run([cli, "run", str(LONG_RUN), "--timeout", "0.3", "--out", str(out), "-q"],
                       capture_output=True, text=True, timeout=30)
    assert time.perf_counter() - t0 < 2
    assert r.returncode == 1, r.stderr
    assert "simulation failed: wall-clock timeout of 0.3 s reached at t = " in r.stderr
    assert len(out.read_text().splitlines()) > 10
    doc = json.loads(LONG_RUN.read_text())
    doc["simulation"]["timeout"] = 0.2
    path = tmp_path / "short.json"
    path.write_text(json.dumps(doc))
    r = subprocess.run([cli, "run", str(path), "-q"], capture_output=True, text=True, timeout=30)
    assert r.returncode == 1 and "wall-clock timeout of 0.2 s" in r.stderr, r.stderr
    r = subprocess.run([cli, "run", str(path), "--timeout", "-1"], capture_output=True, text=True,
                       timeout=30)
    assert r.returncode == 2 and 'parameter "timeout"' in r.stderr, r.stderr


# --- C. Settings: Python and the CLI accept and reject the same values ---

BAD_SETTINGS = [
    ({"rtol": 0}, "rtol", "must be in (0, 1), got 0"),
    ({"rtol": 1}, "rtol", "must be in (0, 1), got 1"),
    ({"rtol": 2}, "rtol", "must be in (0, 1), got 2"),
    ({"rtol": -1e-6}, "rtol", "got -1e-6"),
    ({"atol": -1}, "atol", "must be >= 0, got -1"),
    ({"t_end": 0}, "t_end", "must be > t_start = 0, got 0"),
    ({"t_end": -1}, "t_end", "> t_start"),
    ({"t_start": 20, "t_end": 10}, "t_end", "> t_start = 20, got 10"),
    ({"max_step": -1}, "max_step", "got -1"),
    ({"initial_step": -0.5}, "initial_step", "got -0.5"),
    ({"max_steps": 0}, "max_steps", ""),
    ({"max_steps": 1.5}, "max_steps", "expected an integer"),
    ({"max_steps": 1e16}, "max_steps", "expected an integer of at most 1e15"),
    ({"output_step": -0.1}, "output_step", "got -0.1"),
    ({"output_step": 1e-12}, "output_step",
     "1e-12 over [0, 10] gives 1e13 samples, more than max_samples = 1e7"),
    ({"output_step": 0.01, "max_samples": 100}, "output_step",
     "0.01 over [0, 10] gives 1001 samples, more than max_samples = 100"),
    ({"output_times": [0.5, 1, 2], "max_samples": 2}, "output_times",
     "3 times, more than max_samples = 2"),
    ({"max_consecutive_events": 0}, "max_consecutive_events", ""),
    ({"max_samples": 0}, "max_samples", ""),
    ({"max_samples": 2.5}, "max_samples", "expected an integer"),
    ({"timeout": -1}, "timeout", "got -1"),
    ({"solver": "rk4"}, "solver", "must be one of bdf, adams"),
    ({"log_steps": 1}, "log_steps", "expected true or false"),
    ({"tiemout": 1}, "tiemout", 'did you mean "timeout"?'),
]

GOOD_SETTINGS = [
    {"atol": 0},  # a pure relative tolerance
    {"rtol": 0.5},
    {"output_step": 0},  # 0: not given (every step is logged)
    {"max_step": 0, "initial_step": 0, "timeout": 0},
    {"output_times": [0.5, 1], "max_samples": 2},
    {"output_step": 0.25, "t_end": 1, "max_samples": 5},
    {"max_samples": 10**12},
]


def small_diagram():
    d = blocksim.Diagram()
    d.add("Constant", "c")
    d.add("Integrator", "i", x0=[1.0])
    d.connect("c.y", "i.u")
    return d


def small_file(tmp_path, settings):
    doc = {"version": 1,
           "blocks": [{"name": "c", "type": "Constant"},
                      {"name": "i", "type": "Integrator", "params": {"x0": [1.0]}}],
           "connections": [["c.y", "i.u"]],
           "simulation": settings}
    path = tmp_path / "settings.json"
    path.write_text(json.dumps(doc))
    return path


@pytest.mark.parametrize("settings,name,fragment", BAD_SETTINGS,
                         ids=[json.dumps(s) for s, _, _ in BAD_SETTINGS])
def test_bad_setting_is_refused_by_python_and_the_cli_alike(cli, tmp_path, settings, name,
                                                            fragment):
    with pytest.raises(blocksim.ParamError) as info:
        small_diagram().simulate(**settings)
    msg = str(info.value)
    assert isinstance(info.value, ValueError)
    assert msg.startswith(f'simulation: parameter "{name}": '), msg
    assert fragment in msg
    r = subprocess.run([cli, "run", str(small_file(tmp_path, settings)), "-q"],
                       capture_output=True, text=True, timeout=30)
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert f'"{name}"' in r.stderr and fragment in r.stderr, r.stderr
    assert "Traceback" not in r.stderr and "terminate" not in r.stderr


@pytest.mark.parametrize("settings", GOOD_SETTINGS, ids=json.dumps)
def test_edge_settings_are_accepted_by_python_and_the_cli_alike(cli, tmp_path, settings):
    r = small_diagram().simulate(**settings)
    assert r.ok and len(r) >= 2
    p = subprocess.run([cli, "run", str(small_file(tmp_path, settings)), "-q"],
                       capture_output=True, text=True, timeout=30)
    assert p.returncode == 0, p.stderr


@pytest.mark.parametrize("name,value", [
    ("t_start", math.nan), ("t_end", math.inf), ("rtol", math.nan), ("atol", math.inf),
    ("max_step", math.inf), ("initial_step", math.nan), ("output_step", math.nan),
    ("output_times", [0.1, math.inf]), ("timeout", math.inf), ("max_steps", 10**30),
    ("max_samples", 10**400), ("rtol", 1 + 2j), ("rtol", None), ("rtol", [1e-6]),
    ("rtol", "1e-6"), ("log", [1]), ("log", "lag.y"), ("output_times", {"a": 1}),
])
def test_values_only_python_can_pass_are_param_errors_too(name, value):
    with pytest.raises(blocksim.ParamError, match=f'^simulation: parameter "{name}'):
        small_diagram().simulate(**{name: value})


def test_every_step_logging_stops_at_max_samples_with_partial_result():
    with pytest.raises(blocksim.SolverError, match="logged max_samples = 300 rows") as info:
        endless().simulate(**{**ENDLESS, "dt": None, "output_step": 0, "max_samples": 300})
    assert len(info.value.result) == 300
    assert not info.value.result.ok
