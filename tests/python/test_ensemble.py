"""Ensembles from Python (python/blocksim/ensemble.py):
- case generation: grids, zips, ranges, samples with a seed, Latin hypercube, tables;
- a Kp sweep on the paper's DC-motor loop equals individual runs exactly (metrics and traces);
- identical results for 1, 2 and 8 threads, and on a Dask LocalCluster of 2 worker processes;
- a failing case is reported and the others complete; structural changes recompile that case;
- Ctrl-C returns the cases done.
"""
import os
import signal
import warnings

import numpy as np
import pandas as pd
import pytest

import blocksim
from conftest import ROOT

E1 = ROOT / "diagrams" / "paper" / "e1_pid.json"
STEP = dict(metrics=["motor.y"], final=1, derivative="motor.dy")


def test_grids_zips_and_ranges_make_the_documented_cases():
    r = blocksim.sweep(E1, {"Kp": [12, 17], "Ki": "100:300:3"}, t_end=0.01, progress=False)
    assert list(zip(r.table["Kp"], r.table["Ki"])) == [
        (12, 100), (12, 200), (12, 300), (17, 100), (17, 200), (17, 300)]  # first slowest
    z = blocksim.sweep(E1, {"Kp": [12, 17, 22], "Ki": [100, 200, 300]}, zip=True, t_end=0.01,
                       progress=False)
    assert list(zip(z.table["Kp"], z.table["Ki"])) == [(12, 100), (17, 200), (22, 300)]
    np.testing.assert_array_equal(blocksim._core.parse_values("12:22:101"),
                                  np.linspace(12, 22, 101))
    with pytest.raises(blocksim.ParamError, match="Kq"):
        blocksim.sweep(E1, {"Kq": [1, 2]}, progress=False)  # did you mean Kp


def test_samples_are_reproducible_and_follow_their_distributions():
    dists = {"Kp": blocksim.Uniform(12, 22), "Ki": blocksim.Normal(200, 10)}
    names, a = blocksim._core.sample_cases([(k, v.spec()) for k, v in dists.items()], 2000, 7)
    _, b = blocksim._core.sample_cases([(k, v.spec()) for k, v in dists.items()], 2000, 7)
    _, c = blocksim._core.sample_cases([(k, v.spec()) for k, v in dists.items()], 2000, 8)
    assert names == ["Kp", "Ki"] and a == b and a != c
    kp, ki = np.array(a).T
    assert kp.min() >= 12 and kp.max() <= 22 and abs(kp.mean() - 17) < 0.2
    assert abs(ki.mean() - 200) < 1.0 and abs(ki.std() - 10) < 0.5
    # Latin hypercube: one case in each of the n strata of every dimension.
    _, lhs = blocksim._core.sample_cases([("u", "uniform(0, 1)")], 50, 3, True)
    assert sorted(int(u * 50) for (u,) in lhs) == list(range(50))
    t = blocksim.TruncatedNormal(0, 1, -0.5, 2.0)
    assert -0.5 <= t.quantile(1e-9) < t.quantile(0.5) < t.quantile(1 - 1e-9) <= 2.0
    assert blocksim.LogUniform(1e-3, 1).quantile(0.5) == pytest.approx(10 ** -1.5, rel=1e-14)


def test_a_kp_sweep_equals_individual_runs_exactly():
    kp = np.linspace(12, 22, 5)
    r = blocksim.sweep(E1, {"Kp": kp}, **STEP, progress=False)
    assert r.ok and not r.table["recompiled"].any()
    for i, k in enumerate(kp):
        m = blocksim.stepinfo(E1, "motor.y", 1, derivative="motor.dy", params={"Kp": k})
        assert r.table.loc[i, "motor.y.overshoot"] == m["overshoot"]
        assert r.table.loc[i, "motor.y.t_peak"] == m["t_peak"]
        assert r.table.loc[i, "motor.y.settling_2"] == m["settling_2"]
    # Traces: the same samples as simulate() with the same grid and log.
    grid = np.linspace(0, 0.3, 61)
    tr = blocksim.sweep(E1, {"Kp": kp}, traces=["motor.y"], trace_times=grid, progress=False)
    d = blocksim.load(E1)
    for i, k in enumerate(kp):
        one = d.simulate(params={"Kp": k}, output_times=list(grid), log=["motor.y"])
        np.testing.assert_array_equal(tr.traces[i, :, 0], one["motor.y"])


def test_results_do_not_depend_on_the_number_of_threads():
    kp = np.linspace(12, 22, 24)
    runs = [blocksim.sweep(E1, {"Kp": kp}, **STEP, final_values=["pid.u"],
                           traces=["motor.y"], trace_times=np.linspace(0, 0.3, 31),
                           workers=w, progress=False) for w in (1, 2, 8)]
    for r in runs[1:]:
        pd.testing.assert_frame_equal(runs[0].table, r.table)
        np.testing.assert_array_equal(runs[0].traces, r.traces)


def test_a_failing_case_is_reported_and_the_others_complete():
    r = blocksim.sweep(E1, {"Kp": [15, "no_such_name", 20]}, **STEP, progress=False)
    assert list(r.table["status"]) == ["ok", "failed", "ok"]
    assert "no_such_name" in r.table.loc[1, "message"]
    assert np.isnan(r.table.loc[1, "motor.y.overshoot"])
    assert not r.ok


def test_parameters_that_change_the_structure_recompile_that_case():
    J, b, L, R, K = 3.2284e-6, 3.5077e-6, 2.75e-6, 4.0, 0.0274
    dens = [[J * L, J * R + b * L, b * R + K * K, 0.0], [J * R, b * R + K * K, 0.0]]
    r = blocksim.sweep(E1, {"motor.den": dens}, **STEP, progress=False)
    assert r.ok and list(r.table["recompiled"]) == [False, True]
    second = blocksim.stepinfo(E1, "motor.y", 1, derivative="motor.dy",
                               params={"motor.den": dens[1]})
    assert r.table.loc[1, "motor.y.overshoot"] == second["overshoot"]


def test_cases_from_tables_and_files(tmp_path):
    df = pd.DataFrame({"Kp": [12.0, 20.0], "Ki": [150.0, 250.0]})
    a = blocksim.sweep(E1, cases=df, **STEP, progress=False)
    csv = tmp_path / "cases.csv"
    df.to_csv(csv, index=False)
    b = blocksim.sweep(E1, cases=csv, **STEP, progress=False)
    pq = tmp_path / "cases.parquet"
    df.to_parquet(pq)
    c = blocksim.sweep(E1, cases=pq, **STEP, progress=False)
    pd.testing.assert_frame_equal(a.table, b.table)
    pd.testing.assert_frame_equal(a.table, c.table)
    # Combined with a grid: every table row with every grid value.
    g = blocksim.sweep(E1, {"Kd": [0, 0.001]}, cases=df, t_end=0.01, progress=False)
    assert len(g.table) == 4 and list(g.table.columns[:3]) == ["Kd", "Kp", "Ki"]


def test_monte_carlo_and_xarray():
    mc = blocksim.monte_carlo(E1, {"Kp": blocksim.Uniform(12, 22)}, 6, seed=1, **STEP,
                              traces=["motor.y"], trace_times=[0, 0.01, 0.02], progress=False)
    again = blocksim.monte_carlo(E1, {"Kp": blocksim.Uniform(12, 22)}, 6, seed=1, **STEP,
                                 progress=False)
    np.testing.assert_array_equal(mc.table["Kp"], again.table["Kp"])
    ds = mc.to_xarray()
    assert ds["motor.y"].shape == (6, 3) and "Kp" in ds.coords
    table, traces = mc
    assert traces.shape == (6, 3, 1) and len(table) == 6


def test_a_diagram_built_in_python_sweeps_block_parameters():
    d = blocksim.Diagram()
    d.add("Step", "ref", time=0)
    d.add("PID", "pid", kp=1, ki=0)
    d.add("TransferFunction", "motor", num=[1], den=[1, 2, 0], output_derivative=True)
    d.connect("ref.y", "pid.r")
    d.connect("motor.y", "pid.y")
    d.connect("pid.u", "motor.u")
    r = blocksim.sweep(d, {"pid.kp": [0.5, 2.0]}, **STEP, t_end=20, rtol=1e-10, atol=1e-12,
                       progress=False)
    assert r.ok
    # Closed loop s^2 + 2 s + kp: overdamped at kp = 0.5; zeta = 1/sqrt(2) at kp = 2, where the
    # overshoot is exp(-pi zeta / sqrt(1 - zeta^2)) = exp(-pi).
    assert r.table.loc[0, "motor.y.overshoot"] == 0
    assert r.table.loc[1, "motor.y.overshoot"] == pytest.approx(np.exp(-np.pi), rel=1e-7)
    with pytest.raises(blocksim.ParamError, match="loaded from a file"):
        blocksim.sweep(d, {"Kp": [1, 2]}, progress=False)


def test_ctrl_c_returns_the_cases_done():
    # Ctrl-C once 40 cases are done (sent from the progress callback, which the ensemble calls
    # every few ms with the count so far: whatever the machine's speed), with Python's own
    # SIGINT handler installed for the test.
    sent = []

    def ctrl_c_at_40(done, total):
        if done >= 40 and not sent:
            sent.append(done)
            os.kill(os.getpid(), signal.SIGINT)

    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        with pytest.warns(RuntimeWarning, match="interrupted"):
            r = blocksim.sweep(E1, {"Kp": np.linspace(12, 22, 2000)}, **STEP, workers=1,
                               progress=ctrl_c_at_40)
    finally:
        signal.signal(signal.SIGINT, previous)
    status = r.table["status"]
    assert r.interrupted
    assert 40 <= (status == "ok").sum() < 2000 and (status == "not run").sum() > 0
    first = int(np.flatnonzero(status == "ok")[0])
    m = blocksim.stepinfo(E1, "motor.y", 1, derivative="motor.dy",
                          params={"Kp": r.table.loc[first, "Kp"]})
    assert r.table.loc[first, "motor.y.overshoot"] == m["overshoot"]


@pytest.fixture(scope="module")
def dask_client():
    distributed = pytest.importorskip("distributed")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                           dashboard_address=None)
        client = distributed.Client(cluster)
    yield client
    client.close()
    cluster.close()


@pytest.mark.timeout(300)
def test_a_dask_cluster_gives_the_local_results(dask_client):
    kp = np.linspace(12, 22, 40)
    kw = dict(**STEP, final_values=["pid.u"], traces=["motor.y"],
              trace_times=np.linspace(0, 0.3, 31), progress=False)
    local = blocksim.sweep(E1, {"Kp": kp}, workers=2, **kw)
    remote = blocksim.sweep(E1, {"Kp": kp}, client=dask_client, chunk_size=7, **kw)
    pd.testing.assert_frame_equal(local.table, remote.table)
    np.testing.assert_array_equal(local.traces, remote.traces)
    # A failing case travels back as a row, not an exception.
    bad = blocksim.sweep(E1, {"Kp": [15, "no_such_name"]}, client=dask_client, **STEP,
                         progress=False)
    assert list(bad.table["status"]) == ["ok", "failed"]
