"""Why a problem is infeasible, from its energy budget.

Collecting, processing and downlinking are all optional, so a problem is feasible
exactly when doing nothing - sitting in the allowed mode with the highest net power
(solar minus load) at every step - keeps the battery at or above its floor and ends
with the required energy: that trajectory is the most energy any plan can have at
every step (the battery update is monotone in the net energy).  Buffers start
within their capacities (checked too).  So this check is both necessary and
sufficient, and its numbers are the reason we report.
"""
from __future__ import annotations

import numpy as np

from swarmsched.constants import J_PER_WH
from swarmsched.plan.problem import ScheduleProblem

__all__ = ["max_energy_trajectory", "infeasibility_reason"]


def max_energy_trajectory(problem: ScheduleProblem) -> tuple[np.ndarray, np.ndarray]:
    """Battery energy (S, T+1) [J] when every step is spent in the best-net allowed mode.

    Returns (energy_j, best_mode (S, T)).  The floor is not applied (so a deficit shows).
    """
    p = problem
    net = np.where(p.mode_allowed, p.net_power_w, -np.inf)
    best = np.argmax(net, axis=2)
    net_j = np.take_along_axis(net, best[..., None], axis=2)[..., 0] * p.step_s
    S, T = net_j.shape
    E = np.empty((S, T + 1))
    for s in range(S):
        e = float(p.battery_initial_j[s])
        cap = float(p.battery_capacity_j[s])
        ec, ed = float(p.charge_efficiency[s]), float(p.discharge_efficiency[s])
        E[s, 0] = e
        row = net_j[s].tolist()
        for t in range(T):
            n = row[t]
            e = min(cap, e + (ec * n if n >= 0 else n / ed))
            E[s, t + 1] = e
    return E, best


def infeasibility_reason(problem: ScheduleProblem, end_energy_j=None, tol_j: float = 1e-6) -> str | None:
    """A one-line reason the problem is infeasible, or None if it is feasible.

    Parameters
    ----------
    end_energy_j : (S,) or scalar or None: energy each battery must end with [J]
        (perpetuity: the initial energy).
    tol_j : slack [J] before a shortfall counts
    """
    p = problem
    reasons = []
    for s, name in enumerate(p.satellite_names):
        if p.raw_initial_bits[s] > p.raw_capacity_bits[s]:
            reasons.append(f"{name}: initial raw data {p.raw_initial_bits[s]:.6g} bit exceed the raw buffer "
                           f"({p.raw_capacity_bits[s]:.6g} bit)")
        if p.downlink_initial_bits[s] > p.downlink_capacity_bits[s]:
            reasons.append(f"{name}: initial downlink data {p.downlink_initial_bits[s]:.6g} bit exceed the "
                           f"downlink buffer ({p.downlink_capacity_bits[s]:.6g} bit)")
        if p.battery_initial_j[s] < p.battery_min_j[s] - tol_j:
            reasons.append(f"{name}: the battery starts at {p.battery_initial_j[s] / J_PER_WH:.1f} Wh, below its "
                           f"floor of {p.battery_min_j[s] / J_PER_WH:.1f} Wh")
    if reasons:
        return "; ".join(reasons)
    E, best = max_energy_trajectory(p)
    tol = tol_j + 1e-9 * p.battery_capacity_j
    for s, name in enumerate(p.satellite_names):
        low = E[s, 1:] - p.battery_min_j[s]
        if (low < -tol[s]).any():
            t = int(np.argmin(low))
            reasons.append(
                f"battery floor impossible for {name}: even the mode with the most net power at every step leaves the battery "
                f"{-low[t] / J_PER_WH:.1f} Wh below its floor of {p.battery_min_j[s] / J_PER_WH:.1f} Wh "
                f"at step {t + 1} ({(t + 1) * p.step_s:.0f} s)")
    if end_energy_j is not None and not reasons:
        need = np.broadcast_to(np.asarray(end_energy_j, float), (p.n_sat,))
        for s, name in enumerate(p.satellite_names):
            short = need[s] - E[s, -1]
            if short > tol[s]:
                perpetual = abs(need[s] - p.battery_initial_j[s]) <= tol[s]
                what = "perpetuity impossible" if perpetual else "required end energy impossible"
                loses = p.battery_initial_j[s] - E[s, -1]
                if perpetual:
                    reasons.append(f"{what} for {name}: even the mode with the most net power at every step loses {loses / J_PER_WH:.1f} Wh "
                                   f"over the horizon")
                else:
                    reasons.append(f"{what} for {name}: even the mode with the most net power at every step ends with "
                                   f"{E[s, -1] / J_PER_WH:.1f} Wh, {short / J_PER_WH:.1f} Wh short of "
                                   f"{need[s] / J_PER_WH:.1f} Wh")
    return "; ".join(reasons) if reasons else None
