"""The greedy heuristic of seed 002 Sec. IV-A: downlink at every opportunity.

Step forward in time.  In each step, for each satellite (in order):

1. start in the allowed mode with the highest net power (the "idle" mode);
2. collect when over a target (in the best collecting mode), as much as the raw
   buffer takes;
3. downlink whenever a station is in view and there are data, at the feasible
   rate, in the best mode that keys the radio; stations in order of rate;
4. process when there are raw data (K_pr per bit), as much as the rate and the
   downlink buffer allow;
5. every activity is cut so that the battery ends the step no lower than E_min
   ("then only down to E_min") - more precisely no lower than the reserve that
   idling needs to stay above E_min through the eclipses ahead (the paper's
   "short-term predictive methods to assess whether the constraints will be
   violated"): ``reserve[t] = max(E_min, reserve[t+1] - f(idle net[t]))``.

Passes (runs of `link_support`): at the first step of a pass the heuristic decides
to use it if there are data on board (raw or processed) and the set-up energy is
affordable, and (discrete rate sets) picks the one rate that carries the most
bits over the pass.  With exclusivity (actualized), a station serves the first
satellite that transmits to it and tracks it until that pass ends; the others
wait (in every shared step one satellite only, as in the MILP).
These are exactly the MILP's pass, rate and overlap decisions, so the greedy
plan is feasible for the MILP (which is how lp >= milp >= greedy holds when the
MILP must end with greedy's replayed end energy).

The heuristic knows nothing of perpetuity.  It loops over steps (it is sequential
by nature) with the satellites' arrays turned into Python floats.
"""
from __future__ import annotations

import time

import numpy as np

from swarmsched.plan.fidelity import at_fidelity, is_exclusive
from swarmsched.plan.infeasibility import infeasibility_reason
from swarmsched.plan.problem import ScheduleProblem, find_passes, link_support
from swarmsched.plan.schedule import Schedule

__all__ = ["greedy"]


def _best(net_row, allowed_row, flag_row):
    """Index of the allowed mode with the flag and the highest net power, or -1."""
    best, val = -1, -np.inf
    for m in range(len(net_row)):
        if allowed_row[m] and flag_row[m] and net_row[m] > val:
            best, val = m, net_row[m]
    return best


def greedy(problem: ScheduleProblem, *, fidelity: str = "topological") -> Schedule:
    """The greedy plan (see module docstring)."""
    t0 = time.perf_counter()
    p = at_fidelity(problem, fidelity)
    exclusive = is_exclusive(fidelity)
    S, T, M, G, K = p.n_sat, p.n_steps, p.n_modes, p.n_stations, p.n_radios
    dt = p.step_s
    support = link_support(p)
    raw_cap = p.rate_cap_bps(with_eta=False)
    can = support.any(axis=3)
    passes = find_passes(can.astype(float))
    shared = (can.sum(axis=0) >= 2) if exclusive else np.zeros((T, G), bool)
    owner = [(-1, -1)] * G   # per station: (satellite, step its pass ends) it is tracking

    # per (pass, radio): the rate to use (None: continuous up to the cap), decided at AOS
    def pass_rate(i, k):
        rates = p.rates_bps[k]
        s, g, a, b = passes.satellite[i], passes.station[i], passes.start[i], passes.stop[i]
        capk = raw_cap[s, a:b, g, k] * support[s, a:b, g, k]
        if not rates:
            return None, float((capk * p.visible[s, a:b, g]).sum())
        best_r, best_bits = None, 0.0
        for r in rates:
            bits = float((r * (capk >= r * (1 - 1e-12)) * p.visible[s, a:b, g]).sum())
            if bits > best_bits:
                best_r, best_bits = r, bits
        return best_r, best_bits

    duty = np.zeros((S, T, M))
    tx = np.zeros((S, T, G, K))
    bits_out = np.zeros((S, T, G, K))
    used_out = np.zeros((S, T, G, K), bool)
    proc_out = np.zeros((S, T))
    col_out = np.zeros((S, T))

    net_all = p.net_power_w * dt
    allowed = p.mode_allowed
    radio_flag = p.mode_radio
    E = p.battery_initial_j.astype(float).copy()
    R = p.raw_initial_bits.astype(float).copy()
    D = p.downlink_initial_bits.astype(float).copy()
    chosen: dict[tuple[int, int], float | None] = {}  # (pass, k) -> rate, if used
    reserve = _reserve(p)
    order_rate = np.argsort(-raw_cap.max(axis=(0, 1)), axis=0)  # stations by rate, per radio

    for t in range(T):
        for s in range(S):
            net_row = net_all[s, t]
            al = allowed[s, t]
            b = _best(net_row, al, np.ones(M, bool))
            net_b = net_row[b]
            delta = reserve[s, t + 1] - E[s]
            net_min = delta * p.discharge_efficiency[s] if delta <= 0 else delta / p.charge_efficiency[s]
            avail = net_b - net_min
            free = 1.0
            spent_extra = 0.0  # energy of activities beyond the idle mode
            if avail < 0:
                duty[s, t, b] = 1.0
                E[s] = _battery(E[s], net_b, p, s)
                continue
            # 2. collect
            rate_c = p.collect_bps[s, t]
            if rate_c > 0:
                c = _best(net_row, al, p.mode_collects[s])
                if c >= 0:
                    room = p.raw_capacity_bits[s] - R[s]
                    f = min(free, room / (rate_c * dt)) if np.isfinite(room) else free
                    cost = net_b - net_row[c]
                    if cost > 0:
                        f = min(f, avail / cost)
                    if f > 0:
                        col_out[s, t] = f * rate_c * dt
                        duty[s, t, c] += f
                        free -= f
                        avail -= f * cost
                        spent_extra += f * cost
            # 3. downlink
            for k in range(K):
                d = _best(net_row, al, radio_flag[s, :, k])
                if d < 0:
                    continue
                cost = net_b - net_row[d]
                for g in order_rate[:, k]:
                    if not support[s, t, g, k] or free <= 0:
                        continue
                    i = passes.index[s, t, g]
                    key = (int(i), k)
                    if t == passes.start[i] and key not in chosen:
                        r_pass, pbits = pass_rate(i, k)
                        setup = p.setup_energy_j[s, k]
                        if pbits > 0 and (D[s] > 0 or R[s] > 0) and avail >= setup:
                            chosen[key] = r_pass
                            if setup > 0:
                                used_out[s, t, g, k] = True
                                avail -= setup
                                spent_extra += setup
                        elif setup == 0 and not p.rates_bps[k]:
                            chosen[key] = None  # nothing to decide: free, continuous
                    if key not in chosen:
                        continue
                    r = chosen[key]
                    capr = raw_cap[s, t, g, k]
                    rate = capr if r is None else (r if capr >= r * (1 - 1e-12) else 0.0)
                    eff = rate * p.eta[s, t, g]
                    if eff <= 0 or D[s] <= 0:
                        continue
                    if shared[t, g] and owner[g][0] not in (-1, s) and t < owner[g][1]:
                        continue  # the station is tracking another satellite's pass
                    f = min(free, p.visible[s, t, g], D[s] / (eff * dt))
                    if cost > 0:
                        f = min(f, avail / cost)
                    if f <= 0:
                        continue
                    if exclusive and (owner[g][0] == -1 or t >= owner[g][1]):
                        owner[g] = (s, int(passes.stop[i]))
                    nb = eff * dt * f
                    tx[s, t, g, k] += f
                    bits_out[s, t, g, k] += nb
                    duty[s, t, d] += f
                    free -= f
                    avail -= f * cost
                    spent_extra += f * cost
                    D[s] -= nb
            # 4. process
            raw_here = R[s] + col_out[s, t]
            rate_p = p.processing_bps[s]
            if raw_here > 0 and rate_p > 0 and free > 0:
                q = _best(net_row, al, p.mode_processes[s])
                if q >= 0:
                    per = rate_p * dt
                    f = min(free, raw_here / per)
                    room_d = p.downlink_capacity_bits[s] - D[s]
                    if np.isfinite(room_d):
                        f = min(f, max(room_d, 0.0) / per)
                    cost = (net_b - net_row[q]) + p.processing_j_per_bit[s] * per
                    if cost > 0:
                        f = min(f, max(avail, 0.0) / cost)
                    if f > 0:
                        proc_out[s, t] = f * per
                        duty[s, t, q] += f
                        free -= f
                        avail -= f * cost
                        spent_extra += f * cost
            duty[s, t, b] += max(free, 0.0)
            R[s] = R[s] + col_out[s, t] - proc_out[s, t]
            D[s] = D[s] + proc_out[s, t]
            E[s] = _battery(E[s], net_b - spent_extra, p, s)

    bits_total = float(bits_out.sum())
    reason = infeasibility_reason(p, None)
    return Schedule(status="infeasible" if reason else "optimal", reason=reason or "", duty=duty, tx_time=tx, bits=bits_out, processed_bits=proc_out, collected_bits=col_out,
                    pass_used=used_out, method="greedy", objective_bits=bits_total,
                    bound_bits=None, mip_gap=None, build_seconds=0.0,
                    solve_seconds=time.perf_counter() - t0, fidelity=fidelity)


def _reserve(p: ScheduleProblem) -> np.ndarray:
    """(S, T+1) [J]: the least energy from which idling never takes the battery below E_min."""
    net = np.where(p.mode_allowed, p.net_power_w, -np.inf).max(axis=2) * p.step_s
    S, T = net.shape
    out = np.empty((S, T + 1))
    for s in range(S):
        ec, ed, lo = p.charge_efficiency[s], p.discharge_efficiency[s], float(p.battery_min_j[s])
        gain = np.where(net[s] >= 0, ec * net[s], net[s] / ed).tolist()
        need = lo
        out[s, T] = need
        for t in range(T - 1, -1, -1):
            need = max(lo, need - gain[t])
            out[s, t] = need
    return out


def _battery(e, net, p, s):
    e = e + (p.charge_efficiency[s] * net if net >= 0 else net / p.discharge_efficiency[s])
    return min(e, p.battery_capacity_j[s])
