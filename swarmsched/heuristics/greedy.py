"""The greedy heuristic of seed 002 Sec. IV-A: downlink at every opportunity.

The paper's rule: step forward in time; downlink at the feasible rate whenever a
station is in view and there are data; collect when over a target; process when
there are raw data and energy; "if a future download will deplete the battery below
the acceptable level, we chose to downlink only until this minimum level is reached",
with "short-term predictive methods to assess whether the constraints will be
violated".  In each step, for each satellite (in order):

1. start the step in the allowed mode with the highest net power (the idle mode);
2. **downlink** whenever a station is in view and data wait, at the feasible rate, in
   the best mode that keys the radio, the fastest link first;
3. **collect** with what the step has left, in the collecting mode with the highest
   rate (then value, then net power), as much as the buffer takes; a downlink mode
   that also collects collects in its own share;
4. **process** continuously while raw data wait, as fast as the rate allows;
5. the short-term prediction: every activity is cut so that the battery never goes
   below its floor inside the step and ends it no lower than the reserve idling needs
   to stay above the floor through the eclipse ahead
   (``reserve[t] = max(E_min, reserve[t+1] - change of idling in t)``); processing
   also leaves the energy the downlinks of the next pass of each station take
   (:func:`downlink_energy_ahead_j`), so it never starves the downlink it feeds.

Passes (runs of :func:`~swarmsched.problem.problem.link_support`): in the first step of a
pass with data on board the heuristic uses it if the set-up energy is affordable, and (discrete rate sets) picks the rate that carries the most bits over
the pass; the first ``setup_time_s`` of a used pass carry nothing.  With exclusivity
(actualized), a station serves the first satellite that transmits to it and tracks it
until that pass ends.  These are the MILP's pass, rate and overlap decisions, so the
greedy plan is feasible for the MILP (its MIP start).

Energy follows the one energy law (:mod:`swarmsched.power.battery`): each activity is
a time slice of its step; the heuristic sizes an activity by its slices' stored-energy
change (a charging slice at eta_c, a consuming one at 1/eta_d).  :func:`greedy` knows
nothing of perpetuity: it starts from the problem's initial state.  :func:`greedy_keeping`
is the same heuristic under a perpetuity rule (seed 002 Eq. 12): its reserve ends at the
energy the rule asks the horizon to end with, and under ``cyclic`` it chooses a start it can
come back to.
"""
from __future__ import annotations

import copy
import time
from dataclasses import dataclass, field

import numpy as np

from swarmsched.power.battery import stored_change_j
from swarmsched.problem.fidelity import at_fidelity, is_exclusive
from swarmsched.problem.infeasibility import (
    idle_reserve_j,
    infeasibility_reason,
    max_energy_trajectory,
)
from swarmsched.problem.problem import ScheduleProblem, link_support
from swarmsched.problem.schedule import Schedule

__all__ = ["greedy", "greedy_keeping", "Greedy", "keying_extra_w", "downlink_energy_ahead_j"]

_EPS = 1e-12


def keying_extra_w(p: ScheduleProblem) -> np.ndarray:
    """(S, T, K) [W]: what keying radio k costs over idling at each step (the best allowed
    mode that keys it against the best allowed mode); 0 where no allowed mode keys it."""
    net = np.where(p.mode_allowed, p.net_power_w, -np.inf)
    idle = net.max(axis=2)
    out = np.zeros((p.n_sat, p.n_steps, p.n_radios))
    for k in range(p.n_radios):
        keyed = np.where(p.mode_radio[:, None, :, k], net, -np.inf).max(axis=2)
        out[..., k] = np.where(np.isfinite(keyed), np.maximum(idle - keyed, 0.0), 0.0)
    return out


def downlink_energy_ahead_j(p: ScheduleProblem, support: np.ndarray) -> np.ndarray:
    """(S, T) [J]: the energy the downlinks of the next pass of each station after step
    ``t`` take beyond idling (the best keying mode's extra draw while in view, over
    eta_d), summed over stations: what processing leaves for them."""
    S, T, G = p.n_sat, p.n_steps, p.n_stations
    extra = (keying_extra_w(p)[:, :, None, :] * support).max(axis=3, initial=0.0)     # (S, T, G)
    e_step = extra * p.visible * p.step_s / p.discharge_efficiency[:, None, None]
    on = support.any(axis=3)
    out = np.zeros((S, T))
    steps = np.arange(T)
    for s in range(S):
        for g in range(G):
            row = on[s, :, g]
            if not row.any():
                continue
            ce = np.concatenate([[0.0], np.cumsum(e_step[s, :, g])])
            stops = np.flatnonzero(row & ~np.r_[row[1:], False]) + 1
            # from t+1 to the end of the pass in progress or, if none, of the next pass
            j = np.searchsorted(stops, steps + 1, side="right")
            end = np.where(j < stops.size, stops[np.minimum(j, stops.size - 1)], T)
            end = np.maximum(end, np.minimum(steps + 1, T))
            out[s] += ce[end] - ce[np.minimum(steps + 1, T)]
    return out


@dataclass
class _Step:
    """One satellite's step under construction: slices (mode -> share, processing
    energy) and the two energy limits of the step."""

    net_j: np.ndarray          # (M,) net bus energy of each mode for a whole step [J]
    idle: int
    eta_c: float
    eta_d: float
    start_j: float
    floor_j: float
    reserve_j: float           # the step must end at or above this
    cap_j: float
    free: float = 1.0          # share still in the idle mode
    shares: dict = field(default_factory=dict)     # mode -> share
    spend_j: dict = field(default_factory=dict)    # mode -> processing energy spent in its slice
    extra_j: float = 0.0       # set-up energy drawn from the battery

    def slice_net_j(self) -> dict:
        """Net bus energy of each slice of the step as it stands: mode -> J."""
        out = {self.idle: self.free * float(self.net_j[self.idle])}
        for m, f in self.shares.items():
            out[m] = out.get(m, 0.0) + f * float(self.net_j[m])
        for m, e in self.spend_j.items():
            out[m] = out.get(m, 0.0) - e
        return out

    def totals(self) -> tuple[float, float]:
        """(lowest point, end before the capacity clip) of the step as it stands [J].

        Each slice, and the set-up energy drawn from the battery, goes through the one
        energy law (:func:`swarmsched.power.battery.stored_change_j`)."""
        ec, ed = self.eta_c, self.eta_d
        draw = gain = 0.0
        for n in self.slice_net_j().values():
            d = stored_change_j(n, charge_efficiency=ec, discharge_efficiency=ed)
            if d < 0:
                draw += d
            else:
                gain += d
        if self.extra_j:
            draw += stored_change_j(-self.extra_j, charge_efficiency=ec, discharge_efficiency=ed)
        return self.start_j + draw, self.start_j + draw + gain

    def _slack(self, floor_j: float | None = None) -> tuple[float, float]:
        low, end = self.totals()
        return low - (self.floor_j if floor_j is None else floor_j), end - self.reserve_j

    def afford_share(self, mode: int, want: float, per_unit_spend_j: float = 0.0) -> float:
        """The largest share <= ``want`` (and <= the idle share) that can move from the
        idle mode to ``mode`` (spending ``per_unit_spend_j`` more per unit share in
        that slice) and keep both limits."""
        f = min(want, self.free)
        if f <= _EPS:
            return 0.0
        law = {"charge_efficiency": self.eta_c, "discharge_efficiency": self.eta_d}
        fb = stored_change_j(float(self.net_j[self.idle]), **law)
        fc = stored_change_j(float(self.net_j[mode]) - per_unit_spend_j, **law)
        s_low, s_end = self._slack()
        for slack, coef in ((s_low, min(fc, 0.0) - min(fb, 0.0)), (s_end, fc - fb)):
            if coef < 0:
                f = min(f, max(slack, 0.0) / -coef)
        return max(f, 0.0)

    def afford_energy(self, want_j: float) -> float:
        """The most energy <= ``want_j`` a slice can spend beyond its own (counted at the
        consuming rate 1/eta_d, which no slice exceeds) and keep both limits."""
        s_low, s_end = self._slack()
        return max(0.0, min(want_j, min(s_low, s_end) * self.eta_d))

    def move(self, mode: int, share: float, spend_j: float = 0.0) -> None:
        self.free -= share
        self.shares[mode] = self.shares.get(mode, 0.0) + share
        if spend_j:
            self.spend_j[mode] = self.spend_j.get(mode, 0.0) + spend_j

    def end_j(self) -> float:
        return min(self.cap_j, self.totals()[1])


def best_modes(p: ScheduleProblem, flag_sm: np.ndarray) -> np.ndarray:
    """(S, T) index of the allowed mode with the flag (S, M) and the highest net power, -1
    where no allowed mode has it (ties: the lower index)."""
    net = np.where(p.mode_allowed & flag_sm[:, None, :], p.net_power_w, -np.inf)
    best = np.argmax(net, axis=2)
    return np.where(np.isfinite(np.take_along_axis(net, best[..., None], axis=2)[..., 0]), best, -1)


class Greedy:
    """The state of the heuristic through the horizon (see the module docstring).

    ``policy`` (an object with ``worth(s, t, g, k)`` and ``process_limit_bits(s, t)``)
    lets a heuristic skip costly passes and process only what good passes carry
    (:mod:`swarmsched.heuristics.energy_aware`).
    """

    def __init__(self, problem: ScheduleProblem, fidelity: str = "topological", policy=None, end_energy_j=None):
        p = at_fidelity(problem, fidelity)
        self.p, self.fidelity, self.policy = p, fidelity, None
        S, T, M, G, K = p.n_sat, p.n_steps, p.n_modes, p.n_stations, p.n_radios
        self.exclusive = is_exclusive(fidelity)
        self.support = link_support(p)
        self.cap = p.rate_cap_bps(with_eta=False)
        can = self.support.any(axis=3)
        self.passes = p.link_passes
        self.shared = (can.sum(axis=0) >= 2) if self.exclusive else np.zeros((T, G), bool)
        self.owner = [(-1, -1)] * G
        self.best_idle = best_modes(p, np.ones((S, M), bool))
        self.best_keying = np.stack([best_modes(p, p.mode_radio[:, :, k]) for k in range(K)], axis=-1) \
            if K else np.zeros((S, T, 0), int)
        self.best_processing = best_modes(p, p.mode_processes)
        self.reserve = idle_reserve_j(p, end_energy_j)
        self.ahead_j = downlink_energy_ahead_j(p, self.support)
        if policy is not None:
            self.set_policy(policy)
        self.net_j = p.net_power_w * p.step_s
        self.col_stm = p.collect_stm_bps
        self.E = p.battery_initial_j.astype(float).copy()
        self.R = p.raw_initial_bits.astype(float).copy()
        self.D = p.downlink_initial_bits.astype(float).copy()
        self.chosen: dict[tuple[int, int], float | None] = {}
        self.setup_left: dict[tuple[int, int], float] = {}
        self.duty = np.zeros((S, T, M))
        self.tx = np.zeros((S, T, G, K))
        self.bits = np.zeros((S, T, G, K))
        self.used = np.zeros((S, T, G, K), bool)
        self.proc = np.zeros((S, T, M))
        self.col = np.zeros((S, T, M))

    def set_policy(self, policy) -> None:
        """Use ``policy`` (see the class docstring); processing then keeps energy only for
        the passes the policy would use."""
        self.policy = policy
        mask = getattr(policy, "support_mask", None)
        if mask is not None:
            self.ahead_j = downlink_energy_ahead_j(self.p, self.support & mask())

    # ---------------------------------------------------------------- passes
    def pass_rate(self, i: int, k: int):
        """(rate or None for continuous, bits the pass can carry) for pass i on radio k."""
        p = self.p
        s, g, a, b = self.passes.satellite[i], self.passes.station[i], self.passes.start[i], self.passes.stop[i]
        capk = self.cap[s, a:b, g, k] * self.support[s, a:b, g, k]
        vis = p.visible[s, a:b, g]
        if not p.rates_bps[k]:
            return None, float((capk * vis).sum())
        best_r, best_bits = None, 0.0
        for r in p.rates_bps[k]:
            bits = float((r * (capk >= r * (1 - 1e-12)) * vis).sum())
            if bits > best_bits:
                best_r, best_bits = r, bits
        return best_r, best_bits

    def _open_pass(self, st: _Step, s: int, t: int, g: int, k: int) -> bool:
        """Decide at AOS whether pass (s, g) is used on radio k; True if usable now."""
        p = self.p
        i = int(self.passes.index[s, t, g])
        key = (i, k)
        if key not in self.chosen:   # decided when data first wait during the pass
            rate, pbits = self.pass_rate(i, k)
            paid = bool(self.passes.start[i] == 0 and p.setup_paid[s, g, k])   # set up before the horizon
            setup = 0.0 if paid else float(p.setup_energy_j[s, k])
            worth = self.policy is None or self.policy.worth(s, t, g, k)
            if pbits > 0 and (self.D[s] > 0 or self.R[s] > 0) and worth:
                before = st.extra_j
                st.extra_j += setup
                low, end = st.totals()
                if low >= st.floor_j - 1e-9 and end >= st.reserve_j - 1e-9:
                    self.chosen[key] = rate
                    self.setup_left[key] = 0.0 if paid else float(p.setup_time_s[s, k])
                    if not paid and (setup > 0 or p.setup_time_s[s, k] > 0 or p.rates_bps[k]):
                        self.used[s, t, g, k] = True
                else:
                    st.extra_j = before
        return key in self.chosen

    # ---------------------------------------------------------------- activities
    def downlink(self, st: _Step, s: int, t: int) -> None:
        p = self.p
        dt = p.step_s
        cands = []
        for k in range(p.n_radios):
            d = int(self.best_keying[s, t, k])
            if d < 0:
                continue
            for g in range(p.n_stations):
                if not self.support[s, t, g, k] or not self._open_pass(st, s, t, g, k):
                    continue
                r = self.chosen[(int(self.passes.index[s, t, g]), k)]
                capr = self.cap[s, t, g, k]
                rate = capr if r is None else (r if capr >= r * (1 - 1e-12) else 0.0)
                eff = rate * p.eta[s, t, g]
                if eff > 0:
                    cands.append((-eff, k, g, d))
        for neg_eff, k, g, d in sorted(cands):
            eff = -neg_eff
            if st.free <= _EPS or self.D[s] <= 0:
                break
            if self.shared[t, g] and self.owner[g][0] not in (-1, s) and t < self.owner[g][1]:
                continue
            i = int(self.passes.index[s, t, g])
            key = (i, k)
            blocked = min(self.setup_left.get(key, 0.0) / dt, p.visible[s, t, g])
            view = p.visible[s, t, g] - blocked - self.tx[s, t, g].sum()
            self.setup_left[key] = max(0.0, self.setup_left.get(key, 0.0) - p.visible[s, t, g] * dt)
            f = st.afford_share(d, min(view, self.D[s] / (eff * dt)))
            if f <= _EPS:
                continue
            if self.exclusive and (self.owner[g][0] == -1 or t >= self.owner[g][1]):
                self.owner[g] = (s, int(self.passes.stop[i]))
            nb = eff * dt * f
            self.tx[s, t, g, k] += f
            self.bits[s, t, g, k] += nb
            st.move(d, f)
            self.D[s] -= nb

    def _room(self, s: int) -> float:
        p = self.p
        if p.collect_to_downlink[s]:
            return p.downlink_capacity_bits[s] - self.D[s]
        return p.raw_capacity_bits[s] - self.R[s]

    def collect(self, st: _Step, s: int, t: int) -> None:
        p = self.p
        dt = p.step_s
        rates = self.col_stm[s, t]
        got = 0.0
        room = self._room(s)
        for m, f in list(st.shares.items()):   # modes already chosen that also collect
            if rates[m] > 0 and room - got > 0:
                c = min(f * rates[m] * dt, room - got)
                self.col[s, t, m] += c
                got += c
        allowed = p.mode_allowed[s, t] & (rates > 0)
        if not allowed.any() or st.free <= _EPS or room - got <= 0:
            return
        cand = np.flatnonzero(allowed)
        c = int(cand[np.lexsort((st.net_j[cand], p.collect_value[s, cand], rates[cand]))[-1]])
        want = st.free if not np.isfinite(room) else min(st.free, (room - got) / (rates[c] * dt))
        f = st.afford_share(c, want)
        if f > _EPS:
            self.col[s, t, c] += f * rates[c] * dt
            st.move(c, f)

    def process(self, st: _Step, s: int, t: int, raw_j: float) -> None:
        p = self.p
        rate = p.processing_bps[s]
        if raw_j <= 0 or rate <= 0:
            return
        dt = p.step_s
        per = rate * dt
        kpr = p.processing_j_per_bit[s]
        want = raw_j
        room_d = p.downlink_capacity_bits[s] - self.D[s]
        if np.isfinite(room_d):
            want = min(want, max(room_d, 0.0))
        done = 0.0
        for m, f in list(st.shares.items()):   # modes already chosen that also process
            if not p.mode_processes[s, m] or want - done <= 0:
                continue
            bits = min(f * per, want - done)
            if kpr > 0:
                bits = min(bits, st.afford_energy(bits * kpr) / kpr)
            if bits > 0:
                st.spend_j[m] = st.spend_j.get(m, 0.0) + bits * kpr
                self.proc[s, t, m] += bits
                done += bits
        q = int(self.best_processing[s, t])
        if q >= 0 and st.free > _EPS and want - done > 0:
            f = st.afford_share(q, min(st.free, (want - done) / per), per_unit_spend_j=kpr * per)
            if f > _EPS:
                st.move(q, f, spend_j=f * per * kpr)
                self.proc[s, t, q] += f * per
                done += f * per
        self.R[s] -= done
        self.D[s] += done

    # ---------------------------------------------------------------- the loop
    def step(self, s: int, t: int) -> None:
        p = self.p
        net = self.net_j[s, t]
        b = int(self.best_idle[s, t])
        st = _Step(net_j=net, idle=b, eta_c=float(p.charge_efficiency[s]), eta_d=float(p.discharge_efficiency[s]),
                   start_j=float(self.E[s]), floor_j=float(p.battery_min_j[s]),
                   reserve_j=float(min(self.reserve[s, t + 1], p.battery_capacity_j[s])),
                   cap_j=float(p.battery_capacity_j[s]))
        low, end = st.totals()
        if low >= st.floor_j - 1e-9 and end >= st.reserve_j - 1e-9:
            self.downlink(st, s, t)
            self.collect(st, s, t)
            direct = p.collect_to_downlink[s]
            got = self.col[s, t].sum()
            if direct:
                self.D[s] += got
            else:
                self.R[s] += got
            st.reserve_j = min(st.reserve_j + self.ahead_j[s, t], st.cap_j)
            limit = self.policy.process_limit_bits(s, t) if self.policy is not None else np.inf
            self.process(st, s, t, min(self.R[s], max(limit - self.D[s], 0.0)))
        self.duty[s, t] = 0.0
        self.duty[s, t, b] = st.free
        for m, f in st.shares.items():
            self.duty[s, t, m] += f
        self.E[s] = st.end_j()

    def run(self, deadline: float | None = None) -> Schedule:
        """The plan; past ``deadline`` (a ``time.perf_counter()`` value) the remaining steps
        idle in the best-net mode, which the reserve the heuristic keeps allows (the plan still
        ends with what it must)."""
        t0 = time.perf_counter()
        cut = None
        for t in range(self.p.n_steps):
            if deadline is not None and time.perf_counter() > deadline:
                rest = self.best_idle[:, t:]
                self.duty[:, t:] = 0.0
                np.put_along_axis(self.duty[:, t:], rest[..., None], 1.0, axis=2)
                cut = t
                break
            for s in range(self.p.n_sat):
                self.step(s, t)
        p = self.p
        reason = infeasibility_reason(p, None)
        name = getattr(self.policy, "name", "greedy")
        return Schedule(status="infeasible" if reason else "heuristic", reason=reason or "", duty=self.duty,
                        tx_time=self.tx, bits=self.bits, processed_bits=self.proc.sum(axis=2),
                        collected_bits=self.col.sum(axis=2), mode_processed_bits=self.proc,
                        mode_collected_bits=self.col, pass_used=self.used, method=name,
                        objective_bits=float(self.bits.sum()), bound_bits=None, mip_gap=None,
                        solve_seconds=time.perf_counter() - t0, fidelity=self.fidelity, perpetual="off",
                        info={"cut_at_step": cut, "rule": getattr(self.policy, "rule", None) or (
                            "seed 002 Sec. IV-A: downlink at every opportunity down to the reserve the "
                            "coming eclipse needs; collect with what the step has left; process "
                            "continuously while raw data wait")})


def greedy(problem: ScheduleProblem, *, fidelity: str = "topological") -> Schedule:
    """The greedy plan of seed 002 Sec. IV-A (see the module docstring)."""
    return Greedy(problem, fidelity).run()


#: Bisection steps of :func:`cyclic_start_energy_j` (2^-40 of the battery's range).
_START_BISECTIONS = 40


def cyclic_start_energy_j(p: ScheduleProblem) -> np.ndarray:
    """(S,) [J]: the start energy of a cyclic plan: the problem's, or, where doing nothing
    from it cannot end the horizon with as much (or where it is below what keeps the floor),
    the highest start from which doing nothing keeps the floor and ends with at least it.

    Doing nothing from ``E`` ends with ``f(E)``, nondecreasing in ``E`` with slope at most 1
    (the energy law clips at capacity), so ``f(E) - E`` is nonincreasing and the starts that
    come back are an interval; its top is found by bisection.
    """
    lo = np.maximum(idle_reserve_j(p)[:, 0], p.battery_min_j)
    hi = np.minimum(np.maximum(p.battery_initial_j.astype(float), lo), p.battery_capacity_j)

    def comes_back(e):
        energy, lowest, _ = max_energy_trajectory(p, e)
        tol = 1e-9 * p.battery_capacity_j + 1e-6
        return (energy[:, -1] >= e - tol) & (lowest.min(axis=1) >= p.battery_min_j - tol)

    ok_hi = comes_back(hi)
    good, bad = lo.copy(), hi.copy()
    for _ in range(_START_BISECTIONS):
        mid = 0.5 * (good + bad)
        ok = comes_back(mid)
        good, bad = np.where(ok, mid, good), np.where(ok, bad, mid)
    return np.where(ok_hi, hi, good)


def greedy_keeping(problem: ScheduleProblem, *, fidelity: str = "topological", perpetual: str = "off",
                   end_energy_j=None, deadline: float | None = None) -> Schedule:
    """The greedy plan under a perpetuity rule (seed 002 Eq. 12), a plan the MILP of that rule
    accepts.

    * ``off``: :func:`greedy`, ending with at least ``end_energy_j`` when given;
    * ``from-start``: from the problem's start, ending with at least its start energy;
    * ``cyclic``: from a start it chooses (the least energy from which doing nothing keeps the
      floor, at most :func:`cyclic_start_energy_j`; the problem's buffers where it fixes them,
      else empty ones, which any end holds), ending with at least it.

    Parameters
    ----------
    end_energy_j : (S,) or scalar [J], energy the horizon must end with on top of the rule
    deadline : ``time.perf_counter()`` value past which the plan idles (:meth:`Greedy.run`)
    """
    # the maximum model changes the start state; the other fidelities only the link (Greedy applies them)
    p = at_fidelity(problem, fidelity) if fidelity == "maximum" else problem
    e0, r0, d0 = p.battery_initial_j.astype(float), p.raw_initial_bits.astype(float), \
        p.downlink_initial_bits.astype(float)
    if perpetual == "cyclic":
        # the lowest start that keeps the floor leaves the most energy to spend and come back to
        # (a full start that must come back full leaves nothing)
        low = np.minimum(np.maximum(idle_reserve_j(p)[:, 0], p.battery_min_j), cyclic_start_energy_j(p))
        e0 = np.where(p.fix_initial_energy, e0, low)
        r0 = np.where(p.fix_initial_buffers, r0, 0.0)
        d0 = np.where(p.fix_initial_buffers, d0, 0.0)
    sched = _greedy_from(p, fidelity, perpetual, end_energy_j, e0, r0, d0, deadline)
    sched.fidelity, sched.perpetual = fidelity, perpetual
    sched.initial_energy_j, sched.initial_raw_bits, sched.initial_downlink_bits = e0, r0, d0
    sched.info["rule"] += f"; under the perpetuity rule {perpetual}"
    return sched


def _greedy_from(p, fidelity, perpetual, end_energy_j, e0, r0, d0, deadline=None) -> Schedule:
    """:func:`greedy` from the start ``(e0, r0, d0)``, ending with what the rule asks."""
    end = np.full(p.n_sat, -np.inf) if end_energy_j is None else \
        np.broadcast_to(np.asarray(end_energy_j, float), (p.n_sat,))
    if perpetual in ("cyclic", "from-start"):
        end = np.maximum(end, e0)
    end = np.minimum(end, p.battery_capacity_j)
    start = copy.copy(p)      # the arrays are shared, only the start state is new
    start.battery_initial_j, start.raw_initial_bits, start.downlink_initial_bits = e0, r0, d0
    # a maximum-model problem is at its fidelity already: the model is not applied twice
    return Greedy(start, "topological" if fidelity == "maximum" else fidelity, end_energy_j=end).run(deadline)
