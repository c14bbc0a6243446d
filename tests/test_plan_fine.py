"""The fine replay (swarmsched.judge.fine): a plan judged at 1 s from geometry recomputed at 1 s.

Expected numbers come from outside the module: the step replay (``simulate``) with bounds
derived from the energy law's slopes and the access-window refinement tolerance, the
model file's tumble power (seed 002 Table 1) times the 1 s sunlit fraction of the
geometry, the eclipse times of the coarse geometry, a hand-written SMAD link budget at the
1 s slant range, and hand arithmetic on a constructed pass shared by two radios.
"""
from __future__ import annotations

import dataclasses
import math
from datetime import datetime, timezone
from pathlib import Path

import numpy as np
import pytest

from swarmsched.constants import BOLTZMANN_J_K, SPEED_OF_LIGHT_M_S
from swarmsched.errors import InputError
from swarmsched.geometry import compute_geometry
from swarmsched.geometry.access import EVENT_TOL_S
from swarmsched import Schedule, simulate, solve
from swarmsched.problem.build import build
from swarmsched.judge.fine import fine_replay, fine_work_samples
from swarmsched.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]
RAX = ROOT / "instances" / "rax-1day.yaml"
CIRBE = ROOT / "instances" / "cirbe.yaml"

#: RAX tumble power in full Sun [W]: a quarter of the four long faces' peak (mean of
#: max(0, cos) over the sphere), each 212.8 cm^2 at 24 % under 1367 W/m^2 (seed 002 Table 1).
RAX_TUMBLE_W = 0.25 * 4 * 0.02128 * 0.24 * 1367.0


@pytest.fixture(scope="module")
def rax_10h():
    """RAX, the first 10 h (two zone crossings, then the Ann Arbor and SRI passes), with the
    battery twice as large so that it never fills: the energy is then additive."""
    b = build(load_scenario(RAX), horizon_s=36000.0)
    p = b.problem.copy(battery_capacity_j=2.0 * b.problem.battery_capacity_j)
    return dataclasses.replace(b, problem=p)


def _energy_bound_j(p, sched, solar_1s_w):
    """Bound on |fine - step| stored-energy change, summed over steps [J].

    Per step: the fine slices see the 1 s power instead of the step-start sample, each
    second off by at most max_j |P(t_k + j) - P(t_k)|, and a stored change moves at most
    1/eta_d per joule (Eq. 4); a step replay that nets its slices differs from slice by
    slice by at most (1/eta_d - eta_c) x min(charging, discharging) energy of the step.
    """
    T, n, M = solar_1s_w.shape
    dt = p.step_s
    ec, ed = p.charge_efficiency[0], p.discharge_efficiency[0]
    duty = sched.duty[0]
    dp = np.abs(solar_1s_w - p.solar_w[0][:, None, :]).max(axis=1)
    solar_term = (duty * dt * dp).sum(axis=1) / ed
    a = dt * duty * (p.solar_w[0] - p.load_stm_w[0]) - p.processing_j_per_bit[0] * sched.slice_bits(p, "processed")[0]
    netting = (1.0 / ed - ec) * np.minimum(a.clip(0).sum(axis=1), (-a).clip(0).sum(axis=1))
    return float((solar_term + netting).sum())


def test_greedy_rax_fine_agrees_with_step_within_derived_tolerance(rax_10h):
    b = rax_10h
    p = b.problem
    sched = solve(p, "greedy")
    step = simulate(p, sched)
    assert step.downlinked_bits > 1e7 and not step.violations
    assert step.energy_j.max() < p.battery_capacity_j[0]          # never full: additive energy
    fine = fine_replay(b, sched)
    assert fine.curtailed_j[0] == 0.0

    # bits: only the steps with a pass edge can differ, by the refinement of that edge in the
    # two geometries (each AOS/LOS to EVENT_TOL_S / 2), at the station's rate
    rate = p.rate_cap_bps(with_eta=False)[0]                            # (T, G, K)
    edge = (p.visible[0] > 0) & (p.visible[0] < 1)
    sent = np.asarray(sched.bits[0]) > 0
    tol_bits = float((2 * EVENT_TOL_S * rate * (edge[..., None] & sent)).sum())
    assert abs(fine.downlinked_bits - step.downlinked_bits) <= tol_bits
    assert fine.downlinked_bits <= step.downlinked_bits + 1.0
    assert fine.difference["bits"] == pytest.approx(fine.downlinked_bits - step.downlinked_bits)

    # energy: at every step boundary within the sum of the per-step bounds
    solar_1s = build(b.scenario, step_s=1.0).problem.solar_w[0].reshape(p.n_steps, -1, p.n_modes)
    bound = _energy_bound_j(p, sched, solar_1s)
    n = solar_1s.shape[1]
    gap = np.abs(fine.energy_j[0, ::n] - step.energy_j[0])
    assert gap.max() <= bound
    assert fine.difference["final_energy_j"][0] == pytest.approx(fine.energy_j[0, -1] - step.energy_j[0, -1])
    # the lowest point is at or below every sampled boundary, and in the horizon
    assert fine.min_energy_j[0] <= fine.energy_j[0, ::n].min() + 1e-9
    assert b.times_utc[0] <= fine.lowest_utc[0] <= b.times_utc[-1] + (b.times_utc[1] - b.times_utc[0])
    assert not [v for v in fine.violations if v.kind != "battery_below_min"]


def test_fine_replay_at_the_plan_step_is_the_step_replay(rax_10h):
    # on the plan's own grid the layout has one slice per mode and step, the geometry is the
    # coarse one: an independent replay of the same physics, so it must match simulate to
    # round-off (plus the netting difference if the step replay nets its slices)
    b = rax_10h
    p = b.problem
    sched = solve(p, "greedy")
    step = simulate(p, sched)
    same = fine_replay(b, sched, step_s=p.step_s)
    assert same.downlinked_bits == pytest.approx(step.downlinked_bits, rel=1e-12, abs=1e-6)
    ec, ed = p.charge_efficiency[0], p.discharge_efficiency[0]
    a = p.step_s * sched.duty[0] * p.net_power_w[0] - p.processing_j_per_bit[0] * sched.slice_bits(p, "processed")[0]
    netting = np.cumsum((1.0 / ed - ec) * np.minimum(a.clip(0).sum(axis=1), (-a).clip(0).sum(axis=1)))
    np.testing.assert_array_less(np.abs(same.energy_j[0, 1:] - step.energy_j[0, 1:]), netting + 1e-6)


def _rax_with_twin_station(horizon_s):
    """RAX with a second receiver at SRI taking UHF at 9600 bit/s: both radios see one pass."""
    sc = load_scenario(RAX)
    twin = sc.station_by_name("sri").model_copy(update={"name": "sri-uhf", "radios": ["uhf"],
                                                         "fixed_rate_bps": {"uhf": 9600.0}})
    sc = sc.model_copy(update={"ground_stations": list(sc.ground_stations) + [twin]})
    return build(sc, horizon_s=horizon_s)


def test_two_radios_sharing_a_partly_visible_step_fall_short():
    b = _rax_with_twin_station(7200.0)
    p = b.problem.copy(downlink_initial_bits=1e9)                    # data on board to send
    b = dataclasses.replace(b, problem=p)
    g, k, m = ({x: i for i, x in enumerate(names)} for names in (p.station_names, p.radio_names, p.mode_names))
    # the step where SRI rises: in view for v of its 60 s (AOS inside the step)
    vis = p.visible[0, :, g["sri"]]
    t = int(np.flatnonzero((vis > 0.5) & (vis < 1.0))[0])
    v = float(vis[t])
    sched = Schedule.idle(p, "hand", "heuristic")
    half = 0.5                                    # <= v: each radio alone fits the in-view time
    sched.duty[0, t] = 0.0
    sched.duty[0, t, m["downlink-sband"]] = half
    sched.duty[0, t, m["downlink-uhf"]] = half
    sched.tx_time[0, t, g["sri"], k["sband"]] = half
    sched.tx_time[0, t, g["sri-uhf"], k["uhf"]] = half
    sched.bits[0, t, g["sri"], k["sband"]] = 115200.0 * half * p.step_s
    sched.bits[0, t, g["sri-uhf"], k["uhf"]] = 9600.0 * half * p.step_s
    step = simulate(p, sched)
    assert not step.violations                       # the step model accepts it
    assert step.downlinked_bits == pytest.approx((115200.0 + 9600.0) * half * p.step_s)

    fine = fine_replay(b, sched)
    in_view_s = v * p.step_s
    # one mode at a time: the two transmitting modes share the in-view seconds; the S-band
    # mode (more bits) has them first and needs 30 s, UHF gets the rest of the pass
    assert fine.downlinked_bits <= 115200.0 * (in_view_s + EVENT_TOL_S)
    expect = 115200.0 * half * p.step_s + 9600.0 * (in_view_s - half * p.step_s)
    assert fine.downlinked_bits == pytest.approx(expect, abs=9600.0 * EVENT_TOL_S)
    assert fine.shortfall_bits[0] == pytest.approx(step.downlinked_bits - expect, abs=9600.0 * EVENT_TOL_S)
    assert fine.difference["bits"] == pytest.approx(expect - step.downlinked_bits, abs=9600.0 * EVENT_TOL_S)
    out = [x for x in fine.violation_list() if x["kind"] == "tx_outside_view"]
    assert len(out) == 1 and out[0]["station"] == "sri-uhf" and out[0]["unit"] == "s"
    assert out[0]["amount"] == pytest.approx(2 * half * p.step_s - in_view_s, abs=EVENT_TOL_S)
    assert out[0]["utc"] == b.times_utc[t].strftime("%Y-%m-%dT%H:%M:%SZ")


def test_rate_sampled_at_the_step_start_overstates_a_descending_pass():
    # CIRBE with 0.1 W of S-band RF: the link budget, not the 1 Mbit/s radio, sets the rate
    # on the low part of the Boulder pass of 2023-03-20 18:26-18:33 UTC
    sc = load_scenario(CIRBE)
    entry = sc.spacecraft[0]
    radios = [r.model_copy(update={"rf_power_w": 0.1}) if r.name == "sband" else r for r in entry.model.radios]
    entry = entry.model_copy(update={"model": entry.model.model_copy(update={"radios": radios})})
    sc = sc.model_copy(update={"spacecraft": [entry], "start_utc": datetime(2023, 3, 20, 18, 0, tzinfo=timezone.utc),
                               "duration_s": 3600.0})
    b = build(sc)
    p = b.problem.copy(downlink_initial_bits=1e9)
    b = dataclasses.replace(b, problem=p)
    k, dl = p.radio_names.index("sband"), p.mode_names.index("downlink")
    cap = p.rate_cap_bps(with_eta=False)[0, :, 0, k]
    # a step fully in view after culmination, the rate below the radio's maximum and falling
    t = int(np.flatnonzero((p.visible[0, :-1, 0] == 1) & (cap[:-1] < 1e6) & (cap[1:] < cap[:-1]))[0])
    sched = Schedule.idle(p, "hand", "heuristic")
    sched.duty[0, t] = 0.0
    sched.duty[0, t, dl] = 1.0
    sched.tx_time[0, t, 0, k] = 1.0
    sched.bits[0, t, 0, k] = planned = cap[t] * p.step_s
    sched.pass_used[0, t, 0, k] = True
    step = simulate(p, sched)
    assert not step.violations and step.downlinked_bits == pytest.approx(planned)

    # the rate of every second by hand (SMAD: Eb/N0 = P Gt Gr / (L_line L_fs k T r)) at the
    # slant range of the 1 s geometry
    r, st = entry.model.radio_by_name("sband"), sc.ground_stations[0]
    geo = compute_geometry(sc.model_copy(update={"step_s": 1.0}), progress=False)
    d_m = geo.range_km[0, int(t * p.step_s):int((t + 1) * p.step_s), 0] * 1e3
    l_fs = (4 * np.pi * d_m * r.frequency_hz / SPEED_OF_LIGHT_M_S) ** 2
    gain = 10 ** ((r.antenna_gain_dbi + st.rx_gain_for("sband") - r.line_loss_db - r.required_ebn0_db) / 10)
    rate = np.minimum(gain * r.rf_power_w / (l_fs * BOLTZMANN_J_K * st.noise_temperature_for("sband")), 1e6)
    carried = float(rate.sum() * 1.0)
    assert carried < 0.9 * planned                    # the rate falls by more than 10 % in the step

    fine = fine_replay(b, sched)
    assert fine.downlinked_bits == pytest.approx(carried, rel=1e-9)
    assert fine.shortfall_bits[0] == pytest.approx(planned - carried, rel=1e-9)
    over = [v for v in fine.violation_list() if v["kind"] == "link_rate"]
    assert len(over) == 1 and over[0]["unit"] == "bit" and over[0]["station"] == "boulder"
    assert over[0]["amount"] == pytest.approx(planned - carried, rel=1e-9)
    assert not [v for v in fine.violations if v.kind == "tx_outside_view"]


def test_solar_energy_over_an_orbit_fine_and_coarse():
    sc = load_scenario(RAX)
    period_s = 2 * math.pi * math.sqrt(7053.135 ** 3 / 398600.4418)      # the orbit of rax-1day.yaml
    horizon_s = 60.0 * math.floor(period_s / 60.0)
    b = build(sc, horizon_s=horizon_s)
    p = b.problem
    nominal = p.mode_names.index("nominal")
    sched = Schedule.idle(p, "hand", "heuristic")
    assert np.all(np.argmax(sched.duty[0], axis=1) == nominal)
    fine = fine_replay(b, sched)

    # the fine solar energy is the sum of the 1 s tumble power (model file x 1 s sunlit fraction)
    geo_1s = compute_geometry(sc.model_copy(update={"duration_s": horizon_s, "step_s": 1.0}), progress=False)
    integral_j = RAX_TUMBLE_W * float(geo_1s.sunlit_fraction[0].sum()) * 1.0
    assert fine.solar_j[0] == pytest.approx(integral_j, rel=1e-12)

    # the sunlit time: the horizon less the eclipses (Sun's centre on the limb, refined on the
    # shadow function); the 1 s sunlit fraction crosses 1/2 there and its penumbra ramps are
    # near-symmetric, so the left sums of an entry and an exit ramp are each within 1 s
    start = b.times_utc[0]
    dark_s, edges = 0.0, 0
    for e in b.geometry.eclipses:
        a = min(max((e.entry_utc - start).total_seconds(), 0.0), horizon_s)
        z = min(max((e.exit_utc - start).total_seconds(), 0.0), horizon_s)
        dark_s += z - a
        edges += (0.0 < a < horizon_s) + (0.0 < z < horizon_s)
    assert edges == 2
    assert fine.solar_j[0] / RAX_TUMBLE_W == pytest.approx(horizon_s - dark_s, abs=edges * 1.0)

    # the coarse step sum takes each step's start sample for the whole step; between edges
    # the tumble power is constant, across an edge it is monotone, so each edge costs at
    # most one step of full power (a left sum of a monotone change of height P is within P dt)
    coarse_j = float(p.solar_w[0, :, nominal].sum() * p.step_s)
    # and the bound: at most one whole step of full power per edge
    assert abs(coarse_j - fine.solar_j[0]) <= edges * RAX_TUMBLE_W * p.step_s


def test_refuses_beyond_the_work_limit_and_bad_inputs():
    b = build(load_scenario(RAX), horizon_s=600.0)
    sched = Schedule.idle(b.problem, "hand", "heuristic")
    work = fine_work_samples(b)
    assert work == 600 * 1 * 5                          # 600 s at 1 s x 1 satellite x 5 modes
    with pytest.raises(InputError, match=r"600 s / 1 s x 1 x 5 = 3000 samples"):
        fine_replay(b, sched, max_samples=work - 1)
    with pytest.raises(InputError, match="step_s"):
        fine_replay(b, sched, step_s=7.0)
    with pytest.raises(InputError, match="maximum"):
        fine_replay(b, dataclasses.replace(sched, fidelity="maximum"))
