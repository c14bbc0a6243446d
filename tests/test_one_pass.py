"""One pass definition: every user of a pass sees the passes of ``ScheduleProblem.link_passes``.

A hand-made problem: one satellite, one station in view over steps 1..6 (one visibility run),
and the downlink mode forbidden in step 3 (a ConOps rule), so the link can carry bits in
steps 1-2 and 4-6 only: two passes, [1, 3) and [4, 7).  The MILP keys (and pays set-up for)
those two; the robust budget, the pass-loss study, the Monte Carlo's per-pass efficiency,
``--keep``'s paid set-ups and the ConOps planner's set-up must see the same two.
"""
import numpy as np

from swarmsched.conops.realorbit import _after_setup
from swarmsched.ops.keep import _paid_at
from swarmsched.problem.problem import ScheduleProblem
from swarmsched.solvers.methods import solve
from swarmsched.program.robust import guaranteed_utility, station_passes
from swarmsched.uncertainty.efficiency import EfficiencyDistribution
from swarmsched.uncertainty.montecarlo import pass_efficiency_builder

#: The two link passes, (start, stop) in steps, worked out by hand from the docstring.
PASSES = [(1, 3), (4, 7)]


def _split_run(**kw) -> ScheduleProblem:
    T = 8
    vis = np.zeros(T)
    vis[1:7] = 1.0
    allowed = np.ones((1, T, 2), bool)
    allowed[0, 3, 1] = False                 # no downlink in step 3
    return ScheduleProblem.tiny(np.full(T, 10.0), vis, mode_allowed=allowed, **kw)


def _spans(passes) -> list:
    return sorted(zip(passes.start.tolist(), passes.stop.tolist()))


def test_the_milp_passes_are_the_two_link_runs():
    p = _split_run()
    assert _spans(p.link_passes) == PASSES
    sched = solve(p, "milp")
    # the MILP sends in both passes (data wait on board, energy is plenty): bits in each
    per = [float(sched.bits[0, a:b].sum()) for a, b in PASSES]
    assert all(x > 0 for x in per)


def test_robust_and_pass_loss_see_the_milp_passes():
    p = _split_run()
    assert _spans(station_passes(p)) == PASSES
    sched = solve(p, "milp")
    # losing the better pass (budget 1) leaves the other: 2 steps x 60 s x 1000 bit/s
    # against 3 steps; the guarantee is the smaller pass, 120 kbit
    assert abs(guaranteed_utility(p, sched, 1) - 2 * 60 * 1000.0) < 1e-6


def test_montecarlo_draws_one_efficiency_per_link_pass():
    p = _split_run()
    build = pass_efficiency_builder(p, EfficiencyDistribution((0.5, 1.0), (0.5, 0.5)), base_eta=1.0)
    assert build.n_intervals == len(PASSES)


def test_keep_counts_a_set_up_paid_only_in_the_same_link_pass():
    p = _split_run(setup_time_s=np.array([[10.0]]))
    tx = np.zeros((1, 8, 1, 1))
    tx[0, 1] = 1.0                           # sent in the first pass only
    paid0 = np.zeros((1, 1, 1), bool)
    # at step 5 the second pass is running; its set-up was not paid by the first pass's data
    assert not _paid_at(p, tx, 5, paid0).any()
    tx[0, 4] = 1.0                           # sent at the start of the second pass
    assert _paid_at(p, tx, 5, paid0).all()


def test_conops_set_up_starts_each_link_pass():
    p = _split_run(setup_time_s=np.array([[30.0]]))
    tx = np.zeros((1, 8, 1, 1))
    tx[0, 1:7] = 1.0
    out = _after_setup(p, tx)[0, :, 0, 0]
    # 30 s of set-up at the start of each pass: half of steps 1 and 4 (step 3 carries no
    # link, the ConOps planner's own transmit time there is left as it was)
    assert np.allclose(out[[1, 2, 4, 5, 6]], [0.5, 1.0, 0.5, 1.0, 1.0])
