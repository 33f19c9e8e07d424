"""Checks the plugin's blocks from the CLI's output and from Python against the closed forms.
    python check.py LAG_RESULTS.csv STICK_SLIP_RESULTS.json"""
import csv
import json
import math
import pathlib
import sys

import numpy as np


def lag_closed_form(t, A=2.0, t0=0.5, tau=0.2, rate=4.0):
    x1 = A - rate * tau
    t1 = t0 + x1 / rate
    return np.where(t <= t0, 0.0, np.where(t <= t1, rate * (t - t0), A - rate * tau * np.exp(-(t - t1) / tau)))


# stick_slip.json: v0 = 1, mass 1, kinetic 1, breakaway 1.5, F = k t (see main.cpp).
MASS, KINETIC, BREAKAWAY, V0, K = 1.0, 1.0, 1.5, 1.0, 0.25
T_STOP = (KINETIC - math.sqrt(KINETIC**2 - 2 * K * MASS * V0)) / K  # 4 - 2 sqrt(2)
T_BREAK = BREAKAWAY / K  # 6


def stick_slip_closed_form(t):
    sliding = V0 + (K * t**2 / 2 - KINETIC * t) / MASS
    away = (K * (t**2 - T_BREAK**2) / 2 - KINETIC * (t - T_BREAK)) / MASS
    return np.where(t <= T_STOP, sliding, np.where(t <= T_BREAK, 0.0, away))


def event_time(events, name):
    times = [e["t"] for e in events if e["block"] == "mass" and f'"{name}"' in e["what"]]
    return times[0] if times else math.nan


here = pathlib.Path(__file__).resolve().parent
rows = list(csv.DictReader(open(sys.argv[1])))
t = np.array([float(r["t"]) for r in rows])
y = np.array([float(r["act.y"]) for r in rows])
cli_err = np.max(np.abs(y - lag_closed_form(t)))

import blocksim
blocksim.load_plugin(str(here / "build" / "libcustom_blocks.so"))
d = blocksim.Diagram()
d.add("Step", "cmd", time=0.5, final=2.0)
d.add("RateLimitedLag", "act", tau=0.2, rate=4.0)
d.connect("cmd.y", "act.u")
r = d.simulate(2.0, dt=1e-3, rtol=1e-10, atol=1e-12)
py_err = np.max(np.abs(r["act.y"] - lag_closed_form(r.t)))
loaded = blocksim.load(here / "diagram.json").simulate()
json_err = np.max(np.abs(loaded["act.y"] - lag_closed_form(loaded.t)))
print(f"RateLimitedLag plugin via CLI: max error {cli_err:.3g}; via Python d.add: {py_err:.3g}; "
      f"via Python load(diagram.json): {json_err:.3g}")

out = json.load(open(sys.argv[2]))
stop_err = abs(event_time(out["events"], "stop") - T_STOP)
break_err = abs(event_time(out["events"], "break_fwd") - T_BREAK)
ts = np.array(out["t"])
v_err = np.max(np.abs(np.array(out["signals"]["mass.v"]) - stick_slip_closed_form(ts)))
print(f"StickSlipMass plugin via CLI: stop at {T_STOP:.10f} (|error| {stop_err:.2g}), breakaway at "
      f"{T_BREAK:.10f} (|error| {break_err:.2g}), max |v error| {v_err:.3g}")
# Steps of F (Sum of 0 -> -2 at t = 1 and 0 -> +2 at t = 3) into a mass at rest: the jump past
# -breakaway makes it slide backwards at once (a mode refresh at t = 1, v = -(t - 1)); with F = 0
# from t = 3 kinetic friction brakes it, v = -2 + (t - 3), and it sticks at t = 5.
d = blocksim.Diagram()
d.add("Step", "push", time=1.0, final=-2.0)
d.add("Step", "release", time=3.0, final=2.0)
d.add("Sum", "force", signs="++")
d.add("StickSlipMass", "mass", mass=1.0, kinetic=1.0, breakaway=1.5)
d.connect("push.y", "force.u1")
d.connect("release.y", "force.u2")
d.connect("force.y", "mass.F")
r = d.simulate(6.0, dt=1e-3, rtol=1e-10, atol=1e-12)
steps_v = np.where(r.t <= 1, 0.0, np.where(r.t <= 3, -(r.t - 1), np.minimum(0.0, -2 + (r.t - 3))))
steps_err = np.max(np.abs(r["mass.v"] - steps_v))
mass_events = [(t, what) for t, block, what in r.events if block == "mass"]
steps_ok = [round(t, 8) for t, _ in mass_events] == [1.0, 5.0] and "stop" in mass_events[1][1]
try:
    d.add("StickSlipMass", "bad", kinetic=2.0, breakaway=1.0)
    refused = ""
except blocksim.ParamError as e:
    refused = str(e)
print(f"StickSlipMass plugin via Python, steps of F: events {mass_events}, max |v error| "
      f"{steps_err:.3g}; breakaway < kinetic refused: {refused}")
steps_ok = steps_ok and steps_err < 1e-6 and "breakaway" in refused
ok = max(cli_err, py_err, json_err, v_err) < 1e-6 and stop_err < 1e-8 and break_err < 1e-8 and steps_ok
sys.exit(0 if ok else 1)  # NaN (a missing event) fails the comparisons
