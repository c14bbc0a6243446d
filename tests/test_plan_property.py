"""Property test on small random problems: lp >= milp >= greedy when lp and milp must
end with at least greedy's replayed end energy (greedy's plan is then feasible for
both), every optimiser's plan replays with zero violations, and the replayed bits
equal the optimiser's own count.

Tolerances: the MILP stops at a relative gap of 1e-9 of its bound; 1e-6 relative
(plus 1 bit) covers HiGHS's feasibility tolerances in the scaled units.
"""
import numpy as np
from hypothesis import HealthCheck, given, settings, strategies as st

from swarmsched import ScheduleProblem, simulate, solve

REL = 1e-6


def random_problem(seed, S, T, G, K, exclusive_overlap):
    rng = np.random.default_rng(seed)
    M = 2 + K  # idle, process+collect, one mode per radio
    sun = rng.uniform(0, 8, (S, T)) * (rng.uniform(size=(S, T)) > 0.35)
    solar = np.repeat(sun[..., None], M, axis=2) * rng.uniform(0.8, 1.0, (S, 1, M))
    load = np.concatenate([np.full((S, 1), 1.0), np.full((S, 1), 2.0), 1.0 + rng.uniform(1, 4, (S, K))], axis=1)
    mr = np.zeros((S, M, K), bool)
    for k in range(K):
        mr[:, 2 + k, k] = True
    vis = (rng.uniform(size=(S, T, G)) > 0.55) * rng.uniform(0.2, 1.0, (S, T, G))
    if exclusive_overlap and S > 1:
        vis[1] = np.maximum(vis[1], vis[0])  # force overlaps at the stations
    alpha = rng.uniform(100, 2000, (S, T, G, K))
    alpha[:, :, :, :] *= rng.uniform(size=(1, 1, G, K)) > 0.2  # some stations lack a radio
    rates = [sorted(rng.choice([300.0, 800.0, 1500.0, 3000.0], size=2, replace=False).tolist())
             if rng.uniform() < 0.6 else [] for _ in range(K)]
    cap = rng.uniform(1500, 4000, S)
    return ScheduleProblem(
        step_s=60.0, solar_w=solar, load_w=load, mode_allowed=(rng.uniform(size=(S, T, M)) > 0.15) | (np.arange(M) == 0),
        mode_radio=mr, visible=vis, alpha_bpj=alpha, max_rate_bps=np.full((S, T, G, K), 3000.0),
        tx_power_w=rng.uniform(1, 3, (S, K)), battery_capacity_j=cap, battery_min_j=0.3 * cap,
        battery_initial_j=rng.uniform(0.5, 1.0, S) * cap, charge_efficiency=rng.uniform(0.8, 1.0, S),
        discharge_efficiency=rng.uniform(0.8, 1.0, S), rates_bps=rates,
        setup_energy_j=rng.uniform(0, 40, (S, K)) * (rng.uniform(size=(S, K)) > 0.5),
        eta=rng.uniform(0.6, 1.0, (S, T, G)), collect_bps=(rng.uniform(size=(S, T)) > 0.8) * 4000.0,
        mode_collects=np.tile(np.arange(M) == 1, (S, 1)), mode_processes=np.tile(np.arange(M) == 1, (S, 1)),
        processing_bps=2000.0, processing_j_per_bit=rng.uniform(0, 2e-3, S),
        raw_initial_bits=rng.uniform(0, 5e4, S), downlink_initial_bits=rng.uniform(0, 5e4, S),
        raw_capacity_bits=rng.uniform(5e4, 2e5, S), downlink_capacity_bits=rng.uniform(5e4, 2e5, S))


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10_000), S=st.integers(1, 2), T=st.integers(3, 14), G=st.integers(1, 2),
       K=st.integers(1, 2), fidelity=st.sampled_from(["topological", "actualized"]), overlap=st.booleans())
def test_lp_ge_milp_ge_greedy(seed, S, T, G, K, fidelity, overlap):
    p = random_problem(seed, S, T, G, K, overlap)
    g = solve(p, "greedy", fidelity=fidelity)
    tg = simulate(p, g)
    assert tg.violations == []
    end = tg.final_energy_j
    lp = solve(p, "lp", fidelity=fidelity, perpetual="off", end_energy_j=end)
    mi = solve(p, "milp", fidelity=fidelity, perpetual="off", end_energy_j=end, mip_gap=1e-9)
    assert lp.status == "optimal" and mi.status == "optimal", (lp.reason, mi.reason)
    tl, tm = simulate(p, lp), simulate(p, mi)
    assert tl.violations == [] and tm.violations == [], (tl.violations[:3], tm.violations[:3])
    for s, t in ((lp, tl), (mi, tm)):
        assert abs(t.downlinked_bits - s.objective_bits) <= REL * s.objective_bits + 1.0
        assert np.all(t.final_energy_j >= end - 1e-6 * p.battery_capacity_j - 1e-2)
    slack = REL * tl.downlinked_bits + 1.0
    assert tl.downlinked_bits >= tm.downlinked_bits - slack
    assert tm.downlinked_bits >= tg.downlinked_bits - slack
