"""Control analysis of diagrams (docs/analysis.md): operating points by trim(), linear models
by linearize() around them or around any point of a run."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Mapping, NamedTuple, Sequence

import numpy as np

from . import _core


class LinearModel(NamedTuple):
    """d(dx)/dt = A dx + B du, dy = C dx + D du around the point (t, x); names of each.

    ``sample_time`` 0 is a continuous model; Ts > 0 a discrete one, dx[k+1] = A dx[k] + B du[k]
    at period Ts. ``method`` says how parts of another time base were converted ("zoh" or
    "tustin"; "" when nothing was)."""
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: list[str]
    inputs: list[str]
    outputs: list[str]
    t: float
    x: np.ndarray
    sample_time: float = 0.0
    method: str = ""

    def to_statespace(self) -> Any:
        """The model as a ``control.StateSpace`` (dt = sample_time; 0 is continuous), with the
        names (``.`` becomes ``_``: python-control reserves it)."""
        import control

        def labels(names: list[str]) -> list[str] | None:  # "pid.u" -> "pid_u"
            return [n.replace(".", "_") for n in names] or None
        return control.ss(self.A, self.B, self.C, self.D, self.sample_time,
                          states=labels(self.states), inputs=labels(self.inputs),
                          outputs=labels(self.outputs))


@dataclass
class TrimResult:
    """An operating point found by trim(): ``ok`` when every equation holds to the tolerance
    and a run from ``operating_point`` starts at rest (at the requested derivatives), else
    ``unmet`` names the equations that do not hold (with their residuals), ``inconsistent`` the
    free signals whose drivers compute another value there, and ``message`` says why.
    ``start_dx``: dx/dt as a run from the point starts (free signals computed by their
    drivers)."""
    ok: bool
    message: str
    iterations: int
    states: list[str]
    x: np.ndarray
    free: dict[str, float]
    equations: list[str]
    residuals: np.ndarray
    unmet: list[str]
    residual: float  # the largest scaled residual
    inconsistent: list[str]
    start_dx: np.ndarray
    operating_point: _core.Snapshot = field(repr=False)

    def __repr__(self) -> str:
        head = f"TrimResult({'ok' if self.ok else 'FAILED'}: {self.message}, " \
               f"{self.iterations} iterations, largest scaled residual {self.residual:.3g})"
        lines = [head] + [f"  {s} = {v:.12g}" for s, v in zip(self.states, self.x)]
        lines += [f"  {k} = {v:.12g} (free)" for k, v in self.free.items()]
        lines += [f"  not met: {u}" for u in self.unmet]
        lines += [f"  inconsistent: {u}" for u in self.inconsistent]
        return "\n".join(lines)


def _point_settings(at: Any, settings: dict[str, Any]) -> bool:
    """Adds what ``at`` means to the settings; True when the point is a start instant."""
    if at is None:
        return True
    if isinstance(at, TrimResult):
        at = at.operating_point
    if isinstance(at, _core.Snapshot):
        settings["initial_state"] = at
        return True
    if isinstance(at, (int, float)) and not isinstance(at, bool):
        settings["t_end"] = float(at)
        return False
    raise TypeError("at is a time, a Snapshot (Result.final_state) or a TrimResult, "
                    f"not {type(at).__name__}")


def linearize(diagram, inputs: Sequence[str], outputs: Sequence[str], t: float | None = None,
              *, at: Any = None, open: Sequence[str] = (), pade: int = 0,
              sample_time: float = 0.0, method: str = "zoh",
              as_statespace: bool | None = None, **settings: Any):
    """Linearise ``diagram`` between signals: ``inputs`` ("block.port", analysis points: a
    perturbation is added to the signal, which every reader sees) and ``outputs``.

    The point: ``at`` (or ``t``) None is the start, after the blocks' initialisation (modes
    set from the initial states); a time runs the diagram to it first; a Snapshot
    (``r.final_state``) or a TrimResult is that state. ``open`` lists signals cut for the
    analysis (loop openings): readers see only the injected perturbation, and as an output the
    signal gives its driver's value, so ``linearize(d, ["pid.u"], ["pid.u"], open=["pid.u"])``
    is the loop transfer -C(s)P(s). A TransportDelay is refused unless ``pade=N`` replaces it
    by a Pade approximation of order N. Other keywords are simulation settings. Exact for
    blocks with partial derivatives (every built-in block), difference quotients for others;
    modes (a Saturation's) are held at the point's.

    Blocks with sample times (ZeroOrderHold, UnitDelay, DiscreteTransferFunction, a discrete
    PID, ...) enter through their updates. ``sample_time=Ts`` gives a discrete-time model at
    period Ts (the continuous part discretised, with its inputs held over each period; discrete
    blocks of another period converted); ``sample_time=0`` (the default) a continuous model,
    the discrete blocks converted. ``method`` ("zoh", the default, or "tustin") is how (see
    docs/analysis.md). A block that cannot be linearised (a Memory, a Quantizer) is an error
    naming it.

    Returns a ``control.StateSpace`` with the names (``.`` becomes ``_``: python-control
    reserves it) and ``dt`` = the sample time when python-control is installed (or
    ``as_statespace=True``), else (or with ``as_statespace=False``) a ``LinearModel`` of NumPy
    arrays (``.to_statespace()`` converts it).
    """
    if isinstance(inputs, str) or isinstance(outputs, str) or isinstance(open, str):
        raise TypeError("inputs, outputs and open are lists of signal names, e.g. ['pid.u']")
    if t is not None and at is not None:
        raise TypeError("give the point as at= (t= is the same)")
    at_start = _point_settings(t if at is None else at, settings)
    d, opts = diagram._run_setup(**settings)
    raw = _core.linearize(d, list(inputs), list(outputs), opts, at_start, list(open), pade,
                          float(sample_time), method)
    lm = LinearModel(raw["A"], raw["B"], raw["C"], raw["D"], raw["states"], raw["inputs"],
                     raw["outputs"], raw["t"], np.asarray(raw["x"]), raw["sample_time"],
                     raw["method"])
    if as_statespace is False:
        return lm
    try:
        import control  # noqa: F401
    except ImportError:
        if as_statespace:
            raise ImportError("as_statespace=True needs python-control: pip install control")
        return lm
    return lm.to_statespace()


def trim(diagram, targets: Mapping[str, float] | None = None, free: Sequence[str] = (), *,
         derivatives: Mapping[str, float] | None = None, tolerance: float = 1e-10,
         max_iterations: int = 100, **settings: Any) -> TrimResult:
    """Find an operating point: states where every derivative vanishes (or takes the value
    ``derivatives`` gives, {"state": dx/dt}, states named as in ``TrimResult.states``: "block",
    or "block[i]" for element i) and the ``targets`` ({"block.port": value}) hold, with the
    ``free`` signals ("block.port") as further unknowns. A free signal is held at a trial value
    while trimming (its loop is open), then its driver's states are solved so that it computes
    that value (a PI's integrator such that its output is the trimmed one): a run from the
    point starts there. Where that is impossible (a driver without states), ``inconsistent``
    says which and ``ok`` is False.

    Starts from the initial states (``x0={...}`` or ``initial_state=`` set others) at
    ``t_start``, after the start instant; damped Gauss-Newton with a line search, each equation
    scaled by the size of its terms, converged when each is within ``tolerance``. An
    unreachable target is no exception: the result has ``ok`` False and ``unmet`` lists the
    equations that do not hold. ``operating_point`` is a Snapshot: simulate from it with
    ``initial_state=``, or linearise there with ``at=``.
    """
    if isinstance(free, str):
        raise TypeError("free is a list of signal names, e.g. ['pid.u']")
    d, opts = diagram._run_setup(**settings)
    raw = _core.trim(d, [(k, float(v)) for k, v in (targets or {}).items()], list(free), opts,
                     tolerance, max_iterations,
                     [(k, float(v)) for k, v in (derivatives or {}).items()])
    return TrimResult(raw["ok"], raw["message"], raw["iterations"], raw["states"],
                      np.asarray(raw["x"]), dict(zip(raw["free"], raw["u"])), raw["equations"],
                      np.asarray(raw["residuals"]), raw["unmet"], raw["residual"],
                      raw["inconsistent"], np.asarray(raw["start_dx"]), raw["operating_point"])
