"""The main job: python -m blocksim.paper writes the figures and a generated report, from the
installed package (its diagrams are package data), in any working directory."""
import re
import subprocess
import sys

import pytest

import blocksim
from blocksim import paper
from conftest import ROOT


def test_paper_job_writes_figures_and_report(tmp_path):
    cwd = tmp_path / "elsewhere"  # not the source tree: the diagrams come from the package
    cwd.mkdir()
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, "-m", "blocksim.paper", "--out", str(out),
                        "--monte-carlo", "5"], capture_output=True, text=True, timeout=300,
                       cwd=cwd, env={"MPLBACKEND": "Agg", "PATH": "/usr/bin:/bin"})
    assert r.returncode == 0, r.stdout + r.stderr
    for f in ("e1.png", "e2.png", "e3.png", "e4.png", "e2_monte_carlo.png", "report.md",
              "mass_spring_damper_smc.json"):
        assert (out / f).stat().st_size > 0, f
    report = (out / "report.md").read_text()
    for section in ("## E1", "## E2", "## E3", "## E4", "## Robustness", "## Generalisation", "## Summary"):
        assert section in report
    summary = report.split("## Summary")[1]
    # The verdicts this reproduction stands by (docs/paper.md explains each).
    assert summary.count("| reproduced |") >= 10, summary
    assert "| partly |" in summary  # E3: the PID's 50 % error is not a steady error
    assert "[" in r.stdout and "identified" in r.stdout and "wrote" in r.stdout  # progress lines

    # The identified models are stated next to the stored constants and the acceptance values.
    e1 = report.split("## E1")[1].split("## E2")[0]
    row = re.search(r"\| delta \(zeta\) \| ([0-9.]+) \| ([0-9.]+) \|.*\| 0\.11445 \|", e1)
    assert row, e1
    assert abs(float(row.group(1)) - 0.11445) < 1e-5
    assert re.search(r"\| w_n \[rad/s\] \| 188\.3", e1)
    e4 = report.split("## E4")[1].split("## Robustness")[0]
    assert "steps 1..6" in e4 and "| delta_hat |" in e4 and "| wn_hat |" in e4
    assert e4.count("\n| 6 |") == 1  # one row per step size
    assert "max |x(identified) - x(stored)| / r" in e4 and "| `smc.u` |" in e4
    # A settling time equal to the horizon is "not settled" (the Smith variant of E4 oscillates).
    smith = next(line for line in e4.splitlines()
                 if line.startswith("| SMC-PID, Smith") and " %" in line)  # the metrics row
    assert smith.count("not settled") == 2, smith
    assert not re.search(r"\| 8 s \|", e4)
    # E3 is drawn like the paper's Fig. 6: disturbance, SMC output, error.
    e3 = report.split("## E3")[1].split("## E4")[0]
    assert re.search(r"Figure panels: \(a\) disturbance[^;]*`load\.y`; \(b\) u: SMC output[^;]*"
                     r"`ref\.y` / `smc\.u`; \(c\) error[^;]*`error\.y`", e3), e3


def _runs(key):
    exp = next(e for e in paper.EXPERIMENTS if e.key == key)
    base = paper._find_diagrams() / "paper"
    pid = paper.run_one(key, "PID", base / exp.pid)
    ident = paper.identify_experiment(exp, pid, base / exp.smc)
    smc = paper.run_one(key, "SMC-PID", base / exp.smc, ident.overrides)
    return exp, {"PID": pid, "SMC-PID": smc}, ident


@pytest.mark.parametrize("key", ["E1", "E2", "E3", "E4"])
def test_figure_panels_and_labels_inside(key):
    import matplotlib.pyplot as plt

    exp, runs, _ = _runs(key)
    fig = paper.figure(exp, runs)
    try:
        axes = fig.axes[:3]
        assert paper.ylabels_outside(fig) == []
        for ax in axes:  # the label's box lies within its panel's height and the figure
            assert ax.get_ylabel()
        signals = [[line.get_label() for line in ax.get_lines()] for ax in axes]
        if key == "E3":  # the paper's Fig. 6: (a) disturbance, (b) SMC output u, (c) error
            assert "disturbance" in axes[0].get_ylabel()
            assert "SMC output" in axes[1].get_ylabel()
            assert "error" in axes[2].get_ylabel() and "%" in axes[2].get_ylabel()
            assert signals == [["PID (load.y)", "SMC-PID (load.y)"],
                               ["PID (ref.y)", "SMC-PID (smc.u)"],
                               ["PID (error.y)", "SMC-PID (error.y)"]]
            err = axes[2].get_lines()[1].get_ydata()  # in percent of the reference
            assert err[0] == pytest.approx(100) and max(abs(err[len(err) // 2:])) < 0.6
            assert len(axes[2].child_axes) == 1  # the zoom on the SMC-PID error
        else:
            assert signals[0][1] == "SMC-PID (smc.u)" and signals[0][0] == "PID (ref.y)"
    finally:
        plt.close(fig)


def test_identification_during_the_run_matches_the_stored_constants():
    _, runs, ident = _runs("E1")
    (m,) = ident.models
    assert m.overshoot == runs["PID"].metrics.overshoot and m.t_peak == runs["PID"].metrics.t_peak
    assert ident.overrides == {"Mp": m.overshoot, "tp": m.t_peak}
    assert ident.derived["delta"] == pytest.approx(0.11445, abs=1e-5)
    assert ident.derived["wn"] == pytest.approx(188.31, abs=0.01)
    assert ident.derived["wn"] == pytest.approx(ident.stored["wn"], rel=1e-5)
    # the SMC run really uses the identified values
    assert runs["SMC-PID"].diagram.parameters["wn"] == pytest.approx(m.w_n, rel=1e-14)

    _, runs, ident = _runs("E4")
    assert [m.r_step for m in ident.models] == paper.E4_STEPS
    assert all(m.dead_time == 0.2 for m in ident.models)
    for k in ("delta_1", "delta_2", "wn_1", "wn_2", "delta_hat", "wn_hat"):
        assert ident.derived[k] == pytest.approx(ident.stored[k], rel=5e-6), k  # 6 digits
        assert runs["SMC-PID"].diagram.parameters[k] == ident.derived[k]
    assert ident.derived["delta_1"] == min(m.zeta for m in ident.models)
    assert ident.derived["wn_2"] == max(m.w_n for m in ident.models)


def test_not_settled_instead_of_the_horizon():
    exp = next(e for e in paper.EXPERIMENTS if e.key == "E4")
    run = paper.run_one("E4", "SMC-PID, Smith", paper._find_diagrams() / "paper" /
                        exp.extra["SMC-PID, Smith predictor on model (4)"])
    assert not run.metrics.settled_2 and not run.metrics.settled_5
    assert run.metrics.row()[3:5] == ["not settled", "not settled"]
    assert paper.Metrics(0, 1, 1, 2.5, 2, 0).row()[3] == "2.5 s"


def test_diagrams_found_in_the_package_or_the_override(tmp_path, monkeypatch):
    monkeypatch.delenv("BLOCKSIM_DIAGRAMS", raising=False)
    base = paper._find_diagrams()
    assert (base / "paper" / "e4_smc.json").is_file()
    assert (base / "paper" / "subsystems" / "actuator_predictor.json").is_file()
    assert (base / "mass_spring_damper_pid.json").is_file()
    if paper.PACKAGE != ROOT / "python" / "blocksim":  # an installed package uses its own copy
        assert base == paper.PACKAGED_DIAGRAMS
    monkeypatch.setenv("BLOCKSIM_DIAGRAMS", str(base))
    assert paper._find_diagrams() == base
    monkeypatch.setenv("BLOCKSIM_DIAGRAMS", str(tmp_path))
    with pytest.raises(SystemExit, match="no paper/ folder"):
        paper._find_diagrams()
    assert blocksim.load(base / "paper" / "e4_smc.json").parameters["td"] == 0.2
