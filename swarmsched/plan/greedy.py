"""The greedy heuristic of seed 002 Sec. IV-A / V: downlink at every opportunity.

The paper's rule (Sec. IV-A): step forward in time; collect when over a target;
process when there are raw data and energy; downlink at the feasible rate whenever a
station is in view and there are data, "if a future download will deplete the battery
below the acceptable level, we chose to downlink only until this minimum level is
reached"; decisions use "short-term predictive methods to assess whether the
constraints will be violated".  Fig. 3a shows what processing must mean for RAX: the
battery runs low "immediately following data collection and processing" but never
reaches the 94 kJ floor, and "between approximately 8 and 16 hours" nothing but
nominal operations draws power, although the zone is crossed again and gigabits of raw
data (32 Mbit/s, Table 1) wait.  So processing stops when there is enough processed
data for the downlinks ahead, and it leaves them their energy.  We make both short-term
predictions the same way - over the *next pass of each station only*:

In each step ``t``, for each satellite (in order):

1. start in the allowed mode with the highest net power (the "idle" mode ``b``);
2. **collect** when over a target (in the best collecting mode), as much as the raw
   buffer takes;
3. **downlink** whenever a station is in view and there are processed data, at the
   feasible rate, in the best mode that keys the radio, the fastest link first (when
   two stations are in view, the S-band pass is not cut short by a UHF one).
   Downlink comes before processing: it may spend the battery down to the idle
   reserve (item 5), processing may not;
4. **process** when there are raw data (K_pr per bit), as fast as the rate allows, but
   only while the downlink buffer holds less than the *look-ahead capacity* ``U[t]``:
   the bits that the rest of the current pass and the next pass of each station (the
   first pass to that station that starts after ``t``) can carry at their nominal rate
   (``rate_cap x visible x dt``; the link efficiency is not known in advance).  One
   pass per station, not "the next pass" in time: at 11.1 kbit/s (RAX) filling one
   S-band pass takes longer than the 100 min between passes, so a next-pass-only rule
   would leave the S-band passes of a cluster half empty while the UHF pass between
   them is full.
   Processing also leaves the energy the transmitter needs over that same window
   (the downlink mode's extra draw over the idle mode, times ``visible x dt``, divided
   by eta_d; :func:`lookahead_capacity` gives both figures).  Processing can run in the time share of a
   mode already chosen in this step that processes (a mode that collects or
   downlinks and processes does both at once, as the optimiser allows); the rest
   of the step goes to the best processing mode.  When processing costs nothing
   (no K_pr, no extra load: in-situ measurement is modelled as free processing)
   neither limit applies;
5. the floor: every activity is cut so that the battery ends the step no lower than
   the reserve idling needs to stay above E_min through the eclipse ahead
   (``reserve[t] = max(E_min, reserve[t+1] - f(idle net[t]))``: "downlink only until
   the minimum level is reached", predicted one eclipse ahead).

Passes (runs of `link_support`): at the first step of a pass the heuristic decides to
use it if there are data on board (raw or processed) and the set-up energy is
affordable, and (discrete rate sets) picks the one rate that carries the most bits
over the pass.  With exclusivity (actualized), a station serves the first satellite
that transmits to it and tracks it until that pass ends; the others wait (in every
shared step one satellite only, as in the MILP).  These are exactly the MILP's pass,
rate and overlap decisions, so the greedy plan is feasible for the MILP (which is how
lp >= milp >= greedy holds when the MILP must end with greedy's replayed end energy).

The heuristic knows nothing of perpetuity and looks no further than the next pass of
each station (and the next eclipse for the floor).  It is not optimal: the returned schedule
has ``status="optimal"`` only because :data:`swarmsched.plan.status.STATUSES` has no
heuristic status and "optimal" is what "a plan" means to the rest of the code; it
carries ``info["heuristic"] = True`` and ``bound_bits = None``.  It loops over steps
(it is sequential by nature) with the satellites' arrays turned into Python floats.
"""
from __future__ import annotations

import time

import numpy as np

from swarmsched.plan.fidelity import at_fidelity, is_exclusive
from swarmsched.plan.infeasibility import infeasibility_reason
from swarmsched.plan.problem import ScheduleProblem, find_passes, link_support
from swarmsched.plan.schedule import Schedule

__all__ = ["greedy", "lookahead_capacity"]


def _best(net_row, allowed_row, flag_row):
    """Index of the allowed mode with the flag and the highest net power, or -1."""
    best, val = -1, -np.inf
    for m in range(len(net_row)):
        if allowed_row[m] and flag_row[m] and net_row[m] > val:
            best, val = m, net_row[m]
    return best


def lookahead_capacity(p: ScheduleProblem) -> tuple[np.ndarray, np.ndarray]:
    """Greedy's short-term prediction at every step (S, T): ``(bits, downlink energy)``.

    Per station, the window after step ``t`` runs from step ``t + 1`` to the end of that
    station's next pass (the first run of link support to it that starts after ``t``;
    the rest of a pass in progress is included).  ``bits`` [bit]: what the links can
    carry in the windows at their nominal rate cap (no link efficiency), summed over
    stations; ``energy`` [J]: the extra energy of the best downlink mode over the idle
    mode while in view, over eta_d, summed the same way.
    """
    S, T, M, G, K = p.n_sat, p.n_steps, p.n_modes, p.n_stations, p.n_radios
    dt = p.step_s
    support = link_support(p)
    cap = p.rate_cap_bps(with_eta=False) * support                   # (S, T, G, K)
    bits_step = cap.max(axis=3) * p.visible * dt                       # (S, T, G) one radio at a time
    net = np.where(p.mode_allowed, p.net_power_w, -np.inf)              # (S, T, M)
    idle = net.max(axis=2)
    extra = np.zeros((S, T, G))
    for k in range(K):
        keyed = np.where(p.mode_radio[:, None, :, k], net, -np.inf).max(axis=2)   # (S, T)
        ek = np.where(np.isfinite(keyed), np.maximum(idle - keyed, 0.0), 0.0)
        extra = np.maximum(extra, ek[:, :, None] * support[..., k])
    e_step = extra * p.visible * dt / p.discharge_efficiency[:, None, None]    # (S, T, G)
    on_all = support.any(axis=3)                                               # (S, T, G)
    bits = np.zeros((S, T))
    energy = np.zeros((S, T))
    steps = np.arange(T)
    lo = steps + 1
    for s in range(S):
        for g in range(G):
            row = on_all[s, :, g]
            if not row.any():
                continue
            cb = np.concatenate([[0.0], np.cumsum(bits_step[s, :, g])])
            ce = np.concatenate([[0.0], np.cumsum(e_step[s, :, g])])
            starts = np.flatnonzero(row & ~np.concatenate([[False], row[:-1]]))     # run starts
            stops = np.flatnonzero(row & ~np.concatenate([row[1:], [False]])) + 1   # run ends (excl.)
            j = np.searchsorted(starts, steps, side="right")   # the first run starting after t
            cur = np.searchsorted(stops, lo, side="right")     # the first run ending after t+1
            in_run = (lo < T) & row[np.minimum(lo, T - 1)]
            cur_end = np.where(in_run, stops[np.minimum(cur, stops.size - 1)], lo)
            h = np.where(j < starts.size, stops[np.minimum(j, starts.size - 1)], cur_end)
            h = np.maximum(h, lo).clip(max=T)
            a = lo.clip(max=T)
            bits[s] += cb[h] - cb[a]
            energy[s] += ce[h] - ce[a]
    return bits, energy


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
    ahead_bits, ahead_j = lookahead_capacity(p)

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
    processes = p.mode_processes
    E = p.battery_initial_j.astype(float).copy()
    R = p.raw_initial_bits.astype(float).copy()
    D = p.downlink_initial_bits.astype(float).copy()
    chosen: dict[tuple[int, int], float | None] = {}  # (pass, k) -> rate, if used
    reserve = _reserve(p)

    def budget(s, e_floor, net_b, e_now):
        """Energy [J of net] the step may spend beyond idling and still end >= e_floor."""
        delta = e_floor - e_now
        net_min = delta * p.discharge_efficiency[s] if delta <= 0 else delta / p.charge_efficiency[s]
        return net_b - net_min

    for t in range(T):
        for s in range(S):
            net_row = net_all[s, t]
            al = allowed[s, t]
            b = _best(net_row, al, np.ones(M, bool))
            net_b = net_row[b]
            avail = budget(s, reserve[s, t + 1], net_b, E[s])
            free = 1.0
            spent_extra = 0.0  # energy of activities beyond the idle mode
            share = {}          # mode -> time share given to it in this step (beyond idle)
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
                        share[c] = share.get(c, 0.0) + f
                        free -= f
                        avail -= f * cost
                        spent_extra += f * cost
            # 3. downlink (first: it may use the battery down to the reserve).  Decide the
            # passes that begin now (AOS), then serve the links in order of their rate
            cands = []
            for k in range(K):
                d = _best(net_row, al, radio_flag[s, :, k])
                if d < 0:
                    continue
                for g in range(G):
                    if not support[s, t, g, k]:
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
                    if eff > 0:
                        cands.append((-eff, k, g, int(i), d))
            for neg_eff, k, g, i, d in sorted(cands):
                eff = -neg_eff
                if free <= 0 or D[s] <= 0:
                    break
                if shared[t, g] and owner[g][0] not in (-1, s) and t < owner[g][1]:
                    continue  # the station is tracking another satellite's pass
                cost = net_b - net_row[d]
                f = min(free, p.visible[s, t, g] - tx[s, t, g].sum(), D[s] / (eff * dt))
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
                share[d] = share.get(d, 0.0) + f
                free -= f
                avail -= f * cost
                spent_extra += f * cost
                D[s] -= nb
            # 4. process: up to what the next pass can take, leaving its downlink energy
            raw_here = R[s] + col_out[s, t]
            rate_p = p.processing_bps[s]
            if raw_here > 0 and rate_p > 0:
                per = rate_p * dt
                kpr = p.processing_j_per_bit[s] * per   # energy of a full step of processing
                q = _best(net_row, al, processes[s])
                q_cost = max(net_b - net_row[q], 0.0) if q >= 0 else 0.0   # mode change, per step
                costly = kpr > 0 or q_cost > 0
                want = raw_here
                room_d = p.downlink_capacity_bits[s] - D[s]
                if np.isfinite(room_d):
                    want = min(want, max(room_d, 0.0))
                if costly:
                    # surplus that would be curtailed (battery full): free energy, use it
                    # whatever the look-ahead says (seed 002 Sec. II-B)
                    surplus = net_b - spent_extra - (p.battery_capacity_j[s] - E[s]) / p.charge_efficiency[s]
                    want_free = min(want, surplus / (kpr + q_cost) * per) if surplus > 0 else 0.0
                    want_ahead = min(want, max(ahead_bits[s, t] - D[s], 0.0))
                    if want_free >= want_ahead:
                        want, avail_p = want_free, min(avail, surplus)
                    else:
                        want = want_ahead
                        avail_p = min(avail, budget(s, reserve[s, t + 1] + ahead_j[s, t], net_b, E[s]) - spent_extra)
                else:
                    avail_p = avail
                done = 0.0
                # (a) in the share of modes already chosen that also process: only K_pr
                for m_, f_m in share.items():
                    if not processes[s, m_] or want - done <= 0:
                        continue
                    f = min(f_m, (want - done) / per)
                    if kpr > 0:
                        f = min(f, max(avail_p, 0.0) / kpr)
                    if f > 0:
                        done += f * per
                        avail -= f * kpr
                        avail_p -= f * kpr
                        spent_extra += f * kpr
                # (b) the rest of the step in the best processing mode
                if q >= 0 and free > 0 and want - done > 0:
                    f = min(free, (want - done) / per)
                    cost = (net_b - net_row[q]) + kpr
                    if cost > 0:
                        f = min(f, max(avail_p, 0.0) / cost)
                    if f > 0:
                        done += f * per
                        duty[s, t, q] += f
                        free -= f
                        avail -= f * cost
                        spent_extra += f * cost
                proc_out[s, t] = done
            duty[s, t, b] += max(free, 0.0)
            R[s] = R[s] + col_out[s, t] - proc_out[s, t]
            D[s] = D[s] + proc_out[s, t]
            E[s] = _battery(E[s], net_b - spent_extra, p, s)

    bits_total = float(bits_out.sum())
    reason = infeasibility_reason(p, None)
    return Schedule(status="infeasible" if reason else "optimal", reason=reason or "", duty=duty, tx_time=tx,
                    bits=bits_out, processed_bits=proc_out, collected_bits=col_out,
                    pass_used=used_out, method="greedy", objective_bits=bits_total,
                    bound_bits=None, mip_gap=None, build_seconds=0.0,
                    solve_seconds=time.perf_counter() - t0, fidelity=fidelity,
                    info={"heuristic": True,
                          "rule": "seed 002 Sec. IV-A: downlink at every opportunity down to the reserve; "
                                  "process up to the next pass's capacity, leaving its downlink energy"})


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
