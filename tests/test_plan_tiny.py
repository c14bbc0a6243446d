"""Tiny hand-solved scheduling problems: objective, decisions and violations.

Numbers are worked by hand in the comments (energy balance of seed 002 Eq. 4 with
unit efficiencies).  Tolerances: 1e-6 relative on bits and 1e-6 J on energies -
HiGHS meets constraints to ~1e-7 in the scaled units (Mbit, kJ).
"""
import numpy as np
import pytest

from swarmsched import ScheduleProblem, simulate, solve

REL = 1e-6


def one_pass_problem():
    # 1 satellite, 2 steps of 60 s, 1 station in view during step 0 only.
    # idle 1 W, downlink mode 1 W + 2 W transmitter, 1000 bit/s; no Sun.
    # Battery 300 J, floor 100 J: 200 J to spend.  Idling both steps costs 120 J,
    # so 80 J are left for 80 / 2 = 40 s of transmitting: 40 000 bit.
    return ScheduleProblem.tiny(solar_w=[0.0, 0.0], visible=[1.0, 0.0], capacity_j=1000.0,
                                initial_j=300.0, min_j=100.0)


@pytest.mark.parametrize("method", ["lp", "milp"])
def test_one_pass_objective_and_decisions(method):
    p = one_pass_problem()
    s = solve(p, method, perpetual="off")
    assert s.status == "optimal"
    assert s.objective_bits == pytest.approx(40_000.0, rel=REL)
    # step 0: 40 of 60 s in the downlink mode, the rest idle; step 1 idle
    assert s.duty[0, 0] == pytest.approx([1 / 3, 2 / 3], abs=1e-7)
    assert s.duty[0, 1] == pytest.approx([1.0, 0.0], abs=1e-7)
    assert s.tx_time[0, 0, 0, 0] == pytest.approx(2 / 3, abs=1e-7)
    tr = simulate(p, s)
    assert tr.violations == []
    assert tr.downlinked_bits == pytest.approx(s.objective_bits, rel=REL)
    # E: 300 -> 300 - 60*1 - 40*2 = 160 -> 100
    assert tr.energy_j[0] == pytest.approx([300.0, 160.0, 100.0], abs=1e-4)


def test_one_pass_violation_is_counted_not_hidden():
    # Transmit the whole of step 0: 60 s * 3 W = 180 J, then 60 J idle:
    # 300 -> 120 -> 60 J, 40 J under the 100 J floor at the end of step 1.
    p = one_pass_problem()
    s = solve(p, "lp", perpetual="off")
    s.duty[0, 0] = [0.0, 1.0]
    s.tx_time[0, 0, 0, 0] = 1.0
    s.bits[0, 0, 0, 0] = 60_000.0
    tr = simulate(p, s)
    assert tr.downlinked_bits == pytest.approx(60_000.0, rel=REL)   # executed: the battery holds it
    kinds = [(v.kind, v.step) for v in tr.violations]
    assert kinds == [("battery_below_min", 1)]
    last = [v for v in tr.violations if v.step == 1][0]
    assert last.excess == pytest.approx(40.0, abs=1e-6)
    assert tr.energy_j[0, -1] == pytest.approx(60.0, abs=1e-9)


def test_link_rate_violation_is_cut_to_physics():
    # asking 70 000 bit from a 60 s step at 1000 bit/s: 60 000 go, 10 000 are a violation
    p = one_pass_problem()
    s = solve(p, "lp", perpetual="off")
    s.duty[0, 0] = [0.0, 1.0]
    s.tx_time[0, 0, 0, 0] = 1.0
    s.bits[0, 0, 0, 0] = 70_000.0
    tr = simulate(p, s)
    v = [v for v in tr.violations if v.kind == "link_rate"]
    assert len(v) == 1 and v[0].excess == pytest.approx(10_000.0, rel=REL)
    assert tr.downlinked_bits == pytest.approx(60_000.0, rel=REL)


def waiting_problem():
    # 3 steps of 60 s.  Station A in view at step 0 at 1000 bit/s, station B at step 2
    # at 4000 bit/s, both at 2 W; idle costs nothing, no Sun.  120 J to spend = 60 s
    # of transmitting.  Greedy spends it at A (60 000 bit); waiting for B gives 240 000.
    p = ScheduleProblem.tiny(solar_w=[0.0, 0.0, 0.0], visible=[[1, 0], [0, 0], [0, 1]],
                             idle_load_w=0.0, tx_power_w=2.0, rate_bps=1000.0,
                             capacity_j=1000.0, initial_j=220.0, min_j=100.0)
    p.alpha_bpj[0, :, 1, 0] = 4000.0 / 2.0
    p.max_rate_bps[0, :, 1, 0] = 4000.0
    return p


def test_waiting_for_a_better_pass_beats_greedy():
    p = waiting_problem()
    g = solve(p, "greedy")
    lp = solve(p, "lp", perpetual="off")
    tg, tl = simulate(p, g), simulate(p, lp)
    assert tg.violations == [] and tl.violations == []
    assert tg.downlinked_bits == pytest.approx(60_000.0, rel=REL)
    assert tl.downlinked_bits == pytest.approx(240_000.0, rel=REL)
    # greedy transmits the whole of step 0 at A; the optimum only at B in step 2
    assert g.tx_time[0, 0, 0, 0] == pytest.approx(1.0)
    assert lp.tx_time[0, 0, 0, 0] == pytest.approx(0.0, abs=1e-7)
    assert lp.tx_time[0, 2, 1, 0] == pytest.approx(1.0, abs=1e-7)
    assert tg.energy_j[0, -1] == pytest.approx(100.0, abs=1e-9)   # greedy stops at the floor


def test_infeasible_perpetuity_has_energy_reason():
    # idle draws 10 W for 60 steps of 60 s with no Sun: 36 000 J = 10.0 Wh lost
    p = ScheduleProblem.tiny(solar_w=np.zeros(60), visible=np.zeros(60), idle_load_w=10.0,
                             capacity_j=360_000.0, initial_j=360_000.0, min_j=0.0)
    for method in ("lp", "milp"):
        s = solve(p, method, perpetual="from-start")
        assert s.status == "infeasible"
        assert "perpetuity impossible" in s.reason and "loses 10.0 Wh" in s.reason
    # without perpetuity it is feasible (nothing to downlink, but a plan)
    assert solve(p, "lp", perpetual="off").status == "optimal"


def test_infeasible_floor_has_reason():
    # floor 95 % of 100 Wh, idle loses 10 Wh: the battery ends 5 Wh below the floor
    p = ScheduleProblem.tiny(solar_w=np.zeros(60), visible=np.zeros(60), idle_load_w=10.0,
                             capacity_j=360_000.0, initial_j=360_000.0, min_j=0.95 * 360_000.0)
    s = solve(p, "lp", perpetual="off")
    assert s.status == "infeasible"
    assert "battery floor impossible" in s.reason and "5.0 Wh below" in s.reason


def test_charging_efficiency_and_curtailment():
    # 2 steps of 60 s, 11 W of Sun, idle 1 W: +600 J per step, stored at 0.9.
    # Battery 900 J starting at 500 J: +540 -> capacity 900 J, 140 J of input cut
    # (the surplus beyond capacity, before efficiency: 600 - 400/0.9 = 155.6 J);
    # second step all curtailed (600 J).
    p = ScheduleProblem.tiny(solar_w=[11.0, 11.0], visible=[0.0, 0.0], capacity_j=900.0,
                             initial_j=500.0, charge_efficiency=0.9, downlink_initial_bits=0.0)
    s = solve(p, "lp", perpetual="from-start")
    tr = simulate(p, s)
    assert tr.energy_j[0] == pytest.approx([500.0, 900.0, 900.0], abs=1e-6)
    assert tr.curtailed_j[0] == pytest.approx([600.0 - 400.0 / 0.9, 600.0], abs=1e-6)
    assert tr.violations == []


def test_setup_energy_and_discrete_rates_in_milp():
    # One 2-step pass; link closes at 3000 bit/s in step 0 and 1500 in step 1.
    # Rates {1000, 2500}: 2500 only in step 0 (150 000 bit), 1000 in both (120 000 bit).
    # Set-up 10 J; 1000 J to spare: no energy limit.  MILP picks 2500 in step 0.
    p = ScheduleProblem.tiny(solar_w=[0.0, 0.0], visible=[1.0, 1.0], idle_load_w=0.0,
                             tx_power_w=1.0, rate_bps=3000.0, capacity_j=2000.0,
                             initial_j=1100.0, min_j=100.0, rates_bps=[[1000.0, 2500.0]],
                             setup_energy_j=10.0)
    p.alpha_bpj[0, 1, 0, 0] = 1500.0
    m = solve(p, "milp", perpetual="off", mip_gap=1e-9)
    tm = simulate(p, m)
    assert m.objective_bits == pytest.approx(150_000.0, rel=REL)
    assert tm.violations == []
    assert m.pass_used[0, 0, 0, 0]
    # set-up energy is paid in the replay: 1100 - 10 - 60 s * 1 W = 1030 J after step 0
    assert tm.energy_j[0, 1] == pytest.approx(1030.0, abs=1e-6)
    # the LP relaxation takes the continuous cap: 3000*60 + 1500*60
    lp = solve(p, "lp", perpetual="off")
    assert lp.objective_bits == pytest.approx(270_000.0, rel=REL)
    g = solve(p, "greedy")
    assert simulate(p, g).downlinked_bits == pytest.approx(150_000.0, rel=REL)


def test_exclusivity_station_serves_one_satellite():
    # two satellites, both in view of the one station at both steps, 1000 bit/s, data
    # and energy plenty.  Topological: both send 120 000 bit.  Actualized: the station
    # is shared, 120 000 bit in all; greedy gives it to the first who asks.
    base = ScheduleProblem.tiny(solar_w=[0.0, 0.0], visible=[1.0, 1.0], idle_load_w=0.0,
                                capacity_j=10_000.0)
    p = ScheduleProblem.concat([base, base])
    top = solve(p, "lp", fidelity="topological", perpetual="off")
    assert simulate(p, top).downlinked_bits == pytest.approx(240_000.0, rel=REL)
    for method in ("lp", "milp", "greedy"):
        s = solve(p, method, fidelity="actualized", perpetual="off")
        tr = simulate(p, s)
        assert tr.violations == [], method
        assert tr.downlinked_bits == pytest.approx(120_000.0, rel=REL), method
    g = solve(p, "greedy", fidelity="actualized")
    assert g.tx_time[0].sum() == pytest.approx(2.0) and g.tx_time[1].sum() == 0.0
    # replaying the topological plan under exclusivity reports the sharing
    top.fidelity = "actualized"
    assert any(v.kind == "station_shared" for v in simulate(p, top).violations)


def test_one_mode_per_step_milp():
    # With a whole step in one mode, step 0 is either all downlink (180 J: the battery
    # ends at 300 - 180 - 60 = 60 J < 100 J) or all idle: the only plan sends nothing.
    p = one_pass_problem()
    s = solve(p, "milp", perpetual="off", one_mode_per_step=True)
    assert s.status == "optimal"
    assert s.objective_bits == pytest.approx(0.0, abs=1e-6)
    assert set(np.unique(s.duty)) <= {0.0, 1.0}


def test_greedy_keeps_the_reserve_for_the_eclipse_ahead():
    # step 0 in view, then two eclipse steps idling at 1 W (120 J).  From 300 J with a
    # 100 J floor, greedy may spend only down to 220 J at the end of step 0: 60 J idle
    # leaves 20 J for the transmitter's extra 2 W = 10 s at 1000 bit/s.  (A floor-only
    # rule would send 60 s - 300 - 180 = 120 J - and end the eclipse at 0 J.)
    p = ScheduleProblem.tiny(solar_w=[0.0, 0.0, 0.0], visible=[1.0, 0.0, 0.0], capacity_j=1000.0,
                             initial_j=300.0, min_j=100.0)
    g = solve(p, "greedy")
    tr = simulate(p, g)
    assert tr.violations == []
    assert tr.downlinked_bits == pytest.approx(10_000.0, rel=REL)
    assert tr.energy_j[0] == pytest.approx([300.0, 220.0, 160.0, 100.0], abs=1e-9)
