"""Lagrangian decomposition of station exclusivity (swarmsched.solvers.decompose) against
a hand-solved two-satellite case and the monolithic MILP of a small QB50-class fleet."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from swarmsched import simulate, solve
from swarmsched.judge.status import EXIT_CODES, STATUSES, has_plan
from swarmsched.problem.problem import ScheduleProblem

ROOT = Path(__file__).resolve().parents[1]


def test_two_satellites_dual_bound_is_the_lp_optimum_and_the_plan_the_milp_optimum(two_satellites_one_station):
    p = two_satellites_one_station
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


def test_two_satellites_under_the_default_rule_keep_the_hand_optimum(two_satellites_one_station):
    """sustain (the default rule): each satellite ends at least at the lower of its start energy
    and its own steady-state level; with energy to spare the hand optimum (240 kbit) stands."""
    p = two_satellites_one_station
    d = solve(p, "decompose", fidelity="actualized", workers=0)
    assert d.perpetual == "sustain" and d.status == "optimal"
    assert d.objective_bits == pytest.approx(2 * 60.0 * 2000.0, rel=1e-9)
    assert d.end_energy_j is not None and np.all(d.end_energy_j <= p.battery_initial_j + 1e-9)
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


def test_decompose_against_the_monolithic_milp_on_a_small_fleet(small_fleet):
    p = small_fleet
    from swarmsched.solvers.decompose import contested_cells
    assert contested_cells(p).sum() > 0          # the satellites do compete for stations
    milp = solve(p, "milp", fidelity="actualized", perpetual="cyclic", mip_gap=1e-6, time_limit_s=120)
    assert milp.status == "optimal"
    opt_mbit = milp.info["objective_utility_mbit"]
    d = solve(p, "decompose", fidelity="actualized", perpetual="cyclic", mip_gap=1e-4, time_limit_s=120, workers=2)
    value_mbit = d.info["objective_utility_mbit"]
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
def test_cli_decompose_plan_has_its_bound_and_no_violations(capsys):
    # ~15 s (50 satellites); the decomposition is tested on a small fleet above and the
    # command's path to it by the unreachable-scheduler case below
    import json
    code, out, _ = _cli(capsys, "solve", str(ROOT / "instances" / "qb50-1day.yaml"), "--method", "decompose",
                        "--fidelity", "actualized", "--horizon", "1h", "--workers", "0", "--perpetual", "off",
                        "--judge", "step", "--json")
    assert code == 0
    summ = json.loads(out)
    assert summ["violations"] == [] or summ.get("n_violations", 0) == 0
    assert summ["bound_bits"] >= summ["downlinked_bits"] * (1 - 1e-9)


def test_cli_decompose_unreachable_scheduler_is_one_line_exit_2(capsys, monkeypatch):
    monkeypatch.setattr("swarmsched.cluster.CONNECT_TIMEOUT_S", 1)
    code, out, err = _cli(capsys, "solve", str(ROOT / "instances" / "qb50-1day.yaml"), "--method", "decompose",
                          "--fidelity", "actualized", "--horizon", "1h", "--perpetual", "off",
                          "--scheduler", "tcp://127.0.0.1:9")
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and "--scheduler" in err


def test_master_by_hand_picks_the_better_satellite_for_a_shared_cell():
    """One contested cell, two satellites, one plan each using all of it: worth 1 Mbit to
    satellite 0 and 3 Mbit to satellite 1, and a second plan of satellite 0 worth 0.5 Mbit
    that leaves the cell alone.  By hand the fleet LP takes satellite 1's plan and
    satellite 0's cell-free plan: 3.5 Mbit; the cell's price is between 1 - 0.5 (what
    satellite 0 would pay to switch) and 3."""
    from swarmsched.solvers.decompose import Master
    m = Master(n_sat=2, n_cells=1)
    m.add(0, 1.0, np.array([0]), np.array([1.0]))
    m.add(1, 3.0, np.array([0]), np.array([1.0]))
    m.add(0, 0.5, np.array([], np.int64), np.array([]))
    value, price, share = m.solve()
    assert value == pytest.approx(3.5, abs=1e-9)
    assert 0.5 - 1e-9 <= price[0] <= 3.0 + 1e-9
    assert share[1, 0] == pytest.approx(1.0) and share[0, 0] == pytest.approx(0.0, abs=1e-9)
    # a box of half width 0.1 around price 0.2 caps the dual at 0.3: the cell may then be
    # over-used at 0.3 per unit share, and satellite 0 keeps its 1 Mbit plan as well
    value_box, price_box, _ = m.solve(center=np.array([0.2]), delta=0.1)
    assert price_box[0] == pytest.approx(0.3, abs=1e-9)
    assert value_box == pytest.approx(1.0 + 3.0 - 0.3, abs=1e-9)


def test_aggregate_prices_by_hand():
    """Two cells, two satellites: satellite 0 carries 2 Mbit in either cell, satellite 1
    carries 1 Mbit in cell 0 only; satellite 0 has 2 Mbit to send through them, satellite
    1 has 5.  By hand: satellite 0 takes cell 1 (its only use of it), satellite 1 cell 0,
    3 Mbit in all."""
    from swarmsched.solvers.decompose import aggregate_prices
    cell_bits = [(np.array([0, 1]), np.array([2.0, 2.0])), (np.array([0]), np.array([1.0]))]
    price, share = aggregate_prices(cell_bits, np.array([2.0, 5.0]), 2)
    assert share[0, 1] == pytest.approx(1.0) and share[0, 0] == pytest.approx(0.0, abs=1e-9)
    assert share[1, 0] == pytest.approx(1.0)
    assert price.shape == (2,) and (price >= 0).all()


def test_an_iteration_cap_is_iteration_limit_with_its_reason():
    """Two satellites sharing a station over four steps (in view half of the third): one
    priced round does not close the gap, so the plan stops at the cap, which is said
    (``iteration_limit``), not called a time limit."""
    vis = np.array([1.0, 1.0, 0.5, 1.0])
    sats = [ScheduleProblem.tiny([5.0] * 4, vis, rate_bps=r, satellite_names=[f"sat{i}"])
            for i, r in enumerate((1000.0, 2000.0))]
    d = solve(ScheduleProblem.concat(sats), "decompose", fidelity="actualized", perpetual="off", workers=0,
              iterations=1)
    assert d.status == "iteration_limit" and "cap of 1 priced round" in d.reason
    assert has_plan(d) and EXIT_CODES[d.status] == 0
    assert set(EXIT_CODES) == set(STATUSES)
