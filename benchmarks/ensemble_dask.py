"""B3 from Python and on Dask: the DC-motor PI loop (diagrams/paper/e1_pid.json) with
Kp ~ U[12, 22] (seed 1), t in [0, 0.5] s, 501 outputs of the angle, rtol 1e-6, atol 1e-9, the
overshoot of every case (peak at a zero of the speed). Prints the times of blocksim.sweep on 1
and 2 threads (the GIL is released for the whole ensemble), and through a Dask LocalCluster of
2 worker processes (1 thread each) against the local 2-thread time, and checks that the Dask
results equal the local ones.

    .venv/bin/python benchmarks/ensemble_dask.py [cases]      (default 10000)
"""
import pathlib
import sys
import time
import warnings

import numpy as np
import pandas as pd

import blocksim

ROOT = pathlib.Path(__file__).resolve().parents[1]
E1 = ROOT / "diagrams" / "paper" / "e1_pid.json"
KW = dict(metrics=["motor.y"], final=1, derivative="motor.dy", traces=["motor.y"],
          trace_times=np.linspace(0, 0.5, 501), t_end=0.5, rtol=1e-6, atol=1e-9,
          progress=False)


def timed(f):
    t0 = time.perf_counter()
    r = f()
    return time.perf_counter() - t0, r


def main(n: int) -> None:
    dist = {"Kp": blocksim.Uniform(12, 22)}
    serial, _ = timed(lambda: blocksim.monte_carlo(E1, dist, n // 10, seed=1, workers=1, **KW))
    two, _ = timed(lambda: blocksim.monte_carlo(E1, dist, n // 10, seed=1, workers=2, **KW))
    print(f"B3 from Python, {n // 10} cases: 1 thread {serial:.3f} s, 2 threads {two:.3f} s "
          f"(speed-up {serial / two:.2f})")
    local_t, local = timed(lambda: blocksim.monte_carlo(E1, dist, n, seed=1, workers=2, **KW))
    import distributed
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                      dashboard_address=None) as cluster, \
                distributed.Client(cluster) as client:
            blocksim.monte_carlo(E1, dist, 20, seed=2, client=client, **KW)  # warm the workers
            dask_t, remote = timed(lambda: blocksim.monte_carlo(E1, dist, n, seed=1,
                                                                client=client, **KW))
    same = local.table.equals(remote.table) and np.array_equal(local.traces, remote.traces,
                                                                 equal_nan=True)
    print(f"B3 on {n} cases: local 2 threads {local_t:.3f} s, Dask LocalCluster(2 processes) "
          f"{dask_t:.3f} s, ratio {dask_t / local_t:.3f}; results identical: {same}")
    print(f"  overshoot over the cases: {local.table['motor.y.overshoot'].min():.4f} .. "
          f"{local.table['motor.y.overshoot'].max():.4f}; traces {local.traces.nbytes / 1e6:.0f} MB")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 10000)
