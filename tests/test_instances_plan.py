"""The shipped instances through build -> solve -> simulate (issue 5, "Instances to ship").

References: seed 002 (Eq. 16 and Table 1 by hand, Fig. 5's shape, Sec. V-A's 2.2 ratio),
the refined access windows of the geometry (the optimum of an access-limited day), and the
replay itself (violations, exclusivity, perpetuity).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from swarmsched.cli.solve import bound_terms, compare_plans
from swarmsched.plan import Schedule, simulate, solve
from swarmsched.plan.build import build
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
    """The invariants of issue 5 on one built instance; returns the compare results."""
    p = bp.problem
    res = compare_plans(bp, fidelity, **kw)
    (g, tg, _), (l, tl, _), (m, tm, _), (mp, tmp, _) = (res[k] for k in ("greedy", "lp", "milp", "milp_perpetual"))
    for name, (s, tr, _) in res.items():
        if not s.has_plan:
            continue
        assert tr.violations == [], (name, tr.violations[:3])
        # the replay is the judge and agrees with the optimiser's own count (1e-6 relative, 1 bit floor)
        assert tr.downlinked_bits == pytest.approx(s.objective_bits, rel=1e-6, abs=1.0), name
    assert l.status == m.status == "optimal"
    # greedy's plan is feasible for lp and milp (same end energy): lp >= milp >= greedy; the
    # MILP incumbent is within its relative gap of an optimum that is >= greedy
    assert tl.downlinked_bits >= tm.downlinked_bits * (1 - 1e-9) - 1.0
    assert tm.downlinked_bits >= tg.downlinked_bits * (1 - MIP_GAP) - 1.0
    assert np.all(tl.final_energy_j >= tg.final_energy_j - _e_tol(p))
    assert np.all(tm.final_energy_j >= tg.final_energy_j - _e_tol(p))
    if mp.status == "optimal":
        assert np.all(tmp.final_energy_j >= p.battery_initial_j - _e_tol(p))
    else:
        # perpetuity impossible is a result: doing nothing (the most energy any plan keeps)
        # must itself end below the start, as the reason says
        assert mp.status == "infeasible" and "perpetuity impossible" in mp.reason
        idle = simulate(p, Schedule.idle(p, "idle", "optimal", fidelity=fidelity))
        assert np.any(idle.final_energy_j < p.battery_initial_j - _e_tol(p))
    return res


# --------------------------------------------------------------------------- RAX
@pytest.fixture(scope="module")
def rax():
    return _built("rax-1day.yaml")


def test_rax_1day_invariants_and_access_limited_optimum(rax):
    res = check_instance(rax)
    p, geo = rax.problem, rax.geometry
    # Independent figure: with 32 Mbit/s collected over Poker Flat and 11.1 kbit/s processing
    # (hours of it before any later pass), every pass after the first zone entry can be
    # filled at the station's fixed rate, and the battery allows it at f_dr = 1.  So the
    # optimum is sum(rate x window duration) over those windows, from the refined AOS/LOS.
    first = min(tp.entry_utc for tp in geo.target_passes)
    rate = {"ann-arbor": 9600.0, "sri": 115200.0}
    access_bits = sum(rate[w.station] * w.duration_s for w in geo.windows if w.aos_utc > first)
    # tolerance: 1e-6 relative (solver round-off) + 2 us of datetime rounding per window end
    assert res["lp"][1].downlinked_bits == pytest.approx(access_bits, rel=1e-6, abs=115200 * 4e-6 * len(geo.windows))
    assert res["milp"][1].downlinked_bits == pytest.approx(access_bits, rel=1e-6, abs=115200 * 4e-6 * len(geo.windows))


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


def test_rax_data_rate_sweep_shape_of_fig5():
    bits, end_soc = [], []
    for f in (0.5, 1.0, 2.0, 4.0):
        bp = _built("rax-1day.yaml", f_dr=f)
        s = solve(bp.problem, "lp", perpetual=False)
        tr = simulate(bp.problem, s)
        assert tr.violations == []
        bits.append(tr.downlinked_bits)
        end_soc.append(float(tr.soc[0, -1]))
    b = np.array(bits)
    # seed 002 Fig. 5: doubling from 0.5 to 1 (access-limited: exactly 2 here), then saturating
    # ("only an increase of just over 30 %" from 2 to 4: energy-limited)
    assert b[1] / b[0] == pytest.approx(2.0, rel=0.02)
    assert np.all(np.diff(b) >= -1.0)
    assert b[2] / b[1] < 2.0 and b[3] / b[2] < 1.35
    # the battery ends lower as f_dr grows (Fig. 5a: 100 / 100 / 92 / 84 %), at f_dr 4 on the floor
    assert np.all(np.diff(end_soc) <= 1e-6)
    assert end_soc[3] == pytest.approx(0.80191, abs=1e-6)


def test_rax_fdr4_optimum_beats_greedy_clearly():
    bp = _built("rax-1day-fdr4.yaml")
    res = check_instance(bp)
    g = res["greedy"][1].downlinked_bits
    m = res["milp"][1].downlinked_bits
    # energy-limited day: the optimum spends the battery on passes, not on processing first
    assert m >= 1.5 * g and m - g > 50e6


# --------------------------------------------------------------------------- CIRBE
def test_cirbe_invariants():
    check_instance(_built("cirbe.yaml"))


# --------------------------------------------------------------------------- SWARM-EX
def _exclusive(res, p):
    for name, (s, tr, _) in res.items():
        if not s.has_plan:
            continue
        share = np.minimum(np.clip(s.tx_time, 0, None), p.visible[..., None]).sum(axis=(0, 3))  # (T, G)
        assert share.max() <= 1 + 1e-6, name          # one satellite per station per instant
        assert not [v for v in tr.violations if v.kind == "station_shared"]


def test_swarmex_sci_actualized_exclusivity_6h():
    bp = _built("swarmex-sci.yaml", horizon_s=6 * 3600)
    p = bp.problem
    # the three spacecraft see Boulder together (59 km apart): exclusivity has to bite
    assert ((p.visible > 0).sum(axis=0) >= 2).sum() > 5
    res = check_instance(bp, "actualized", mip_gap=MIP_GAP)
    _exclusive(res, p)


@pytest.mark.slow
def test_swarmex_sci_actualized_seven_days(request):
    # ~5 min (two 7-day MILPs); this repo's default run does not deselect `slow`, so skip
    # unless it was asked for (pytest -m slow)
    if "slow" not in (request.config.option.markexpr or ""):
        pytest.skip("slow (~5 min): run with pytest -m slow")
    bp = _built("swarmex-sci.yaml")
    res = check_instance(bp, "actualized", mip_gap=MIP_GAP)
    _exclusive(res, bp.problem)
