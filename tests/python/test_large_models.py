"""Large models from Python: the linear solver and Jacobian the engine chose are in the run's
statistics, every choice gives the same solution, and a contradictory choice is refused."""
import numpy as np
import pytest

import blocksim


def feedback_chain(n: int, tau: float = 0.05) -> blocksim.Diagram:
    """n lags in series from a step, the last fed back into the first: a Jacobian with two entries
    per row, but a full band (the corner)."""
    d = blocksim.Diagram()
    d.add("Step", "ref", time=0)
    d.add("Sum", "err", signs="+-")
    d.connect("ref.y", "err.u1")
    prev = "err.y"
    for k in range(1, n + 1):
        d.add("TransferFunction", f"lag{k}", num=[1], den=[tau, 1])
        d.connect(prev, f"lag{k}.u")
        prev = f"lag{k}.y"
    d.connect(prev, "err.u2")
    return d


def test_the_solver_choice_is_reported_and_every_choice_agrees():
    d = feedback_chain(100)
    runs = {kind: d.simulate(t_end=1, dt=0.01, linear_solver=kind, log=["lag100.y"])
            for kind in ("auto", "dense", "band", "sparse")}
    assert runs["auto"].stats["linear_solver"].startswith("sparse (KLU")
    assert runs["dense"].stats["linear_solver"] == "dense"
    assert runs["band"].stats["linear_solver"] == "band (upper 99, lower 1)"
    assert runs["auto"].stats["jacobian"] == "assembled (2 colours, 200 entries)"
    cvode = d.simulate(t_end=1, dt=0.01, jacobian="difference_quotient", log=["lag100.y"])
    assert cvode.stats["jacobian"].startswith("difference quotients")
    for r in list(runs.values()) + [cvode]:
        np.testing.assert_allclose(r["lag100.y"], runs["dense"]["lag100.y"], atol=1e-7)


def test_a_sparse_solver_without_the_assembled_jacobian_is_refused():
    with pytest.raises(blocksim.ParamError, match="sparse needs the assembled Jacobian"):
        feedback_chain(3).simulate(linear_solver="sparse", jacobian="difference_quotient")
