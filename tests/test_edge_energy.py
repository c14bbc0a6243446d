"""The energy law at a step that holds an eclipse exit: hand-solved tiny instances.

One satellite, ``idle`` (1 W) and ``downlink`` (3 W: 1 W bus + 2 W transmitter, 1000 bit/s
whenever in view), 60 s steps.  Step 0 is an eclipse exit: 20 s of shadow (0 W), then
40 s of Sun at 9 W (lowest 0 W, sunlit-part lowest 9 W, sunlit share 2/3, mean 6 W).
Steps 1-4 are eclipse (0 W).  The station is in view throughout and data wait on board,
so the bits are 60000 x (total downlink duty) and only the battery limits them.
"""
from __future__ import annotations

import numpy as np
import pytest

from swarmsched import simulate, solve
from swarmsched.judge.status import has_plan
from swarmsched.problem.problem import ScheduleProblem

DT = 60.0
RATE = 1000.0


def _edge_problem(initial_j: float, eta: float = 1.0) -> ScheduleProblem:
    solar = np.array([6.0, 0.0, 0.0, 0.0, 0.0])
    p = ScheduleProblem.tiny(solar, np.ones(5), idle_load_w=1.0, tx_power_w=2.0, rate_bps=RATE,
                             capacity_j=1e4, min_j=0.0, initial_j=initial_j,
                             charge_efficiency=eta, discharge_efficiency=eta)
    floor = np.zeros((1, 5, 2))
    lit = np.zeros((1, 5, 2))
    lit[0, 0] = 9.0
    share = np.ones((1, 5))
    share[0, 0] = 2.0 / 3.0
    return p.copy(solar_floor_w=floor, solar_lit_w=lit, lit_share=share)


def test_edge_step_arrays_by_hand():
    p = _edge_problem(400.0)
    assert p.edge_steps[0].tolist() == [True, False, False, False, False]
    # lossless: one second in shadow costs 9 W against the sunlit part in either mode;
    # it adds at most the downlink's 3 W to the draws
    assert p.edge_loss_w[0, 0] == pytest.approx(9.0 / 3.0)
    assert p.edge_draw_w[0, 0] == pytest.approx(3.0 / 3.0)
    assert p.net_edge_w[0, 0].tolist() == pytest.approx([8.0, 6.0])


@pytest.mark.parametrize("method", ["lp", "milp"])
def test_lossless_edge_step_counts_the_sunlit_part(method):
    """Lossless battery, same power in both modes: the step's energy is the physics.

    Step 0: E1 = E0 + 40 s x 9 W - 60 s x (1 + 2 x0) = E0 + 300 - 120 x0; steps 1-4:
    60 s x (1 + 2 x) each.  E5 = E0 + 60 - 120 (x0 + ... + x4) >= 0 with E0 = 400 gives a
    total duty of 460 / 120 = 3.8333: 230000 bit.  Counting the step's lowest power for the
    whole of step 0 (E1 = E0 - 60 - 120 x0) would allow 100 / 120 of a step: 50000 bit."""
    p = _edge_problem(400.0)
    sched = solve(p, method, perpetual="off")
    tr = simulate(p, sched)
    assert tr.downlinked_bits == pytest.approx(RATE * DT * 460.0 / 120.0, rel=1e-6)
    assert not tr.violations


def test_lossy_edge_step_by_hand():
    """eta_c = eta_d = 0.9.  Step 0 (both slices charge at the sunlit part):
    0.9 x 60 x (8 (1 - x0) + 6 x0) = 432 - 108 x0, less the shadowed third of the step at
    the worst change per second, the downlink's 0.9 x 6 + 3 / 0.9 = 8.7333 W: 174.667 J.
    Steps 1-4 draw 60 (1 + 2 x) / 0.9.  With E0 = 400 the cheaper step 0 is flown in full
    (x0 = 1) and E5 = 400 + 257.333 - 108 - 266.667 - 133.333 (x1 + .. + x4) = 0."""
    p = _edge_problem(400.0, eta=0.9)
    loss_j = DT / 3.0 * (0.9 * 6.0 + 3.0 / 0.9)
    assert p.edge_loss_w[0, 0] * DT == pytest.approx(loss_j)
    sched = solve(p, "lp", perpetual="off")
    rest = (400.0 + 432.0 - loss_j - 108.0 - 4 * DT / 0.9) / (2 * DT / 0.9)
    assert np.asarray(sched.duty)[0, 0, 1] == pytest.approx(1.0, abs=1e-7)
    assert simulate(p, sched).downlinked_bits == pytest.approx(RATE * DT * (1.0 + rest), rel=1e-6)


def test_edge_step_low_point_holds_for_the_worst_placement():
    """The lowest point inside step 0 is E0 less the shadowed 20 s at the downlink's 3 W
    (60 J) when the downlink may sit in the shadow: from 50 J the step cannot be planned
    on that count, from 70 J it can."""
    assert not has_plan(solve(_edge_problem(50.0), "lp", perpetual="off"))
    assert has_plan(solve(_edge_problem(70.0), "lp", perpetual="off"))
