"""Every parameter of every block type can be set by name as a file writes it: from Python
(simulate(params=), load(overrides=)) and from the command line (--set, read as JSON, else as
text for a text parameter or an expression for a numeric one). The reference is the block that
Diagram.add builds with the typed value (what a file's "params" hold once read)."""
import json
import subprocess

import pytest

import blocksim
from blocksim import _core

_NUMERIC = {"number", "integer", "vector", "matrix"}


# Values for the types whose defaults are not a valid block (as tests/buildable_params.hpp).
_MINIMAL = {
    "TimeTable": {"time": [0.0, 1.0], "values": [0.0, 1.0]},
    "Lookup1D": {"breakpoints": [0.0, 1.0], "table": [0.0, 1.0]},
    "Lookup2D": {"row_breakpoints": [0.0, 1.0], "column_breakpoints": [0.0, 1.0],
                 "table": [[0.0, 1.0], [1.0, 2.0]]},
    "Fcn": {"expr": "sin(u) * t"},
    "FromTable": {"time": [0.0, 1.0], "values": [0.0, 1.0]},
    "ToFile": {"file": "unused.csv"},
    **{t: {"sample_time": 0.1} for t in ("UnitDelay", "DiscreteTransferFunction",
                                         "DiscreteStateSpace", "DiscreteIntegrator",
                                         "ZeroOrderHold", "RateLimiter", "Backlash")},
}


def _base(type_, param, tmp_path):
    """Parameters that build the type, for setting `param` (FromTable's file replaces its
    arrays, a Fcn with other inputs needs an expression that holds for any number of them)."""
    p = {row["name"]: row["default"] for row in _core.block_params(type_)}
    p.update(_MINIMAL.get(type_, {}))
    if type_ == "Fcn" and param == "inputs":
        p["expr"] = "2*t"
    if type_ == "Integrator" and param == "reset_to":
        p["reset"] = "rising"  # reset_to = "input" needs a reset edge
    if type_ == "FromTable" and param == "file":
        p.update(time=[], values=[], file=_csv(tmp_path, "a.csv"))
    return p


def _csv(tmp_path, name):
    path = tmp_path / name
    path.write_text("t,y\n0,0\n1,2\n")
    return str(path)


def _candidates(row, default, tmp_path):
    """Values of the row's kind other than its default, the likeliest valid first."""
    kind = row["kind"]
    if kind == "number":
        x = default if isinstance(default, (int, float)) else 0.0
        return [x + 0.5, 2 * x + 1, x / 2, x - 0.5, 0.25, 0.75, 2.0, -1.0, 1e-3]
    if kind == "integer":
        return [default + 1, default + 2, default - 1, 2, 3, 0]
    if kind == "boolean":
        return [not default]
    if kind == "string":
        allowed = row["allowed"]
        choices = allowed[len("one of "):].split(", ") if allowed.startswith("one of ") else []
        return choices + ["+-", "-+", "*/", "/*", "u*2", "sin(u) + 1", _csv(tmp_path, "b.csv")]
    if kind == "vector":
        v = [x for x in default if isinstance(x, (int, float))]
        return [[2 * x for x in v], [x + 1 for x in v], [1.0, 2.0], [0.5], [1.0, 2.0, 3.0],
                [2.0, 1.0]]
    if kind == "matrix":
        doubled = [[2 * x + 1 if isinstance(x, (int, float)) else 1.0 for x in r] for r in default]
        return [doubled, [[2.0]], [[0.0], [2.0]], [[1.0, 0.0], [0.0, 1.0]], [[-1.0]]]
    return [["a"]]


def _built(type_, params):
    d = blocksim.Diagram()
    d.add(type_, "b", **params)
    return d


@pytest.fixture(scope="module")
def settings(tmp_path_factory):
    """(type, row, base, value, expected params, same ports) for every parameter of every type,
    with the first candidate value the reference accepts and that changes the block."""
    tmp = tmp_path_factory.mktemp("tables")
    out, missing = [], []
    for type_ in _core.block_types():
        if type_ in ("Inport", "Outport"):
            continue
        for row in _core.block_params(type_):
            base = _base(type_, row["name"], tmp)
            d0 = _built(type_, base)
            before = d0.block_params("b")
            for value in _candidates(row, before[row["name"]], tmp):
                try:
                    d = _built(type_, {**base, row["name"]: value})
                except (blocksim.ParamError, blocksim.DiagramError):
                    continue
                if d.block_params("b") != before:
                    out.append((type_, row, base, value, d.block_params("b"),
                                d.ports("b") == d0.ports("b")))
                    break
            else:
                missing.append(f"{type_}.{row['name']}")
    assert not missing, f"no value found for {missing}"
    assert {row["kind"] for _, row, *_ in out} >= _NUMERIC | {"boolean", "string"}
    return out


def test_simulate_params_set_every_parameter_as_the_file_does(settings):
    for type_, row, base, value, expected, _ in settings:
        d = _built(type_, base)
        forms = [({}, value)]
        if row["kind"] in ("number", "integer"):
            forms.append(({"half": value / 2}, "2*half"))  # an expression of the parameters
        for parameters, given in forms:
            d.parameters = parameters
            copy = d._with_overrides({f"b.{row['name']}": given})
            assert copy.block_params("b") == expected, (type_, row["name"], given)


def _document(settings, tmp_path):
    """One diagram with a block per parameter whose value keeps its ports (inputs driven by
    Constants), the --set text of each value (bare text for text kinds, an expression of a
    diagram parameter for numeric kinds, JSON for the rest) and the Python value of each (the
    same strings, and booleans as booleans)."""
    doc = {"version": 1, "parameters": {}, "blocks": [], "connections": []}
    sets, values, expected = {}, {}, {}
    for i, (type_, row, base, value, params, same_ports) in enumerate(settings):
        if not same_ports:
            continue
        name = f"b{i}"
        doc["blocks"].append({"name": name, "type": type_, "params": base})
        for port, width in _built(type_, base).ports("b").inputs.items():
            doc["blocks"].append({"name": f"{name}_{port}", "type": "Constant",
                                  "params": {"value": [0.5] * width}})
            doc["connections"].append([f"{name}_{port}.y", f"{name}.{port}"])
        kind = row["kind"]
        if kind == "string":
            text = value
        elif kind in ("number", "integer"):
            doc["parameters"][f"half{i}"] = value / 2
            text = f"2*half{i}"
        elif kind in ("vector", "matrix"):
            doc["parameters"][f"given{i}"] = value
            text = f"given{i}"
        else:
            text = json.dumps(value)
        sets[f"{name}.{row['name']}"] = text
        values[f"{name}.{row['name']}"] = value if kind == "boolean" else text
        expected[name] = params
    path = tmp_path / "all.json"
    path.write_text(json.dumps(doc))
    assert len(expected) > 150
    return path, sets, values, expected


def test_load_overrides_set_every_parameter_as_the_file_does(settings, tmp_path):
    path, _, values, expected = _document(settings, tmp_path)
    d = blocksim.load(path, overrides=values)  # strings: text, or expressions
    for name, params in expected.items():
        assert d.block_params(name) == params, name


def test_cli_set_sets_every_parameter_as_the_file_does(settings, tmp_path, cli):
    path, sets, _, expected = _document(settings, tmp_path)
    args = [cli, "graph", str(path), "--json"]
    for target, text in sets.items():
        args += ["--set", f"{target}={text}"]
    r = subprocess.run(args, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    loaded = {b["name"]: b["params"] for b in json.loads(r.stdout)["blocks"]}
    for name, params in expected.items():
        assert loaded[name] == params, name


PI_LOOP = {
    "version": 1, "parameters": {"Kp": 2},
    "blocks": [{"name": "r", "type": "Step", "params": {"time": 2, "initial": 1, "final": 0.2}},
               {"name": "e", "type": "Sum", "params": {"signs": "+-"}},
               {"name": "pi", "type": "PID",
                "params": {"kp": "Kp", "ki": 4, "u_max": 0.5, "anti_windup": "clamping",
                           "input": "error"}},
               {"name": "plant", "type": "TransferFunction",
                "params": {"num": [1], "den": [1, 1]}}],
    "connections": [["r.y", "e.u1"], ["plant.y", "e.u2"], ["e.y", "pi.e"], ["pi.u", "plant.u"]],
    "simulation": {"t_end": 5, "output_times": [1.0, 2.5, 3.0, 5.0]}}


def test_text_parameters_from_every_front_end_run_as_the_file(tmp_path, cli):
    """--set pi.anti_windup=none (quoted or not), load(overrides=), simulate(params=) and a sweep
    run as the file that writes "none"; the saturated loop leaves the limit later without
    anti-windup, so the answer differs from the file's clamping (the test can fail)."""
    path = tmp_path / "pi.json"
    path.write_text(json.dumps(PI_LOOP))
    written = json.loads(json.dumps(PI_LOOP))
    written["blocks"][2]["params"]["anti_windup"] = "none"
    reference = blocksim.load(written).simulate()["plant.y"]
    clamped = blocksim.load(path).simulate()["plant.y"]
    assert abs(reference[2] - clamped[2]) > 1e-3
    assert list(blocksim.load(path, overrides={"pi.anti_windup": "none"}).simulate()["plant.y"]) \
        == list(reference)
    assert list(blocksim.load(path).simulate(params={"pi.anti_windup": "none"})["plant.y"]) \
        == list(reference)
    for text in ("none", '"none"'):
        out = tmp_path / "r.json"
        r = subprocess.run([cli, "run", str(path), "--set", f"pi.anti_windup={text}", "-q",
                            "--out", str(out)], capture_output=True, text=True, timeout=60)
        assert r.returncode == 0, r.stderr
        assert json.loads(out.read_text())["signals"]["plant.y"] == pytest.approx(
            list(reference), rel=1e-12)
    r = subprocess.run([cli, "sweep", str(path), "--set", "pi.anti_windup=none", "-q",
                        "--final-value", "plant.y"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert float(r.stdout.splitlines()[1].split(",")[-1]) == pytest.approx(reference[-1],
                                                                          rel=1e-12)
    cases = tmp_path / "cases.csv"  # a case file's text values are in double quotes
    cases.write_text('pi.anti_windup\n"none"\n')
    r = subprocess.run([cli, "sweep", str(path), "--cases", str(cases), "-q",
                        "--final-value", "plant.y"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert float(r.stdout.splitlines()[1].split(",")[-1]) == pytest.approx(reference[-1],
                                                                          rel=1e-12)


def test_a_bad_choice_names_the_block_the_parameter_and_the_choices(tmp_path, cli):
    path = tmp_path / "pi.json"
    path.write_text(json.dumps(PI_LOOP))
    with pytest.raises(blocksim.Error,
                       match=r'overrides=\{"pi.anti_windup": \.\.\.\}: block "pi" \(type PID\): '
                             r'parameter "anti_windup": must be one of none, clamping, '
                             r'back_calculation, got "clamp"'):
        blocksim.load(path, overrides={"pi.anti_windup": "clamp"})
    r = subprocess.run([cli, "run", str(path), "--set", "pi.anti_windup=clamp", "-q"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2
    assert '--set pi.anti_windup: block "pi" (type PID): parameter "anti_windup": must be one ' \
           'of none, clamping, back_calculation, got "clamp"' in r.stderr
    assert 'did you mean "clamping"?' in r.stderr
    # A numeric parameter still evaluates text as an expression of the diagram's parameters.
    assert blocksim.load(path, overrides={"pi.kp": "2*Kp+1"}).block_params("pi")["kp"] == 5.0


def test_python_sweep_cases_set_text_parameters_as_the_file(tmp_path):
    """sweep(params=) and sweep(cases=) with text values (a list, a list of dicts, a CSV file
    read by pandas) run each case as the file that writes its value."""
    path = tmp_path / "pi.json"
    path.write_text(json.dumps(PI_LOOP))
    finals = {}
    for aw in ("none", "clamping", "back_calculation"):
        written = json.loads(json.dumps(PI_LOOP))
        written["blocks"][2]["params"]["anti_windup"] = aw
        finals[aw] = blocksim.load(written).simulate()["plant.y"][-1]
    assert abs(finals["none"] - finals["clamping"]) > 1e-3
    csv = tmp_path / "cases.csv"
    csv.write_text("pi.anti_windup,Kp\nnone,2\nback_calculation,2\n")
    runs = [blocksim.sweep(path, {"pi.anti_windup": list(finals)}, final_values=["plant.y"],
                           progress=False),
            blocksim.sweep(path, cases=[{"pi.anti_windup": aw} for aw in finals],
                           final_values=["plant.y"], progress=False),
            blocksim.sweep(path, cases=csv, final_values=["plant.y"], progress=False)]
    for r in runs:
        assert list(r.table["status"]) == ["ok"] * len(r.table), r.table["message"]
        for aw, y in zip(r.table["pi.anti_windup"], r.table["plant.y"]):
            assert y == pytest.approx(finals[aw], rel=1e-12), aw


def test_a_simulink_name_is_noted_once_per_load_not_on_every_run():
    """Two Scopes (Recorders here): one note on load(), kept in Diagram.notes; the reloads of
    simulate(params=) with a diagram parameter warn nothing again."""
    import warnings
    doc = json.loads(json.dumps(PI_LOOP))
    doc["blocks"] += [{"name": "s1", "type": "Scope"}, {"name": "s2", "type": "Scope"}]
    doc["connections"] += [["plant.y", "s1.u"], ["plant.y", "s2.u"]]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        d = blocksim.load(doc)
        d.simulate(params={"Kp": 3})
        d.simulate(params={"Kp": 4})
    assert [str(w.message) for w in caught] == d.notes
    assert len(d.notes) == 1
    assert '"Scope" is Simulink\'s name; loaded as Recorder (and in 1 more block)' in d.notes[0]
    # A Simulink name that does not load names the block meant, not the nearest spelling.
    doc["blocks"][-1]["type"] = "Delay"
    with pytest.raises(blocksim.DiagramError, match="UnitDelay") as e:
        blocksim.load(doc)
    assert "DelayRobustSMC" not in str(e.value)
