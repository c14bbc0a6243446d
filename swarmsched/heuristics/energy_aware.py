"""The energy-aware heuristic: the greedy loop with a pass policy.

Rank the coming passes by the energy each delivered bit costs (the downlink mode's extra
draw over idling per bit, plus the processing energy of the bit), key a radio only on
passes within :data:`COST_RATIO` of the cheapest pass of the coming day unless the battery
is nearly full (the energy goes to the good passes instead), and process only what the
good passes of the coming day can carry (surplus sun always processes).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from swarmsched.heuristics.greedy import Greedy, keying_extra_w
from swarmsched.problem.problem import ScheduleProblem
from swarmsched.problem.schedule import Schedule

__all__ = ["energy_aware", "COST_RATIO", "LOOKAHEAD_S", "FULL_SOC"]

#: A pass is worth keying a radio for when each bit costs at most this multiple of the
#: cheapest pass of the coming :data:`LOOKAHEAD_S` (operator's rule of thumb: a UHF bit
#: that costs twice an S-band bit waits for the S-band pass).
COST_RATIO = 1.5
#: How far ahead the energy-aware heuristic ranks passes [s].
LOOKAHEAD_S = 86400.0
#: Above this state of charge energy would be curtailed soon: every pass is worth it.
FULL_SOC = 0.98


@dataclass
class _PassCost:
    """Per pass (of the greedy's pass list) and radio: the energy per delivered bit and
    the bits the whole pass carries."""

    cost_j_per_bit: np.ndarray   # (P, K), inf where the radio cannot use the pass
    bits: np.ndarray             # (P, K)


def _pass_costs(g: Greedy) -> _PassCost:
    p = g.p
    P, K = len(g.passes), p.n_radios
    cost = np.full((P, K), np.inf)
    bits = np.zeros((P, K))
    extra = keying_extra_w(p)
    keys = p.mode_radio.any(axis=1)                                   # (S, K) some mode keys k
    for i in range(P):
        s, gg, a, b = g.passes.satellite[i], g.passes.station[i], g.passes.start[i], g.passes.stop[i]
        for k in range(K):
            if not keys[s, k]:
                continue
            extra_w = extra[s, a:b, k]
            rate = g.cap[s, a:b, gg, k] * g.support[s, a:b, gg, k] * p.eta[s, a:b, gg]
            vis_s = p.visible[s, a:b, gg] * p.step_s
            nb = float((rate * vis_s).sum())
            if nb <= 0:
                continue
            e = float((extra_w * vis_s).sum()) / p.discharge_efficiency[s] + p.setup_energy_j[s, k]
            bits[i, k] = nb
            cost[i, k] = e / nb + p.processing_j_per_bit[s]
    return _PassCost(cost, bits)


class _EnergyAwarePolicy:
    """The pass policy the greedy loop consults (see the module docstring)."""

    name = "energy-aware"
    rule = ("energy-aware: key a radio only on passes within {r:g}x the cheapest energy per bit of the coming "
            "day (or with the battery nearly full); process only what the good passes of the coming day carry")

    def __init__(self, g: Greedy):
        self.g = g
        p = g.p
        self.costs = _pass_costs(g)
        self.rule = self.rule.format(r=COST_RATIO)
        P = len(g.passes)
        horizon = int(np.ceil(LOOKAHEAD_S / p.step_s))
        best = np.full(P, np.inf)
        start, sat = g.passes.start, g.passes.satellite
        pc = self.costs.cost_j_per_bit.min(axis=1)
        for i in range(P):
            near = (sat == sat[i]) & (start >= start[i]) & (start < start[i] + horizon)
            best[i] = pc[near].min()
        self.good = self.costs.cost_j_per_bit <= COST_RATIO * best[:, None] * (1 + 1e-9)

    def worth(self, s, t, g_, k) -> bool:
        g = self.g
        i = int(g.passes.index[s, t, g_])
        full = g.E[s] >= FULL_SOC * g.p.battery_capacity_j[s]
        return bool(self.good[i, k] or full)

    def support_mask(self) -> np.ndarray:
        """(S, T, G, K): the link support of the good passes only."""
        g = self.g
        idx = g.passes.index                                    # (S, T, G)
        if not len(g.passes):                                   # no pass in the horizon
            return np.zeros(idx.shape + (g.p.n_radios,), bool)
        good = np.where(idx[..., None] >= 0, self.good[np.maximum(idx, 0)], False)
        return good

    def process_limit_bits(self, s, t) -> float:
        """Processed bits worth having on board: what the good passes of the coming day
        can carry (surplus sun processes anyway: the battery is then nearly full)."""
        g = self.g
        if g.E[s] >= FULL_SOC * g.p.battery_capacity_j[s]:
            return np.inf
        horizon = t + LOOKAHEAD_S / g.p.step_s
        sel = (g.passes.satellite == s) & (g.passes.stop > t) & (g.passes.start < horizon)
        return float((self.costs.bits * self.good)[sel].max(axis=1, initial=0.0).sum())


def energy_aware(problem: ScheduleProblem, *, fidelity: str = "topological") -> Schedule:
    """The energy-aware heuristic (see the module docstring)."""
    g = Greedy(problem, fidelity)
    g.set_policy(_EnergyAwarePolicy(g))
    return g.run()
