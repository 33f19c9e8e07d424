"""Control-design tools: step metrics, second-order identification, the sliding-mode designs of
the cascade SMC-PID, and deovershoot (docs/design-tools.md).

    import blocksim
    d = blocksim.load("diagrams/mass_spring_damper_pid.json")
    m = blocksim.stepinfo(d, "plant.y", final=0.1, t_step=0.5)      # dict of metrics
    model = blocksim.identify_from_overshoot(m["overshoot"], m["t_peak"])
    new, report = blocksim.deovershoot(d, "ref", "plant.y")         # SMC cascaded in front

The computations are the C++ design library's (design/include/blocksim/design/); this module
adds the conveniences that take a Diagram, a dict or a path. The options of stepinfo, identify
and deovershoot are the C++ options tables' (STEPINFO_OPTIONS, IDENTIFY_OPTIONS,
DEOVERSHOOT_OPTIONS: name, kind, unit, doc, default); they work on any diagram, also one with
C++ plugin blocks or Python blocks.
"""
from __future__ import annotations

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

#: The options tables (lists of {name, kind, unit, doc, required, default, flag}).
STEPINFO_OPTIONS = _core.stepinfo_options()[0]
IDENTIFY_OPTIONS = _core.identify_options()[0]
DEOVERSHOOT_OPTIONS = _core.deovershoot_options()[0]


def _as_diagram(diagram: Diagram | Mapping | str | os.PathLike) -> Diagram:
    if isinstance(diagram, Diagram):
        return diagram
    return load(diagram)


def _split(options: dict, *tables: list) -> list[dict]:
    """The entries of ``options`` named in each table, in order; what is left stays."""
    out = []
    for table in tables:
        names = {o["name"] for o in table}
        out.append({k: options.pop(k) for k in list(options) if k in names})
    return out


def stepinfo(diagram: Diagram | Mapping | str | os.PathLike, signal: str, final: float,
             t_step: float = 0.0, derivative: str | None = None, *, initial: float = 0.0,
             band_2: float = 0.02, band_5: float = 0.05, rise_low: float = 0.1,
             rise_high: float = 0.9, **simulate_options: Any) -> dict:
    """Step-response metrics of ``signal``, measured during a run by a StepInfo block.

    A StepInfo block (see ``blocksim.describe("StepInfo")``) is added to a copy of the diagram
    on ``signal`` (and ``derivative``, a signal carrying d(signal)/dt, on its u_dot: then the
    peak is located as a zero of the derivative; otherwise the largest sample at the solver's
    accepted steps is refined on the solver's dense output by a second run, to solver tolerance
    too). The copy is simulated with ``simulate_options`` (as ``Diagram.simulate``: t_end, dt,
    rtol, params, ...) and the block's outputs at the end are returned: overshoot (a fraction),
    overshoot_percent, peak, t_peak, rise_time (-1: not reached), settling_2, settling_5
    (t_end - t_step when not settled), undershoot, steady_error, settled_2, settled_5, final,
    initial, t_step, t_end, runs (simulations it took). Times are from t_step. The options are
    STEPINFO_OPTIONS (the C++ StepSpec table).
    """
    spec = dict(final=final, t_step=t_step, derivative=derivative or "", initial=initial,
                band_2=band_2, band_5=band_5, rise_low=rise_low, rise_high=rise_high)
    spec.update(_split(simulate_options, STEPINFO_OPTIONS)[0])
    core, opts = _as_diagram(diagram)._run_setup(**simulate_options)
    return _core.measure_step(core, opts, signal, spec)


def identify(diagram: Diagram | Mapping | str | os.PathLike, signal: str, final: float,
             t_step: float = 0.0, derivative: str | None = None, *, dead_time: float = 0.0,
             fit_delay: bool = False, **options: Any) -> dict:
    """Second-order model of the step response of ``signal``, as ``blocksim identify`` prints it:
    {"metrics": stepinfo's dict, "eq3": {zeta, w_n, t_d} by eq. (3), "fit": the least-squares
    fit to the run's samples}. ``options``: stepinfo's (STEPINFO_OPTIONS), identify's
    (IDENTIFY_OPTIONS) and the simulation settings of ``Diagram.simulate``.
    """
    spec, ident = _split(options, STEPINFO_OPTIONS, IDENTIFY_OPTIONS)
    spec.update(final=final, t_step=t_step, derivative=derivative or "")
    ident.update(dead_time=dead_time, fit_delay=fit_delay)
    core, opts = _as_diagram(diagram)._run_setup(**options)
    return _core.identify(core, opts, signal, spec, ident)


def deovershoot(diagram: Diagram | Mapping | str | os.PathLike, reference: str, output: str,
                out: str | os.PathLike | None = None, **options: Any) -> tuple[Any, dict]:
    """Cascade a sliding-mode controller in front of a PID loop so that its step response does
    not overshoot (the paper's Remark 1).

    ``reference`` is the loop's Step block, ``output`` its output signal. Options (all
    optional, DEOVERSHOOT_OPTIONS): output_derivative (a signal carrying the output's
    derivative), loop_input (the loop's reference input, when the Step drives several),
    smc_name, dead_time, settling_ratio (0.8), disturbance_fraction (1.0), boundary ("auto" or
    None: automatic), boundary_fraction (0.005), fit (True). Returns (the new diagram, the report:
    before/after metrics, the identified model, the least-squares fit, the design). The new
    diagram is a dict (JSON) that ``blocksim.load`` takes, or, when the diagram has Python
    blocks (which JSON cannot hold), a ``blocksim.Diagram``. With ``out`` the new diagram is
    also written there as JSON.
    """
    d = _as_diagram(diagram)
    info = {"description": d.description, "metadata": d.metadata, "plugins": d.plugins,
            "parameters": d.parameters}
    core, opts, new_info, report = _core.deovershoot(d._d, d.options, info, reference, output,
                                                     dict(options))
    new = Diagram(new_info["description"])
    new._d, new.options, new.metadata = core, opts, new_info["metadata"]
    new.plugins = list(new_info["plugins"])
    new._python_blocks = dict(d._python_blocks)
    if d._python_blocks and out is None:
        return new, report
    doc = _core.diagram_file_json(core, opts, new_info)  # DiagramError for Python blocks
    if out is not None:
        with open(out, "w") as f:
            json.dump(doc, f, indent=2)
            f.write("\n")
    return (new if d._python_blocks else doc), report
