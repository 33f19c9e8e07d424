"""The blocksim command-line tool: exit codes, the bad-diagram corpus, outputs, generated docs."""
import json
import subprocess

import jsonschema
import pytest

from conftest import ROOT

BAD = ROOT / "tests" / "bad_diagrams"
EXPECTED = json.loads((BAD / "expected.json").read_text())
SHIPPED = sorted(p for p in (ROOT / "diagrams").rglob("*.json") if p.parent.name != "subsystems")


def run(cli, *args, timeout=60):
    return subprocess.run([cli, *args], capture_output=True, text=True, timeout=timeout)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_bad_diagram_exits_2_with_its_message(cli, name):
    for cmd in ("validate", "run"):
        r = run(cli, cmd, str(BAD / name), timeout=20)  # a hang fails by timeout
        assert r.returncode == 2, (cmd, r.stdout, r.stderr)
        for fragment in EXPECTED[name]:
            assert fragment in r.stderr, (cmd, fragment, r.stderr)


def test_bad_corpus_is_large_enough():
    assert len(EXPECTED) >= 40


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_shipped_diagram_validates_against_the_schema_and_runs(cli, path, tmp_path):
    schema = json.loads((ROOT / "docs" / "diagram.schema.json").read_text())
    jsonschema.validate(json.loads(path.read_text()), schema)
    out = tmp_path / "r.json"
    r = run(cli, "run", str(path), "--out", str(out), "-q")
    assert r.returncode == 0, r.stderr
    result = json.loads(out.read_text())
    assert result["ok"] and len(result["t"]) > 10


def test_subsystem_files_validate_against_the_schema():
    schema = json.loads((ROOT / "docs" / "diagram.schema.json").read_text())
    for path in (ROOT / "diagrams").rglob("subsystems/*.json"):
        jsonschema.validate(json.loads(path.read_text()), schema)


def test_committed_docs_are_not_stale(cli):
    md = run(cli, "describe", "--markdown").stdout
    assert md == (ROOT / "docs" / "blocks.md").read_text(), (
        "docs/blocks.md is stale: build/core/blocksim describe --markdown > docs/blocks.md")
    schema = run(cli, "describe", "--json-schema").stdout
    assert schema == (ROOT / "docs" / "diagram.schema.json").read_text(), (
        "docs/diagram.schema.json is stale: "
        "build/core/blocksim describe --json-schema > docs/diagram.schema.json")


def test_simulation_settings_docs_match_the_table(cli):
    md = run(cli, "describe", "--simulation", "--markdown").stdout
    doc = (ROOT / "docs" / "diagram-format.md").read_text()
    begin = doc.index("-->\n", doc.index("<!-- simulation-settings:begin")) + 4
    end = doc.index("<!-- simulation-settings:end -->")
    assert doc[begin:end] == md, (
        "the settings table of docs/diagram-format.md is stale: paste "
        "build/core/blocksim describe --simulation --markdown between its markers")
    names = [line.split("`")[1] for line in md.splitlines()[2:]]
    assert "min_event_gap" in names and "log" in names
    import blocksim
    for name in names:  # Python's docstring lists the same settings
        assert f"  {name} (" in blocksim.Diagram.simulate.__doc__, name


def test_sim_settings_from_the_command_line(cli, tmp_path):
    out = tmp_path / "r.csv"
    r = run(cli, "run", str(ROOT / "diagrams" / "dc_motor_pi.json"), "--sim", "output_step=0.1",
            "--sim", "solver=adams", "--sim", "min_event_gap=1e-12", "--out", str(out), "-q")
    assert r.returncode == 0, r.stderr
    assert len(out.read_text().splitlines()) == 1 + 6  # header, t = 0, 0.1, ..., 0.5
    bad = run(cli, "run", str(ROOT / "diagrams" / "dc_motor_pi.json"), "--sim", "output_step=-1")
    assert bad.returncode == 2
    assert 'parameter "output_step": must be >= 0, got -1' in bad.stderr
    bad = run(cli, "run", str(ROOT / "diagrams" / "dc_motor_pi.json"), "--sim", "rtol")
    assert bad.returncode == 2 and 'parameter "--sim": expected SETTING=VALUE' in bad.stderr
    bad = run(cli, "run", str(ROOT / "diagrams" / "dc_motor_pi.json"), "--t-end", "-1")
    assert bad.returncode == 2 and "must be > t_start" in bad.stderr


def test_run_writes_csv_and_overrides_apply(cli, tmp_path):
    out = tmp_path / "dc.csv"
    r = run(cli, "run", str(ROOT / "diagrams" / "dc_motor_pi.json"), "--out", str(out),
            "--set", "Kp=10", "--t-end", "0.1", "-q")
    assert r.returncode == 0, r.stderr
    lines = out.read_text().splitlines()
    assert lines[0] == "t,ref.y,pid.u,motor.y"
    assert float(lines[-1].split(",")[0]) == pytest.approx(0.1)
    assert float(lines[1].split(",")[2]) == pytest.approx(10.0)  # u(0) = Kp * e(0)


def test_simulation_failure_exits_1_and_writes_partial_results(cli, tmp_path):
    diagram = {  # 1 / d with d stepping from 1 to 0 at t = 0.5
        "version": 1,
        "blocks": [{"name": "one", "type": "Constant"},
                   {"name": "d", "type": "Step", "params": {"time": 0.5, "initial": 1, "final": 0}},
                   {"name": "q", "type": "Product", "params": {"ops": "*/"}}],
        "connections": [["one.y", "q.u1"], ["d.y", "q.u2"]],
        "simulation": {"t_end": 2, "output_step": 0.1},
    }
    path = tmp_path / "div0.json"
    path.write_text(json.dumps(diagram))
    out = tmp_path / "partial.csv"
    r = run(cli, "run", str(path), "--out", str(out), "-q")
    assert r.returncode == 1, r.stderr
    assert "simulation failed" in r.stderr and 'block "q" (type Product)' in r.stderr
    rows = out.read_text().splitlines()[1:]
    assert len(rows) == 5 and float(rows[-1].split(",")[0]) == pytest.approx(0.4)


def test_help_and_describe(cli):
    assert run(cli, "--help").returncode == 0
    for sub in ("run", "validate", "describe", "graph"):
        assert run(cli, sub, "--help").returncode == 0
    r = run(cli, "describe", "TransferFunction")
    assert r.returncode == 0 and "num" in r.stdout and "den" in r.stdout
    r = run(cli, "describe", "TranferFunction")
    assert r.returncode == 2 and 'did you mean "TransferFunction"?' in r.stderr
    assert run(cli, "frobnicate").returncode == 2


def test_graph_prints_dot(cli):
    r = run(cli, "graph", str(ROOT / "diagrams" / "lag_chain.json"))
    assert r.returncode == 0 and r.stdout.startswith("digraph") and "cluster_lag1" in r.stdout
