"""Python-defined blocks cannot crash the process or reach the engine's memory: bad port indices
raise IndexError, arrays and contexts kept from a callback are safe after the run, and
exceptions raised in a block become SolverErrors naming it."""
import gc

import numpy as np
import pytest

import blocksim


class Probe(blocksim.Block):
    """Two inputs (widths 2 and 1); records what its callbacks were handed and what they raised."""

    def __init__(self, probe_ports=()):
        super().__init__()
        self.add_input("a", width=2)
        self.add_input("b", optional=True)
        self.add_output("y", feedthrough=False)
        self.add_states([1.0])
        self.add_discrete_states([0.0])
        self.add_zero_crossing("half", direction=-1)
        self.probe_ports = probe_ports
        self.kept = {}
        self.errors = []

    def output(self, ctx, port, y):
        self.kept.update(y=y, ctx=ctx, x=ctx.x, xd=ctx.xd, a=ctx.input(0))
        for i in self.probe_ports:
            for name, call in (("u", lambda: ctx.u(i)), ("input", lambda: ctx.input(i)),
                               ("connected", lambda: ctx.connected(i))):
                try:
                    call()
                except Exception as e:  # noqa: BLE001 - recorded, then checked
                    self.errors.append((name, i, type(e), str(e)))
        y[0] = ctx.x[0]
        self.kept["y_written"] = y[0]

    def derivatives(self, ctx, dx):
        self.kept["dx"] = dx
        dx[0] = -ctx.x[0]

    def zero_crossings(self, ctx, g):
        self.kept["g"] = g
        g[0] = ctx.x[0] - 0.5

    def on_zero_crossing(self, i, rising, ctx, x, xd):
        self.kept.update(event_x=x, event_xd=xd)
        xd[0] += 1


def run(block, t_end=1.0):
    d = blocksim.Diagram()
    d.add("Constant", "c", value=[1.0, 2.0])
    d.add_block("p", block)
    d.connect("c.y", "p.a")
    return d.simulate(t_end, dt=0.1)


def test_bad_port_indices_raise_index_error_naming_the_port_count():
    p = Probe(probe_ports=(-1, 2, 3, 10**6, -(10**6)))
    r = run(p)
    assert r.ok
    assert p.errors, "the probes did not run"
    calls = {(name, i) for name, i, _, _ in p.errors}
    assert calls == {(n, i) for n in ("u", "input", "connected")
                     for i in (-1, 2, 3, 10**6, -(10**6))}
    for name, i, kind, msg in p.errors:
        assert kind is IndexError, (name, i, kind, msg)
        assert msg == f"input port {i} is out of range: the block has 2 inputs (ports 0 to 1)"


def test_valid_ports_still_work_and_values_are_right():
    class Reader(Probe):
        def output(self, ctx, port, y):
            np.testing.assert_array_equal(ctx.input(0), [1.0, 2.0])
            assert ctx.u(0) == 1.0 and ctx.u(1) == 0.0  # b: unconnected optional, reads 0
            assert ctx.connected(0) and not ctx.connected(1)
            assert ctx.num_inputs == 2
            y[0] = ctx.x[0]

    r = run(Reader())
    np.testing.assert_allclose(r["p.y"], np.exp(-r.t), rtol=1e-4)
    assert r["p.y"][-1] < 0.5 and len(r.events) == 1  # the crossing at x = 0.5 fired


def test_a_block_without_inputs_says_so():
    class Source(blocksim.Block):
        def __init__(self):
            super().__init__()
            self.add_output("y")

        def output(self, ctx, port, y):
            ctx.u()

    d = blocksim.Diagram()
    d.add_block("s", Source())
    with pytest.raises(blocksim.SolverError) as info:
        d.simulate(1.0)
    msg = str(info.value)
    assert msg.startswith('block "s" (type Source): Python exception in output() at t = 0: ')
    assert "IndexError: input port 0 is out of range: the block has no inputs" in msg
    assert info.value.result is not None


def test_arrays_and_contexts_kept_from_callbacks_are_safe_after_the_run():
    p = Probe()
    r = run(p)
    kept = dict(p.kept)
    assert set(kept) >= {"y", "ctx", "x", "xd", "a", "dx", "g", "event_x", "event_xd"}
    del r
    gc.collect()
    # Run again so that freed engine buffers are reused: kept arrays must not follow them.
    snapshot = {k: np.array(v, copy=True) for k, v in kept.items() if isinstance(v, np.ndarray)}
    for _ in range(3):
        run(Probe(), t_end=2.0)
    for k, v in snapshot.items():
        arr = kept[k]
        assert arr.flags.owndata, f"{k} is a view into someone else's memory"
        np.testing.assert_array_equal(arr, v, err_msg=k)
    assert kept["y"][0] == kept["y_written"]
    kept["y"][0] = 123.0  # writable copies stay writable, and touch nothing
    kept["dx"][:] = 7.0
    for k in ("x", "xd", "a"):  # read-only copies
        with pytest.raises(ValueError, match="read-only"):
            kept[k][0] = 1.0
    ctx = kept["ctx"]
    for use in (lambda: ctx.t, lambda: ctx.x, lambda: ctx.xd, lambda: ctx.u(0),
                lambda: ctx.input(0), lambda: ctx.connected(0)):
        with pytest.raises(RuntimeError, match="valid only during that call"):
            use()


def test_writing_inputs_or_states_through_the_context_is_refused():
    class Writer(Probe):
        def output(self, ctx, port, y):
            ctx.x[0] = 5.0

    with pytest.raises(blocksim.SolverError, match="ValueError: assignment destination is read-only"):
        run(Writer())


@pytest.mark.parametrize("method", ["output", "derivatives", "zero_crossings",
                                    "on_zero_crossing"])
def test_an_exception_in_any_callback_is_a_solver_error_naming_the_block(method):
    class Broken(Probe):
        pass

    def boom(self, *args):
        raise ArithmeticError(f"broken {method}")

    setattr(Broken, method, boom)
    with pytest.raises(blocksim.SolverError) as info:
        run(Broken())
    msg = str(info.value)
    assert msg.startswith(f'block "p" (type Broken): Python exception in {method}() at t = '), msg
    assert f"ArithmeticError: broken {method}" in msg
    assert info.value.result is not None and not info.value.result.ok


def test_an_exception_in_a_sample_hit_names_the_block():
    class Held(blocksim.Block):
        def __init__(self):
            super().__init__()
            self.add_output("y", feedthrough=False)
            self.add_discrete_states([0.0])
            self.add_sample_time(0.25)

        def output(self, ctx, port, y):
            y[0] = ctx.xd[0]

        def on_sample_hit(self, i, ctx, xd):
            if ctx.t > 0.3:
                raise KeyError("no sample")
            xd[0] += 1

    d = blocksim.Diagram()
    d.add_block("h", Held())
    with pytest.raises(blocksim.SolverError) as info:
        d.simulate(1.0, dt=0.05)
    assert str(info.value).startswith(
        'block "h" (type Held): Python exception in on_sample_hit() at t = 0.5: KeyError')
    r = info.value.result
    assert r.t[-1] < 0.5 and r["h.y"][-1] == 2  # hits at 0 and 0.25 were logged


def test_misdeclared_blocks_fail_cleanly():
    class NoOutput(blocksim.Block):
        def __init__(self):
            super().__init__()
            self.add_output("y")

    d = blocksim.Diagram()
    d.add_block("n", NoOutput())
    with pytest.raises(blocksim.SolverError, match=r'block "n" \(type NoOutput\): Python block: '
                                                   r"output\(ctx, port, y\) is not defined"):
        d.simulate(1.0)

    class NoInit(blocksim.Block):
        def __init__(self):
            pass

    with pytest.raises(TypeError, match="__init__"):
        blocksim.Diagram().add_block("x", NoInit())

    class BadCrossing(blocksim.Block):
        def __init__(self):
            super().__init__()
            self.add_zero_crossing("z", direction=5)

    with pytest.raises(blocksim.ParamError, match='"direction": must be \\+1'):
        BadCrossing()
