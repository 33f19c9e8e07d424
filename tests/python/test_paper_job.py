"""The main job: python -m blocksim.paper writes the figures and a generated report."""
import subprocess
import sys

from conftest import ROOT


def test_paper_job_writes_figures_and_report(tmp_path):
    r = subprocess.run([sys.executable, "-m", "blocksim.paper", "--out", str(tmp_path),
                        "--monte-carlo", "5"], capture_output=True, text=True, timeout=300,
                       cwd=ROOT, env={"MPLBACKEND": "Agg", "PATH": "/usr/bin:/bin"})
    assert r.returncode == 0, r.stdout + r.stderr
    for f in ("e1.png", "e2.png", "e3.png", "e4.png", "e2_monte_carlo.png", "report.md",
              "mass_spring_damper_smc.json"):
        assert (tmp_path / f).stat().st_size > 0, f
    report = (tmp_path / "report.md").read_text()
    for section in ("## E1", "## E2", "## E3", "## E4", "## Robustness", "## Generalisation", "## Summary"):
        assert section in report
    summary = report.split("## Summary")[1]
    # The verdicts this reproduction stands by (docs/paper.md explains each).
    assert summary.count("| reproduced |") >= 10, summary
    assert "| partly |" in summary  # E3: the PID's 50 % error is not a steady error
    assert "[" in r.stdout and "wrote" in r.stdout  # progress lines
