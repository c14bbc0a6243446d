"""Monte Carlo driver (swarmsched.uncertainty.montecarlo).

The replay here is a hand-written judge for ScheduleProblem.tiny: a plan that
transmits at the full rate whenever the station is in view downlinks
``rate * step * eta`` per in-view step, so the expected data over runs is
``rate * step * n_in_view * mean(eta)`` with the mean fixed by seed 002 Eq. 18
(the paper's example: p(0) = p(1) = 0.05, mean 0.7).
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from swarmsched.errors import InputError
from swarmsched.problem.problem import ScheduleProblem
from swarmsched.uncertainty.efficiency import solve_unknown_level
from swarmsched.uncertainty.montecarlo import (distribution_summary, pass_efficiency_builder, trace_metrics,
                                               run_generators, run_montecarlo)

RATE_BPS = 1000.0
STEP_S = 60.0
# 3 passes of 4, 2 and 5 steps over 30 steps
VISIBLE = np.zeros(30)
VISIBLE[2:6] = VISIBLE[10:12] = VISIBLE[20:25] = 1.0
DIST = solve_unknown_level([0.0, 1.0], [0.05, 0.05], 0.7)


def problem():
    return ScheduleProblem.tiny(np.full(30, 5.0), VISIBLE, step_s=STEP_S, rate_bps=RATE_BPS)


def replay_always_on(p, plan):
    bits = float((p.rate_cap_bps()[0, :, 0, 0] * p.visible[0, :, 0]).sum() * p.step_s)
    return {"downlinked_bits": bits, "min_soc": 1.0 - 0.1 * plan, "perpetual": bits > 0}


def test_pass_builder_one_efficiency_per_pass():
    build = pass_efficiency_builder(problem(), DIST)
    assert build.n_intervals == 3
    eta = build(np.random.default_rng(1)).eta[0, :, 0]
    for sl in (slice(2, 6), slice(10, 12), slice(20, 25)):
        assert len(set(eta[sl])) == 1 and eta[sl][0] in DIST.levels
    assert np.all(eta[VISIBLE == 0] == 1.0)


def test_same_seed_identical_results():
    build = pass_efficiency_builder(problem(), DIST)
    a = run_montecarlo(build, 0, replay_always_on, runs=50, seed=7)
    b = run_montecarlo(build, 0, replay_always_on, runs=50, seed=7)
    assert a.summary == b.summary
    assert a.runs.equals(b.runs)
    c = run_montecarlo(build, 0, replay_always_on, runs=50, seed=8)
    assert c.runs["downlinked_bits"].tolist() != a.runs["downlinked_bits"].tolist()
    # run i's stream does not depend on how many runs there are (SeedSequence.spawn keys)
    d = run_montecarlo(build, 0, replay_always_on, runs=20, seed=7)
    assert d.runs["downlinked_bits"].tolist() == a.runs["downlinked_bits"].tolist()[:20]


def test_mean_data_matches_mean_efficiency():
    build = pass_efficiency_builder(problem(), DIST)
    runs = 2000
    result = run_montecarlo(build, 0, replay_always_on, runs=runs, seed=3)
    n_on = VISIBLE.sum()
    expected = RATE_BPS * STEP_S * n_on * DIST.mean
    # sd of one run's data: passes independent, per-pass sd of eta times the pass length
    var_eta = float(np.dot(DIST.probabilities, (np.array(DIST.levels) - DIST.mean) ** 2))
    sd_run = RATE_BPS * STEP_S * math.sqrt(var_eta * (4 ** 2 + 2 ** 2 + 5 ** 2))
    # 5 standard errors of the mean: fails by chance with probability < 1e-6
    assert abs(result.summary["downlinked_bits"]["mean"] - expected) < 5 * sd_run / math.sqrt(runs)
    s = result.summary["downlinked_bits"]
    assert s["p5"] <= s["p50"] <= s["p95"]
    assert result.summary["fraction_perpetual"] == pytest.approx(
        float((result.runs["downlinked_bits"] > 0).mean()))


def test_replan_uses_solve_per_sample():
    build = pass_efficiency_builder(problem(), DIST)
    seen = []

    def solve(p):
        seen.append(float(p.eta.sum()))
        return 2

    result = run_montecarlo(build, 0, replay_always_on, runs=5, seed=1, replan=True, solve=solve)
    assert len(seen) == 5
    assert result.summary["min_soc"]["mean"] == pytest.approx(0.8)  # the replanned schedule (2) was replayed
    with pytest.raises(ValueError):
        run_montecarlo(build, 0, replay_always_on, runs=5, seed=1, replan=True)


def test_summary_percentiles_hand_example():
    # 1..21: mean 11, numpy linear percentiles P5 = 2, P50 = 11, P95 = 20
    assert distribution_summary(np.arange(1, 22)) == {"mean": 11.0, "p5": 2.0, "p50": 11.0, "p95": 20.0}


def test_bad_runs_and_seed():
    with pytest.raises(InputError, match="--runs"):
        run_generators(1, 0)
    with pytest.raises(InputError, match="--seed"):
        run_generators(-1, 3)


def test_fixed_greedy_plan_replayed_with_the_real_simulator():
    # Energy is ample (5 W solar vs 1 W idle + 2 W transmitter, full battery), so greedy
    # transmits at 1000 bit/s through every in-view step; under a sampled efficiency the
    # simulator delivers rate * step * sum(eta over in-view steps) (seed 002 Sec. V-B-4:
    # efficiency cuts data, not energy).  Replanning cannot do better here.
    from swarmsched import simulate, solve

    p = problem()
    build = pass_efficiency_builder(p, DIST)
    plan = solve(p, "greedy", fidelity="actualized")

    def replay(q, s):
        return trace_metrics(simulate(q, s), s)

    fixed = run_montecarlo(build, plan, replay, runs=8, seed=11)
    expected = [RATE_BPS * STEP_S * float((build(g).eta[0, :, 0] * VISIBLE).sum())
                for g in run_generators(11, 8)]
    # 1e-6 bit: float round-off on sums of ~1e5 bit
    assert fixed.runs["downlinked_bits"].tolist() == pytest.approx(expected, abs=1e-6)
    assert fixed.summary["fraction_perpetual"] == 1.0  # solar exceeds every load
    replanned = run_montecarlo(build, plan, replay, runs=8, seed=11, replan=True,
                               solve=lambda q: solve(q, "greedy", fidelity="actualized"))
    assert replanned.runs["downlinked_bits"].tolist() == pytest.approx(expected, abs=1e-6)
