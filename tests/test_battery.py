"""Battery stepper: analytic SoC curves, bounds, and exact energy bookkeeping."""
import numpy as np
import pytest

from swarmsched.power.battery import Battery, step_battery
from swarmsched.power.budget import run_budget, verdict


def _eclipse_orbit(n, ecl_frac, gen_w, load_w):
    """One orbit of n steps: eclipse first (no generation), then sunlight."""
    n_ecl = int(round(ecl_frac * n))
    gen = np.r_[np.zeros(n_ecl), np.full(n - n_ecl, gen_w)]
    return gen, np.full(n, load_w), n_ecl


def test_constant_load_eclipse_matches_analytic_curve():
    # Hand-solved case: T = 6000 s in 100 steps of 60 s, 36 % eclipse first, 10 W load,
    # 30 W in sunlight, 20 Wh battery starting full, eta_c 0.95, eta_d 0.9.
    cap, eta_c, eta_d, step_s = 20.0, 0.95, 0.9, 60.0
    gen, load, n_ecl = _eclipse_orbit(100, 0.36, 30.0, 10.0)
    tr = step_battery(gen, load, step_s, Battery(cap, 0.0, eta_c, eta_d), cap)
    t_h = np.arange(101) * step_s / 3600.0
    t_ecl_h = n_ecl * step_s / 3600.0
    # Eclipse: drain 10 W through eta_d; sunlight: charge 20 W through eta_c, capped.
    analytic = np.where(
        t_h <= t_ecl_h,
        cap - 10.0 * t_h / eta_d,
        np.minimum(cap, cap - 10.0 * t_ecl_h / eta_d + eta_c * 20.0 * (t_h - t_ecl_h)),
    )
    # Tolerance 1e-12 Wh: the curve is piecewise linear, so the stepper is exact up to round-off.
    np.testing.assert_allclose(tr.stored_wh, analytic, rtol=0, atol=1e-12)
    drained_wh = 10.0 * t_ecl_h / eta_d                       # 6.667 Wh
    assert tr.depth_of_discharge == pytest.approx(drained_wh / cap, abs=1e-12)
    # Refill takes drained/(eta_c*20 W); the rest of the surplus is curtailed.
    sun_h = (100 - n_ecl) * step_s / 3600.0
    curtailed_wh = 20.0 * sun_h - drained_wh / eta_c
    assert tr.curtailed_wh.sum() == pytest.approx(curtailed_wh, abs=1e-9)
    assert tr.losses_wh.sum() == pytest.approx(drained_wh * (1 - eta_d) + drained_wh / eta_c * (1 - eta_c), abs=1e-9)


def test_depletion_time_simulated_and_extrapolated():
    # 10 W, no generation, 10 Wh battery with a 2 Wh floor: the floor is reached after
    # 8 Wh / 10 W = 0.8 h = 48 steps of 60 s.
    gen, load = np.zeros(100), np.full(100, 10.0)
    bat = Battery(10.0, 2.0, 1.0, 1.0)
    v = verdict({"x": (gen, load)}, ["x"], 60.0, bat, 10.0)
    assert not v.power_positive and v.depletion_basis == "simulated"
    assert v.hours_to_depletion == pytest.approx(0.8, abs=1e-12)
    # A tiny deficit: 0.1 W net drain over a 6000 s orbit = 1/6 Wh per orbit; from 10 Wh
    # to the 2 Wh floor takes 48 orbits = 80 h.  With 3 repeats allowed it must extrapolate.
    gen2 = np.full(100, 9.9)
    v2 = verdict({"x": (gen2, load)}, ["x"], 60.0, bat, 10.0, max_repeats=3)
    assert v2.depletion_basis == "extrapolated"
    assert v2.deficit_wh_per_sequence == pytest.approx(1 / 6, rel=1e-12)
    assert v2.hours_to_depletion == pytest.approx(80.0, rel=1e-9)
    # Allowed to run, the simulation reaches the floor at the same time (to one step).
    v3 = verdict({"x": (gen2, load)}, ["x"], 60.0, bat, 10.0)
    assert v3.depletion_basis == "simulated"
    assert v3.hours_to_depletion == pytest.approx(80.0, abs=60.0 / 3600.0)


def test_power_positive_periodic_from_partial_charge():
    # Surplus orbit starting half full: fills, then repeats exactly.
    gen, load, _ = _eclipse_orbit(100, 0.36, 30.0, 10.0)
    bat = Battery(20.0, 2.0, 0.95, 0.9)
    run = run_budget({"t": (gen, load)}, ["t"], 60.0, bat, 0.5, n_orbits=4)
    assert run.verdict.power_positive and run.verdict.hours_to_depletion is None
    assert run.orbits[-1].end_soc == pytest.approx(run.orbits[-2].end_soc, abs=1e-12)
    assert run.verdict.repeats >= 2


@pytest.mark.parametrize("seed", range(5))
def test_random_run_bookkeeping_and_bounds(seed):
    rng = np.random.default_rng(seed)
    n = 5000
    gen = rng.uniform(0, 60, n) * (rng.random(n) > 0.5)
    # Draining first half, filling second half: both bounds get hit.
    load = np.r_[rng.uniform(5, 35, n // 2), rng.uniform(0, 10, n - n // 2)]
    step_s = rng.uniform(10, 120, n)
    bat = Battery(capacity_wh=rng.uniform(3, 10), floor_wh=0.0,
                  charge_efficiency=rng.uniform(0.8, 1), discharge_efficiency=rng.uniform(0.8, 1))
    bat = Battery(bat.capacity_wh, 0.2 * bat.capacity_wh, bat.charge_efficiency, bat.discharge_efficiency)
    tr = step_battery(gen, load, step_s, bat, rng.uniform(bat.floor_wh, bat.capacity_wh))
    scale = tr.generated_wh.sum() + tr.demand_wh.sum()
    # generated - used - curtailed - losses = delta stored, to 1e-9 relative (exact but for round-off).
    assert tr.bookkeeping_residual_wh() <= 1e-9 * scale
    # Per step too, and every flow has its sign.
    per_step = tr.generated_wh - tr.used_wh - tr.curtailed_wh - tr.losses_wh - np.diff(tr.stored_wh)
    assert np.abs(per_step).max() <= 1e-9 * scale
    for arr in (tr.curtailed_wh, tr.losses_wh, tr.unserved_wh):
        assert arr.min() >= -1e-12
    assert tr.stored_wh.max() <= bat.capacity_wh + 1e-12
    assert tr.stored_wh.min() >= bat.floor_wh - 1e-12
    # Both bounds were active in this run, or the test would not test them.
    assert tr.curtailed_wh.sum() > 1e-3 and tr.unserved_wh.sum() > 1e-3


def test_bad_battery_rejected():
    with pytest.raises(ValueError):
        Battery(0.0)
    with pytest.raises(ValueError):
        Battery(10.0, 10.0)
    with pytest.raises(ValueError):
        Battery(10.0, 0.0, 1.2, 1.0)


def test_one_law_for_a_float_and_an_array():
    # seed 002 Eq. 4 by hand: +10 J through eta_c = 0.9 stores 9 J; -10 J through
    # eta_d = 0.8 takes 12.5 J out. The float path (the greedy heuristic's) and the array
    # path (the replays') are the same law, value for value.
    from swarmsched.power.battery import stored_change_j

    law = {"charge_efficiency": 0.9, "discharge_efficiency": 0.8}
    assert stored_change_j(10.0, **law) == pytest.approx(9.0, abs=1e-12)
    assert stored_change_j(-10.0, **law) == pytest.approx(-12.5, abs=1e-12)
    assert stored_change_j(0.0, **law) == 0.0
    net = np.random.default_rng(4).normal(0.0, 50.0, 200)
    arr = stored_change_j(net, **law)
    assert [stored_change_j(float(n), **law) for n in net] == pytest.approx(list(arr), abs=0.0)
    with pytest.raises(TypeError):
        stored_change_j(10.0, 0.9, 0.8)      # keyword-only: the order cannot be swapped
