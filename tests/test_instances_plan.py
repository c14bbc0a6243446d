"""The shipped instances through build -> solve -> simulate.

References: seed 002 (Eq. 16 and Table 1 by hand, Fig. 5's shape, Sec. V-A's 2.2 ratio),
the refined access windows of the geometry (the optimum of an access-limited day), and the
replay itself (violations, exclusivity, perpetuity).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from swarmsched import simulate, solve
from swarmsched.judge.status import has_plan
from swarmsched.solvers.compare import bound_terms, compare_plans
from swarmsched.problem.build import build
from swarmsched.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]
INST = ROOT / "instances"
MIP_GAP = 1e-4          # solve()'s default relative gap


def _built(name, **kw):
    return build(load_scenario(INST / name), **kw)


def _e_tol(p):
    # simulate's own tolerance on energy bounds: 1e-6 of capacity + 10 mJ (simulate.REL_TOL)
    return 1e-6 * p.battery_capacity_j + 1e-2


def check_instance(bp, fidelity="topological", **kw):
    """The invariants every plan of one built instance must hold; returns the rows by name.

    Every plan replays with zero violations and its replayed bits equal the optimiser's
    own count; the heuristics' plans are feasible for the LP and the MILP (same start,
    end energy >= the heuristics' lowest), so lp >= milp >= every heuristic; the cyclic
    rows end with at least their chosen start; lp_cyclic >= milp_cyclic.
    """
    p = bp.problem
    rows = {r.name: r for r in compare_plans(p, fidelity, **kw)}
    for name, r in rows.items():
        s, tr = r.schedule, r.trace
        if not has_plan(s):
            continue
        assert tr.violations == [], (name, [str(v) for v in tr.violations[:3]])
        assert s.status in ("optimal", "heuristic"), (name, s.status)
        # the replay is the judge and agrees with the optimiser's own count (1e-6 relative, 1 bit floor)
        assert tr.downlinked_bits == pytest.approx(s.objective_bits, rel=1e-6, abs=1.0), name
    heur = [r for r in rows.values() if r.kind == "heuristic"]
    best = max(r.trace.downlinked_bits for r in heur)
    # the heuristics' end energy as the planners count it (compare_plans' end condition)
    low_end = np.min([simulate(p.planning_view(), r.schedule).final_energy_j for r in heur], axis=0)
    lp, milp = rows["lp"].trace, rows["milp"].trace
    assert rows["lp"].schedule.status == rows["milp"].schedule.status == "optimal"
    assert lp.downlinked_bits >= milp.downlinked_bits * (1 - 1e-9) - 1.0
    # the MILP starts from the best heuristic: never below it (its incumbent keeps the start)
    assert milp.downlinked_bits >= best * (1 - 1e-9) - 1.0
    for t in (lp, milp):
        assert np.all(t.final_energy_j >= low_end - _e_tol(p))
        assert np.allclose(t.energy_j[:, 0], p.battery_initial_j)
    lc, mc = rows["lp_cyclic"], rows["milp_cyclic"]
    if mc.schedule.status == "optimal":
        assert lc.trace.downlinked_bits >= mc.trace.downlinked_bits * (1 - 1e-9) - 1.0
        for t in (lc.trace, mc.trace):
            assert np.all(t.final_energy_j >= t.energy_j[:, 0] - _e_tol(p))
            assert np.all(t.downlink_buffer_bits[:, -1] >= t.downlink_buffer_bits[:, 0] - 1.0)
            assert np.all(t.raw_bits[:, -1] >= t.raw_bits[:, 0] - 1.0)
    else:
        # a cyclic plan impossible is a result: doing nothing from the least start that keeps
        # the floor must itself end below that start, as the reason says
        assert mc.schedule.status == "infeasible" and "impossible" in mc.schedule.reason
    return rows


# --------------------------------------------------------------------------- RAX
#: seed 002 Sec. IV-C: fixed rates of the two stations (f_dr = 1)
RAX_RATE_BPS = {"ann-arbor": 9600.0, "sri": 115200.0}


def access_bits(geo, rate_bps, f_dr=1.0):
    """Hand figure from the refined AOS/LOS alone: after the first zone entry (D_0 = 0, seed
    002 Sec. III), the spacecraft sends at the fastest station in view (one radio at a time:
    RAX has one downlink mode per radio).  Integral of max(rate in view) dt [bit]."""
    first = min(tp.entry_utc for tp in geo.target_passes)
    t0 = geo.grid.start_utc
    iv = [(max((w.aos_utc - t0).total_seconds(), (first - t0).total_seconds()),
           (w.los_utc - t0).total_seconds(), rate_bps[w.station] * f_dr) for w in geo.windows]
    iv = [x for x in iv if x[1] > x[0]]
    edges = sorted({e for a, b, _ in iv for e in (a, b)})
    total = 0.0
    for a, b in zip(edges[:-1], edges[1:]):
        mid = 0.5 * (a + b)
        r = max([r for lo, hi, r in iv if lo <= mid < hi], default=0.0)
        total += r * (b - a)
    return total


@pytest.fixture(scope="module")
def rax(rax_day):
    return rax_day


@pytest.fixture(scope="module")
def rax_fdr(rax):
    """f_dr 0.5 / 1 / 2 / 4 (seed 002 Fig. 5) on rax-1day's geometry: greedy, then lp and
    milp ending with greedy's end energy; (schedule, trace) per method."""
    sc = rax.scenario
    out = {}
    for f in (0.5, 1.0, 2.0, 4.0):
        bp = build(sc, rax.geometry, f_dr=f)
        p = bp.problem
        g = solve(p, "greedy")
        tg = simulate(p, g)
        m = solve(p, "milp", perpetual="off", end_energy_j=tg.final_energy_j)
        out[f] = {"problem": p, "greedy": (g, tg), "milp": (m, simulate(p, m))}
    return out


# tolerance of the access figure: 1e-6 relative (solver round-off) + 2 us of datetime rounding
# per window end at the fastest rate
def _access_tol(geo):
    return 115200 * 4e-6 * len(geo.windows)


def test_rax_1day_invariants_and_access_limited_optimum(rax):
    res = check_instance(rax)
    geo = rax.geometry
    # Independent figure: with 32 Mbit/s collected over Poker Flat, 11.1 kbit/s processing and
    # (on this orbit) 5.5 W day-mean array power, every pass after the first zone entry can be
    # filled at the station's fixed rate at f_dr = 1: the optimum is the hand figure above.
    hand = access_bits(geo, RAX_RATE_BPS)
    for name in ("greedy", "lp", "milp"):
        assert res[name].trace.downlinked_bits == pytest.approx(hand, rel=1e-6, abs=_access_tol(geo)), name
    # the day of seed 002 Sec. V-A: four S-band passes (SRI), two full UHF passes (Ann Arbor,
    # culminating above 45 deg; the others graze the 10 deg mask), several zone crossings
    sri = [w for w in geo.windows if w.station == "sri"]
    full_uhf = [w for w in geo.windows if w.station == "ann-arbor" and w.max_elevation_deg > 45]
    assert len(sri) == 4 and len(full_uhf) == 2 and len(geo.target_passes) >= 4


def test_rax_1day_greedy_against_hand_figures(rax):
    p = rax.problem
    g = solve(p, "greedy")
    tr = simulate(p, g)
    assert tr.violations == []
    assert g.status == "heuristic" and g.bound_bits is None
    # 1. replayed bits = sum over the passes of rate x time actually transmitted (the plan's own
    #    tx_time, the stations' fixed rates of seed 002 Sec. IV-C, efficiency 1 at topological)
    rate = np.array([RAX_RATE_BPS[n] for n in p.station_names])
    sent = (g.tx_time.sum(axis=3) * rate[None, None, :]).sum() * p.step_s
    assert tr.downlinked_bits == pytest.approx(sent, rel=1e-9)
    # 2. greedy fills every pass after the first zone entry at f_dr = 1 (energy and processing
    #    keep up), so it reaches the access figure, like the optimum.  Seed 002 says "just over
    #    300 Mbit": our orbit (not given by the paper) offers only ~182 Mbit of link time after
    #    the first crossing (three S-band passes of 401-558 s); see instances/rax-1day.yaml.
    assert tr.downlinked_bits == pytest.approx(access_bits(rax.geometry, RAX_RATE_BPS), rel=1e-6,
                                               abs=_access_tol(rax.geometry))
    # 3. Fig. 3a: the battery dips after collection and processing but stays above the floor
    assert tr.soc.min() > p.battery_min_j[0] / p.battery_capacity_j[0]


def test_rax_bound_ratio_seed002(rax):
    b = bound_terms(rax)
    uhf, sband = b["radios"]["uhf"]["cmax_bits"], b["radios"]["sband"]["cmax_bits"]
    # Eq. 16 ratio from Table 1 by hand: (K_pr + P_dl/9600) / (K_pr + P_dl/115200)
    kpr = 2.5 / 11100
    hand = (kpr + 3.2 / 9600) / (kpr + 3.2 / 115200)
    assert sband / uhf == pytest.approx(hand, rel=1e-9)
    # seed 002 Sec. V-A: 670 / 303 Mbit/day ("a factor of only 2.2"); the printed figures are
    # rounded to 1 Mbit: 0.5 % covers it
    assert sband / uhf == pytest.approx(670 / 303, rel=5e-3)
    assert b["horizon_s"] == 86400.0
    # the orbit plane was chosen for Eq. 16's day-mean power (5.43 W): the absolute bounds are
    # the paper's within 3 % (303 and 670 Mbit/day)
    assert uhf == pytest.approx(303e6, rel=0.03) and sband == pytest.approx(670e6, rel=0.03)


def test_rax_maximum_fidelity_lp_equals_eq16(rax):
    s = solve(rax.problem, "lp", fidelity="maximum")
    tr = simulate(rax.problem, s)
    assert tr.violations == []
    # both radios always in view: the optimum takes the S-band (larger alpha); Eq. 16 by hand:
    # (P_sol - P_op) T / (K_pr + P_dl / r) with P_sol the horizon-mean array power
    p = rax.problem
    p_sol = p.solar_w[0, :, p.mode_names.index("nominal")].mean()
    hand = (p_sol - 3.47) * 86400 / (2.5 / 11100 + 3.2 / 115200)
    assert tr.downlinked_bits == pytest.approx(hand, rel=1e-6)
    assert tr.downlinked_bits == pytest.approx(bound_terms(rax)["radios"]["sband"]["cmax_bits"], rel=1e-6)


def test_rax_data_rate_sweep_shape_of_fig5(rax, rax_fdr):
    """Seed 002 Fig. 5 / Sec. V-B-2: 150, 300, 600, ~800 Mbit; battery ending 100, 100, 92, 84 %."""
    fs = (0.5, 1.0, 2.0, 4.0)
    for f in fs:
        for name in ("greedy", "milp"):
            assert rax_fdr[f][name][1].violations == [], (f, name)
    g = np.array([rax_fdr[f]["greedy"][1].downlinked_bits for f in fs])
    m = np.array([rax_fdr[f]["milp"][1].downlinked_bits for f in fs])
    g_end = np.array([rax_fdr[f]["greedy"][1].soc[0, -1] for f in fs])
    m_end = np.array([rax_fdr[f]["milp"][1].soc[0, -1] for f in fs])
    # optimum >= greedy (greedy's plan is feasible for it), within the MILP gap
    assert np.all(m >= g * (1 - MIP_GAP) - 1.0)
    # 0.5 -> 1: "approximately doubles" - access-limited, the rate doubles: exactly 2 here for
    # both (hand figure above, 1e-6 + datetime rounding)
    hand = access_bits(rax.geometry, RAX_RATE_BPS)
    for b in (g, m):
        assert b[0] == pytest.approx(0.5 * hand, rel=1e-6, abs=_access_tol(rax.geometry))
        assert b[1] == pytest.approx(hand, rel=1e-6, abs=_access_tol(rax.geometry))
    # 1 -> 2: "doubles again" (600 Mbit): both still fill every pass (x 2 exactly); greedy
    # processes continuously, keeping the energy of the coming passes' downlinks
    for b in (g, m):
        assert b[2] == pytest.approx(2 * hand, rel=1e-6, abs=2 * _access_tol(rax.geometry))
    # 2 -> 4: "only an increase of just over 30 %" (energy-limited): 1.33; the optimum within
    # 1.2 .. 1.5; greedy, which fills the f_dr 2 passes completely, gains less (ours 1.17)
    assert 1.1 <= g[3] / g[2] <= 1.5 and 1.2 <= m[3] / m[2] <= 1.5
    # Fig. 5a end of day (paper 100, 100, 92, 84 %): greedy processes continuously down to
    # the eclipse reserve (seed 002 Sec. IV-A), so it ends near that
    # reserve at every f_dr (ours 83-84 %); f_dr 4 matches the paper's 84 % within 3 points
    floor = rax.problem.battery_min_j[0] / rax.problem.battery_capacity_j[0]
    assert np.all(g_end > floor)
    assert g_end[3] == pytest.approx(0.84, abs=0.03)
    # the optimum ends with at least greedy's energy (compare's rule), 1e-6 of capacity
    assert np.all(m_end >= g_end - 1e-6)


def test_rax_fdr4_optimum_beats_greedy_clearly():
    bp = _built("rax-1day-fdr4.yaml")
    res = check_instance(bp)
    g = res["greedy"].trace.downlinked_bits
    m = res["milp"].trace.downlinked_bits
    # energy-limited day: greedy spends energy on UHF passes and processing for the next pass
    # only; the optimum processes early and keeps the energy for the S-band passes
    # (measured: 423 vs 517 Mbit, +22 %)
    assert m >= 1.15 * g and m - g > 50e6
    # the instance equals rax-1day at f_dr = 4 (radio_overrides on both radios)
    assert bp.f_dr == {"uhf": 4.0, "sband": 4.0}


# --------------------------------------------------------------------------- CIRBE
def test_cirbe_invariants():
    check_instance(_built("cirbe.yaml"))


# --------------------------------------------------------------------------- SWARM-EX
def _exclusive(res, p):
    for name, r in res.items():
        s, tr = r.schedule, r.trace
        if not has_plan(s):
            continue
        share = np.minimum(np.clip(s.tx_time, 0, None), p.visible[..., None]).sum(axis=(0, 3))  # (T, G)
        assert share.max() <= 1 + 1e-6, name          # one satellite per station per instant
        assert not [v for v in tr.violations if v.kind == "station_shared"]


@pytest.mark.slow
def test_swarmex_sci_actualized_exclusivity_6h():
    bp = _built("swarmex-sci.yaml", horizon_s=6 * 3600)
    p = bp.problem
    # the three spacecraft see Boulder together (59 km apart): exclusivity has to bite
    assert ((p.visible > 0).sum(axis=0) >= 2).sum() > 5
    res = check_instance(bp, "actualized", mip_gap=MIP_GAP)
    _exclusive(res, p)


@pytest.mark.slow
def test_swarmex_sci_actualized_seven_days():
    # ~5 min (two 7-day MILPs)
    bp = _built("swarmex-sci.yaml")
    res = check_instance(bp, "actualized", mip_gap=MIP_GAP)
    _exclusive(res, bp.problem)
