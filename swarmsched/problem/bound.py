"""The upper bound on capacity, seed 002 Eq. 16.

    C_max = (eta_sol P_sol - P_op) T / (K_pr + 1 / alpha)

Energy balance over the horizon with perfect storage (Eq. 15) and the link active
(Eq. 9, r = alpha P_dl): every joule left after nominal operations goes either to
processing (K_pr per bit) or to transmitting (1/alpha per bit).  It ignores the
maximum rate, visibility and the battery limits, hence an upper bound.

From a `ScheduleProblem` (per satellite and radio):

* ``eta_sol P_sol - P_op`` is the best time-mean net power of a mode that keys no
  radio (the "idle" mode: mean solar minus load);
* the transmit power ``P_dl`` is how much less net power the best mode keying the
  radio has than that idle mode (the transmitter in its load);
* alpha is the bits per joule of transmit power at the link's rate cap,
  ``min(alpha P_tx, max rate) / P_dl``, taken at the best station for that radio
  (mean over the samples in view, the maximum model's constant path length).

The LP of the maximum model (`swarmsched.problem.fidelity.maximum_model`) equals this
exactly when processing needs no mode costlier than idle and neither the duty
cycles nor the processing rate bind (tested).
"""
from __future__ import annotations

import numpy as np

from swarmsched.problem.fidelity import maximum_model
from swarmsched.problem.problem import ScheduleProblem

__all__ = ["eq16_cmax_bits", "cmax_bits", "implied_net_power_w", "bound_terms", "link_bound_bits"]


def eq16_cmax_bits(net_power_w, horizon_s, k_pr_j_per_bit, alpha_bpj):
    """Seed 002 Eq. 16 [bit].

    Parameters
    ----------
    net_power_w : eta_sol P_sol - P_op [W] (time-mean power left after nominal ops)
    horizon_s : T [s]
    k_pr_j_per_bit : K_pr, processing energy per bit [J/bit]
    alpha_bpj : alpha = r / P_dl [bit/J]
    """
    net = np.asarray(net_power_w, float)
    alpha = np.asarray(alpha_bpj, float)
    with np.errstate(divide="ignore"):
        per_bit = np.asarray(k_pr_j_per_bit, float) + np.where(alpha > 0, 1.0 / np.where(alpha > 0, alpha, 1.0), np.inf)
    return np.where((net > 0) & np.isfinite(per_bit), net * horizon_s / per_bit, 0.0)


def implied_net_power_w(cmax_bits, horizon_s, k_pr_j_per_bit, alpha_bpj):
    """Invert Eq. 16: the eta_sol P_sol - P_op that gives ``cmax_bits`` [W]."""
    return np.asarray(cmax_bits, float) * (k_pr_j_per_bit + 1.0 / np.asarray(alpha_bpj, float)) / horizon_s


def cmax_bits(problem: ScheduleProblem) -> dict:
    """Eq. 16 from a problem: ``{"radios": {name: (S,) bits}, "horizon_s", "net_power_w" (S,),
    "alpha_bpj": {name: (S,)}}``.  A radio no station receives gets 0.
    """
    mp = maximum_model(problem)
    S, K = mp.n_sat, mp.n_radios
    net = mp.net_power_w[:, 0, :]                # (S, M) time-mean (the model is stationary)
    allowed = mp.mode_allowed[:, 0, :]
    keys_any = mp.mode_radio.any(axis=2)
    idle_net = np.where(allowed & ~keys_any, net, -np.inf).max(axis=1)   # (S,)
    idle_net = np.where(np.isfinite(idle_net), idle_net, np.where(allowed, net, -np.inf).max(axis=1))
    cap = mp.rate_cap_bps(with_eta=False)[:, 0]  # (S, G, K)
    out, alphas = {}, {}
    for k, name in enumerate(mp.radio_names):
        radio_net = np.where(allowed & mp.mode_radio[:, :, k], net, -np.inf).max(axis=1)  # (S,)
        p_dl = idle_net - radio_net
        rate = cap[:, :, k].max(axis=1)
        with np.errstate(divide="ignore", invalid="ignore"):
            alpha = np.where((p_dl > 0) & np.isfinite(radio_net), rate / np.where(p_dl > 0, p_dl, 1.0), 0.0)
        alpha = np.where(np.isfinite(radio_net) & (p_dl <= 0) & (rate > 0), np.inf, alpha)
        out[name] = eq16_cmax_bits(idle_net, mp.horizon_s, mp.processing_j_per_bit, alpha)
        alphas[name] = alpha
    return {"radios": out, "horizon_s": mp.horizon_s, "net_power_w": idle_net, "alpha_bpj": alphas}


def bound_terms(built) -> dict:
    """Eq. 16 per radio, with its terms (network capacity: summed over satellites, Eq. 1).

    * eta_sol P_sol: the horizon-mean array power in the nominal mode's attitude (the
      lowest-load mode keying no radio), from the geometry;
    * P_op: the nominal mode's load;
    * K_pr = processing_power_w / processing_rate_bps (per bit, as built);
    * alpha = rate / P_dl: the station's fixed rate (or the mean in-view link-budget
      rate) of the best station receiving the radio, over the transmitter's draw.
    """
    p = built.problem
    radios = {}
    per_sat = []
    for s, name in enumerate(p.satellite_names):
        m = p.mode_names.index(built.nominal_mode[s])
        p_sol = float(p.solar_w[s, :, m].mean())
        p_op = float(built.p_op_w[s])
        row = {"satellite": name, "nominal_mode": built.nominal_mode[s], "p_sol_w": p_sol, "p_op_w": p_op,
               "k_pr_j_per_bit": float(built.k_pr_j_per_bit[s]), "radios": {}}
        cap = p.rate_cap_bps(with_eta=False)[s]               # (T, G, K)
        vis = p.visible[s] > 0
        for k, rn in enumerate(p.radio_names):
            best = 0.0
            for g in range(p.n_stations):
                on = vis[:, g] & (cap[:, g, k] > 0)
                if on.any():
                    best = max(best, float(cap[on, g, k].mean()))
            p_dl = float(p.tx_power_w[s, k])
            alpha = best / p_dl if p_dl > 0 else 0.0
            c = float(eq16_cmax_bits(p_sol - p_op, p.horizon_s, built.k_pr_j_per_bit[s], alpha))
            row["radios"][rn] = {"rate_bps": best, "p_dl_w": p_dl, "alpha_bpj": alpha, "cmax_bits": c}
            radios[rn] = radios.get(rn, 0.0) + c
        per_sat.append(row)
    return {"radios": {k: {"cmax_bits": v} for k, v in radios.items()}, "horizon_s": float(p.horizon_s),
            "per_satellite": per_sat}


def _knapsack_bits(bits: np.ndarray, cost_j: np.ndarray, budget_j: float) -> float:
    """Most bits of items taken in fractions, each at most whole, for at most ``budget_j`` of cost."""
    free = cost_j <= 0
    total = float(bits[free].sum())
    bits, cost_j = bits[~free], cost_j[~free]
    order = np.argsort(-bits / cost_j)
    spent = np.cumsum(cost_j[order])
    whole = spent <= budget_j
    total += float(bits[order][whole].sum())
    k = int(whole.sum())
    if k < order.size:
        left = budget_j - (spent[k - 1] if k else 0.0)
        total += float(bits[order[k]] * max(left, 0.0) / cost_j[order[k]])
    return total


def link_bound_bits(problem: ScheduleProblem) -> float:
    """A bound on what any plan of ``problem`` downlinks [bit], known before any solve.

    Per satellite the lower of two bounds (apply :func:`~swarmsched.problem.fidelity.at_fidelity`
    first for a fidelity):

    * the links: per step and radio, the best station's rate cap (link efficiency included)
      for the part of the step it is in view (a radio sends to one station at a time);
    * the energy: each step flies the mode of best net power (array power less load) but
      for a share given to a mode that keys radios, which carries that step's link bits and
      costs the difference in net power; the shares are bought, best bits per joule first,
      with the energy of those best-power steps plus the whole usable battery (capacity
      less floor).

    Both ignore storage losses and the battery's top (every surplus joule is kept),
    processing, set-up and station sharing, so both only over-count.
    """
    p = problem
    dt = float(p.step_s)
    sent = (p.rate_cap_bps(with_eta=True) * np.asarray(p.visible, float)[..., None]).max(axis=2)  # (S, T, K) bit/s
    net = np.where(p.mode_allowed, p.solar_w - np.broadcast_to(p.load_stm_w, p.solar_w.shape), -np.inf)
    best = net.max(axis=2)                                                                     # (S, T) [W]
    mode_bits = dt * np.einsum("stk,smk->stm", sent, p.mode_radio.astype(float))               # (S, T, M)
    total = 0.0
    for s in range(p.n_sat):
        use = np.isfinite(net[s]) & (mode_bits[s] > 0) & np.isfinite(best[s])[:, None]
        cost = dt * (best[s][:, None] - net[s])
        budget = float(p.battery_capacity_j[s] - p.battery_min_j[s]) + dt * float(np.where(
            np.isfinite(best[s]), best[s], 0.0).sum())
        energy = _knapsack_bits(mode_bits[s][use], cost[use], max(budget, 0.0))
        total += min(energy, float(sent[s].sum() * dt))
    return total
