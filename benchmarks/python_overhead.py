"""Cost of calling simulate() from Python vs the same run timed inside C++ (DC-motor PI loop,
t in [0, 0.5] s, 1 ms output, rtol 1e-6, atol 1e-9). Prints the medians and their ratio.

    .venv/bin/python benchmarks/python_overhead.py [repetitions]
"""
import pathlib
import statistics
import sys
import time

import blocksim
from blocksim import _core

ROOT = pathlib.Path(__file__).resolve().parents[1]


def main(reps: int) -> None:
    d = blocksim.load(ROOT / "diagrams" / "dc_motor_pi.json")
    model = d.compile()
    opts = dict(d.options)
    cpp = _core.time_cpp_run(model, opts, reps)
    times = []
    for _ in range(reps):
        t0 = time.perf_counter()
        r = _core.simulate_model(model, opts)
        y = r["motor.y"]  # include taking the NumPy view
        times.append(time.perf_counter() - t0)
    py = statistics.median(times)
    t0 = time.perf_counter()
    for _ in range(reps):
        d.simulate()["motor.y"]
    full = (time.perf_counter() - t0) / reps
    print(f"DC-motor PI loop ({len(y)} samples), {reps} runs each")
    print(f"  C++ (timed inside C++):           median {cpp * 1e6:9.1f} us")
    print(f"  Python simulate_model(model):     median {py * 1e6:9.1f} us   ratio {py / cpp:.3f}")
    print(f"  Python Diagram.simulate() (compiles each run): mean {full * 1e6:9.1f} us   "
          f"ratio {full / cpp:.3f}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 101)
