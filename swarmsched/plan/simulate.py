"""`simulate`: the judge.  Replays a `Schedule` against the physics of a problem.

It steps the battery and the data buffers forward from the decisions alone.  A
decision that would breach a bound is executed as far as physics allows and
recorded as a :class:`Violation` (beyond a tolerance that absorbs solver round-off,
stated at :data:`REL_TOL`).  Every reported figure comes from here.

Within a step (the optimiser uses the same step-level balance): collected data
enter the raw buffer, processing takes from it, processed data enter the downlink
buffer, downlinked bits leave it; buffers and battery are checked at step ends.
Energy: ``net = dt * sum_m duty (solar - load) - K_pr * processed - set-up
[- transmitter draw + transmit energy, Shannon link]``; a surplus charges the
battery with efficiency eta_c up to capacity (the rest is curtailed), a deficit
discharges it, costing ``-net / eta_d`` (seed 002 Eq. 4).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from swarmsched.plan.fidelity import at_fidelity, is_exclusive
from swarmsched.plan.problem import ScheduleProblem, find_passes
from swarmsched.plan.schedule import Schedule

__all__ = ["simulate", "Trace", "Violation", "REL_TOL", "shannon_bits", "energy_step"]

#: Relative tolerance on decisions before a violation is recorded.  HiGHS and
#: Clarabel meet constraints to ~1e-7 in the scaled units (Mbit, kJ), i.e. 0.1 bit
#: and 0.1 mJ; 1e-6 of the bound (plus an absolute floor) is well above that and far
#: below anything physical (1e-6 of a 100 kJ battery is 0.1 J).
REL_TOL = 1e-6
ABS_TOL_BITS = 1.0
ABS_TOL_J = 1e-2


@dataclass
class Violation:
    kind: str
    satellite: int
    step: int
    excess: float
    unit: str

    def __str__(self) -> str:
        return f"{self.kind}: satellite {self.satellite} step {self.step}: {self.excess:.6g} {self.unit}"


@dataclass
class Trace:
    """The replay of a schedule (all reported figures)."""

    energy_j: np.ndarray               # (S, T+1) battery energy at step boundaries
    soc: np.ndarray                    # (S, T+1) energy / capacity
    raw_bits: np.ndarray               # (S, T+1)
    downlink_buffer_bits: np.ndarray   # (S, T+1)
    bits: np.ndarray                   # (S, T, G, K) executed
    processed_bits: np.ndarray         # (S, T) executed
    collected_bits: np.ndarray         # (S, T) executed
    net_energy_j: np.ndarray           # (S, T) net energy before battery efficiencies
    curtailed_j: np.ndarray            # (S, T) surplus that did not fit in the battery
    violations: list[Violation] = field(default_factory=list)
    pass_bits: list[dict] = field(default_factory=list)

    @property
    def bits_per_step(self) -> np.ndarray:
        return self.bits.sum(axis=(2, 3))

    @property
    def bits_per_station(self) -> np.ndarray:
        """(S, G) downlinked bits per satellite and station."""
        return self.bits.sum(axis=(1, 3))

    @property
    def downlinked_bits_per_satellite(self) -> np.ndarray:
        return self.bits.sum(axis=(1, 2, 3))

    @property
    def downlinked_bits(self) -> float:
        return float(self.bits.sum())

    @property
    def final_energy_j(self) -> np.ndarray:
        return self.energy_j[:, -1]

    @property
    def min_soc(self) -> np.ndarray:
        return self.soc.min(axis=1)


def shannon_bits(tx_time, energy_j, bandwidth_hz, snr_per_w, step_s, eta):
    """Bits of a Shannon link: eta * B tau log2(1 + c E / (B tau)), tau = tx_time*dt."""
    tau = np.asarray(tx_time) * step_s
    y = bandwidth_hz * tau
    with np.errstate(divide="ignore", invalid="ignore"):
        val = np.where(y > 0, y * np.log1p(snr_per_w * energy_j / np.where(y > 0, y, 1.0)) / np.log(2.0), 0.0)
    return eta * val


def energy_step(energy_j, net_j, cap_j, eta_c, eta_d):
    """One battery step (scalar or array): returns (new energy, curtailed)."""
    gain = np.where(net_j >= 0, eta_c * net_j, net_j / eta_d)
    raw = energy_j + gain
    new = np.minimum(raw, cap_j)
    curtailed = np.where(raw > cap_j, (raw - cap_j) / eta_c, 0.0)
    return new, curtailed


def _tol(limit, rel=REL_TOL, abs_=ABS_TOL_BITS):
    return rel * np.abs(limit) + abs_


def simulate(problem: ScheduleProblem, schedule: Schedule, *, exclusive: bool | None = None) -> Trace:
    """Replay ``schedule`` on ``problem`` (at the schedule's fidelity).

    Parameters
    ----------
    problem : the problem the schedule was made for (as built; the schedule's
        ``fidelity`` is applied here exactly as the solver applied it)
    schedule : the decisions
    exclusive : check station exclusivity (default: actualized fidelity)
    """
    p = at_fidelity(problem, schedule.fidelity)
    if exclusive is None:
        exclusive = is_exclusive(schedule.fidelity)
    S, T, M, G, K = p.n_sat, p.n_steps, p.n_modes, p.n_stations, p.n_radios
    dt = p.step_s
    viol: list[Violation] = []

    def record(kind, mask, excess, unit):
        idx = np.argwhere(mask)
        for ii in idx:
            s = int(ii[0]) if ii.size else 0
            t = int(ii[1]) if ii.size > 1 else -1
            viol.append(Violation(kind, s, t, float(excess[tuple(ii)]), unit))

    duty = np.clip(np.asarray(schedule.duty, float), 0.0, None)
    tx = np.clip(np.asarray(schedule.tx_time, float), 0.0, None)
    bits_req = np.clip(np.asarray(schedule.bits, float), 0.0, None)

    # --- decisions against the rules (vectorised) ------------------------------
    dsum = duty.sum(axis=2)
    record("duty_sum", np.abs(dsum - 1.0) > 1e-6, dsum - 1.0, "fraction")
    bad_mode = (duty * ~p.mode_allowed).sum(axis=2)
    record("mode_not_allowed", bad_mode > 1e-6, bad_mode, "fraction")
    over_view = tx - p.visible[..., None]
    record("tx_outside_view", (over_view > 1e-6).any(axis=(2, 3)), over_view.max(axis=(2, 3)), "fraction")
    tx = np.minimum(tx, p.visible[..., None])
    radio_on = np.einsum("stm,smk->stk", duty, p.mode_radio.astype(float))
    radio_tx = tx.sum(axis=2)
    over_radio = radio_tx - radio_on
    record("radio_not_on", (over_radio > 1e-6).any(axis=2), over_radio.max(axis=2), "fraction")
    # scale transmit time down to what the modes allow
    scale_r = np.where(radio_tx > radio_on, radio_on / np.where(radio_tx > 0, radio_tx, 1.0), 1.0)
    tx = tx * scale_r[:, :, None, :]
    if exclusive:
        station_load = tx.sum(axis=(0, 3))  # (T, G)
        over = station_load - 1.0
        bad = over > 1e-6
        for t, g in np.argwhere(bad):
            viol.append(Violation("station_shared", -1, int(t), float(over[t, g]), "fraction"))
        scale_g = np.where(station_load > 1.0, 1.0 / np.where(station_load > 0, station_load, 1.0), 1.0)
        tx = tx * scale_g[None, :, :, None]

    tx_energy = np.zeros((S, T, G, K))
    if schedule.link == "shannon":
        if p.shannon_bandwidth_hz is None:
            raise ValueError("schedule.link: got 'shannon'; the problem has no shannon_bandwidth_hz")
        e_req = np.clip(np.asarray(schedule.tx_energy_j, float), 0.0, None)
        e_max = p.tx_power_w[:, None, None, :] * tx * dt
        over_e = e_req - e_max
        record("tx_power", (over_e > _tol(e_max, abs_=ABS_TOL_J)).any(axis=(2, 3)), over_e.max(axis=(2, 3)), "J")
        tx_energy = np.minimum(e_req, e_max)
        cap_bits = shannon_bits(tx, tx_energy, p.shannon_bandwidth_hz[:, None, None, :],
                                p.shannon_snr_per_w, dt, p.eta[..., None])
        cap_bits = np.minimum(cap_bits, p.max_rate_bps * p.eta[..., None] * tx * dt)
    else:
        cap_bits = p.rate_cap_bps(with_eta=True) * tx * dt
    over_b = bits_req - cap_bits
    record("link_rate", (over_b > _tol(cap_bits)).any(axis=(2, 3)), over_b.max(axis=(2, 3)), "bit")
    bits = np.minimum(bits_req, cap_bits)

    proc_cap = p.processing_bps[:, None] * dt * (duty * p.mode_processes[:, None, :]).sum(axis=2)
    proc_req = np.clip(np.asarray(schedule.processed_bits, float), 0.0, None)
    record("processing_rate", proc_req - proc_cap > _tol(proc_cap), proc_req - proc_cap, "bit")
    proc = np.minimum(proc_req, proc_cap)
    col_cap = p.collect_bps * dt * (duty * p.mode_collects[:, None, :]).sum(axis=2)
    col_req = np.clip(np.asarray(schedule.collected_bits, float), 0.0, None)
    record("collection_rate", col_req - col_cap > _tol(col_cap), col_req - col_cap, "bit")
    col = np.minimum(col_req, col_cap)

    # --- data buffers (sequential only where something must be cut) -----------
    out_bits = bits.sum(axis=(2, 3))
    R0, D0 = p.raw_initial_bits, p.downlink_initial_bits
    Rcap, Dcap = p.raw_capacity_bits, p.downlink_capacity_bits
    R = np.concatenate([R0[:, None], R0[:, None] + np.cumsum(col - proc, axis=1)], axis=1)
    D = np.concatenate([D0[:, None], D0[:, None] + np.cumsum(proc - out_bits, axis=1)], axis=1)
    tolR, tolD = _tol(Rcap[:, None]), _tol(Dcap[:, None])
    need_loop = ((R[:, 1:] < -ABS_TOL_BITS - REL_TOL * np.abs(R[:, 1:])).any()
                 or (D[:, 1:] < -ABS_TOL_BITS - REL_TOL * np.abs(D[:, 1:])).any()
                 or (R[:, 1:] - Rcap[:, None] > tolR).any() or (D[:, 1:] - Dcap[:, None] > tolD).any())
    if need_loop:
        R = np.empty((S, T + 1)); D = np.empty((S, T + 1))
        for s in range(S):
            r, d = float(R0[s]), float(D0[s])
            R[s, 0], D[s, 0] = r, d
            for t in range(T):
                c = col[s, t]
                if r + c > Rcap[s] + _tol(Rcap[s]):
                    viol.append(Violation("raw_buffer_full", s, t, r + c - Rcap[s], "bit"))
                    c = max(0.0, Rcap[s] - r)
                    col[s, t] = c
                pr = proc[s, t]
                if pr > r + c + _tol(r + c):
                    viol.append(Violation("raw_buffer_empty", s, t, pr - r - c, "bit"))
                    pr = r + c
                if d + pr - out_bits[s, t] > Dcap[s] + _tol(Dcap[s]):
                    viol.append(Violation("downlink_buffer_full", s, t, d + pr - out_bits[s, t] - Dcap[s], "bit"))
                    pr = max(0.0, Dcap[s] - d + out_bits[s, t])
                proc[s, t] = pr
                ob = out_bits[s, t]
                if ob > d + pr + _tol(d + pr):
                    viol.append(Violation("downlink_buffer_empty", s, t, ob - d - pr, "bit"))
                    f = (d + pr) / ob
                    bits[s, t] *= f
                    ob = d + pr
                    out_bits[s, t] = ob
                r = min(max(r + c - pr, 0.0), Rcap[s])
                d = min(max(d + pr - ob, 0.0), Dcap[s])
                R[s, t + 1], D[s, t + 1] = r, d

    # --- energy ----------------------------------------------------------------
    net = dt * (duty * p.net_power_w).sum(axis=2) - p.processing_j_per_bit[:, None] * proc
    used = np.asarray(schedule.pass_used, bool)
    net -= (used * p.setup_energy_j[:, None, None, :]).sum(axis=(2, 3))
    if schedule.link == "shannon":
        # the transmitter's draw is replaced by the transmit energy decided
        keyed = np.einsum("stm,smk,sk->st", duty, p.mode_radio.astype(float), p.tx_power_w) * dt
        net += keyed - tx_energy.sum(axis=(2, 3))
    E = np.empty((S, T + 1))
    curt = np.zeros((S, T))
    netl = net.tolist()
    for s in range(S):
        e = float(p.battery_initial_j[s])
        cap, lo = float(p.battery_capacity_j[s]), float(p.battery_min_j[s])
        ec, ed = float(p.charge_efficiency[s]), float(p.discharge_efficiency[s])
        tol = REL_TOL * cap + ABS_TOL_J
        row = E[s]
        row[0] = e
        ns = netl[s]
        for t in range(T):
            n = ns[t]
            e = e + (ec * n if n >= 0 else n / ed)
            if e > cap:
                curt[s, t] = (e - cap) / ec
                e = cap
            if e < lo - tol:
                viol.append(Violation("battery_below_min", s, t, lo - e, "J"))
            if e < 0.0:
                viol.append(Violation("battery_empty", s, t, -e, "J"))
                e = 0.0
            row[t + 1] = e
    soc = E / p.battery_capacity_j[:, None]

    # bits per pass (satellite, station, radio)
    pb = []
    pas = find_passes(p.visible)
    if len(pas):
        per = bits.sum(axis=3)  # (S,T,G)
        for i in range(len(pas)):
            s, g, a, b = int(pas.satellite[i]), int(pas.station[i]), int(pas.start[i]), int(pas.stop[i])
            pb.append({"satellite": s, "station": g, "start_step": a, "stop_step": b,
                       "bits": float(per[s, a:b, g].sum()),
                       "used": bool(used[s, a:b, g].any() or per[s, a:b, g].sum() > 0)})
    return Trace(energy_j=E, soc=soc, raw_bits=R, downlink_buffer_bits=D, bits=bits,
                 processed_bits=proc, collected_bits=col, net_energy_j=net, curtailed_j=curt,
                 violations=viol, pass_bits=pb)
