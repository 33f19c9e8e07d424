"""Hostile and unusual input through the CLI: every case ends in a located error (exit 2), a
clean simulation failure (exit 1) or a correct run (exit 0), never a crash or a hang."""
import csv
import json
import math
import os
import subprocess
import time

import pytest

from conftest import BUILD, ROOT

DIAGRAMS = ROOT / "diagrams"
PLUGIN = BUILD / "tests" / "libtest_good_plugin.so"


def run(cli, *args, timeout=30):
    return subprocess.run([cli, *map(str, args)], capture_output=True, text=True,
                          timeout=timeout)


def write(path, doc):
    path.write_text(json.dumps(doc))
    return path


def columns(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return {name: [float(r[i]) for r in rows[1:]] for i, name in enumerate(rows[0])}


# --- structure ---------------------------------------------------------------------------

def test_controller_and_plant_subsystems_in_feedback_equal_the_flat_loop(cli, tmp_path):
    r = run(cli, "run", DIAGRAMS / "subsystem_feedback.json", "--out", tmp_path / "sub.csv", "-q")
    assert r.returncode == 0, r.stderr
    flat = {
        "version": 1,
        "blocks": [
            {"name": "ref", "type": "Step", "params": {"time": 0}},
            {"name": "pid", "type": "PID", "params": {"kp": 4, "ki": 3}},
            {"name": "lag", "type": "TransferFunction", "params": {"num": [1], "den": [0.5, 1]}},
        ],
        "connections": [["ref.y", "pid.r"], ["pid.u", "lag.u"], ["lag.y", "pid.y"]],
        "simulation": {"t_end": 4, "output_step": 0.05, "rtol": 1e-9, "atol": 1e-12},
        "log": ["lag.y", "pid.u"],
    }
    r = run(cli, "run", write(tmp_path / "flat.json", flat), "--out", tmp_path / "flat.csv", "-q")
    assert r.returncode == 0, r.stderr
    sub, ref = columns(tmp_path / "sub.csv"), columns(tmp_path / "flat.csv")
    assert sub["plant.y"] == ref["lag.y"]  # bit-identical
    assert sub["ctrl.u"] == ref["pid.u"]
    # Closed loop (8 s + 6) / (s^2 + 10 s + 6), step response by partial fractions.
    p1, p2 = -5 + math.sqrt(19), -5 - math.sqrt(19)
    for t, y in zip(sub["t"], sub["plant.y"]):
        exact = (1 + (8 * p1 + 6) / (p1 * (p1 - p2)) * math.exp(p1 * t)
                 + (8 * p2 + 6) / (p2 * (p2 - p1)) * math.exp(p2 * t))
        assert abs(y - exact) < 1e-7


def test_feedback_between_subsystem_files_two_levels_deep(cli, tmp_path):
    (tmp_path / "ctrl.json").write_text((DIAGRAMS / "subsystems" / "pi_controller.json").read_text())
    (tmp_path / "lag.json").write_text((DIAGRAMS / "subsystems" / "first_order_lag.json").read_text())
    loop = {"version": 1, "blocks": [
        {"name": "r", "type": "Inport"},
        {"name": "ctrl", "type": "Subsystem", "file": "ctrl.json", "params": {"kp": 4, "ki": 3}},
        {"name": "plant", "type": "Subsystem", "file": "lag.json", "params": {"tau": 0.5}},
        {"name": "y", "type": "Outport"}],
        "connections": [["r.y", "ctrl.r"], ["ctrl.u", "plant.u"], ["plant.y", "ctrl.y"],
                        ["plant.y", "y.u"]]}
    write(tmp_path / "loop.json", loop)
    top = {"version": 1, "blocks": [
        {"name": "ref", "type": "Step", "params": {"time": 0}},
        {"name": "loop", "type": "Subsystem", "file": "loop.json"}],
        "connections": [["ref.y", "loop.r"]],
        "simulation": {"t_end": 4, "output_step": 0.05, "rtol": 1e-9, "atol": 1e-12},
        "log": ["loop.y"]}
    r = run(cli, "run", write(tmp_path / "top.json", top), "--out", tmp_path / "top.csv", "-q")
    assert r.returncode == 0, r.stderr
    r = run(cli, "run", DIAGRAMS / "subsystem_feedback.json", "--out", tmp_path / "sub.csv", "-q")
    assert columns(tmp_path / "top.csv")["loop.y"] == columns(tmp_path / "sub.csv")["plant.y"]


def test_json_nested_100000_deep_is_refused_at_once(cli, tmp_path):
    f = tmp_path / "deep.json"
    f.write_text('{"version": 1, "blocks": ' + "[" * 100000 + "]" * 100000 + "}")
    r = run(cli, "validate", f)
    assert r.returncode == 2
    assert "deep.json:1:" in r.stderr and "nested deeper than 256" in r.stderr


# --- files -------------------------------------------------------------------------------

def test_a_fifo_is_refused_without_blocking(cli, tmp_path):
    fifo = tmp_path / "pipe.json"
    os.mkfifo(fifo)
    for cmd in ("validate", "run"):
        r = run(cli, cmd, fifo, timeout=10)  # blocking on the FIFO would time out
        assert r.returncode == 2 and "not a regular file" in r.stderr, r.stderr
    top = write(tmp_path / "top.json", {"version": 1, "blocks": [
        {"name": "s", "type": "Subsystem", "file": "pipe.json"}]})
    r = run(cli, "validate", top, timeout=10)
    assert r.returncode == 2 and "top.json:/blocks/0/file" in r.stderr
    assert "not a regular file" in r.stderr


@pytest.mark.parametrize("path,why", [("/dev/zero", "not a regular file"),
                                      ("/dev/null", "not a regular file"),
                                      ("/tmp", "is a folder")])
def test_devices_and_directories_are_refused(cli, path, why):
    r = run(cli, "validate", path, timeout=10)
    assert r.returncode == 2 and why in r.stderr, r.stderr


def test_size_limit_is_checked_before_reading(cli, tmp_path):
    big = tmp_path / "big.json"
    with open(big, "wb") as f:  # sparse: 65 MiB that were never written
        f.truncate(65 << 20)
    start = time.monotonic()
    r = run(cli, "validate", big)
    assert r.returncode == 2 and "more than the limit of 67108864" in r.stderr
    assert time.monotonic() - start < 5


def test_symlink_to_itself_is_self_inclusion(cli, tmp_path):
    a = write(tmp_path / "a.json", {"version": 1, "blocks": [
        {"name": "s", "type": "Subsystem", "file": "link.json"}]})
    os.symlink(a, tmp_path / "link.json")
    r = run(cli, "validate", a)
    assert r.returncode == 2
    assert "a.json:/blocks/0/file" in r.stderr and "includes itself" in r.stderr


def test_fan_out_bomb_is_stopped_well_under_a_second(cli):
    start = time.monotonic()
    r = run(cli, "validate", ROOT / "tests" / "bad_diagrams" / "bomb_0.json")
    elapsed = time.monotonic() - start
    assert r.returncode == 2 and "more than 20000 subsystem instances" in r.stderr
    assert elapsed < 3, elapsed  # about 0.2 s on the 2-core CI machine


# --- cost --------------------------------------------------------------------------------

def test_wide_fan_out_and_high_order_transfer_function_validate_quickly(cli, tmp_path):
    # The largest transfer function allowed (order 1000; 20,000 once hung in balancing) and a
    # 100,000-way fan-out.
    n = 100000
    fan = {"version": 1,
           "blocks": [{"name": "c", "type": "Constant"}]
           + [{"name": f"g{i}", "type": "Gain"} for i in range(n)],
           "connections": [{"from": "c.y", "to": [f"g{i}.u" for i in range(n)]}]}
    tf = {"version": 1, "blocks": [
        {"name": "u", "type": "Step"},
        {"name": "tf", "type": "TransferFunction",
         "params": {"num": [1.0], "den": [1.0] + [1e-3] * 1000}}],
        "connections": [["u.y", "tf.u"]]}
    for doc, name in ((fan, "fan.json"), (tf, "tf.json")):
        start = time.monotonic()
        r = run(cli, "validate", write(tmp_path / name, doc))
        elapsed = time.monotonic() - start
        assert r.returncode == 0, r.stderr
        assert elapsed < 6, (name, elapsed)  # about 0.7 s and 0.15 s on the CI machine


# --- plugins -----------------------------------------------------------------------------

@pytest.fixture()
def plugin_diagram(tmp_path):
    assert PLUGIN.exists(), PLUGIN
    return write(tmp_path / "uses_plugin.json", {
        "version": 1, "plugins": [str(PLUGIN)],
        "blocks": [{"name": "c", "type": "Constant", "params": {"value": 3}},
                   {"name": "x", "type": "TestDoubler"}],
        "connections": [["c.y", "x.u"]],
        "simulation": {"t_end": 1, "output_step": 0.5}})


def test_validate_never_loads_plugins(cli, plugin_diagram):
    r = run(cli, "validate", plugin_diagram)
    assert r.returncode == 0, r.stderr
    assert "1 blocks not checked" in r.stdout
    assert 'block "x" (type TestDoubler): not checked' in r.stdout
    assert str(PLUGIN) in r.stdout and "validate does not load" in r.stdout


def test_run_needs_consent_to_load_a_diagrams_plugins(cli, plugin_diagram, tmp_path):
    r = run(cli, "run", plugin_diagram, "-q")
    assert r.returncode == 2
    assert "uses_plugin.json:/plugins/0" in r.stderr and str(PLUGIN) in r.stderr
    assert "--allow-plugins" in r.stderr
    out = tmp_path / "r.json"
    r = run(cli, "run", "--allow-plugins", plugin_diagram, "-q", "--out", out)
    assert r.returncode == 0, r.stderr
    assert json.loads(out.read_text())["signals"]["x.y"][-1] == 6.0
    r = run(cli, "--plugin", PLUGIN, "run", plugin_diagram, "-q")  # named by the user: consent
    assert r.returncode == 0, r.stderr
    r = run(cli, "--plugin", PLUGIN, "validate", plugin_diagram)
    assert r.returncode == 0 and r.stdout.strip().endswith(": ok"), r.stdout


# --- Python: the same rules as the files -------------------------------------------------

def test_python_values_that_contain_themselves_or_nest_too_deep_are_param_errors():
    import blocksim
    cyclic = []
    cyclic.append(cyclic)
    deep = 0
    for _ in range(10000):
        deep = [deep]
    for value in (cyclic, deep, {"a": cyclic}):
        with pytest.raises(blocksim.ParamError, match="nested deeper than 256 levels"):
            blocksim.Diagram().add("Gain", "g", k=value)
    with pytest.raises(blocksim.ParamError, match="nested deeper than 256"):
        blocksim.load({"version": 1, "blocks": deep})


def test_integers_beyond_2_53_are_rejected_in_python_as_in_files(tmp_path):
    import blocksim
    for value in (2**53 + 1, -(2**53) - 1, 2**200):
        with pytest.raises(blocksim.ParamError, match="beyond 2\\^53"):
            blocksim.Diagram().add("Constant", "c", value=value)
    blocksim.Diagram().add("Constant", "c", value=2**53)  # exact: accepted
    f = write(tmp_path / "big.json", {"version": 1, "blocks": [
        {"name": "c", "type": "Constant", "params": {"value": 2**53 + 1}}]})
    with pytest.raises(blocksim.DiagramError, match="big.json:1:.*beyond 2\\^53"):
        blocksim.load(f)


def test_python_load_needs_consent_for_plugins(plugin_diagram):
    import blocksim
    with pytest.raises(blocksim.DiagramError, match="allow_plugins=True") as err:
        blocksim.load(plugin_diagram)
    assert str(PLUGIN) in str(err.value) and "/plugins/0" in str(err.value)
    d = blocksim.load(plugin_diagram, allow_plugins=True)
    assert d.simulate()["x.y"][-1] == 6.0


def test_python_load_of_subsystem_feedback_equals_the_cli(cli, tmp_path):
    import blocksim
    r = blocksim.load(DIAGRAMS / "subsystem_feedback.json").simulate()
    run(cli, "run", DIAGRAMS / "subsystem_feedback.json", "--out", tmp_path / "c.csv", "-q")
    assert list(r["plant.y"]) == columns(tmp_path / "c.csv")["plant.y"]


# --- numerically degenerate models: a located failure in bounded time --------------------

STORM_ZOH = {"version": 1, "blocks": [
    {"name": "s", "type": "Sine"},
    {"name": "zoh", "type": "ZeroOrderHold", "params": {"sample_time": 1e-20}}],
    "connections": [["s.y", "zoh.u"]]}
STORM_PULSE = {"version": 1, "blocks": [{"name": "p", "type": "Pulse", "params": {"period": 1e-300}}]}
DENORMAL = {"version": 1, "blocks": [
    {"name": "r", "type": "Step"}, {"name": "g", "type": "Gain", "params": {"k": 1e-310}},
    {"name": "x", "type": "Integrator"}], "connections": [["r.y", "g.u"], ["g.y", "x.u"]],
    "simulation": {"t_end": 2, "output_step": 0.01}}


@pytest.mark.parametrize("case,args,code,fragments", [
    ("zoh_storm", [], 1, ['rounds of time events at t = 0, the last by block "zoh"']),
    ("pulse_storm", [], 1, ['the last by block "p" (type Pulse)']),
    ("denormal_gain", [], 0, []),
    ("vanishing_boundary_layer", ["--set", "boundary=1e-300"], 1,
     ["chattering", "smc: zero crossing"]),
    # A layer this thin is a sign: the chattering guard or the stall guard ends it, whichever
    # trips first (which depends on the Newton iteration's Jacobian).
    ("tiny_boundary_layer", ["--set", "boundary=1e-12"], 1,
     [("the solver is stuck", "chattering"), "smc: zero crossing"]),
    ("vanishing_delay", ["--set", "delay.delay=1e-9"], 1,
     ['block "delay" (type TransportDelay) limits the step to 1e-9 s', "a delay this short"]),
])
def test_degenerate_models_end_in_bounded_time(cli, tmp_path, case, args, code, fragments):
    docs = {"zoh_storm": STORM_ZOH, "pulse_storm": STORM_PULSE, "denormal_gain": DENORMAL}
    if case in docs:
        path = write(tmp_path / f"{case}.json", docs[case])
    elif case == "vanishing_delay":
        path = DIAGRAMS / "paper" / "e4_smc.json"
    else:
        path = DIAGRAMS / "paper" / "e1_smc.json"
    start = time.monotonic()
    r = run(cli, "run", path, "-q", *args, timeout=60)
    elapsed = time.monotonic() - start
    assert r.returncode == code, r.stderr
    for f in fragments:  # a tuple: any one of them
        assert any(g in r.stderr for g in (f if isinstance(f, tuple) else (f,))), (f, r.stderr)
    assert "nan" not in r.stderr.lower()
    assert elapsed < 10, elapsed  # all well under a second on the CI machine


def test_long_names_are_shortened_and_pointers_escaped(cli, tmp_path):
    n = "q" * 100000
    doc = {"version": 1, "parameters": {n: 1},
           "blocks": [{"name": n, "type": "T" * 100000}, {"name": n},
                      {"name": "g", "type": "Gain", "params": {n: 1, "a/b~c": 2}}],
           "connections": [[n + ".y", "g.u"], ["g.y", n]], "log": [n]}
    r = run(cli, "validate", write(tmp_path / "long.json", doc))
    assert r.returncode == 2
    lines = r.stderr.splitlines()
    assert lines[0].startswith(f"{len(lines) - 1} problems in ")  # the count is the true one
    assert max(len(line) for line in r.stderr.splitlines()) < 1000
    assert "long.json:/blocks/2/params/a~1b~0c" in r.stderr  # RFC 6901 escapes


def test_a_long_broken_parameter_chain_costs_linear_time(cli, tmp_path):
    n = 100000
    params = {f"a{i}": f"a{i + 1}+1" for i in range(n)}
    params[f"a{n}"] = 1
    start = time.monotonic()
    r = run(cli, "validate", write(tmp_path / "chain.json", {"version": 1, "parameters": params,
                                                             "blocks": []}), timeout=60)
    elapsed = time.monotonic() - start
    assert r.returncode == 2
    assert "chain.json:/parameters/a0: " in r.stderr and "chain of more than 256" in r.stderr
    # About 3 s on an idle machine (20 s seen with a build beside it); walking the chain again
    # per name took minutes.
    assert elapsed < 60, elapsed


def test_many_misspelt_names_over_many_blocks_cost_linear_time(cli, tmp_path):
    # 100,000 connections to misspelt blocks among 100,000: "did you mean" for each one was
    # quadratic; the load's suggestion budget ranks the first few and lists the rest.
    n = 100000
    doc = {"version": 1, "blocks": [{"name": f"blk{i}", "type": "Gain"} for i in range(n)],
           "connections": [[f"blk{i}.y", f"bkl{i}.u"] for i in range(n)]}
    start = time.monotonic()
    r = run(cli, "validate", write(tmp_path / "typos.json", doc), timeout=60)
    elapsed = time.monotonic() - start
    assert r.returncode == 2
    assert r.stderr.startswith(f"{n} problems in ")
    assert 'unknown block "bkl0". Hint: did you mean "blk0"?' in r.stderr
    assert elapsed < 15, elapsed  # about 1.2 s on the CI machine
