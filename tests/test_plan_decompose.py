"""Column generation over contacts (swarmsched.solvers.decompose) against a hand-solved
two-satellite case and the monolithic contact MILP of a small QB50-class fleet."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from swarmsched import ScheduleProblem, simulate, solve

ROOT = Path(__file__).resolve().parents[1]


def _two_satellites_one_station():
    """Two satellites see one station in both steps of a 60 s-step, two-step horizon:
    satellite 0 sends 1000 bit/s, satellite 1 2000 bit/s, with energy to spare.

    By hand: the station can serve one satellite at a time, so the optimum (LP and
    MILP alike) gives both steps to satellite 1: 2 x 60 s x 2000 bit/s = 240 kbit.
    """
    sats = [ScheduleProblem.tiny([5.0, 5.0], [1.0, 1.0], rate_bps=r, satellite_names=[f"sat{i}"])
            for i, r in enumerate((1000.0, 2000.0))]
    return ScheduleProblem.concat(sats)


def test_two_satellites_dual_bound_is_the_lp_optimum_and_the_plan_the_milp_optimum():
    p = _two_satellites_one_station()
    hand_bits = 2 * 60.0 * 2000.0
    lp = solve(p, "lp", fidelity="actualized", perpetual="off")
    milp = solve(p, "milp", fidelity="actualized", perpetual="off")
    assert lp.objective_bits == pytest.approx(hand_bits, rel=1e-9)
    assert milp.objective_bits == pytest.approx(hand_bits, rel=1e-9)
    d = solve(p, "decompose", fidelity="actualized", perpetual="off", workers=0)
    # each program carries its own 0.1-bit end-energy tie-breaker (END_ENERGY_WEIGHT)
    assert d.bound_bits == pytest.approx(lp.bound_bits, abs=1.0)
    assert d.objective_bits == pytest.approx(milp.objective_bits, rel=1e-9)
    assert d.bits[1].sum() == pytest.approx(hand_bits, rel=1e-9) and d.bits[0].sum() == pytest.approx(0.0, abs=1e-6)
    assert d.mip_gap == pytest.approx(0.0, abs=1e-6)
    assert not simulate(p, d).violations


@pytest.fixture(scope="module")
def small_fleet():
    """Four satellites of the QB50-class instance that share passes (release phases
    within 60 deg), six hours."""
    from swarmsched.problem.build import build
    from swarmsched.scenario import load_scenario
    sc = load_scenario(ROOT / "instances" / "qb50-1day.yaml")
    keep = [sc.spacecraft[i] for i in (0, 1, 3, 5)]
    sc = sc.model_copy(update={"spacecraft": keep})
    return build(sc, fidelity="actualized", horizon_s=6 * 3600.0).problem


@pytest.mark.slow
def test_decompose_against_the_monolithic_contact_milp_on_a_small_fleet(small_fleet, request):
    if "slow" not in (request.config.option.markexpr or ""):
        pytest.skip("slow: run with pytest -m slow")
    p = small_fleet
    from swarmsched.solvers.decompose import fleet_contacts
    assert fleet_contacts(p).n_cliques > 0          # the satellites do compete for stations
    milp = solve(p, "milp", fidelity="actualized", perpetual="cyclic", mip_gap=1e-6, time_limit_s=120,
                 exclusivity="contact")
    assert milp.status == "optimal"
    opt_mbit = milp.info["objective_utility_mbit"]
    d = solve(p, "decompose", fidelity="actualized", perpetual="cyclic", mip_gap=1e-4, time_limit_s=120, workers=2)
    value_mbit = d.info["objective_utility_mbit"]
    # the bound is the monolithic contact LP's (the duals start there), above the MILP optimum
    assert d.info["lp_relaxation_mbit"] == pytest.approx(d.bound_bits / 1e6, rel=1e-6)
    assert d.bound_bits / 1e6 >= opt_mbit * (1 - 1e-6)
    assert value_mbit <= opt_mbit * (1 + 1e-6)
    assert (opt_mbit - value_mbit) / (d.bound_bits / 1e6) <= d.mip_gap + 1e-6
    assert d.mip_gap < 0.01
    assert not simulate(p, d).violations


def _cli(capsys, *args):
    from swarmsched.cli import main
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.slow
def test_cli_decompose_plan_has_its_bound_and_no_violations(capsys, request):
    if "slow" not in (request.config.option.markexpr or ""):
        pytest.skip("slow: run with pytest -m slow")
    import json
    code, out, _ = _cli(capsys, "solve", str(ROOT / "instances" / "qb50-1day.yaml"), "--method", "decompose",
                        "--fidelity", "actualized", "--horizon", "1h", "--workers", "0", "--perpetual", "off",
                        "--judge", "step", "--json")
    assert code == 0
    summ = json.loads(out)
    assert summ["violations"] == [] or summ.get("n_violations", 0) == 0
    assert summ["bound_bits"] >= summ["downlinked_bits"] * (1 - 1e-9)


def test_cli_decompose_unreachable_scheduler_is_one_line_exit_2(capsys):
    code, out, err = _cli(capsys, "solve", str(ROOT / "instances" / "qb50-1day.yaml"), "--method", "decompose",
                          "--fidelity", "actualized", "--horizon", "1h", "--perpetual", "off",
                          "--scheduler", "tcp://127.0.0.1:9")
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and "--scheduler" in err


def test_master_by_hand_picks_the_better_satellite_for_a_shared_clique():
    """One clique, two satellites, one plan each using it whole: worth 1 Mbit to
    satellite 0 and 3 Mbit to satellite 1, and a plan of satellite 0 worth 0.5 Mbit that
    leaves it alone.  By hand the fleet takes satellite 1's plan and satellite 0's
    clique-free one: 3.5 Mbit, LP and MIP alike; the clique's price is between 1 - 0.5
    (what satellite 0 would pay to switch) and 3.  A relaxed plan of satellite 0 using
    half the clique for 2.5 Mbit changes nothing: satellite 1's only plan uses the clique
    whole, so satellite 0 must leave it."""
    from swarmsched.solvers.decompose import Master
    m = Master(n_sat=2, n_cliques=1)
    m.add(0, dict(value=1.0, cliques=np.array([0]), use=np.array([1.0])), integer=True)
    m.add(1, dict(value=3.0, cliques=np.array([0]), use=np.array([1.0])), integer=True)
    m.add(0, dict(value=0.5, cliques=np.array([], np.int64), use=np.array([])), integer=True)
    value, price, share = m.solve_lp()
    assert value == pytest.approx(3.5, abs=1e-9)
    assert 0.5 - 1e-9 <= price[0] <= 3.0 + 1e-9
    assert share[1, 0] == pytest.approx(1.0) and share[0, 0] == pytest.approx(0.0, abs=1e-9)
    mip_value, chosen = m.solve_mip()
    assert mip_value == pytest.approx(3.5, abs=1e-9) and list(chosen) == [2, 1]
    m.add(0, dict(value=2.5, cliques=np.array([0]), use=np.array([0.5])), integer=False)
    value2, _, _ = m.solve_lp()
    assert value2 == pytest.approx(3.5, abs=1e-9)
    assert m.solve_mip()[0] == pytest.approx(3.5, abs=1e-9)


def test_contacts_by_hand():
    """One station; satellite 0 sees it in steps 0-5, satellite 1 in steps 3-8, satellite 2
    sees another station.  By hand: the events on station 0 are 0, 3, 6, 9, so satellite 0
    has pieces [0, 3) and [3, 6), satellite 1 [3, 6) and [6, 9); one clique, [3, 6), of
    satellite 0's second piece and satellite 1's first; satellite 2 has one piece, in no
    clique."""
    from swarmsched.solvers.contacts import find_contacts
    on = np.zeros((3, 10, 2), bool)
    on[0, 0:6, 0] = True
    on[1, 3:9, 0] = True
    on[2, 2:7, 1] = True
    ct = find_contacts(on)
    got = sorted(zip(ct.satellite.tolist(), ct.station.tolist(), ct.start.tolist(), ct.stop.tolist(),
                     ct.clique.tolist()))
    assert got == [(0, 0, 0, 3, -1), (0, 0, 3, 6, 0), (1, 0, 3, 6, 0), (1, 0, 6, 9, -1), (2, 1, 2, 7, -1)]
    assert ct.n_cliques == 1
    assert sorted(ct.shared.tolist()) == [False] + [True] * 4
    one = ct.select([1])
    assert one.n_sat == 1 and one.satellite.tolist() == [0, 0] and one.clique.tolist() == [0, -1]


def test_contact_milp_is_the_step_milp_without_mid_piece_hand_overs():
    """The two-satellite case by hand: one piece each over the same two steps, so the
    contact and step models are the same program (240 kbit, satellite 1 alone)."""
    p = _two_satellites_one_station()
    hand_bits = 2 * 60.0 * 2000.0
    for method in ("lp", "milp"):
        c = solve(p, method, fidelity="actualized", perpetual="off", exclusivity="contact")
        assert c.objective_bits == pytest.approx(hand_bits, rel=1e-9)
        assert not simulate(p, c).violations


@pytest.mark.slow
def test_contact_model_against_the_step_model_on_six_satellites(request):
    """benchmarks/solve.py's synthetic fleet: every pass shared by up to four satellites two
    minutes apart (the worst case for hand-overs at pass events only).  The contact MILP is
    a restriction of the step MILP (no mid-piece hand-over, a set-up at each re-acquisition),
    so it is at most the step optimum, which is at most the step LP; its plans replay clean."""
    if "slow" not in (request.config.option.markexpr or ""):
        pytest.skip("slow: run with pytest -m slow")
    import sys
    sys.path.insert(0, str(ROOT / "benchmarks"))
    from solve import synthetic
    p = synthetic(6, 1)
    step = solve(p, "milp", fidelity="actualized", time_limit_s=120)
    contact = solve(p, "milp", fidelity="actualized", time_limit_s=120, exclusivity="contact")
    step_lp = solve(p, "lp", fidelity="actualized")
    # any contact plan is below the step MILP's dual bound, and that bound below the step LP's
    assert contact.has_plan and contact.objective_bits <= step.bound_bits * (1 + 1e-6)
    assert step.bound_bits <= step_lp.objective_bits * (1 + 1e-6)
    assert not simulate(p, contact).violations


def test_cli_exclusivity_bad_value_is_one_line_exit_2(capsys):
    code, out, err = _cli(capsys, "solve", str(ROOT / "instances" / "rax-1day.yaml"), "--method", "milp",
                          "--exclusivity", "per-minute")
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and "--exclusivity" in err
