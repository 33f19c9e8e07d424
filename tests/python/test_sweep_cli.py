"""blocksim sweep: case sources, results table (CSV, JSON), failures, bad input, Ctrl-C."""
import csv
import io
import json
import math
import signal
import subprocess
import time

import pytest

from conftest import ROOT

E1 = str(ROOT / "diagrams" / "paper" / "e1_pid.json")
METRICS = ["--metrics", "motor.y", "--final", "1", "--derivative", "motor.dy"]


def run(cli, *args, timeout=60):
    return subprocess.run([cli, *args], capture_output=True, text=True, timeout=timeout)


def rows(text):
    return list(csv.DictReader(io.StringIO(text)))


def sweep(cli, *args):
    r = run(cli, "sweep", E1, "-q", *args)
    assert r.returncode == 0, r.stderr
    return rows(r.stdout)


def test_grid_metrics_equal_individual_stepinfo_runs(cli, tmp_path):
    out = tmp_path / "r.csv"
    r = run(cli, "sweep", E1, "--set", "Kp=12:22:5", *METRICS, "--final-value", "pid.u",
            "--out", str(out))
    assert r.returncode == 0, r.stderr
    assert "5 cases: 5 ok" in r.stderr
    table = rows(out.read_text())
    assert list(table[0])[:8] == ["case", "Kp", "status", "message", "t_fail", "recompiled",
                                  "steps", "motor.y.overshoot"]
    assert "pid.u" in table[0] and "motor.y.settled_5" in table[0]
    assert [float(t["Kp"]) for t in table] == [12, 14.5, 17, 19.5, 22]
    for t in table:
        assert t["status"] == "ok" and t["message"] == "" and t["t_fail"] == ""
        assert t["recompiled"] == "0" and int(t["steps"]) > 0
        one = run(cli, "stepinfo", E1, "--set", f"Kp={t['Kp']}", "--signal", "motor.y",
                  "--final", "1", "--derivative", "motor.dy", "--json")
        assert one.returncode == 0, one.stderr
        expected = json.loads(one.stdout)["overshoot"]
        assert float(t["motor.y.overshoot"]) == pytest.approx(expected, rel=1e-12, abs=0)


def test_grid_order_first_slowest_and_zip(cli):
    g = sweep(cli, "--set", "Kp=[10,20]", "--set", "Ki=[100,200,300]", "--t-end", "0.01")
    assert [(t["Kp"], t["Ki"]) for t in g] == [
        ("10", "100"), ("10", "200"), ("10", "300"), ("20", "100"), ("20", "200"), ("20", "300")]
    assert [t["case"] for t in g] == [str(i) for i in range(6)]
    z = sweep(cli, "--set", "Kp=[10,20,30]", "--set", "Ki=[100,200,300]", "--zip",
              "--t-end", "0.01")
    assert [(t["Kp"], t["Ki"]) for t in z] == [("10", "100"), ("20", "200"), ("30", "300")]


def test_block_parameter_and_product_with_csv_cases(cli, tmp_path):
    cases = tmp_path / "cases.csv"
    cases.write_text("Ki\n100\n300\n")
    t = sweep(cli, "--set", "pid.kd=[0,0.001]", "--cases", str(cases), "--t-end", "0.01",
              "--final-value", "motor.y")
    assert [(r["pid.kd"], r["Ki"]) for r in t] == [
        ("0", "100"), ("0", "300"), ("0.001", "100"), ("0.001", "300")]
    assert len({r["motor.y"] for r in t}) == 4


def test_sampling_is_reproducible_by_seed(cli):
    args = ["--sample", "J_m=uniform(2.6e-6,3.9e-6)", "--n", "4", "--t-end", "0.01"]
    a = [r["J_m"] for r in sweep(cli, *args, "--seed", "7")]
    b = [r["J_m"] for r in sweep(cli, *args, "--seed", "7")]
    c = [r["J_m"] for r in sweep(cli, *args, "--seed", "8")]
    assert a == b and a != c and len(set(a)) == 4
    assert all(2.6e-6 <= float(x) <= 3.9e-6 for x in a)
    lhs = sorted(float(r["J_m"]) for r in sweep(cli, *args, "--lhs"))
    for k, x in enumerate(lhs):  # one sample per stratum
        assert 2.6e-6 + k * 0.325e-6 <= x <= 2.6e-6 + (k + 1) * 0.325e-6


def test_a_failing_case_exits_1_and_is_reported(cli):
    r = run(cli, "sweep", E1, "--set", 'Kp=[15, "no_such_name"]', "--t-end", "0.01",
            "--final-value", "motor.y")
    assert r.returncode == 1, r.stderr
    t = rows(r.stdout)
    assert [x["status"] for x in t] == ["ok", "failed"]
    assert t[0]["Kp"] == "15" and t[1]["Kp"] == '"no_such_name"'  # JSON text
    assert "no_such_name" in t[1]["message"] and t[1]["motor.y"] == ""
    assert "2 cases: 1 ok, 1 failed (case 1: " in r.stderr


@pytest.mark.parametrize("args, fragments", [
    (["--set", "Kpp=1:2:3"], ["Kpp", "did you mean", "\"Kp\""]),
    (["--set", "pid.kpp=[1,2]"], ["kpp", "kp"]),
    (["--set", "Kp=1:2:0"], ["Kp", "count"]),
    (["--set", "Kp=1:2"], ["1:2"]),
    (["--sample", "J_m=uniform(2,1)", "--n", "3"], ["uniform"]),
    (["--sample", "J_m=gauss(1,2)", "--n", "3"], ["gauss"]),
    (["--sample", "J_m=uniform(1,2)"], ["--n"]),
    (["--set", "Kp=[1]", "--out", "r.xlsx"], [".xlsx", ".csv", ".json", ".parquet"]),
    (["--set", "Kp=[1]", "--metrics", "motor.y"], ["--final"]),
    (["--set", "Kp=[1]", "--final-value", "motor.q"], ["motor.q"]),
    (["--set", "Kp=[1]", "--sim", "rtoll=1"], ["rtoll"]),
    ([], ["nothing to sweep"]),
])
def test_bad_input_exits_2_with_a_clear_message(cli, args, fragments):
    r = run(cli, "sweep", E1, *args)
    assert r.returncode == 2, (r.stdout, r.stderr)
    for f in fragments:
        assert f in r.stderr, (f, r.stderr)


def test_out_being_a_directory_is_refused(cli, tmp_path):
    d = tmp_path / "r.csv"
    d.mkdir()
    r = run(cli, "sweep", E1, "--set", "Kp=[1]", "--out", str(d))
    assert r.returncode == 2 and "is a directory" in r.stderr, r.stderr


def test_json_output(cli, tmp_path):
    out = tmp_path / "r.json"
    r = run(cli, "sweep", E1, "--set", 'Kp=[12,"2*Ki/10"]', "--t-end", "0.01", "--metrics",
            "motor.y", "--final", "1", "--out", str(out), "-q")
    assert r.returncode == 0 and r.stderr == "", r.stderr
    doc = json.loads(out.read_text())
    assert doc["columns"][:7] == ["case", "Kp", "status", "message", "t_fail", "recompiled",
                                  "steps"]
    assert set(doc["data"]) == set(doc["columns"])
    d = doc["data"]
    assert d["case"] == [0, 1] and d["Kp"] == ["12", '"2*Ki/10"'] and d["status"] == ["ok", "ok"]
    assert d["t_fail"] == [None, None] and d["recompiled"] == [0, 0]
    assert all(isinstance(x, float) and math.isfinite(x) for x in d["motor.y.overshoot"])


def test_parquet_output(cli, tmp_path):
    out = tmp_path / "r.parquet"
    r = run(cli, "sweep", E1, "--set", "Kp=[12,15]", "--t-end", "0.01", "--out", str(out))
    if "parquet writer not built" in r.stderr:
        pytest.skip("the Parquet writer is a stub in this build")
    assert r.returncode == 0, r.stderr
    pq = pytest.importorskip("pyarrow.parquet")
    assert pq.read_table(out).column("Kp").to_pylist() == [12, 15]


def test_ctrl_c_writes_the_partial_table_and_exits_130(cli, tmp_path):
    out = tmp_path / "r.csv"
    p = subprocess.Popen([cli, "sweep", E1, "--set", "Kp=10:30:20000", "--jobs", "1",
                          "--final-value", "motor.y", "--out", str(out)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(1.0)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=30)
    assert p.returncode == 130, err
    t = rows(out.read_text())
    assert len(t) == 20000
    status = [r["status"] for r in t]
    done = status.count("ok")
    assert done > 0 and status.count("not run") > 0
    assert set(status) <= {"ok", "interrupted", "not run"}
    assert f"interrupted: {done} of 20000 cases completed" in err
