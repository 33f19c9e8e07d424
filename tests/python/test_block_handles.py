"""Editing diagrams from Python: block handles with port attributes, d["name"], ports(),
remove() and disconnect()."""
import pickle

import numpy as np
import pytest

import blocksim


def p_loop(kp=2.0):
    """Step -> P controller -> 1/(s+1), unity feedback: y = kp/(kp+1) (1 - exp(-(kp+1) t))."""
    d = blocksim.Diagram()
    ref = d.add("Step", "ref", time=0)
    pid = d.add("PID", "pid", kp=kp)
    plant = d.add("TransferFunction", "plant", num=[1], den=[1, 1])
    d.connect(ref.y, pid.r)
    d.connect(plant.y, pid.y)
    d.connect(pid.u, plant.u)
    return d, pid


def test_handles_are_names_whose_attributes_are_ports():
    d, pid = p_loop()
    assert pid == "pid" and isinstance(pid, blocksim.BlockRef) and {"pid": 1}[pid] == 1
    assert pid.r == "pid.r" and isinstance(pid.u, blocksim.PortRef)
    assert (pid.u.block, pid.u.port) == ("pid", "u") and pid.u.block.type == "PID"
    assert d.connections == [("ref.y", "pid.r"), ("plant.y", "pid.y"), ("pid.u", "plant.u")]
    r = d.simulate(1.0, dt=0.25, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(r["plant.y"], 2 / 3 * (1 - np.exp(-3 * r.t)), atol=1e-8)
    # Strings and port attributes mix; a handle's name still indexes and slices as a str.
    assert pid[0] == "p" and pid[1:] == "id" and pid["u"] == "pid.u"
    assert type(pickle.loads(pickle.dumps(pid.u))) is str  # without the diagram


def test_dir_lists_the_ports_and_unknown_ones_name_them():
    d, pid = p_loop()
    assert {"r", "y", "u"} <= set(dir(pid))
    with pytest.raises(AttributeError,
                       match=r'block "pid" \(PID\) has no port "q"; inputs: r\[1\], y\[1\]; '
                             r"outputs: u\[1\]"):
        pid.q
    assert not hasattr(pid, "q") and not hasattr(pid, "_repr_html_")
    with pytest.raises(KeyError, match='no port "q"'):
        pid["q"]


def test_ports_follow_set_params():
    d = blocksim.Diagram()
    s = d.add("Sum", "s", signs="++")
    assert not hasattr(s, "u3")
    d.set_params("s", signs="+-+")
    assert s.u3 == "s.u3"


def test_lookup_by_name():
    d, pid = p_loop()
    assert d["pid"] == pid and d.block("pid").u == "pid.u" and d["plant"].type == "TransferFunction"
    with pytest.raises(blocksim.DiagramError, match=r'unknown block "pdi".*did you mean "pid"\?'):
        d["pdi"]
    assert "pid" in d and "pdi" not in d and 3 not in d
    sub = blocksim.Diagram()
    sub.add("Inport", "a")
    sub.add("Outport", "b")
    sub.connect("a.y", "b.u")
    box = d.add_subsystem("box", sub)
    assert box.a == "box.a" and box.b == "box.b"  # a subsystem's ports are its Inport/Outport


def test_ports_give_widths_in_order():
    d = blocksim.Diagram()
    d.add("Mux", "m", widths=[2, 1])
    ports = d.ports("m")
    assert ports == blocksim.BlockPorts(inputs={"u1": 2, "u2": 1}, outputs={"y": 3})
    assert list(ports.inputs) == ["u1", "u2"]
    with pytest.raises(blocksim.DiagramError, match='did you mean "m"'):
        d.ports("n")


def test_remove_drops_the_block_and_its_connections():
    d, pid = p_loop()
    d.remove("pid")
    assert d.blocks == ["ref", "plant"] and d.connections == []
    assert not hasattr(pid, "u")  # the handle's block is gone
    with pytest.raises(blocksim.DiagramError, match=r'unknown block "plnt".*did you mean "plant"'):
        d.remove("plnt")
    pid = d.add("PID", "pid", kp=4)  # the name is free again; rewire with another gain
    d.connect("ref.y", pid.r)
    d.connect("plant.y", pid.y)
    d.connect(pid.u, "plant.u")
    r = d.simulate(1.0, dt=0.25, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(r["plant.y"], 4 / 5 * (1 - np.exp(-5 * r.t)), atol=1e-8)


def test_remove_takes_many_names_in_one_pass_and_an_unknown_one_removes_nothing():
    d, _ = p_loop()
    with pytest.raises(blocksim.DiagramError, match=r'unknown block "nope"'):
        d.remove("pid", "nope")
    assert d.blocks == ["ref", "pid", "plant"]
    d.remove("pid", "ref")
    assert d.blocks == ["plant"] and d.connections == []


def test_disconnect_by_input_or_by_both_ends():
    d, pid = p_loop()
    d.disconnect(pid.y)  # open the loop: the plant sees u = kp = 2, y = 2 (1 - exp(-t))
    assert ("plant.y", "pid.y") not in d.connections and len(d.connections) == 2
    with pytest.raises(blocksim.DiagramError, match="input pid.y is not connected"):
        d.disconnect(pid.y)
    d.add("Constant", "zero", value=0)
    d.connect("zero.y", pid.y)
    r = d.simulate(1.0, dt=0.25, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(r["plant.y"], 2 * (1 - np.exp(-r.t)), atol=1e-8)
    with pytest.raises(blocksim.DiagramError,
                       match=r"no connection ref.y -> pid.y.*pid.y is driven by zero.y"):
        d.disconnect("ref.y", pid.y)
    d.disconnect("zero.y", pid.y)
    assert ("zero.y", "pid.y") not in d.connections
    with pytest.raises(TypeError, match=r"disconnect\(dst\) or disconnect\(src, dst\)"):
        d.disconnect()
