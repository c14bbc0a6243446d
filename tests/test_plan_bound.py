"""Seed 002 Eq. 16 and the maximum model.

The RAX figures come from seed 002 Sec. V-A and Appendix A: UHF 9600 bit/s and
S-band 115.2 kbit/s, both at P_dl = 3.2 W; K_pr = 2.5 W / 11.1 kbit/s; C_max 303 vs
670 Mbit/day (ratio "only 2.2").  The paper does not print eta_sol P_sol - P_op; we
infer it from the UHF figure and check the S-band one against the paper.
"""
import numpy as np
import pytest

from swarmsched import ScheduleProblem, cmax_bits, simulate, solve
from swarmsched.solvers import eq16_cmax_bits, implied_net_power_w

DAY_S = 86400.0
K_PR = 2.5 / 11100.0                   # J/bit (Appendix A: P_pr / R_pr)
A_UHF, A_S = 9600.0 / 3.2, 115200.0 / 3.2


def test_eq16_reproduces_rax_figures():
    net = implied_net_power_w(303e6, DAY_S, K_PR, A_UHF)
    assert net == pytest.approx(1.96, abs=0.005)           # Eq. 16 solved for the net power: 1.96 W
    uhf, sband = eq16_cmax_bits(net, DAY_S, K_PR, [A_UHF, A_S])
    assert uhf == pytest.approx(303e6, rel=1e-12)
    # paper: 670 Mbit (rounded); Eq. 16 gives 668.9: within the paper's 3 digits +- 0.2 %
    assert sband == pytest.approx(670e6, rel=2e-3)
    assert sband / uhf == pytest.approx(2.2, abs=0.01)     # "a factor of only 2.2"


def rax_like(n_steps=1440, step_s=60.0, radios=("uhf", "sband")):
    """A RAX-shaped problem: modes idle / uhf / sband / process, P_op 3.47 W, P_dl 3.2 W."""
    T = n_steps
    t = np.arange(T) * step_s
    sun = (np.sin(2 * np.pi * t / 5800.0) > -0.3).astype(float)
    solar = np.repeat((8.0 * sun)[None, :, None], 4, axis=2)
    mr = np.zeros((1, 4, 2), bool)
    mr[0, 1, 0] = True
    mr[0, 2, 1] = True
    vis = np.zeros((1, T, 2))
    vis[0, 100:110, 0] = 1.0
    vis[0, 500:510, 1] = 1.0
    alpha = np.zeros((1, T, 2, 2))
    maxr = np.zeros((1, T, 2, 2))
    if "uhf" in radios:
        alpha[0, :, 0, 0], maxr[0, :, 0, 0] = A_UHF, 9600.0
    if "sband" in radios:
        alpha[0, :, 1, 1], maxr[0, :, 1, 1] = A_S, 115200.0
    return ScheduleProblem(
        step_s=step_s, solar_w=solar, load_w=[[3.47, 3.47 + 3.2, 3.47 + 3.2, 3.47]],
        mode_allowed=np.ones((1, T, 4), bool), mode_radio=mr, visible=vis, alpha_bpj=alpha,
        max_rate_bps=maxr, tx_power_w=[[3.2, 3.2]], battery_capacity_j=1e5, battery_min_j=2e4,
        battery_initial_j=1e5, charge_efficiency=0.8, discharge_efficiency=0.8,
        mode_processes=[[True, False, False, True]], processing_bps=11100.0, processing_j_per_bit=K_PR,
        radio_names=["uhf", "sband"], mode_names=["idle", "uhf", "sband", "process"])


@pytest.mark.parametrize("radios", [("uhf",), ("sband",), ("uhf", "sband")])
def test_maximum_model_lp_equals_eq16(radios):
    p = rax_like(radios=radios)
    b = cmax_bits(p)
    # the bound from the problem's own numbers, by hand: mean solar - P_op, alpha = r / P_dl
    net = 8.0 * np.mean(np.sin(2 * np.pi * np.arange(1440) * 60.0 / 5800.0) > -0.3) - 3.47
    assert b["net_power_w"][0] == pytest.approx(net, rel=1e-12)
    for name, alpha in (("uhf", A_UHF), ("sband", A_S)):
        expect = eq16_cmax_bits(net, DAY_S, K_PR, alpha) if name in radios else 0.0
        assert b["radios"][name][0] == pytest.approx(expect, rel=1e-12)
    s = solve(p, "lp", fidelity="maximum")
    best = max(b["radios"][r][0] for r in radios)
    assert s.status == "optimal"
    assert s.objective_bits == pytest.approx(best, rel=1e-6)
    tr = simulate(p, s)
    assert tr.violations == []
    assert tr.downlinked_bits == pytest.approx(best, rel=1e-6)


def test_topological_is_below_maximum():
    # started full, the battery cannot end full in eclipse (perpetuity from the start);
    # the cyclic plan chooses its start and is feasible
    p = rax_like().copy(battery_initial_j=8e4, raw_initial_bits=1e9)
    assert solve(rax_like(), "lp", perpetual="from-start").status == "infeasible"
    assert solve(rax_like(), "lp", perpetual="cyclic").status == "optimal"
    top = solve(p, "lp", fidelity="topological", perpetual="from-start")
    assert top.status == "optimal"
    assert top.objective_bits <= max(v[0] for v in cmax_bits(p)["radios"].values())
    assert simulate(p, top).violations == []


def test_link_bound_is_the_hand_optimum_where_energy_binds():
    """No sunlight, 200 J stored, idle 1 W, the radio 2 W more at 1000 bit/s, two 60 s steps in
    view.  By hand: idling costs 120 J, the 80 J left buy 40 s of transmit: 40 kbit, which is
    also the LP's optimum."""
    from swarmsched import solve
    from swarmsched.problem.bound import link_bound_bits
    from swarmsched.problem.problem import ScheduleProblem

    p = ScheduleProblem.tiny([0.0, 0.0], [1.0, 1.0], idle_load_w=1.0, tx_power_w=2.0, rate_bps=1000.0,
                             capacity_j=200.0, min_j=0.0, initial_j=200.0)
    assert link_bound_bits(p) == pytest.approx(40e3, rel=1e-12)
    assert solve(p, "lp", perpetual="off").objective_bits == pytest.approx(40e3, rel=1e-6)


def test_link_bound_counts_every_satellite_s_links_where_energy_is_spare(two_satellites_one_station):
    """Energy to spare: 2 steps x 60 s at 1000 and at 2000 bit/s = 360 kbit, above the shared
    station's hand optimum of 240 kbit."""
    from swarmsched.problem.bound import link_bound_bits

    assert link_bound_bits(two_satellites_one_station) == pytest.approx(360e3, rel=1e-12)
