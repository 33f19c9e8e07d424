"""Result habits: read-only views, r.at inside the run only, iteration over signal names, one
time label per figure column, and a hint when matplotlib is missing."""
import sys

import numpy as np
import pytest

import blocksim
from conftest import ROOT


@pytest.fixture(scope="module")
def result():
    return blocksim.load(ROOT / "diagrams" / "paper" / "e1_pid.json").simulate(0.1, dt=1e-3)


def test_arrays_are_read_only_views(result):
    y = result["motor.y"]
    with pytest.raises(ValueError, match="read-only"):
        y[0] = 1.0
    with pytest.raises(ValueError, match="read-only"):
        result.t[:] = 0.0
    assert np.array(y).flags.writeable  # a copy is the user's to change


def test_at_inside_the_run_only(result):
    assert result.at("motor.y", 0.05) == pytest.approx(np.interp(0.05, result.t, result["motor.y"]))
    assert result.at("motor.y", 0.1) == result["motor.y"][-1]
    with pytest.raises(ValueError, match=r"t = 0.2 is outside the run, \[0, 0.1\]"):
        result.at("motor.y", 0.2)
    with pytest.raises(ValueError, match="outside the run"):
        result.at("motor.y", -1e-3)


def test_iteration_gives_signal_names(result):
    assert list(result) == result.keys() == result.signals
    assert {name: result[name].shape for name in result}["motor.y"] == (101,)


def test_one_time_label_per_column(result):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, 1, sharex=True)
    result.plot(["motor.y"], ax=axes[0])
    result.plot(["pid.u"], ax=axes[1])
    assert axes[0].get_xlabel() == "" and axes[1].get_xlabel() == "t [s]"
    plt.close(fig)
    ax = result.plot(["motor.y"])
    assert ax.get_xlabel() == "t [s]"
    plt.close(ax.figure)


def test_a_missing_matplotlib_gets_the_install_hint(result, monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib.pyplot", None)  # import fails
    with pytest.raises(ImportError, match=r"blocksim\[plot\]"):
        result.plot()
