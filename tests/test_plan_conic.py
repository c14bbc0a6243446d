"""The conic (Shannon) link against hand-derived optima.

One step of 60 s in view, no Sun, no idle load: all the energy budget E goes to the
transmitter.  For a fixed energy the Shannon bits B tau log2(1 + c E / (B tau)) grow
with the time tau (perspective of a concave increasing function), so the optimum
transmits the whole step with all the energy: bits = B dt log2(1 + c E / (B dt)).
Tolerance 1e-6 relative: Clarabel runs with gap tolerances 1e-10 on O(1e-2) Mbit.
"""
import numpy as np
import pytest

from swarmsched.plan import ScheduleProblem, simulate, solve

B_HZ = 1e4
ALPHA = 1000.0                    # bit/J of the linear model
C = ALPHA * np.log(2.0)           # tangent to the linear link at zero power


def one_step(budget_j, p_max_w=2.0, c=C):
    return ScheduleProblem.tiny(solar_w=[0.0], visible=[1.0], idle_load_w=0.0, tx_power_w=p_max_w,
                                rate_bps=1e9, capacity_j=1000.0, initial_j=100.0 + budget_j, min_j=100.0,
                                shannon_bandwidth_hz=[[B_HZ]], shannon_snr_per_w=np.full((1, 1, 1, 1), c))


@pytest.mark.parametrize("budget_j", [30.0, 90.0])
def test_one_step_energy_limited(budget_j):
    p = one_step(budget_j)
    s = solve(p, "conic", perpetual=False)
    expect = B_HZ * 60.0 * np.log2(1.0 + C * budget_j / (B_HZ * 60.0))
    assert s.status == "optimal"
    assert s.objective_bits == pytest.approx(expect, rel=1e-6)
    tr = simulate(p, s)
    assert tr.violations == []
    assert tr.downlinked_bits == pytest.approx(expect, rel=1e-6)
    # the bits are flat in tau near the optimum (slope ~ 1e-3 of the value), so the
    # interior-point solution pins tau only to ~1e-5
    assert s.tx_time[0, 0, 0, 0] == pytest.approx(1.0, abs=1e-4)
    # Shannon is below the linear link it is tangent to
    assert s.objective_bits < ALPHA * budget_j


def test_power_limited():
    # 500 J available but at most 2 W for 60 s = 120 J can be radiated
    p = one_step(500.0)
    s = solve(p, "conic", perpetual=False)
    expect = B_HZ * 60.0 * np.log2(1.0 + C * 120.0 / (B_HZ * 60.0))
    assert s.objective_bits == pytest.approx(expect, rel=1e-6)


def test_conic_matches_fine_piecewise_linear_lp():
    # Two passes with different c (a near and a far pass) sharing 60 J: the optimum
    # splits the energy so that the marginal bits per joule are equal.  Check against a
    # brute-force split on a fine grid (1e-4 J resolution around the optimum).
    p = ScheduleProblem.tiny(solar_w=[0.0, 0.0], visible=[1.0, 1.0], idle_load_w=0.0, tx_power_w=2.0,
                             rate_bps=1e9, capacity_j=1000.0, initial_j=160.0, min_j=100.0,
                             shannon_bandwidth_hz=[[B_HZ]], shannon_snr_per_w=np.full((1, 2, 1, 1), C))
    p.shannon_snr_per_w[0, 1] = 3 * C
    s = solve(p, "conic", perpetual=False)
    f = lambda e, c: B_HZ * 60 * np.log2(1 + c * e / (B_HZ * 60))
    e = np.linspace(0, 60, 600_001)
    best = np.max(f(e, C) + f(60 - e, 3 * C))
    assert s.objective_bits == pytest.approx(best, rel=1e-6)
    assert simulate(p, s).violations == []
