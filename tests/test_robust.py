"""The pass-loss budget: hand-solved tiny cases, every loss pattern replayed, and the
measured trade-off on the RAX day."""
import itertools

import numpy as np
import pytest

from swarmsched.errors import InputError
from swarmsched.judge.simulate import simulate
from swarmsched.problem.build import build_problem
from swarmsched.problem.problem import ScheduleProblem
from swarmsched.scenario import load_scenario
from swarmsched.solvers.methods import solve
from swarmsched.program.robust import counting_segments, guaranteed_utility, station_passes
from swarmsched.uncertainty.passloss import (
    _replanner,
    fly,
    guaranteed,
    lost_schedule,
    pass_loss_probability,
    pass_loss_study,
)

T = 12
VIS = np.zeros(T)
VIS[[2, 3, 6, 7, 10, 11]] = 1.0     # three passes of two steps: 120 kbit each at 1 kbit/s


def _collecting(**kw):
    """Idle collects 1 kbit/s straight into a 300 kbit downlink buffer; three passes."""
    return ScheduleProblem.tiny(np.full(T, 5.0), VIS, rate_bps=1000.0, downlink_initial_bits=0.0,
                                collect_bps=np.full((1, T), 1000.0), mode_collects=np.array([[True, False]]),
                                collect_to_downlink=True, downlink_capacity_bits=300e3, fix_initial_buffers=True, **kw)


def _patterns(n, budget):
    return [list(c) for k in range(budget + 1) for c in itertools.combinations(range(n), k)]


def test_guaranteed_data_of_a_spread_plan_is_hand_solved():
    # 200 kbit on board, three 120 kbit passes: max sum b - max_G b with sum b <= 200, b <= 120
    # spreads evenly, 200/3 per pass: G = 1 keeps 2 x 200/3 kbit, G = 2 keeps 200/3 kbit
    p = ScheduleProblem.tiny(np.full(T, 5.0), VIS, rate_bps=1000.0, downlink_initial_bits=200e3,
                             fix_initial_buffers=True)
    for G, want in ((1, 400e3 / 3), (2, 200e3 / 3)):
        s = solve(p, "lp", perpetual="from-start", robust_passes=G)
        g = guaranteed(p, s, G)
        assert g["exhaustive"] and g["violating_patterns"] == 0
        assert g["guaranteed_bits"] == pytest.approx(want, rel=1e-6)
        assert g["nominal_bits"] == pytest.approx(200e3, rel=1e-6)
    nominal = guaranteed(p, solve(p, "lp", perpetual="from-start"), 2)
    assert nominal["guaranteed_bits"] <= 200e3 / 3 + 1.0


@pytest.mark.parametrize("G, guarantee", [(1, 180e3), (2, 60e3)])
def test_robust_plan_sends_what_its_guarantee_leaves_free(G, guarantee):
    # 400 kbit on board, passes of 60, 120 and 240 kbit: G = 1 guarantees the two smallest
    # (60 + 120), G = 2 the smallest (60); the largest pass is then free to carry the rest,
    # 400 - 180 = 220 kbit (G = 2: 400 - 60 in the two larger passes), so every robust plan
    # also sends all 400 kbit, though sending costs energy (2 W, 800 J of the 1000 J margin)
    vis = np.zeros(T)
    vis[[1, 4, 5, 8, 9, 10, 11]] = 1.0
    p = ScheduleProblem.tiny(np.full(T, 5.0), vis, rate_bps=1000.0, downlink_initial_bits=400e3,
                             fix_initial_buffers=True, idle_load_w=5.0, capacity_j=2000.0, min_j=1000.0,
                             initial_j=2000.0)
    for method in ("lp", "milp"):
        plan = solve(p, method, perpetual="off", robust_passes=G)
        g = guaranteed(p, plan, G)
        assert g["exhaustive"] and g["guaranteed_bits"] == pytest.approx(guarantee, rel=1e-6)
        assert guaranteed_utility(p, plan, G) == pytest.approx(guarantee, rel=1e-6)
        assert g["nominal_bits"] == pytest.approx(400e3, rel=1e-6)


def test_replanned_windows_keep_the_sustain_end_energy():
    # idle balances the array but for 120 J of surplus in the last two steps; a downlink
    # step costs 120 J, so the steady state starts at least 120 J above the 1000 J floor and
    # a plan from 1500 J must end above the floor.  Re-planned after a lost pass, the window
    # has that pass's data still on board and must not spend below that end energy to send it
    solar = np.full(T, 5.0)
    solar[-2:] = 6.0
    p = ScheduleProblem.tiny(solar, VIS, rate_bps=1000.0, downlink_initial_bits=0.0,
                             collect_bps=np.full((1, T), 1000.0), mode_collects=np.array([[True, False]]),
                             collect_to_downlink=True, fix_initial_buffers=True, capacity_j=2000.0, min_j=1000.0,
                             initial_j=1500.0, idle_load_w=5.0)
    plan = solve(p, "milp", robust_passes=1)
    end_j = plan.end_energy_j[0]
    assert plan.perpetual == "sustain" and 1120.0 - 1e-6 <= end_j <= 1500.0
    for lost in ([True, False, False], [False, True, False]):
        flown = fly(p, plan, np.array(lost), _replanner(solve, "milp", 1))
        assert flown["violations"] == 0
        assert flown["trace"].final_energy_j[0] >= end_j - 1e-6


def test_buffer_room_for_lost_data_is_hand_solved():
    # losing passes 1 and 2 keeps everything collected by step 9 on board (<= 300 kbit);
    # pass 3 sends b while the rest of its steps collect (<= 120 kbit - b): 3 b <= 300 + 120 - b,
    # so the robust plan sends b = 105 kbit per pass and guarantees 105 kbit
    p = _collecting()
    s = solve(p, "lp", perpetual="from-start", robust_passes=2)
    g = guaranteed(p, s, 2)
    assert g["guaranteed_bits"] == pytest.approx(105e3, rel=1e-6)
    assert g["nominal_bits"] == pytest.approx(315e3, rel=1e-6)


@pytest.mark.parametrize("budget", [1, 2])
@pytest.mark.parametrize("energy_binds", [False, True])
def test_robust_plan_holds_in_every_loss_pattern_of_its_budget(budget, energy_binds):
    # energy_binds: downlinking drains 2 W above the idle balance from a 500 J margin
    p = _collecting(capacity_j=2000.0, min_j=1000.0, initial_j=1500.0, idle_load_w=5.0) if energy_binds else _collecting()
    robust = solve(p, "milp", perpetual="from-start", robust_passes=budget)
    assert robust.status == "optimal"
    n = len(station_passes(p))
    floor = p.battery_min_j[0]
    for lost in _patterns(n, budget):
        tr = simulate(p, lost_schedule(p, robust, lost))
        assert tr.violations == [], (lost, [str(v) for v in tr.violations])
        assert tr.lowest_energy_j.min() >= floor - 1e-6


def test_nominal_plan_overflows_its_buffer_when_two_passes_go():
    # sending 360 kbit needs every pass step for the radio: 360 kbit collected by step 9, over 300
    p = _collecting()
    nominal = solve(p, "milp", perpetual="from-start")
    assert simulate(p, nominal).bits.sum() == pytest.approx(360e3)
    kinds = {v.kind for v in simulate(p, lost_schedule(p, nominal, [0, 1])).violations}
    assert kinds == {"downlink_buffer_full"}


def test_counting_segments_follow_pass_ends():
    passes = station_passes(ScheduleProblem.tiny(np.ones(T), VIS))
    segs = counting_segments(passes, 0, T)
    assert [(a, b, list(c)) for a, b, c in segs] == [(3, 7, [0]), (7, 11, [0, 1]), (11, 12, [0, 1, 2])]


def test_lost_pass_keeps_its_energy_and_its_data_on_board():
    p = _collecting()
    s = solve(p, "lp", perpetual="from-start")
    full, lost = simulate(p, s), simulate(p, lost_schedule(p, s, [0]))
    np.testing.assert_allclose(lost.energy_j, full.energy_j)
    sent0 = full.bits[0, 2:4].sum()
    assert lost.bits.sum() == pytest.approx(full.bits.sum() - sent0)
    assert lost.downlink_buffer_bits[0, 4] == pytest.approx(full.downlink_buffer_bits[0, 4] + sent0)


def test_bad_budget_is_refused():
    p = _collecting()
    with pytest.raises(InputError, match="robust_passes: got -1"):
        solve(p, "lp", robust_passes=-1)


@pytest.mark.slow
@pytest.mark.parametrize("rule", ["cyclic", "sustain"])
def test_rax_day_robust_plan_against_nominal(rule):
    p = build_problem(load_scenario("instances/rax-1day-fdr4.yaml"))
    out = pass_loss_study(p, ["milp", "robust"], pass_loss_probability(p, 0.2), budget=2, runs=200, seed=0,
                          perpetual=rule)
    nom, rob = out["plans"]["milp"], out["plans"]["robust"]
    assert out["perpetual"] == rule and nom["perpetual"] == rob["perpetual"] == rule
    assert rob["mean_bits"] >= 0.9 * nom["mean_bits"]
    assert rob["fraction_clean"] == 1.0 and rob["guaranteed"]["violating_patterns"] == 0
    assert rob["guaranteed"]["exhaustive"] and nom["guaranteed"]["exhaustive"]
    assert rob["guaranteed"]["guaranteed_bits"] > nom["guaranteed"]["guaranteed_bits"]
    for r in (nom, rob):
        # mean over runs of a fixed plan: each pass delivers with probability 0.8
        assert r["mean_bits"] == pytest.approx(0.8 * r["guaranteed"]["nominal_bits"], rel=0.05)
    if rule == "cyclic":
        # the steady state starts with a backlog: four S-band passes carry data, any two of
        # them lost leave two, and the robust plan lifts P5.  (From the scenario's empty
        # start the first S-band pass has nothing to send: three passes carry the day, any
        # two lost leave the smallest, and P5, in the runs that lose two of the three, is
        # not lifted; see the user guide.)
        assert rob["p5_bits"] > nom["p5_bits"]
