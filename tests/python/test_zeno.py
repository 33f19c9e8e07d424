"""The Zeno guard from Python: the naive bouncing ball (diagrams/bouncing_ball.json) run past its
accumulation time t* = sqrt(2 h0 / g) (1 + 2e / (1 - e)) raises SolverError with the block, the
predicted t* (within 2e-4 s of the closed form at the default tolerances) and the partial result,
in which the ball never went through the floor; the guard's settings are keywords; the ball with
a resting mode comes to rest."""
import math
import re

import numpy as np
import pytest

import blocksim
from conftest import ROOT

T_STAR = math.sqrt(2 * 10 / 9.81) * (1 + 2 * 0.8 / (1 - 0.8))  # 12.850588


def test_the_naive_ball_stops_before_the_accumulation():
    ball = blocksim.load(ROOT / "diagrams" / "bouncing_ball.json")
    with pytest.raises(blocksim.SolverError, match=r'block "v" \(type Integrator\): zero '
                                                   r'crossing "reset" \(falling\)') as info:
        ball.simulate(20.0)
    predicted = float(re.search(r"accumulate at t = ([0-9.]+)", str(info.value)).group(1))
    assert predicted == pytest.approx(T_STAR, abs=2e-4)
    assert info.value.time < T_STAR
    partial = info.value.result
    assert not partial.ok and partial.t[-1] <= info.value.time
    assert np.min(partial["h.y"]) >= -1e-9  # never through the floor
    off = ball.simulate(30.0, zeno_events=0)  # the run: exit 0, h(30) = -1442 m
    assert off["h.y"][-1] == pytest.approx(-1442.76, abs=0.5)
    with pytest.raises(blocksim.ParamError, match="zeno_events"):
        ball.simulate(20.0, zeno_events=2)


def test_the_ball_with_a_resting_mode_comes_to_rest():
    r = blocksim.load(ROOT / "diagrams" / "bouncing_ball_rest.json").simulate()
    after = r.t > T_STAR
    assert np.all(r["h.y"][after] == 0.0) and np.all(r["v.y"][after] == 0.0)
    assert np.all(r["resting.y"][after] == 1.0)
