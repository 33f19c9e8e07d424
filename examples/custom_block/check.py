"""Checks the plugin from the CLI's output and from Python against the closed form.
    python check.py RESULTS.csv"""
import csv
import math
import pathlib
import sys

import numpy as np


def closed_form(t, A=2.0, t0=0.5, tau=0.2, rate=4.0):
    x1 = A - rate * tau
    t1 = t0 + x1 / rate
    return np.where(t <= t0, 0.0, np.where(t <= t1, rate * (t - t0), A - rate * tau * np.exp(-(t - t1) / tau)))


here = pathlib.Path(__file__).resolve().parent
rows = list(csv.DictReader(open(sys.argv[1])))
t = np.array([float(r["t"]) for r in rows])
y = np.array([float(r["act.y"]) for r in rows])
cli_err = np.max(np.abs(y - closed_form(t)))

import blocksim
blocksim.load_plugin(str(here / "build" / "librate_limited_lag.so"))
d = blocksim.Diagram()
d.add("Step", "cmd", time=0.5, final=2.0)
d.add("RateLimitedLag", "act", tau=0.2, rate=4.0)
d.connect("cmd.y", "act.u")
r = d.simulate(2.0, dt=1e-3, rtol=1e-10, atol=1e-12)
py_err = np.max(np.abs(r["act.y"] - closed_form(r.t)))
loaded = blocksim.load(here / "diagram.json").simulate()
json_err = np.max(np.abs(loaded["act.y"] - closed_form(loaded.t)))
print(f"plugin via CLI: max error {cli_err:.3g}; via Python d.add: {py_err:.3g}; "
      f"via Python load(diagram.json): {json_err:.3g}")
sys.exit(0 if max(cli_err, py_err, json_err) < 1e-6 else 1)
