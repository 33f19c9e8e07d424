"""Python habits. Results: read-only views, r.at inside the run only, iteration over signal
names, one time label per figure column, a hint when matplotlib is missing. Block types: help()
per type from the registry, describe() as a table in Jupyter. params= errors that name the
argument."""
import pickle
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


# --- help per block type, describe() as a table -----------------------------------------

def test_blocks_module_documents_every_type_from_the_registry():
    import pydoc
    assert set(blocksim.block_types()) <= set(dir(blocksim.blocks))  # completion
    text = pydoc.render_doc(blocksim.blocks.PID, renderer=pydoc.plaintext)
    info = blocksim.describe("PID")
    assert info.summary in text and "PIDController" in text  # the summary, the Simulink name
    for p in blocksim.block_params("PID"):  # every parameter with its default and meaning
        assert f"{p['name']} : {p['kind']}" in text and p["doc"] in text
    assert "kp : number, default 1.0" in text and "ki : number, 1/s, default 0.0" in text
    assert "r : in, width 1" in text and "u : out, width 1" in text
    assert "States: 1 continuous, 0 discrete." in text
    assert blocksim.blocks.TransferFcn is blocksim.blocks.TransferFunction  # an alias
    with pytest.raises(AttributeError, match=r'no block type \'PDI\'.*did you mean "PID"'):
        blocksim.blocks.PDI


def test_block_classes_go_into_add():
    d = blocksim.Diagram()
    k = d.add(blocksim.blocks.Gain, "k", k=3)
    d.add(blocksim.blocks.Gain(k=4, width=2), "k2")
    d.add(blocksim.blocks.Gain(k=4), "k3", k=5)  # add's keywords win
    assert d.block_type(k) == "Gain" and d.block_params("k")["k"] == [[3.0]]
    assert d.block_params("k2")["k"] == [[4.0]] and d.ports("k2").inputs == {"u": 2}
    assert d.block_params("k3")["k"] == [[5.0]]
    assert repr(blocksim.blocks.Gain(k=4)) == "blocksim.blocks.Gain(k=4)"
    with pytest.raises(blocksim.ParamError, match='block "k4" \\(type Gain\\)'):
        d.add(blocksim.blocks.Gain(kk=1), "k4")
    assert "blocksim.blocks" in blocksim.Diagram.add.__doc__
    assert "describe" in blocksim.Diagram.add.__doc__


def test_types_from_a_plugin_loaded_later(tmp_path):
    import subprocess
    from conftest import BUILD
    plugin = BUILD / "tests" / "libtest_good_plugin.so"
    assert plugin.exists(), plugin
    code = ("import blocksim\n"
            "assert 'TestDoubler' not in dir(blocksim.blocks)\n"
            f"blocksim.load_plugin({str(plugin)!r})\n"
            "assert 'TestDoubler' in dir(blocksim.blocks)\n"
            "print(blocksim.blocks.TestDoubler.__doc__)\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("TestDoubler: ") and "u : in, width 1" in r.stdout


def test_describe_is_the_text_and_a_table_in_jupyter():
    info = blocksim.describe("Gain")
    assert isinstance(info, str) and info == blocksim._core.describe("Gain")  # as before
    assert info.type == "Gain" and str(info).startswith("Gain: ")
    page = info._repr_html_()
    assert page.count("<table>") == 2  # parameters, ports
    for p in blocksim.block_params("Gain"):
        assert f"<tr><td>{p['name']}</td><td>{p['kind']}</td>" in page
    assert "<tr><td>u</td><td>in</td><td>1</td>" in page
    md = info._repr_markdown_()
    assert "| k | matrix |" in md and "|---|---|---|---|---|---|" in md
    assert "| y | out | 1 |" in md
    assert type(pickle.loads(pickle.dumps(info))) is str


# --- params= errors name the argument ---------------------------------------------------

E1 = ROOT / "diagrams" / "paper" / "e1_pid.json"


def test_params_errors_speak_python():
    d = blocksim.load(E1)
    with pytest.raises(blocksim.DiagramError,
                       match=r'params=\{"Kq": \.\.\.\}: no parameter "Kq" to set.*did you mean .*"Kp"'):
        d.simulate(0.01, params={"Kq": 1})
    with pytest.raises(blocksim.ParamError, match=r'params=\{"pid.kq": \.\.\.\}: .*did you mean "kp"'):
        d.simulate(0.01, params={"pid.kq": 1})  # block parameters only: set on a copy
    with pytest.raises(blocksim.DiagramError, match=r'params=\{"pid.kq": \.\.\.\}: .*did you mean "kp"'):
        d.simulate(0.01, params={"Kp": 20, "pid.kq": 1})  # with diagram ones: reloaded
    with pytest.raises(blocksim.DiagramError, match=r'load\(\.\.\., Kq=\.\.\.\): no parameter "Kq"'):
        blocksim.load(E1, Kq=1)
    with pytest.raises(blocksim.DiagramError, match=r'overrides=\{"pid.kq": \.\.\.\}: '):
        blocksim.load(E1, {"pid.kq": 1})
    for params in ({"Kq": 1}, {"pid.kq": 1}):
        with pytest.raises(blocksim.Error) as e:
            d.simulate(0.01, params=params)
        assert "--set" not in str(e.value)
