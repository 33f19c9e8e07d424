"""The paper, reproduced: ``python -m blocksim.paper [--out DIR]``.

"Robust Non-Overshoot Time Responses using Cascade Sliding Mode-PID Control" (shared/paper-
cascade-smc-pid.txt). Runs the shipped diagrams of diagrams/paper/ (E1-E4, each PID alone and
SMC-PID), draws one figure per experiment laid out like the paper's Figures 3, 5, 6 and 7
(a: the SMC output u = PID-loop reference, b: the plant input, c: the output; PID dashed,
SMC-PID solid), a Monte Carlo robustness study of E2, the generalisation to a non-paper loop
(deovershoot), and writes report.md with every metric next to the paper's claim and a verdict
computed from the numbers.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import pathlib
import sys
import time
from typing import Callable

import numpy as np

import blocksim

ROOT = pathlib.Path(__file__).resolve().parents[2]
DIAGRAMS = pathlib.Path(os.environ.get("BLOCKSIM_DIAGRAMS", ROOT / "diagrams"))


def _find_diagrams() -> pathlib.Path:
    for base in (DIAGRAMS, pathlib.Path.cwd() / "diagrams"):
        if (base / "paper").is_dir():
            return base
    raise SystemExit("diagrams/paper not found: run from the blocksim source tree or set "
                     "BLOCKSIM_DIAGRAMS")


# ---------------------------------------------------------------------------------------------
# Measuring a step response
# ---------------------------------------------------------------------------------------------

@dataclasses.dataclass
class Metrics:
    overshoot: float      # fraction
    t_peak: float         # s after the step
    rise_time: float      # 10-90 %
    settling_2: float     # last exit from the 2 % band, s after the step
    settling_5: float
    steady_error: float   # final - y at the end

    def row(self) -> list[str]:
        return [f"{100 * self.overshoot:.3f} %", f"{self.t_peak:.5g} s", f"{self.rise_time:.4g} s",
                f"{self.settling_2:.4g} s", f"{self.settling_5:.4g} s", f"{self.steady_error:.3g}"]


def measure(d: blocksim.Diagram, signal: str, final: float, t_step: float = 0.0,
            derivative: str | None = None, **options) -> Metrics:
    """Step metrics located by the engine's root finder (the StepInfo block)."""
    m = blocksim.stepinfo(d, signal, final, t_step=t_step, derivative=derivative, **options)
    return Metrics(m["overshoot"], m["t_peak"], m["rise_time"], m["settling_2"], m["settling_5"],
                   m["steady_error"])


# ---------------------------------------------------------------------------------------------
# Experiments
# ---------------------------------------------------------------------------------------------

@dataclasses.dataclass
class Run:
    label: str
    path: pathlib.Path
    diagram: blocksim.Diagram
    result: "blocksim.Result"
    panels: dict
    metrics: Metrics


@dataclasses.dataclass
class Experiment:
    key: str
    title: str
    figure: str
    pid: str
    smc: str
    extra: dict = dataclasses.field(default_factory=dict)  # label -> file, reported too


EXPERIMENTS = [
    Experiment("E1", "DC-motor position control (Section 3, Table I)", "Fig. 3",
               "e1_pid.json", "e1_smc.json", {"SMC-PID, filtered derivative": "e1_smc_filtered.json"}),
    Experiment("E2", "UGV hydraulic brake (Section 4, Table II)", "Fig. 5",
               "e2_pid.json", "e2_smc.json"),
    Experiment("E3", "UGV brake with a load-torque disturbance", "Fig. 6",
               "e3_pid.json", "e3_smc.json"),
    Experiment("E4", "UGV brake with a 0.2 s input delay and output predictor", "Fig. 7",
               "e4_pid.json", "e4_smc.json", {"SMC-PID, Smith predictor on model (4)": "e4_smc_smith.json",
                                              "SMC-PID, actuator-model predictor": "e4_smc_model.json"}),
]


# What each figure shows (docs/paper.md, "signals per figure panel"): panel a is the SMC output u
# (the PID-loop reference) for SMC-PID and the reference itself for PID alone; c_dot is the
# output's derivative, which lets StepInfo locate the peak exactly.
PANELS = {
    "E1": {"a_smc": "smc.u", "a_pid": "ref.y", "b": "pid.u", "c": "motor.y", "c_dot": "motor.dy",
           "labels": {"a": "u: PID reference [rad]", "b": "motor voltage V [V]",
                      "c": "shaft position [rad]"}},
    "E2": {"a_smc": "smc.u", "a_pid": "ref.y", "b": "pid.u", "c": "pressure.y",
           "c_dot": "pressure.rate",
           "labels": {"a": "u: PID reference", "b": "actuator voltage [V]", "c": "pressure"}},
    "E3": {"a_smc": "smc.u", "a_pid": "ref.y", "b": "pid.u", "c": "pressure.y",
           "c_dot": "pressure.rate", "t_disturbance": "t_load",
           "labels": {"a": "u: PID reference", "b": "actuator voltage [V]", "c": "pressure"}},
    "E4": {"a_smc": "smc.u", "a_pid": "ref.y", "b": "delay.y", "c": "pressure.y",
           "c_dot": "pressure.rate",
           "labels": {"a": "u: PID reference", "b": "actuator voltage (after the 0.2 s delay) [V]",
                      "c": "pressure"}},
}
MONTE_CARLO = ["J_m", "B_m"]  # E2 parameters varied +-20 %


def run_one(key: str, label: str, path: pathlib.Path, **overrides) -> Run:
    d = blocksim.load(path, **overrides)
    spec = dict(PANELS[key])
    spec["a"] = spec["a_pid"] if label == "PID" else spec["a_smc"]
    spec["final"] = float(d.parameters["r_step"])
    r = d.simulate()
    opts = {}
    if "t_disturbance" in spec:  # step metrics before the load change
        spec["t_disturbance"] = float(d.parameters[spec["t_disturbance"]])
        opts["t_end"] = spec["t_disturbance"]
    m = measure(d, spec["c"], spec["final"], 0.0, spec.get("c_dot"), **opts)
    return Run(label, path, d, r, spec, m)


def draw(exp: Experiment, runs: list[Run], out: pathlib.Path) -> pathlib.Path:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    styles = {"PID": dict(ls="--", color="tab:red"), "SMC-PID": dict(ls="-", color="tab:blue")}
    runs = list(runs.values()) if isinstance(runs, dict) else runs
    for run in runs:
        if run.label not in styles:
            continue
        st = styles[run.label]
        for ax, panel in zip(axes, "abc"):
            sig = run.panels[panel]
            ax.plot(run.result.t, run.result[sig], label=f"{run.label} ({sig})", **st)
    names = runs[0].panels.get("labels", {}) if runs else {}
    for ax, panel, default in zip(axes, "abc", ["PID reference u", "plant input", "output"]):
        ax.set_ylabel(names.get(panel, default))
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="best")
        ax.set_title(f"({panel})", loc="left", fontsize=9)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(f"{exp.key}: {exp.title} (paper's {exp.figure})\nPID dashed, SMC-PID solid",
                 fontsize=10)
    fig.tight_layout()
    path = out / f"{exp.key.lower()}.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


# ---------------------------------------------------------------------------------------------
# Claims and verdicts: computed from the measurements, never written by hand
# ---------------------------------------------------------------------------------------------

def verdict(ok: bool, partly: bool = False) -> str:
    return "reproduced" if ok else ("partly" if partly else "not reproduced")


def pct(x: float) -> str:
    return f"{100 * x:.3g} %"


def disturbance_errors(run: Run) -> dict:
    """Error after the load step, relative to the reference, for E3."""
    spec = run.panels
    t, y = run.result.t, run.result[spec["c"]]
    final, t_d = float(spec["final"]), float(spec["t_disturbance"])
    err = np.abs(final - y) / abs(final)
    after = t >= t_d
    out = {"max": float(err[after].max()),
           "t_max": float(t[after][err[after].argmax()] - t_d)}
    for dt in (0.5, 1.0, 2.0):
        out[f"+{dt:g} s"] = float(np.interp(t_d + dt, t, err))
    out["end"] = float(err[-1])
    return out


def claims_for(key: str, runs: dict[str, Run]) -> list[tuple[str, str, str, str]]:
    """(claim, paper, measured, verdict) rows of one experiment."""
    pid, smc = runs["PID"].metrics, runs["SMC-PID"].metrics
    rows = []
    if key in ("E1", "E2"):
        rows.append(("PID alone overshoots (a large overshoot in Fig. %s)" % ("3c" if key == "E1" else "5c"),
                     "large (not quantified)", pct(pid.overshoot), verdict(pid.overshoot > 0.2)))
        rows.append(("SMC-PID eliminates the overshoot", "no overshoot", pct(smc.overshoot),
                     verdict(smc.overshoot < 0.005, smc.overshoot < 0.05)))
        rows.append(("...while keeping the settling time (2 % band)", "kept",
                     f"{smc.settling_2:.4g} s vs PID {pid.settling_2:.4g} s",
                     verdict(smc.settling_2 <= pid.settling_2 * 1.0001, smc.settling_2 <= 1.5 * pid.settling_2)))
    if key == "E3":
        e_pid, e_smc = disturbance_errors(runs["PID"]), disturbance_errors(runs["SMC-PID"])
        rows.append(("SMC-PID error after the load change < 0.6 %", "< 0.6 %",
                     f"max {pct(e_smc['max'])}, +2 s {pct(e_smc['+2 s'])}, end {pct(e_smc['end'])}",
                     verdict(e_smc["max"] < 0.006, e_smc["end"] < 0.006)))
        held = e_pid["end"] > 0.4
        rows.append(("PID error ~50 % (cannot regulate the brake)", "50 %",
                     f"max {pct(e_pid['max'])} at +{e_pid['t_max']:.2g} s, +2 s {pct(e_pid['+2 s'])}, end {pct(e_pid['end'])}",
                     verdict(held, e_pid["max"] > 0.3)))
    if key == "E4":
        rows.append(("0.2 s delay: PID alone overshoots by around 50 %", "~50 %", pct(pid.overshoot),
                     verdict(0.35 <= pid.overshoot <= 0.65, pid.overshoot > 0.2)))
        rows.append(("SMC-PID with an output predictor (default: actuator-model predictor): very small overshoot",
                     "very small", pct(smc.overshoot), verdict(smc.overshoot < 0.01, smc.overshoot < 0.05)))
        smith = runs.get("SMC-PID, Smith predictor on model (4)")
        if smith:
            m = smith.metrics
            rows.append(("...with the predictor the paper describes (Smith predictor on model (4))",
                         "very small", f"{pct(m.overshoot)}, not settled by t = {smith.result.t[-1]:g} s"
                         if m.settling_2 >= smith.result.t[-1] - 1e-9 else pct(m.overshoot),
                         verdict(m.overshoot < 0.01, m.overshoot < 0.05)))
    return rows


# ---------------------------------------------------------------------------------------------
# Robustness: Monte Carlo over the actuator's J_m and B_m (E2)
# ---------------------------------------------------------------------------------------------

def monte_carlo(base: pathlib.Path, pid_file: str, smc_file: str, n: int, seed: int,
                out: pathlib.Path, progress: Callable[[str], None]) -> dict:
    rng = np.random.default_rng(seed)
    names = MONTE_CARLO
    nominal = blocksim.load(base / pid_file).parameters
    samples = [{k: nominal[k] * rng.uniform(0.8, 1.2) for k in names} for _ in range(n)]
    stats = {}
    for label, f in (("PID", pid_file), ("SMC-PID", smc_file)):
        stats[label] = [run_one("E2", label, base / f, **s).metrics for s in samples]
        progress(f"Monte Carlo {label}: {n} runs")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.6))
    a.boxplot([[100 * m.overshoot for m in stats[k]] for k in stats])
    a.set_ylabel("overshoot [%]")
    b.boxplot([[m.settling_2 for m in stats[k]] for k in stats])
    b.set_ylabel("2 % settling time [s]")
    for ax in (a, b):
        ax.set_xticks(range(1, len(stats) + 1), list(stats))
        ax.grid(alpha=0.3)
    fig.suptitle(f"E2 Monte Carlo: {', '.join(names)} uniform within +-20 %, {n} samples")
    fig.tight_layout()
    fig.savefig(out / "e2_monte_carlo.png", dpi=110)
    plt.close(fig)
    return {"names": names, "n": n, "seed": seed, "stats": stats}


# ---------------------------------------------------------------------------------------------
# Generalisation (Remark 1): de-overshoot a loop that is not from the paper
# ---------------------------------------------------------------------------------------------

def generalisation(base: pathlib.Path, out: pathlib.Path) -> dict:
    src = base / "mass_spring_damper_pid.json"
    new_path = out / "mass_spring_damper_smc.json"
    _, report = blocksim.deovershoot(src, reference="ref", output="plant.y", out=new_path)
    return {"source": src, "new": new_path, "report": report}


# ---------------------------------------------------------------------------------------------
# Report
# ---------------------------------------------------------------------------------------------

HEADER = ["controller", "overshoot", "peak time", "rise 10-90 %", "settling 2 %", "settling 5 %",
          "steady error"]


def _rel(path: pathlib.Path) -> str:
    return os.path.relpath(path, _find_diagrams().parent)


def table(header: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def write_report(out: pathlib.Path, results: list[tuple[Experiment, dict[str, Run], pathlib.Path]],
                 mc: dict | None, gen: dict | None, seconds: float) -> pathlib.Path:
    lines = ["# Paper reproduction report", "",
             "Generated by `python -m blocksim.paper`; every number below is measured in this run "
             "(step metrics located by the engine's root finder with the StepInfo block), every "
             "verdict computed from those numbers. Paper: *Robust Non-Overshoot Time Responses "
             "using Cascade Sliding Mode-PID Control*. Choices and derivations: docs/paper.md.", ""]
    verdicts = []
    for exp, runs, fig in results:
        lines += [f"## {exp.key}: {exp.title} (paper's {exp.figure})", "",
                  f"![{exp.key}]({fig.name})", ""]
        rows = [[label] + run.metrics.row() for label, run in runs.items()]
        for r_, run in zip(rows, runs.values()):
            if run.metrics.overshoot <= 0:
                r_[2] = "- (no peak)"
        lines += [table(HEADER, rows), ""]
        lines += ["Diagrams: " + ", ".join(f"`{_rel(run.path)}`" for run in runs.values()), ""]
        if exp.key == "E1":
            rng = [[label, f"[{run.result[run.panels['a']].min():.3g}, {run.result[run.panels['a']].max():.3g}]",
                    f"[{run.result['pid.u'].min():.3g}, {run.result['pid.u'].max():.3g}] V"]
                   for label, run in runs.items()]
            lines += ["Ranges of the PID reference u (panel a) and the motor voltage V (panel b):", "",
                      table(["controller", "u", "V"], rng), ""]
        if exp.key == "E3":
            er = [[label] + [pct(v) if k != "t_max" else f"{v:.3g} s" for k, v in disturbance_errors(run).items()]
                  for label, run in runs.items() if label in ("PID", "SMC-PID")]
            lines += ["Error |r - y| / r after the load step:", "",
                      table(["controller", "max", "max at (after step)", "+0.5 s", "+1 s", "+2 s", "end"], er), ""]
        claims = claims_for(exp.key, runs)
        verdicts += [(exp.key, c[0], c[3]) for c in claims]
        lines += [table(["claim", "paper", "measured", "verdict"], [list(c) for c in claims]), ""]
    if mc:
        lines += ["## Robustness: E2 Monte Carlo", "",
                  f"{mc['n']} samples of {', '.join(mc['names'])} drawn uniformly within +-20 % of "
                  f"Table II (seed {mc['seed']}), each simulated with PID alone and SMC-PID.", "",
                  "![Monte Carlo](e2_monte_carlo.png)", ""]
        rows = []
        for label, ms in mc["stats"].items():
            os_ = np.array([m.overshoot for m in ms]) * 100
            ts = np.array([m.settling_2 for m in ms])
            rows.append([label, f"{os_.mean():.3g} %", f"{np.percentile(os_, 5):.3g} %",
                         f"{np.percentile(os_, 95):.3g} %", f"{os_.max():.3g} %",
                         f"{ts.mean():.3g} s", f"{ts.max():.3g} s"])
        lines += [table(["controller", "overshoot mean", "p5", "p95", "max", "settling 2 % mean",
                         "settling 2 % max"], rows), ""]
        smc_max = max(m.overshoot for m in mc["stats"]["SMC-PID"])
        verdicts.append(("E2 MC", "SMC-PID robust to +-20 % actuator uncertainty (overshoot < 0.5 % in every sample)",
                         verdict(smc_max < 0.005, smc_max < 0.02)))
    if gen:
        rep = gen["report"]
        lines += ["## Generalisation (Remark 1): a loop that is not from the paper", "",
                  f"`blocksim deovershoot` on `{_rel(gen['source'])}` "
                  f"(a mass-spring-damper under PID): identified delta = {rep['model']['zeta']:.5g}, "
                  f"w_n = {rep['model']['w_n']:.5g} rad/s by eq. (3) (least-squares check: delta = "
                  f"{rep['fit']['zeta']:.5g}, w_n = {rep['fit']['w_n']:.5g}); SMC designed "
                  f"(lambda = {rep['design']['lambda']:.4g}, rho = {rep['design']['rho']:.4g}) and cascaded in front of "
                  f"the PID loop, written to `{gen['new'].name}`.", ""]
        b, a = rep["before"], rep["after"]
        lines += [table(["", "overshoot", "settling 2 %"],
                        [["PID alone", pct(b["overshoot"]), f"{b['settling_2']:.4g} s"],
                         ["with the SMC", pct(a["overshoot"]), f"{a['settling_2']:.4g} s"]]), ""]
        verdicts.append(("Remark 1", "deovershoot removes the overshoot of a non-paper loop without slowing it",
                         verdict(a["overshoot"] < 0.005 and a["settling_2"] <= b["settling_2"] * 1.0001,
                                 a["overshoot"] < 0.02)))
    lines += ["## Summary", "", table(["experiment", "claim", "verdict"], [list(v) for v in verdicts]), "",
              f"Run time: {seconds:.1f} s."]
    path = out / "report.md"
    path.write_text("\n".join(lines) + "\n")
    return path


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m blocksim.paper", description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/paper", help="output folder (figures, report.md)")
    ap.add_argument("--monte-carlo", type=int, default=40, help="samples per controller (0: skip)")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args(argv)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    base = _find_diagrams()
    paper = base / "paper"
    t0 = time.perf_counter()

    def progress(msg: str) -> None:
        print(f"[{time.perf_counter() - t0:6.2f} s] {msg}", flush=True)

    results = []
    for exp in EXPERIMENTS:
        runs = {}
        for label, f in [("PID", exp.pid), ("SMC-PID", exp.smc)] + list(exp.extra.items()):
            if not (paper / f).exists():
                continue
            try:
                runs[label] = run_one(exp.key, label, paper / f)
            except blocksim.SolverError as e:
                progress(f"{exp.key} {label}: run failed: {e}")
                continue
            m = runs[label].metrics
            progress(f"{exp.key} {label:38s} overshoot {100 * m.overshoot:8.3f} %  "
                     f"settling(2%) {m.settling_2:.4g} s")
        fig = draw(exp, runs, out)
        progress(f"{exp.key}: figure {fig}")
        results.append((exp, runs, fig))
    mc = monte_carlo(paper, "e2_pid.json", "e2_smc.json", args.monte_carlo, args.seed, out, progress) \
        if args.monte_carlo > 0 else None
    gen = generalisation(base, out)
    progress("generalisation: deovershoot on the mass-spring-damper")
    report = write_report(out, results, mc, gen, time.perf_counter() - t0)
    progress(f"wrote {report}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
