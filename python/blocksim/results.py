"""Conveniences on Result: plotting, pandas, notebook display."""
from __future__ import annotations

import io
import os
from typing import Iterable

import numpy as np

from . import __version__, _core
from ._core import Result

_engine_write, _engine_write_hdf5 = Result.write, Result.write_hdf5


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


def _write_hdf5(self: Result, path, gzip_level: int = 0) -> None:
    """HDF5 datasets "t" and one per signal ((n,) or (n, width); "sub/b.y" inside group "sub"),
    shuffled and gzip-compressed at gzip_level (1 to 9; 0: not), root attributes created_by, ok
    and, for a failed run, error (docs/diagram-format.md). Through the engine where it was built
    with HDF5, otherwise (wheels) through h5py, in the same layout."""
    path = os.fspath(path)
    if _core.has_hdf5:
        return _engine_write_hdf5(self, path, gzip_level)
    if not 0 <= gzip_level <= 9:
        raise _core.ParamError(f"gzip_level: must be 0 (no compression) to 9, got {gzip_level}")
    try:
        import h5py
    except ImportError as e:
        raise ImportError("this blocksim writes .h5 through h5py: pip install h5py "
                          "(or write .npz / .parquet)") from e
    compress = {"compression": "gzip", "compression_opts": gzip_level, "shuffle": True}
    _core.check_output_path(path)  # before the work
    # Built in memory and written whole by the engine (as its own HDF5 writer does): HDF5 never
    # sees a failing disk, and a failed write leaves no half file.
    image = io.BytesIO()
    with h5py.File(image, "w") as f:
        for name in ["t", *self.keys()]:
            data = self.t if name == "t" else self[name]
            f.create_dataset(name, data=data, chunks=True if len(data) else None,
                             **(compress if gzip_level and len(data) else {}))
        f.attrs["created_by"] = "blocksim " + __version__
        f.attrs["ok"] = np.int32(1 if self.ok else 0)
        if not self.ok:
            f.attrs["error"] = self.error
    _core.write_file(path, image.getvalue())


def _write(self: Result, path) -> None:
    """Write by extension: .csv, .json, .parquet, .npz or .h5/.hdf5 (HDF5, not compressed)."""
    path = os.fspath(path)
    if os.path.splitext(path)[1].lower() in (".h5", ".hdf5") and not _core.has_hdf5:
        return _write_hdf5(self, path)
    return _engine_write(self, path)


# The engine's Result gains its Python-side methods (the stubs in _core.pyi declare them).
Result.write = _write  # type: ignore[method-assign]
Result.write_hdf5 = _write_hdf5  # type: ignore[method-assign]
Result.plot = _plot  # type: ignore[method-assign]
Result.to_pandas = _to_pandas  # type: ignore[method-assign]
Result._repr_html_ = _repr_html_  # type: ignore[attr-defined]
