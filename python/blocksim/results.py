"""Conveniences on Result: plotting, pandas, notebook display."""
from __future__ import annotations

from typing import Iterable

from ._core import Result


def _plot(self: Result, signals: Iterable[str] | None = None, ax=None, **kwargs):
    """Plot signals (default: all logged) against time with matplotlib; returns the axes. The
    time label goes on the bottom axes only, when ``ax`` is one of a column of subplots."""
    try:
        import matplotlib.pyplot as plt
    except ImportError as e:
        raise ImportError("Result.plot needs matplotlib: pip install 'blocksim[plot]' "
                          "(or pip install matplotlib)") from e

    if ax is None:
        _, ax = plt.subplots()
    for name in signals or self.keys():
        y = self[name]
        if y.ndim == 1:
            ax.plot(self.t, y, label=name, **kwargs)
        else:
            for k in range(y.shape[1]):
                ax.plot(self.t, y[:, k], label=f"{name}[{k}]", **kwargs)
    spec = ax.get_subplotspec() if hasattr(ax, "get_subplotspec") else None
    if spec is None or spec.is_last_row():  # one time label per figure column
        ax.set_xlabel("t [s]")
    ax.legend()
    ax.grid(True, alpha=0.3)
    return ax


def _to_pandas(self: Result):
    """A DataFrame indexed by time, one column per signal element (needs pandas)."""
    import pandas as pd

    cols = {}
    for name in self.keys():
        y = self[name]
        if y.ndim == 1:
            cols[name] = y
        else:
            for k in range(y.shape[1]):
                cols[f"{name}[{k}]"] = y[:, k]
    return pd.DataFrame(cols, index=pd.Index(self.t, name="t"))


def _repr_html_(self: Result) -> str:
    rows = "".join(f"<tr><td><code>{n}</code></td><td>{self[n].shape}</td>"
                   f"<td>{self[n].min():.6g}</td><td>{self[n].max():.6g}</td></tr>"
                   for n in self.keys())
    status = "ok" if self.ok else f"<b>failed</b>: {self.error}"
    span = f"t = [{self.t[0]:.6g}, {self.t[-1]:.6g}]" if len(self) else "no samples"
    return (f"<p>blocksim Result: {len(self)} samples, {span}, {self.stats['steps']} steps, "
            f"{status}</p><table><tr><th>signal</th><th>shape</th><th>min</th><th>max</th></tr>"
            f"{rows}</table>")


Result.plot = _plot
Result.to_pandas = _to_pandas
Result._repr_html_ = _repr_html_
