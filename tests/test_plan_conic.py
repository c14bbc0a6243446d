"""The conic (Shannon) link against hand-derived optima.

One step of 60 s in view, no Sun, no idle load: all the energy budget E goes to the
transmitter.  For a fixed energy the Shannon bits B tau log2(1 + c E / (B tau)) grow
with the time tau (perspective of a concave increasing function), so the optimum
transmits the whole step with all the energy: bits = B dt log2(1 + c E / (B dt)).
Tolerance 1e-6 relative: Clarabel runs with gap tolerances 1e-10 on O(1e-2) Mbit.
"""
import numpy as np
import pytest

from swarmsched import ScheduleProblem, simulate, solve
from swarmsched.judge.status import has_plan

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
    s = solve(p, "conic", perpetual="off")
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
    s = solve(p, "conic", perpetual="off")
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
    s = solve(p, "conic", perpetual="off")
    f = lambda e, c: B_HZ * 60 * np.log2(1 + c * e / (B_HZ * 60))
    e = np.linspace(0, 60, 600_001)
    best = np.max(f(e, C) + f(60 - e, 3 * C))
    assert s.objective_bits == pytest.approx(best, rel=1e-6)
    assert simulate(p, s).violations == []


def _benchmark_problem(n_sat, days):
    import pathlib
    import sys
    sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "benchmarks"))
    from solve import synthetic  # the benchmark's synthetic week (RAX-like loads)
    p = synthetic(n_sat, days)
    return p.copy(shannon_bandwidth_hz=np.tile([15e3, 180e3], (p.n_sat, 1)))


def test_multi_day_shannon_plan_is_optimal_and_replays():
    # Regression for Clarabel "InsufficientProgress" on 1 sat x 3 d (the benchmarks/solve.py row).
    # Judged by the simulator, not by the solver: zero violations, replayed bits equal the
    # objective to 1e-6 relative (the simulator's REL_TOL), the perpetual plan ends with
    # its starting energy (to 1 J: Clarabel meets rows to ~1e-8 of 100 kJ), and the bits
    # stay below full transmit power over all in-view time (Shannon at P_max, capped by
    # the radio's maximum rate), computed here from the problem arrays.
    p = _benchmark_problem(1, 3)
    s = solve(p, "conic", fidelity="topological", perpetual="from-start")
    assert s.status == "optimal", (s.reason, s.info.get("attempts"))
    tr = simulate(p, s)
    assert tr.violations == []
    assert tr.downlinked_bits == pytest.approx(s.objective_bits, rel=1e-6)
    assert tr.final_energy_j[0] >= p.battery_initial_j[0] - 1.0
    shannon_max = p.shannon_bandwidth_hz[:, None, None, :] * np.log2(
        1 + p.shannon_snr_per_w * p.tx_power_w[:, None, None, :] / p.shannon_bandwidth_hz[:, None, None, :])
    full = np.minimum(shannon_max, p.max_rate_bps) * p.visible[..., None] * p.step_s
    full = np.where(p.visible[..., None] > 0, full, 0.0)
    assert 0 < tr.downlinked_bits <= full.sum()


def test_last_resort_scs_is_tried_and_only_an_accurate_point_is_a_plan(monkeypatch):
    # The ladder of CONIC_ATTEMPTS: a Clarabel run cut at one iteration (no plan) must
    # fall through to SCS.  SCS's last digits are not the test: on today's SCS (3.4) this
    # one-step program ends "optimal_inaccurate" at every eps from 1e-8 to 1e-3, which must
    # come back as no plan (status error, both rungs named); an SCS optimum must be a plan
    # that replays to the hand optimum within 1e-4 relative (the ladder's SCS eps is 1e-8,
    # first-order methods meet it only roughly).
    import swarmsched.solvers.optimal as opt
    monkeypatch.setattr(opt, "CONIC_ATTEMPTS",
                        (("CLARABEL", "one iteration", dict(max_iter=1)), opt.CONIC_ATTEMPTS[-1]))
    p = one_step(30.0)
    s = solve(p, "conic", perpetual="off")
    attempts = s.info["attempts"]
    assert [a["solver"] for a in attempts] == ["CLARABEL", "SCS"]
    assert attempts[0]["cvxpy_status"] != "optimal"
    scs = attempts[-1]["cvxpy_status"]
    assert scs in ("optimal", "optimal_inaccurate"), attempts
    if scs == "optimal":
        expect = B_HZ * 60.0 * np.log2(1.0 + C * 30.0 / (B_HZ * 60.0))
        assert s.status == "optimal" and s.info["solver"] == "SCS"
        tr = simulate(p, s)
        assert tr.violations == []
        assert tr.downlinked_bits == pytest.approx(expect, rel=1e-4)
    else:
        assert s.status == "error" and not has_plan(s)
        assert "CLARABEL one iteration" in s.reason and "SCS eps 1e-8: optimal_inaccurate" in s.reason


@pytest.mark.parametrize("name, horizon_s", [("rax-1day.yaml", None), ("rax-1day-fdr4.yaml", None),
                                             ("cirbe.yaml", None), ("swarmex-sci.yaml", 12 * 3600)])
def test_conic_solves_every_shipped_instance(name, horizon_s):
    # the Shannon program in Mbit and kJ with fixed columns eliminated solves each shipped
    # instance (cyclic perpetuity): optimal, zero replay violations, the replay equal to
    # the solver's own count, and never above the Shannon curve's ceiling B dt log2(1+cP/B)
    # at full power in every in-view step
    from pathlib import Path
    from swarmsched.problem.build import build
    from swarmsched.scenario import load_scenario
    bp = build(load_scenario(Path(__file__).resolve().parents[1] / "instances" / name), horizon_s=horizon_s)
    p = bp.problem
    s = solve(p, "conic", perpetual="cyclic")
    tr = simulate(p, s)
    assert s.status == "optimal" and tr.violations == [], [str(v) for v in tr.violations[:3]]
    assert tr.downlinked_bits == pytest.approx(s.objective_bits, rel=1e-6, abs=1.0)
    B = p.shannon_bandwidth_hz[:, None, None, :]
    ceiling = np.minimum(B * p.step_s * np.log2(1 + p.shannon_snr_per_w * p.tx_power_w[:, None, None, :] / B),
                         p.max_rate_bps * p.step_s) * p.visible[..., None]
    assert tr.downlinked_bits <= ceiling.max(axis=3).sum() + 1.0
