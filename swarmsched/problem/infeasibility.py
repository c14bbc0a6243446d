"""Why a problem is infeasible, from its energy budget.

Collecting, processing and downlinking are all optional, so a problem is feasible
exactly when doing nothing - sitting for the whole step in the allowed mode with the
highest net power (solar minus load) - keeps the battery at or above its floor and
ends with the required energy: by the energy law (:mod:`swarmsched.power.battery`) a
mix of modes keeps no more energy than its best mode alone (each slice's stored change
is its share of that mode's), and the battery update is monotone, so that trajectory
is the most energy any plan can have at every step.  With cyclic perpetuity the start
energy is free: the least start that keeps the floor is found backwards, and the
horizon must end with at least it.  This check is both necessary and sufficient, and
its numbers are the reason we report.
"""
from __future__ import annotations

import numpy as np

from swarmsched.constants import J_PER_WH
from swarmsched.power.battery import replay_energy, slice_changes_j
from swarmsched.problem.problem import ScheduleProblem

__all__ = ["max_energy_trajectory", "idle_reserve_j", "least_start_energy", "infeasibility_reason"]


def _best_changes(p: ScheduleProblem):
    """(draw_j, gain_j, best mode) per (S, T) for a whole step in the best-net mode."""
    net = np.where(p.mode_allowed, p.net_power_w, -np.inf)
    best = np.argmax(net, axis=2)
    net_j = np.take_along_axis(net, best[..., None], axis=2) * p.step_s      # (S, T, 1)
    draw, gain = slice_changes_j(net_j, charge_efficiency=p.charge_efficiency[:, None],
                                 discharge_efficiency=p.discharge_efficiency[:, None])
    return draw, gain, best


def max_energy_trajectory(problem: ScheduleProblem, initial_j=None):
    """``(energy_j (S, T+1), lowest_j (S, T), best_mode (S, T))`` doing nothing from
    ``initial_j`` (default the problem's); the floor is not applied (a deficit shows)."""
    p = problem
    draw, gain, best = _best_changes(p)
    e0 = p.battery_initial_j if initial_j is None else initial_j
    rep = replay_energy(e0, draw, gain, p.battery_capacity_j, -np.inf,
                        charge_efficiency=p.charge_efficiency, discharge_efficiency=p.discharge_efficiency)
    return rep.energy_j, rep.lowest_j, best


def idle_reserve_j(problem: ScheduleProblem, end_j=None) -> np.ndarray:
    """(S, T+1) [J]: the least energy at each step boundary from which doing nothing (the
    best-net mode for the whole step) keeps the battery at or above its floor, inside steps
    included, to the end of the horizon, and ends it with at least ``end_j`` ((S,) or
    scalar [J], default the floor); may exceed the capacity: then nothing does."""
    p = problem
    draw, gain, _ = _best_changes(p)
    change = draw + gain
    S, T = draw.shape
    out = np.empty((S, T + 1))
    need = np.array(p.battery_min_j, float)
    if end_j is not None:
        need = np.maximum(need, np.broadcast_to(np.asarray(end_j, float), (S,)))
    out[:, T] = need
    for t in range(T - 1, -1, -1):
        need = np.maximum(p.battery_min_j - draw[:, t], need - change[:, t])
        out[:, t] = need
    return out


def least_start_energy(problem: ScheduleProblem) -> np.ndarray:
    """(S,) [J]: the least start energy from which doing nothing keeps the floor through
    the horizon (may exceed the capacity: then no start does)."""
    return idle_reserve_j(problem)[:, 0]


def _buffer_reasons(p: ScheduleProblem, tol_j: float) -> list[str]:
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
    return reasons


def infeasibility_reason(problem: ScheduleProblem, end_energy_j=None, tol_j: float = 1e-6, *,
                         perpetual: str = "off") -> str | None:
    """A one-line reason the problem is infeasible, or None if it is feasible.

    Parameters
    ----------
    end_energy_j : (S,) or scalar or None: energy each battery must end with [J]
    perpetual : cyclic | from-start | off (:data:`swarmsched.program.families.PERPETUAL`)
    tol_j : slack [J] before a shortfall counts
    """
    p = problem
    reasons = _buffer_reasons(p, tol_j)
    if reasons:
        return "; ".join(reasons)
    tol = tol_j + 1e-9 * p.battery_capacity_j
    free = (perpetual == "cyclic") & ~p.fix_initial_energy
    least = least_start_energy(p)
    e0 = np.where(free, np.minimum(np.maximum(least, p.battery_min_j), p.battery_capacity_j), p.battery_initial_j)
    E, lowest, _ = max_energy_trajectory(p, e0)
    for s, name in enumerate(p.satellite_names):
        low = lowest[s] - p.battery_min_j[s]
        if (low < -tol[s]).any():
            t = int(np.argmin(low))
            start = "from any start energy" if free[s] else "from its start energy"
            reasons.append(
                f"battery floor impossible for {name}: even the mode with the most net power at every step, "
                f"{start}, leaves the battery {-low[t] / J_PER_WH:.1f} Wh below its floor of "
                f"{p.battery_min_j[s] / J_PER_WH:.1f} Wh in step {t} ({t * p.step_s:.0f} s)")
    if reasons:
        return "; ".join(reasons)
    need = np.zeros(p.n_sat) - np.inf
    if perpetual in ("cyclic", "from-start"):
        need = e0.copy()
    if end_energy_j is not None:
        need = np.maximum(need, np.broadcast_to(np.asarray(end_energy_j, float), (p.n_sat,)))
    for s, name in enumerate(p.satellite_names):
        short = need[s] - E[s, -1]
        if short > tol[s]:
            if perpetual in ("cyclic", "from-start") and need[s] == e0[s]:
                reasons.append(f"perpetuity impossible for {name}: even the mode with the most net power at every "
                               f"step loses {(e0[s] - E[s, -1]) / J_PER_WH:.1f} Wh over the horizon")
            else:
                reasons.append(f"required end energy impossible for {name}: even the mode with the most net power at "
                               f"every step ends with {E[s, -1] / J_PER_WH:.1f} Wh, {short / J_PER_WH:.1f} Wh short of "
                               f"{need[s] / J_PER_WH:.1f} Wh")
    return "; ".join(reasons) if reasons else None
