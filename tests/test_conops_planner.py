"""The ConOps planner on the real SWARM-EX orbit and its battery algebra."""
import numpy as np
import pytest

from swarmsched.conops import conops_problem, orbit_rows, summary_rows, to_markdown
from swarmsched.conops.planner import (_orbit_end, _orbit_stats, best_single, check_rules, evaluate, plan_greedy,
                                       plan_milp, timeline_constants)
from swarmsched.conops.realorbit import find_nodes, place
from swarmsched.power.battery import replay_energy, slice_changes_j
from swarmsched.scenario import load_scenario

INSTANCE = "instances/swarmex-sci.yaml"


def test_orbit_stats_by_hand():
    # gains -2, 3, -4, 1: G = 0, -2, 1, -3, -2; the deepest fall from a peak is 1 -> -3
    assert _orbit_stats(np.array([-2.0, 3.0, -4.0, 1.0])) == (-2.0, -3.0, 1.0, 4.0)


@pytest.mark.parametrize("e0", [10.0, 50.0, 95.0])
def test_orbit_end_matches_stepping_the_battery(e0):
    # the closed form of planner._orbit_end against the simulator's own battery step
    rng = np.random.default_rng(1)
    net = rng.normal(0.0, 8.0, 40)
    cap, ec, ed = 100.0, 0.9, 0.95
    gain = np.where(net >= 0, ec * net, net / ed)
    draw, gain_ = slice_changes_j(net[:, None], charge_efficiency=ec, discharge_efficiency=ed)
    rep = replay_energy(e0, draw, gain_, cap, -np.inf, charge_efficiency=ec, discharge_efficiency=ed)
    e, low = rep.energy_j[-1], min(e0, float(rep.energy_j.min()))
    class TC:  # one satellite, one orbit, one timeline
        pass
    tc = TC()
    st = _orbit_stats(gain)
    tc.g_end_j, tc.g_min_j, tc.g_max_j, tc.drawdown_j = ([np.array([[x]])] for x in st)
    end, lowest = _orbit_end(e0, tc, 0, 0, 0, cap)
    assert end == pytest.approx(float(e), abs=1e-9)
    assert lowest == pytest.approx(low, abs=1e-9)


def test_ascending_nodes_of_a_circle():
    # z = sin(2 pi t / P): nodes at t = 0, P, 2P (the one at t = 0 is the first sample, not a crossing)
    t = np.arange(0.0, 3000.0, 7.0)
    r = np.stack([np.cos(2 * np.pi * t / 1000), np.zeros_like(t), np.sin(2 * np.pi * t / 1000)], axis=1)
    np.testing.assert_allclose(find_nodes(r, t), [1000.0, 2000.0], atol=0.05)


@pytest.fixture(scope="module")
def two_days():
    sc = load_scenario(INSTANCE)
    cp = conops_problem(sc, days=2)
    tc = timeline_constants(cp)
    rules = check_rules(sc.spacecraft[0].model, tc.names)
    milp = evaluate(cp, plan_milp(cp, tc, rules))
    greedy = evaluate(cp, plan_greedy(cp, tc, rules))
    single = best_single(cp, tc)
    return cp, tc, rules, milp, greedy, single


def test_milp_beats_greedy_beats_a_repeated_timeline(two_days):
    cp, tc, rules, milp, greedy, single = two_days
    assert milp.status == "optimal"
    assert milp.figures["violations"] == 0 and greedy.figures["violations"] == 0
    assert milp.figures["utility"] >= greedy.figures["utility"] >= single.figures["utility"]
    assert min(milp.figures["min_soc"]) >= 0.2 - 1e-9


def test_every_satellite_flies_fipex_science_every_day(two_days):
    cp, tc, rules, milp, *_ = two_days
    sci = set(cp.timelines) & set(rules[0].groups["SCI"])
    for s, names in enumerate(milp.plan):
        days = np.floor(np.maximum(cp.orbits[s].node_s, 0) / 86400).astype(int)
        for d in (0, 1):
            assert any(names[o] in sci for o in np.flatnonzero(days == d))


def test_swarm_rule_and_station_exclusivity_hold(two_days):
    cp, tc, rules, milp, *_ = two_days
    groups = rules[0].groups
    for o in range(4, 7):   # the model's 3-orbit drag manoeuvre
        flown = {milp.plan[s][o] for s in range(cp.problem.n_sat)}
        assert flown & set(groups["SCI"]) and flown & set(groups["SAFE"])
    assert (milp.schedule.tx_time.sum(axis=(0, 3)) <= 1 + 1e-9).all()


def test_a_pass_timeline_is_refused_without_a_pass(two_days):
    cp = two_days[0]
    refused = [o for o in range(len(cp.orbits[0])) if not place(cp, 0, o, "SCI Orbit w/ X-Band (GS dayside)").ok]
    assert refused
    assert "no pass of radio xband" in place(cp, 0, refused[0], "SCI Orbit w/ X-Band (GS dayside)").reason


def test_table_renders_with_totals(two_days):
    cp, tc, rules, milp, *_ = two_days
    rows = orbit_rows(cp, milp)
    totals = summary_rows(rows)
    md = to_markdown(rows, totals)
    assert md.count("\n") == 2 + len(rows) + len(totals)
    # the swarm total equals the replay's downlinked bits
    assert totals[-1]["downlinked_mbit"] == pytest.approx(milp.trace.downlinked_bits / 1e6, rel=1e-9)
    assert totals[-1]["utility"] == pytest.approx(milp.figures["utility"] / 1e6, rel=1e-9)


def test_swarm_rule_uses_the_drag_numbers(two_days):
    from swarmsched.conops.planner import swarm_window
    from swarmsched.errors import InputError
    from swarmsched.scenario.schema import SwarmPair

    cp, tc, rules, *_ = two_days
    groups = rules[1]
    loose = swarm_window(cp, tc, SwarmPair(low="SCI", high="SAFE", from_orbit=4, orbits=3, min_delta_b_pct=1), groups)
    assert set(loose) == {4, 5, 6} and all(loose.values())
    # seed 000's 200 % is not reached with the model's stated geometry (see swarmsched drag)
    with pytest.raises(InputError, match="dB >= 200"):
        swarm_window(cp, tc, SwarmPair(low="SCI", high="SAFE", from_orbit=4, orbits=3, min_delta_b_pct=200), groups)


@pytest.fixture(scope="module")
def one_sat_day():
    sc = load_scenario(INSTANCE)
    one = sc.model_copy(update={"spacecraft": sc.spacecraft[:1]})
    cp = conops_problem(one, days=1)
    return one.spacecraft[0].model, cp, timeline_constants(cp)


def _rules(model, names, **update):
    from swarmsched.scenario.schema import MissionRules
    mr = MissionRules(groups=model.mission_rules.groups, **update)
    return check_rules(model.model_copy(update={"mission_rules": mr}), names)


def test_greedy_honours_min_share(one_sat_day):
    # Safe orbits measure nothing, so the greedy never takes one unless a rule owes it; with
    # "3 Safe orbits a day" it must fly exactly 3, on the last orbits of the day that allow one
    # (it waits until the orbits left equal the share owed)
    model, cp, tc = one_sat_day
    safe = set(model.mission_rules.groups["SAFE"])
    free = evaluate(cp, plan_greedy(cp, tc, _rules(model, tc.names)))
    assert not any(n in safe for n in free.plan[0])
    owed = evaluate(cp, plan_greedy(cp, tc, _rules(model, tc.names, min_share=[{"group": "SAFE", "min_per_day": 3}])))
    flown = [o for o, n in enumerate(owed.plan[0]) if n in safe]
    allow = [o for o in range(len(cp.orbits[0])) if any(tc.ok[0][o, tc.names.index(n)] for n in safe if n in tc.names)]
    assert flown == allow[-3:]
    assert owed.figures["violations"] == 0
    assert owed.figures["utility"] <= free.figures["utility"]


def test_a_dayside_timeline_is_refused_where_every_pass_is_in_eclipse(one_sat_day):
    # seed 000 Fig. 4: "GS dayside" timelines fly their pass in sunlight (footnote 3: the FIPEX
    # measures only there); an orbit whose X-band passes are all in the Earth's shadow refuses
    # them, with the reason, and still allows the "GS nightside" sister
    model, cp, tc = one_sat_day
    p = cp.problem
    k = p.radio_names.index("xband")
    day, night = "SCI Orbit w/ X-Band (GS dayside)", "SCI Orbit w/ X-Band (GS nightside)"
    shadow_only = lit_pass = 0
    for o in range(len(cp.orbits[0])):
        a, b = int(cp.orbits[0].start[o]), int(cp.orbits[0].stop[o])
        view = p.visible[0, a:b, :].sum(axis=1) * (p.max_rate_bps[0, a:b, :, k].max(axis=1) > 0)
        if view.sum() == 0:
            continue
        lit = float(view @ cp.sunlit[0, a:b]) / float(view.sum())   # sunlit share of the time in view
        pl = place(cp, 0, o, day)
        if lit == 0.0:
            shadow_only += 1
            assert not pl.ok and "eclipse" in pl.reason and "dayside" in pl.reason
            assert place(cp, 0, o, night).ok
        elif lit == 1.0:
            lit_pass += 1
            assert pl.ok
    assert shadow_only and lit_pass


def test_milp_model_solves_to_scipys_optimum(one_sat_day):
    # the ConOps MILP as the project's LinearModel, solved by solve_highs (highspy), against the
    # same matrix handed to scipy.optimize.milp (scipy's own HiGHS build), both to a zero gap
    from scipy.optimize import Bounds, LinearConstraint, milp

    from swarmsched.conops.planner import SOC_MARGIN, _build_milp
    from swarmsched.program.model import solve_highs

    model, cp, tc = one_sat_day
    m, _ = _build_milp(cp, tc, _rules(model, tc.names), SOC_MARGIN)
    ours = solve_highs(m, mip_gap=0.0)
    A, lo, hi = m.matrix()
    lb, ub = m.bounds()
    ref = milp(-m.objective(), constraints=LinearConstraint(A, lo, hi), integrality=m.integrality().astype(float),
               bounds=Bounds(lb, ub), options={"mip_rel_gap": 0.0})
    assert ours.status == "optimal" and ref.status == 0
    assert ours.objective == pytest.approx(-ref.fun, rel=1e-9)
