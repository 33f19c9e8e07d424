"""Control-design tools: step metrics, second-order identification, the sliding-mode designs of
the cascade SMC-PID, and deovershoot (docs/design-tools.md).

    import blocksim
    d = blocksim.load("diagrams/mass_spring_damper_pid.json")
    m = blocksim.stepinfo(d, "plant.y", final=0.1, t_step=0.5)      # dict of metrics
    model = blocksim.identify_from_overshoot(m["overshoot"], m["t_peak"])
    new, report = blocksim.deovershoot(d, "ref", "plant.y")         # SMC cascaded in front

The computations are the C++ core's (core/include/blocksim/control_design.hpp); this module
adds the conveniences that take a Diagram, a dict or a path.
"""
from __future__ import annotations

import copy
import json
import os
from typing import Any, Mapping

from . import _core
from .diagram import Diagram, load

identify_from_overshoot = _core.identify_from_overshoot
fit_second_order = _core.fit_second_order
design_smc = _core.design_smc
design_delay_robust_smc = _core.design_delay_robust_smc

#: The outputs of the StepInfo block, in its port order.
STEPINFO_OUTPUTS = ("overshoot", "peak", "t_peak", "rise_time", "settling_2", "settling_5",
                    "undershoot", "steady_error")


def _as_doc(diagram: Diagram | Mapping | str | os.PathLike) -> tuple[dict, str]:
    """(a JSON document of the diagram that may be changed, the folder its paths start from)."""
    if isinstance(diagram, Diagram):
        return diagram.to_dict(), (diagram._source[2] if diagram._source else ".")
    if isinstance(diagram, Mapping):
        return copy.deepcopy(dict(diagram)), "."
    path = os.fspath(diagram)
    with open(path) as f:
        return json.load(f), os.path.dirname(path) or "."


def _free_name(doc: dict, base: str) -> str:
    names = {b.get("name") for b in doc.get("blocks", []) if isinstance(b, Mapping)}
    name, k = base, 2
    while name in names:
        name, k = f"{base}_{k}", k + 1
    return name


def stepinfo(diagram: Diagram | Mapping | str | os.PathLike, signal: str, final: float,
             t_step: float = 0.0, derivative: str | None = None, *, initial: float = 0.0,
             band_2: float = 0.02, band_5: float = 0.05, rise_low: float = 0.1,
             rise_high: float = 0.9, **simulate_options: Any) -> dict:
    """Step-response metrics of ``signal``, measured during a run by a StepInfo block.

    A StepInfo block (see ``blocksim.describe("StepInfo")``) is added to a copy of the diagram
    on ``signal`` (and ``derivative``, a signal carrying d(signal)/dt, on its u_dot: then the
    peak is located exactly as a zero of the derivative; otherwise it is the largest value at
    the solver's accepted steps). The copy is simulated with ``simulate_options`` (as
    ``Diagram.simulate``: t_end, dt, rtol, params, ...) and the block's outputs at the end are
    returned: overshoot (a fraction), overshoot_percent, peak, t_peak, rise_time (-1: not
    reached), settling_2, settling_5 (t_end - t_step when not settled), undershoot,
    steady_error, settled_2, settled_5, final, initial, t_step, t_end. Times are from t_step.
    """
    doc, base_dir = _as_doc(diagram)
    name = _free_name(doc, "stepinfo")
    doc.setdefault("blocks", []).append({
        "name": name, "type": "StepInfo",
        "params": {"final": final, "initial": initial, "t_step": t_step, "band_2": band_2,
                   "band_5": band_5, "rise_low": rise_low, "rise_high": rise_high}})
    conns = doc.setdefault("connections", [])
    conns.append([signal, f"{name}.u"])
    if derivative:
        conns.append([derivative, f"{name}.u_dot"])
    for where in (doc, doc.get("simulation", {})):
        if where.get("log"):
            where["log"] = list(where["log"]) + [signal, name]
    r = load(doc, base_dir=base_dir).simulate(**simulate_options)
    out: dict[str, Any] = {k: float(r[f"{name}.{k}"][-1]) for k in STEPINFO_OUTPUTS}
    size = abs(final - initial)
    out["overshoot_percent"] = 100.0 * out["overshoot"]
    out["settled_2"] = abs(out["steady_error"]) <= band_2 * size
    out["settled_5"] = abs(out["steady_error"]) <= band_5 * size
    out.update(final=float(final), initial=float(initial), t_step=float(t_step),
               t_end=float(r.t[-1]))
    return out


def deovershoot(diagram: Diagram | Mapping | str | os.PathLike, reference: str, output: str,
                out: str | os.PathLike | None = None, **options: Any) -> tuple[dict, dict]:
    """Cascade a sliding-mode controller in front of a PID loop so that its step response does
    not overshoot (the paper's Remark 1).

    ``reference`` is the loop's Step block, ``output`` its output signal. Options (all
    optional): output_derivative (a signal carrying the output's derivative), loop_input (the
    loop's reference input, when the Step drives several), smc_name, dead_time,
    settling_ratio (0.8), disturbance_fraction (1.0), boundary (None: automatic),
    boundary_fraction (0.005), fit (True). Returns (the new diagram as a dict, the report:
    before/after metrics, the identified model, the least-squares fit, the design). With
    ``out`` the new diagram is also written there as JSON.
    """
    doc, base_dir = _as_doc(diagram)
    new_doc, report = _core.deovershoot(doc, reference, output, dict(options), base_dir)
    if out is not None:
        with open(out, "w") as f:
            json.dump(new_doc, f, indent=2)
            f.write("\n")
    return new_doc, report
