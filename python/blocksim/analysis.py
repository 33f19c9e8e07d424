"""Linear analysis of diagrams: linearize() around a point of a run (docs/analysis.md)."""
from __future__ import annotations

from typing import Any, NamedTuple, Sequence

import numpy as np

from . import _core


class LinearModel(NamedTuple):
    """d(dx)/dt = A dx + B du, dy = C dx + D du around the point (t, x); names of each."""
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: list[str]
    inputs: list[str]
    outputs: list[str]
    t: float
    x: np.ndarray


def linearize(diagram, inputs: Sequence[str], outputs: Sequence[str], t: float | None = None,
              *, as_statespace: bool | None = None, **settings: Any):
    """Linearise ``diagram`` between signals: ``inputs`` ("block.port", opened as analysis
    points: a perturbation is added to the signal, which every reader sees) and ``outputs``.

    ``t=None`` linearises at the start, after the blocks' initialisation (modes set from the
    initial states); a time runs the diagram to ``t`` first and linearises there. Other keywords
    are simulation settings. Exact for blocks with partial derivatives (every built-in block),
    difference quotients for others; modes and discrete states are held at the point's; a
    TransportDelay is refused (replace it by a Pade TransferFunction for the analysis).

    Returns a ``control.StateSpace`` with the names (``.`` becomes ``_``: python-control
    reserves it) when python-control is installed (or ``as_statespace=True``), else (or with
    ``as_statespace=False``) a ``LinearModel`` of NumPy arrays.
    """
    if isinstance(inputs, str) or isinstance(outputs, str):
        raise TypeError("inputs and outputs are lists of signal names, e.g. ['pid.u']")
    d, opts = diagram._run_setup(t_end=t, **settings)
    raw = _core.linearize(d, list(inputs), list(outputs), opts, t is None)
    lm = LinearModel(raw["A"], raw["B"], raw["C"], raw["D"], raw["states"], raw["inputs"],
                     raw["outputs"], raw["t"], np.asarray(raw["x"]))
    if as_statespace is False:
        return lm
    try:
        import control
    except ImportError:
        if as_statespace:
            raise ImportError("as_statespace=True needs python-control: pip install control")
        return lm
    def labels(names):  # python-control reserves '.' in signal names: "pid.u" -> "pid_u"
        return [n.replace(".", "_") for n in names] or None
    return control.ss(lm.A, lm.B, lm.C, lm.D, states=labels(lm.states), inputs=labels(lm.inputs),
                      outputs=labels(lm.outputs))
