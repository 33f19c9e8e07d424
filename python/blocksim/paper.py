"""The paper, reproduced: ``python -m blocksim.paper [--out DIR]``.

"Robust Non-Overshoot Time Responses using Cascade Sliding Mode-PID Control" (shared/paper-
cascade-smc-pid.txt). Runs the shipped diagrams of diagrams/paper/ (E1-E4, each PID alone and
SMC-PID), draws one figure per experiment laid out like the paper's Figures 3, 5, 6 and 7
(a: the SMC output u = PID-loop reference, b: the plant input, c: the output; PID dashed,
SMC-PID solid), a Monte Carlo robustness study of E2, the generalisation to a non-paper loop
(deovershoot), and writes report.md with every metric next to the paper's claim and a verdict
computed from the numbers.

The second-order models of the SMC designs (eq. 3; E4: the intervals (16) over the step sizes
1..6) are identified during the run from the simulated PID responses and passed to the SMC
diagrams as parameter overrides; the rounded constants stored in the diagrams are only their
defaults. The diagrams come from the installed package (``blocksim/diagrams``, a copy of the
source tree's ``diagrams/paper`` and of the generalisation's loop), from the source tree when run
from a checkout, or from ``$BLOCKSIM_DIAGRAMS`` (a folder holding ``paper/``).
"""
from __future__ import annotations

import argparse
import dataclasses
import math
import os
import pathlib
import sys
import time
from typing import Any, Callable

import numpy as np

import blocksim

PACKAGE = pathlib.Path(__file__).resolve().parent
PACKAGED_DIAGRAMS = PACKAGE / "diagrams"            # package data (python/CMakeLists.txt)
SOURCE_DIAGRAMS = PACKAGE.parents[1] / "diagrams"   # python/blocksim/ in a source checkout


def _find_diagrams() -> pathlib.Path:
    """The folder holding paper/: $BLOCKSIM_DIAGRAMS, else the installed package's copy, else
    the source tree's (running from a checkout with PYTHONPATH=python)."""
    env = os.environ.get("BLOCKSIM_DIAGRAMS")
    if env:
        if not (pathlib.Path(env) / "paper").is_dir():
            raise SystemExit(f"BLOCKSIM_DIAGRAMS={env} has no paper/ folder")
        return pathlib.Path(env)
    for base in (PACKAGED_DIAGRAMS, SOURCE_DIAGRAMS):
        if (base / "paper").is_dir():
            return base
    raise SystemExit(f"the paper diagrams are not installed ({PACKAGED_DIAGRAMS}/paper is "
                     "missing): reinstall blocksim, or set BLOCKSIM_DIAGRAMS to a folder "
                     "holding paper/")


# ---------------------------------------------------------------------------------------------
# Measuring a step response
# ---------------------------------------------------------------------------------------------

@dataclasses.dataclass
class Metrics:
    overshoot: float      # fraction
    t_peak: float         # s after the step
    rise_time: float      # 10-90 %
    settling_2: float     # last exit from the 2 % band, s after the step (the horizon: not settled)
    settling_5: float
    steady_error: float   # final - y at the end
    settled_2: bool = True  # inside the band at the end and settled before the horizon
    settled_5: bool = True

    def settling(self, band: int) -> str:
        t, ok = (self.settling_2, self.settled_2) if band == 2 else (self.settling_5, self.settled_5)
        return f"{t:.4g} s" if ok else "not settled"

    def row(self) -> list[str]:
        return [f"{100 * self.overshoot:.3f} %", f"{self.t_peak:.5g} s", f"{self.rise_time:.4g} s",
                self.settling(2), self.settling(5), f"{self.steady_error:.3g}"]


def metrics_from_table(table, signal: str, t_end: float, t_step: float = 0.0) -> list[Metrics]:
    """The Metrics of every row of an ensemble's table (its ``signal.*`` metric columns)."""
    out = []
    for _, row in table.iterrows():
        m = {k: row[f"{signal}.{k}"] for k in ("overshoot", "t_peak", "rise_time", "settling_2",
                                              "settling_5", "steady_error", "settled_2",
                                              "settled_5")}
        m.update(t_end=t_end, t_step=t_step)
        out.append(Metrics(m["overshoot"], m["t_peak"], m["rise_time"], m["settling_2"],
                           m["settling_5"], m["steady_error"], settled(m, 2), settled(m, 5)))
    return out


def settled(m: dict, band: int) -> bool:
    """Whether a stepinfo result settled into the band (2 or 5 %) before the horizon: StepInfo
    reports the horizon as the settling time when it did not."""
    horizon = m["t_end"] - m["t_step"]
    return bool(m[f"settled_{band}"]) and m[f"settling_{band}"] < horizon * (1 - 1e-9)


def measure(d: blocksim.Diagram, signal: str, final: float, t_step: float = 0.0,
            derivative: str | None = None, **options) -> Metrics:
    """Step metrics located by the engine's root finder (the StepInfo block)."""
    m = blocksim.stepinfo(d, signal, final, t_step=t_step, derivative=derivative, **options)
    return Metrics(m["overshoot"], m["t_peak"], m["rise_time"], m["settling_2"], m["settling_5"],
                   m["steady_error"], settled(m, 2), settled(m, 5))


# ---------------------------------------------------------------------------------------------
# Experiments
# ---------------------------------------------------------------------------------------------

@dataclasses.dataclass
class Run:
    label: str
    path: pathlib.Path
    diagram: blocksim.Diagram
    result: "blocksim.Result"
    panels: dict[str, Any]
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


# What each figure shows (docs/paper.md, "signals per figure panel"). Panels a, b, c; a key
# "a_smc"/"a_pid" picks the signal by controller (the SMC output u for SMC-PID, the reference
# itself for PID alone). "y" is the measured output and "y_dot" its derivative, which lets
# StepInfo locate the peak exactly (the peak times of eq. 3 are measured with it). E3 is drawn
# like the paper's Fig. 6: (a) the disturbance, (b) the SMC output u, (c) the error in percent
# of the reference.
PANELS: dict[str, dict[str, Any]] = {
    "E1": {"a_smc": "smc.u", "a_pid": "ref.y", "b": "pid.u", "c": "motor.y",
           "y": "motor.y", "y_dot": "motor.dy",
           "labels": {"a": "u: PID reference [rad]", "b": "motor voltage V [V]",
                      "c": "shaft position [rad]"}},
    "E2": {"a_smc": "smc.u", "a_pid": "ref.y", "b": "pid.u", "c": "pressure.y",
           "y": "pressure.y", "y_dot": "pressure.rate",
           "labels": {"a": "u: PID reference", "b": "actuator voltage [V]", "c": "pressure"}},
    "E3": {"a": "load.y", "b_smc": "smc.u", "b_pid": "ref.y", "c": "error.y", "c_percent": True,
           "y": "pressure.y", "y_dot": "pressure.rate", "t_disturbance": "t_load",
           "labels": {"a": "disturbance:\nload torque", "b": "u: SMC output\n(PID reference)",
                      "c": "error (r - y) / r [%]"}},
    "E4": {"a_smc": "smc.u", "a_pid": "ref.y", "b": "delay.y", "c": "pressure.y",
           "y": "pressure.y", "y_dot": "pressure.rate",
           "labels": {"a": "u: PID reference", "b": "actuator voltage\n(0.2 s delayed) [V]",
                      "c": "pressure"}},
}
MONTE_CARLO = ["J_m", "B_m"]  # E2 parameters varied +-20 %
E4_STEPS = [1, 2, 3, 4, 5, 6]  # eq. (16): the E4 intervals over these step sizes


def run_one(key: str, label: str, path: pathlib.Path, params: dict | None = None) -> Run:
    """Simulate one diagram (``params``: parameter overrides) and measure its step response."""
    d = blocksim.load(path, overrides=params or {})
    spec = dict(PANELS[key])
    which = "pid" if label == "PID" else "smc"
    for panel in "abc":
        spec[panel] = spec.get(f"{panel}_{which}", spec.get(panel))
    spec["final"] = float(d.parameters["r_step"])
    r = d.simulate()
    opts = {}
    if "t_disturbance" in spec:  # step metrics before the load change
        spec["t_disturbance"] = float(d.parameters[spec["t_disturbance"]])
        opts["t_end"] = spec["t_disturbance"]
    m = measure(d, spec["y"], spec["final"], 0.0, spec["y_dot"], **opts)
    return Run(label, path, d, r, spec, m)


# ---------------------------------------------------------------------------------------------
# Identification (eq. 3) during the run, from the simulated PID responses
# ---------------------------------------------------------------------------------------------

@dataclasses.dataclass
class Model:
    """A second-order model (2) identified by eq. (3) from one PID step response."""
    r_step: float
    overshoot: float   # Mp, a fraction
    t_peak: float      # from the step, located as the zero of the output's derivative
    dead_time: float   # subtracted from t_peak (E4: model (4))
    zeta: float
    w_n: float


@dataclasses.dataclass
class Identification:
    models: list[Model]
    overrides: dict[str, float]  # the SMC diagrams' parameters, set to the identified values
    derived: dict[str, float]    # what the SMC diagrams evaluate from them (delta, wn, intervals)
    stored: dict[str, float]     # the same and the overridden parameters, from the rounded
    #                              constants stored in the diagrams
    deviation: dict[str, dict[str, float]] = dataclasses.field(default_factory=dict)
    # label -> signal -> max |x(identified) - x(stored constants)| / r over the run


def identify(metrics: Metrics, r_step: float, dead_time: float = 0.0) -> Model:
    m = blocksim.identify_from_overshoot(metrics.overshoot, metrics.t_peak, dead_time)
    return Model(r_step, metrics.overshoot, metrics.t_peak, dead_time, m["zeta"], m["w_n"])


# The parameters each SMC diagram evaluates from the identification (docs/paper.md).
DERIVED = {"E1": ["delta", "wn"], "E2": ["delta", "wn"], "E3": ["delta", "wn"],
           "E4": ["delta_1", "delta_2", "wn_1", "wn_2", "delta_hat", "wn_hat"]}


def identify_experiment(exp: "Experiment", pid: Run, smc_path: pathlib.Path) -> Identification:
    """E1-E3: eq. (3) on the PID response (Mp, tp overridden in the SMC diagrams). E4: eq. (3)
    with the 0.2 s dead time on the delayed PID loop at every step of E4_STEPS (delta_s<k>,
    wn_s<k>), from which the diagrams take the intervals (16) and nominal values (17)."""
    if exp.key != "E4":
        model = identify(pid.metrics, pid.panels["final"])
        models = [model]
        overrides = {"Mp": model.overshoot, "tp": model.t_peak}
    else:
        td = float(pid.diagram.parameters["td"])
        models, overrides = [], {}
        for k in E4_STEPS:
            if k == pid.panels["final"]:
                m = pid.metrics
            else:
                d = blocksim.load(pid.path, r_step=k)
                m = measure(d, pid.panels["y"], k, 0.0, pid.panels["y_dot"])
            model = identify(m, k, td)
            models.append(model)
            overrides.update({f"delta_s{k}": model.zeta, f"wn_s{k}": model.w_n})
    names = DERIVED[exp.key]
    now = blocksim.load(smc_path, overrides=overrides).parameters
    stored = blocksim.load(smc_path).parameters
    ident = Identification(models, overrides, {k: float(now[k]) for k in names},
                           {k: float(stored[k]) for k in names + list(overrides)})
    if exp.key != "E4":  # the diagram's eq. (3) and identify_from_overshoot must agree
        for name, v in (("delta", models[0].zeta), ("wn", models[0].w_n)):
            if not math.isclose(ident.derived[name], v, rel_tol=1e-12):
                raise SystemExit(f"{smc_path.name}: {name} = {ident.derived[name]!r} from the "
                                 f"overrides, eq. (3) gives {v!r}")
    return ident


def deviation_from_stored(run: Run) -> dict[str, float]:
    """How far the run is from the same diagram with its stored constants: max |y - y_stored| / r
    for the output y and the SMC output u."""
    stored = blocksim.load(run.path).simulate()
    return {sig: float(np.max(np.abs(run.result[sig] - stored[sig])) / abs(run.panels["final"]))
            for sig in (run.panels["y"], "smc.u")}  # every SMC diagram names its SMC "smc"


# ---------------------------------------------------------------------------------------------
# Figures
# ---------------------------------------------------------------------------------------------

def ylabels_outside(fig) -> list[str]:
    """The y-labels that reach beyond their panel's height or the figure's left edge."""
    renderer = fig.canvas.get_renderer()
    bad = []
    for ax in fig.axes:
        label = ax.yaxis.label
        if not label.get_text():
            continue
        lb, ab = label.get_window_extent(renderer), ax.get_window_extent(renderer)
        if lb.y0 < ab.y0 - 0.5 or lb.y1 > ab.y1 + 0.5 or lb.x0 < 0:
            bad.append(label.get_text())
    return bad


def figure(exp: "Experiment", runs: dict[str, Run] | list[Run]):
    """The figure of one experiment (a matplotlib Figure): three panels, PID dashed, SMC-PID
    solid; the y-labels are kept inside their panels."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    styles = {"PID": dict(ls="--", color="tab:red"), "SMC-PID": dict(ls="-", color="tab:blue")}
    runs = list(runs.values()) if isinstance(runs, dict) else runs
    runs = [run for run in runs if run.label in styles]
    spec = runs[0].panels if runs else PANELS[exp.key]
    percent = spec.get("c_percent", False)

    def values(run: Run, panel: str):
        y = run.result[run.panels[panel]]
        return 100 * y / run.panels["final"] if panel == "c" and percent else y

    for run in runs:
        for ax, panel in zip(axes, "abc"):
            ax.plot(run.result.t, values(run, panel), label=f"{run.label} ({run.panels[panel]})",
                    **styles[run.label])
    names = spec.get("labels", {})
    for ax, panel, default in zip(axes, "abc", ["PID reference u", "plant input", "output"]):
        ax.set_ylabel(names.get(panel, default))
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="best")
        ax.set_title(f"({panel})", loc="left", fontsize=9)
    smc = [run for run in runs if run.label == "SMC-PID"]
    if percent and smc and "t_disturbance" in spec:  # the SMC-PID error is < 1 %: a zoom
        run = smc[0]
        inset = axes[2].inset_axes([0.74, 0.3, 0.24, 0.6])
        after = run.result.t >= run.panels["t_disturbance"] - 0.5
        inset.plot(run.result.t[after], values(run, "c")[after], **styles["SMC-PID"])
        inset.set_title("SMC-PID [%]", fontsize=7)
        inset.tick_params(labelsize=6)
        inset.grid(alpha=0.3)
        axes[2].legend(fontsize=8, loc="upper left", bbox_to_anchor=(0.18, 0.98))  # off the zoom
    axes[-1].set_xlabel("t [s]")
    fig.suptitle(f"{exp.key}: {exp.title} (paper's {exp.figure})\nPID dashed, SMC-PID solid",
                 fontsize=10)
    fig.tight_layout()
    for size in (9, 8, 7, 6):  # shrink the y-labels until each fits its panel
        fig.canvas.draw()
        if not ylabels_outside(fig):
            break
        for ax in axes:
            ax.yaxis.label.set_fontsize(size)
        fig.tight_layout()
    return fig


def draw(exp: "Experiment", runs: dict[str, Run] | list[Run], out: pathlib.Path) -> pathlib.Path:
    import matplotlib.pyplot as plt

    fig = figure(exp, runs)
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
    t, y = run.result.t, run.result[spec["y"]]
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
        kept = smc.settled_2 and (not pid.settled_2 or smc.settling_2 <= pid.settling_2 * 1.0001)
        rows.append(("...while keeping the settling time (2 % band)", "kept",
                     f"{smc.settling(2)} vs PID {pid.settling(2)}",
                     verdict(kept, smc.settled_2 and smc.settling_2 <= 1.5 * pid.settling_2)))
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
                         if not m.settled_2 else pct(m.overshoot),
                         verdict(m.overshoot < 0.01, m.overshoot < 0.05)))
    return rows


# ---------------------------------------------------------------------------------------------
# Robustness: Monte Carlo over the actuator's J_m and B_m (E2)
# ---------------------------------------------------------------------------------------------

def monte_carlo(base: pathlib.Path, pid_file: str, smc_file: str, n: int, seed: int,
                out: pathlib.Path, progress: Callable[[str], None],
                smc_params: dict | None = None) -> dict:
    """``smc_params``: the SMC's design on the nominal plant (the E2 identification). The
    samples come from the engine's generator (blocksim.monte_carlo), the same for both
    controllers, and run as one ensemble per controller on every core."""
    names = MONTE_CARLO
    nominal = blocksim.load(base / pid_file).parameters
    dists = {k: blocksim.Uniform(0.8 * nominal[k], 1.2 * nominal[k]) for k in names}
    stats = {}
    for label, f, design in (("PID", pid_file, {}), ("SMC-PID", smc_file, smc_params or {})):
        d = blocksim.load(base / f)
        spec = PANELS["E2"]
        r = blocksim.monte_carlo(d, dists, n, seed, params=design, metrics=[spec["y"]],
                                 final=float(d.parameters["r_step"]), derivative=spec["y_dot"],
                                 progress=False)
        failed = r.table[r.table["status"] != "ok"]
        if len(failed):
            progress(f"Monte Carlo {label}: {len(failed)} runs failed, first: "
                     f"{failed['message'].iloc[0]}")
        stats[label] = metrics_from_table(r.table[r.table["status"] == "ok"], spec["y"],
                                          float(d.options["t_end"]))
        progress(f"Monte Carlo {label}: {n} runs")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.6))
    a.boxplot([[100 * m.overshoot for m in stats[k]] for k in stats])
    a.set_ylabel("overshoot [%]")
    b.boxplot([[m.settling_2 for m in stats[k] if m.settled_2] for k in stats])
    b.set_ylabel("2 % settling time [s]\n(settled samples)")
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
    return {"source": src, "new": new_path, "report": report,
            "robustness": robustness(src, new_path)}


ROBUST_PLANT = ["m", "c", "k"]  # the mass-spring-damper's parameters, varied +-20 %


def robustness(src: pathlib.Path, new_path: pathlib.Path, n: int = 200, seed: int = 1) -> dict:
    """The deovershoot result on plants other than the one it was designed on: plants with m,
    c, k uniform within +-20 % (the engine's generator), each loop run as one ensemble over the
    plant's denominator [m, c, k]."""
    d = blocksim.load(src)
    nominal = d.parameters
    plants = blocksim.sample_cases(
        {k: blocksim.Uniform(0.8 * nominal[k], 1.2 * nominal[k]) for k in ROBUST_PLANT}, n, seed)
    dens = plants[ROBUST_PLANT].to_numpy().tolist()
    ref = d.block_params("ref")
    tables = {}
    for label, path in (("PID alone", src), ("with the SMC", new_path)):
        r = blocksim.sweep(path, {"plant.den": dens}, metrics=["plant.y"], final=ref["final"],
                           initial=ref["initial"], t_step=ref["time"], progress=False)
        tables[label] = r.table
    return {"n": n, "seed": seed, "names": ROBUST_PLANT, "tables": tables}


# ---------------------------------------------------------------------------------------------
# Report
# ---------------------------------------------------------------------------------------------

HEADER = ["controller", "overshoot", "peak time", "rise 10-90 %", "settling 2 %", "settling 5 %",
          "steady error"]


def _rel(path: pathlib.Path) -> str:
    return os.path.relpath(path, _find_diagrams().parent)


def _panel_text(key: str, panel: str, runs: dict[str, Run]) -> str:
    label = PANELS[key]["labels"][panel].replace("\n", " ")
    sigs = " / ".join(dict.fromkeys(f"`{run.panels[panel]}`" for run in runs.values()
                                    if run.label in ("PID", "SMC-PID")))
    scale = " x 100 / r" if panel == "c" and PANELS[key].get("c_percent") else ""
    return f"{label}: {sigs}{scale}"


def _settling_text(m: dict) -> str:
    """A stepinfo result's 2 % settling time, or "not settled"."""
    return f"{m['settling_2']:.4g} s" if settled(m, 2) else "not settled"


def table(header: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


# The values of record (docs/paper.md) the identification is compared with. The paper itself
# states eq. (3) but no numbers for (delta, w_n); E1's are the acceptance values of the issue.
RECORD = {"E1": {"delta": 0.11445, "wn": 188.31}}


def _g(x: float, digits: int = 7) -> str:
    return f"{x:.{digits}g}"


def identification_section(exp: Experiment, ident: Identification) -> list[str]:
    lines = []
    if exp.key != "E4":
        m = ident.models[0]
        lines += [f"Identified during this run by eq. (3) from the PID response (peak located as "
                  f"the zero of `{PANELS[exp.key]['y_dot']}`) and passed to the SMC diagrams as "
                  f"`Mp`, `tp`; the diagrams' stored 6-digit constants are only their defaults:", ""]
        rows = [["Mp (overshoot)", _g(m.overshoot, 9), _g(ident.stored["Mp"], 9),
                 f"{m.overshoot / ident.stored['Mp'] - 1:+.2g}", ""],
                ["tp (peak time) [s]", _g(m.t_peak, 9), _g(ident.stored["tp"], 9),
                 f"{m.t_peak / ident.stored['tp'] - 1:+.2g}", ""]]
        for k, name in (("delta", "delta (zeta)"), ("wn", "w_n [rad/s]")):
            rec = RECORD.get(exp.key, {}).get(k)
            rows.append([name, _g(ident.derived[k], 9), _g(ident.stored[k], 9),
                         f"{ident.derived[k] / ident.stored[k] - 1:+.2g}",
                         _g(rec) if rec is not None else "none stated"])
        lines += [table(["", "identified (this run)", "stored in the diagram", "relative difference",
                         "paper / acceptance"], rows), ""]
    else:
        lines += ["Identified during this run by eq. (3) on the delayed PID loop (`e4_pid.json`) at "
                  f"steps {E4_STEPS[0]}..{E4_STEPS[-1]}, the peak time counted from the end of the "
                  "0.2 s delay (model (4)), and passed to the SMC diagrams as `delta_s<k>`, "
                  "`wn_s<k>`; they take the intervals (16) and nominal values (17) from them:", ""]
        rows = [[f"{m.r_step:g}", f"{100 * m.overshoot:.5g} %", f"{m.t_peak:.7g} s",
                 _g(m.zeta), _g(ident.stored[f"delta_s{m.r_step:g}"]),
                 _g(m.w_n), _g(ident.stored[f"wn_s{m.r_step:g}"])]
                for m in ident.models]
        lines += [table(["step", "overshoot Mp", "peak time tp", "delta", "delta stored", "w_n",
                         "w_n stored"], rows), ""]
        rows = [[k, _g(ident.derived[k], 9), _g(ident.stored[k], 9),
                 f"{ident.derived[k] / ident.stored[k] - 1:+.2g}"] for k in DERIVED["E4"]]
        lines += [table(["", "identified (this run)", "from the stored constants", "relative difference"],
                        rows), "", "The paper states the intervals (16) and eq. (17) but no numbers.", ""]
    if ident.deviation:
        lines += ["Effect of identifying instead of using the stored constants, "
                  "max |x(identified) - x(stored)| / r over the run:", "",
                  table(["controller"] + [f"`{sig}`" for sig in next(iter(ident.deviation.values()))],
                        [[label] + [f"{v:.2g}" for v in dev.values()]
                         for label, dev in ident.deviation.items()]), ""]
    return lines


def write_report(out: pathlib.Path,
                 results: list[tuple[Experiment, dict[str, Run], pathlib.Path, Identification | None]],
                 mc: dict | None, gen: dict | None, seconds: float) -> pathlib.Path:
    lines = ["# Paper reproduction report", "",
             "Generated by `python -m blocksim.paper`; every number below is measured in this run "
             "(step metrics located by the engine's root finder with the StepInfo block), every "
             "verdict computed from those numbers. Paper: *Robust Non-Overshoot Time Responses "
             "using Cascade Sliding Mode-PID Control*. Choices and derivations: docs/paper.md.", ""]
    verdicts = []
    for exp, runs, fig, ident in results:
        lines += [f"## {exp.key}: {exp.title} (paper's {exp.figure})", "",
                  f"![{exp.key}]({fig.name})", ""]
        if runs:
            lines += ["Figure panels: " + "; ".join(
                f"({p}) {_panel_text(exp.key, p, runs)}" for p in "abc") + ".", ""]
        if ident:
            lines += identification_section(exp, ident)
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
                  f"Table II (seed {mc['seed']}, the engine's generator: `blocksim.monte_carlo`), "
                  f"each simulated with PID alone and SMC-PID (the SMC designed on the nominal "
                  f"plant: the E2 identification of this run), as one ensemble per controller.", "",
                  "![Monte Carlo](e2_monte_carlo.png)", ""]
        rows = []
        for label, ms in mc["stats"].items():
            os_ = np.array([m.overshoot for m in ms]) * 100
            ts = np.array([m.settling_2 for m in ms if m.settled_2])
            unsettled = f" ({len(ms) - len(ts)} not settled)" if len(ts) < len(ms) else ""
            rows.append([label, f"{os_.mean():.3g} %", f"{np.percentile(os_, 5):.3g} %",
                         f"{np.percentile(os_, 95):.3g} %", f"{os_.max():.3g} %",
                         (f"{ts.mean():.3g} s" if len(ts) else "not settled") + unsettled,
                         f"{ts.max():.3g} s" if len(ts) else "not settled"])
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
                        [["PID alone", pct(b["overshoot"]), _settling_text(b)],
                         ["with the SMC", pct(a["overshoot"]), _settling_text(a)]]), ""]
        verdicts.append(("Remark 1", "deovershoot removes the overshoot of a non-paper loop without slowing it",
                         verdict(a["overshoot"] < 0.005 and settled(a, 2)
                                 and a["settling_2"] <= b["settling_2"] * 1.0001,
                                 a["overshoot"] < 0.02)))
        rob = gen["robustness"]
        rows = []
        for label, t in rob["tables"].items():
            ok = t[t["status"] == "ok"]
            os_ = 100 * ok["plant.y.overshoot"]
            rows.append([label, f"{len(ok)}/{len(t)}", f"{os_.mean():.3g} %",
                         f"{np.percentile(os_, 95):.3g} %", f"{os_.max():.3g} %"])
        lines += [f"Robustness of the result: {rob['n']} plants with {', '.join(rob['names'])} "
                  f"uniform within +-20 % of the nominal ones (seed {rob['seed']}), both loops run "
                  f"as ensembles (`blocksim.sweep` over `plant.den`).", "",
                  table(["loop", "runs ok", "overshoot mean", "p95", "max"], rows), ""]
        smc = rob["tables"]["with the SMC"]
        worst = smc["plant.y.overshoot"].max()
        verdicts.append(("Remark 1", "...and keeps it off on plants within +-20 % (overshoot < 0.5 % "
                         "on every sampled plant)",
                         verdict(bool((smc["status"] == "ok").all()) and worst < 0.005,
                                 worst < 0.02)))
    lines += ["## Summary", "", table(["experiment", "claim", "verdict"], [list(v) for v in verdicts]), "",
              f"Run time: {seconds:.1f} s."]
    path = out / "report.md"
    path.write_text("\n".join(lines) + "\n")
    return path


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m blocksim.paper", description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/paper", help="output folder (figures, report.md)")
    ap.add_argument("--monte-carlo", type=int, default=200, help="samples per controller (0: skip)")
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
    identified: dict[str, Identification] = {}
    for exp in EXPERIMENTS:
        runs: dict[str, Run] = {}
        ident: Identification | None = None
        for label, f in [("PID", exp.pid), ("SMC-PID", exp.smc)] + list(exp.extra.items()):
            if not (paper / f).exists():
                continue
            if label != "PID" and ident is None:
                if "PID" not in runs:
                    progress(f"{exp.key} {label}: skipped (no PID response to identify from)")
                    continue
                ident = identify_experiment(exp, runs["PID"], paper / exp.smc)
                identified[exp.key] = ident
                progress(f"{exp.key} identified: " + ", ".join(
                    f"{k} {v:.7g}" for k, v in ident.derived.items()))
            try:
                runs[label] = run_one(exp.key, label, paper / f,
                                      ident.overrides if label != "PID" and ident else None)
            except blocksim.SolverError as e:
                progress(f"{exp.key} {label}: run failed: {e}")
                continue
            if label != "PID" and ident is not None:
                ident.deviation[label] = deviation_from_stored(runs[label])
            m = runs[label].metrics
            progress(f"{exp.key} {label:38s} overshoot {100 * m.overshoot:8.3f} %  "
                     f"settling(2%) {m.settling(2)}")
        fig = draw(exp, runs, out)
        progress(f"{exp.key}: figure {fig}")
        results.append((exp, runs, fig, ident))
    e2 = identified.get("E2")
    mc = monte_carlo(paper, "e2_pid.json", "e2_smc.json", args.monte_carlo, args.seed, out, progress,
                     e2.overrides if e2 else None) if args.monte_carlo > 0 else None
    gen = generalisation(base, out)
    progress("generalisation: deovershoot on the mass-spring-damper")
    report = write_report(out, results, mc, gen, time.perf_counter() - t0)
    progress(f"wrote {report}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
