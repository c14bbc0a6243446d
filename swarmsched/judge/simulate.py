"""`simulate`: the step judge.  Replays a `Schedule` against the physics of a problem.

It steps the battery and the data buffers forward from the decisions alone.  A
decision that would breach a bound is executed as far as physics allows and recorded
as a :class:`Violation` (beyond a tolerance that absorbs solver round-off, stated at
:data:`REL_TOL`).  Every reported figure comes from a replay (this one, or the fine
replay of :mod:`swarmsched.judge.fine` on a 1 s grid).

Energy: the one energy law (:mod:`swarmsched.power.battery`).  Each mode's share of a
step is a time slice with its own net energy ``duty x (solar - load) x dt`` minus the
processing energy it spends (K_pr per bit processed in that slice); a pass's set-up
energy and the Shannon link's transmit energy are drawn from the battery.  Consuming
slices come first, so the floor is checked at each step's lowest point.  Data: collected
bits enter the raw buffer (or the downlink buffer where there is no processing stage),
processing moves them to the downlink buffer, downlinked bits leave it; buffers are
checked at step ends.  The plan starts where it says it does (a cyclic plan chooses its
start) and its perpetuity rule is checked at the end.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from datetime import timedelta

import numpy as np

from swarmsched.geometry.timegrid import iso_utc
from swarmsched.judge.tolerances import ABS_TOL_BITS, ABS_TOL_J, REL_TOL, SHARE_TOL, TX_USED_SHARE
from swarmsched.power.battery import replay_energy, slice_changes_j
from swarmsched.problem.fidelity import at_fidelity, is_exclusive
from swarmsched.problem.problem import ScheduleProblem
from swarmsched.problem.schedule import Schedule

__all__ = ["simulate", "Trace", "Violation", "shannon_bits", "end_energy_need_j"]



@dataclass
class Violation:
    """A bound the plan breaks: ``kind`` at ``step`` of ``satellite`` (-1: the station).

    Both judges record these: the step replay at a step, the fine replay (1 s) also at
    ``at_s`` seconds from the horizon start and, for a link, at ``station`` (-1: none)."""

    kind: str
    satellite: int
    step: int
    excess: float
    unit: str
    station: int = -1
    at_s: float | None = None

    def __str__(self) -> str:
        return f"{self.kind}: satellite {self.satellite} step {self.step}: {self.excess:.6g} {self.unit}"

    def as_dict(self, problem: ScheduleProblem) -> dict:
        """``{kind, satellite, utc, step, amount, unit}`` (satellite by name, UTC of the step
        start or of the second) and ``station`` (by name) where there is one."""
        sat = problem.satellite_names[self.satellite] if 0 <= self.satellite < problem.n_sat else None
        utc = None
        at_s = self.at_s if self.at_s is not None else (self.step * problem.step_s if self.step >= 0 else None)
        if problem.start_utc is not None and at_s is not None:
            utc = iso_utc(problem.start_utc + timedelta(seconds=float(at_s)))
        out = {"kind": self.kind, "satellite": sat, "utc": utc, "step": self.step,
               "amount": float(self.excess), "unit": self.unit}
        if 0 <= self.station < problem.n_stations:
            out["station"] = problem.station_names[self.station]
        return out


@dataclass
class Trace:
    """The replay of a schedule (all reported figures)."""

    energy_j: np.ndarray               # (S, T+1) battery energy at step boundaries
    soc: np.ndarray                    # (S, T+1) energy / capacity
    lowest_energy_j: np.ndarray        # (S, T) lowest point inside each step
    raw_bits: np.ndarray               # (S, T+1)
    downlink_buffer_bits: np.ndarray   # (S, T+1)
    bits: np.ndarray                   # (S, T, G, K) executed
    processed_bits: np.ndarray         # (S, T) executed
    collected_bits: np.ndarray         # (S, T) executed
    mode_collected_bits: np.ndarray    # (S, T, M) executed
    net_energy_j: np.ndarray           # (S, T) net bus energy of the step's slices
    curtailed_j: np.ndarray            # (S, T) surplus that did not fit in the battery
    capacity_j: np.ndarray             # (S,)
    utility: float = 0.0               # value-weighted downlinked, collected and stored bits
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
    def initial_energy_j(self) -> np.ndarray:
        return self.energy_j[:, 0]

    @property
    def min_soc(self) -> np.ndarray:
        """Lowest state of charge reached, inside steps included (S,)."""
        if not self.lowest_energy_j.size:
            return self.soc.min(axis=1)
        return np.minimum(self.soc.min(axis=1), self.lowest_energy_j.min(axis=1) / self.capacity_j)

    def data_balance(self) -> dict:
        """Bits collected, processed, downlinked and left on board (total over satellites)."""
        return {"collected_bits": float(self.collected_bits.sum()),
                "processed_bits": float(self.processed_bits.sum()),
                "downlinked_bits": self.downlinked_bits,
                "onboard_start_bits": float(self.raw_bits[:, 0].sum() + self.downlink_buffer_bits[:, 0].sum()),
                "onboard_end_bits": float(self.raw_bits[:, -1].sum() + self.downlink_buffer_bits[:, -1].sum())}


def shannon_bits(tx_time, energy_j, bandwidth_hz, snr_per_w, step_s, eta):
    """Bits of a Shannon link: eta * B tau log2(1 + c E / (B tau)), tau = tx_time*dt."""
    tau = np.asarray(tx_time) * step_s
    y = bandwidth_hz * tau
    with np.errstate(divide="ignore", invalid="ignore"):
        val = np.where(y > 0, y * np.log1p(snr_per_w * energy_j / np.where(y > 0, y, 1.0)) / np.log(2.0), 0.0)
    return eta * val


def _tol(limit, rel=REL_TOL, abs_=ABS_TOL_BITS):
    return rel * np.abs(limit) + abs_


class _Recorder:
    def __init__(self):
        self.items: list[Violation] = []

    def mask(self, kind, mask, excess, unit):
        for ii in np.argwhere(mask):
            s = int(ii[0]) if ii.size else 0
            t = int(ii[1]) if ii.size > 1 else -1
            self.items.append(Violation(kind, s, t, float(excess[tuple(ii)]), unit))


def _check_modes(p, duty, rec):
    dsum = duty.sum(axis=2)
    rec.mask("duty_sum", np.abs(dsum - 1.0) > SHARE_TOL, dsum - 1.0, "fraction")
    bad_mode = (duty * ~p.mode_allowed).sum(axis=2)
    rec.mask("mode_not_allowed", bad_mode > SHARE_TOL, bad_mode, "fraction")


def _transmit_time(p, schedule, duty, exclusive, rec):
    """Transmit shares cut to the view, the keyed radio time, the set-up time and one
    satellite per station."""
    tx = np.clip(np.asarray(schedule.tx_time, float), 0.0, None)
    over_view = tx - p.visible[..., None]
    rec.mask("tx_outside_view", (over_view > SHARE_TOL).any(axis=(2, 3)), over_view.max(axis=(2, 3), initial=0.0), "fraction")
    tx = np.minimum(tx, p.visible[..., None])
    per_station = tx.sum(axis=3)               # one radio at a time to a station
    both = per_station - p.visible
    rec.mask("tx_outside_view", (both > SHARE_TOL).any(axis=2), both.max(axis=2, initial=0.0), "fraction")
    tx = tx * np.where(both > SHARE_TOL, p.visible / np.where(per_station > 0, per_station, 1.0), 1.0)[..., None]
    radio_on = np.einsum("stm,smk->stk", duty, p.mode_radio.astype(float))
    radio_tx = tx.sum(axis=2)
    over_radio = radio_tx - radio_on
    rec.mask("radio_not_on", (over_radio > SHARE_TOL).any(axis=2), over_radio.max(axis=2, initial=0.0), "fraction")
    scale_r = np.where(radio_tx > radio_on, radio_on / np.where(radio_tx > 0, radio_tx, 1.0), 1.0)
    tx = tx * scale_r[:, :, None, :]
    if np.any(p.setup_time_s > 0) and not schedule.info.get("relaxation"):
        # set-up: the first setup_time_s of a used pass's view (from AOS) carry nothing
        passes = p.link_passes
        share = p.setup_share
        for i in range(len(passes)):
            s, g, a, b = passes.satellite[i], passes.station[i], passes.start[i], passes.stop[i]
            for k in np.flatnonzero(p.setup_time_s[s] > 0):
                if a == 0 and p.setup_paid[s, g, k]:
                    continue        # set up before the horizon: its set-up time is behind it
                sent = tx[s, a:b, g, k]
                if sent.sum() <= TX_USED_SHARE:
                    continue
                room = np.clip(p.visible[s, a:b, g] - share[s, a:b, g, k], 0.0, None)
                over = sent - room
                if (over > SHARE_TOL).any():
                    rec.items.append(Violation("setup_time", int(s), int(a + np.argmax(over > SHARE_TOL)),
                                               float(np.clip(over, 0.0, None).sum() * p.step_s), "s"))
                    tx[s, a:b, g, k] = np.minimum(sent, room)
    if exclusive:
        station_load = tx.sum(axis=(0, 3))  # (T, G)
        over = station_load - 1.0
        for t, g in np.argwhere(over > SHARE_TOL):
            rec.items.append(Violation("station_shared", -1, int(t), float(over[t, g]), "fraction"))
        scale_g = np.where(station_load > 1.0, 1.0 / np.where(station_load > 0, station_load, 1.0), 1.0)
        tx = tx * scale_g[None, :, :, None]
    return tx


def _link_bits(p, schedule, tx, rec):
    """Bits the links carry, within the rate (or Shannon) cap; transmit energy (Shannon)."""
    dt = p.step_s
    bits_req = np.clip(np.asarray(schedule.bits, float), 0.0, None)
    tx_energy = np.zeros_like(tx)
    if schedule.link == "shannon":
        if p.shannon_bandwidth_hz is None:
            raise ValueError("schedule.link: got 'shannon'; the problem has no shannon_bandwidth_hz")
        e_req = np.clip(np.asarray(schedule.tx_energy_j, float), 0.0, None)
        e_max = p.tx_power_w[:, None, None, :] * tx * dt
        over_e = e_req - e_max
        rec.mask("tx_power", (over_e > _tol(e_max, abs_=ABS_TOL_J)).any(axis=(2, 3)), over_e.max(axis=(2, 3), initial=0.0), "J")
        tx_energy = np.minimum(e_req, e_max)
        cap_bits = shannon_bits(tx, tx_energy, p.shannon_bandwidth_hz[:, None, None, :],
                                p.shannon_snr_per_w, dt, p.eta[..., None])
        cap_bits = np.minimum(cap_bits, p.max_rate_bps * p.eta[..., None] * tx * dt)
    else:
        cap_bits = p.rate_cap_bps(with_eta=True) * tx * dt
    over_b = bits_req - cap_bits
    rec.mask("link_rate", (over_b > _tol(cap_bits)).any(axis=(2, 3)), over_b.max(axis=(2, 3), initial=0.0), "bit")
    return np.minimum(bits_req, cap_bits), tx_energy


def _slice_data(p, schedule, duty, rec):
    """Processed and collected bits per slice (S, T, M), within each slice's rate."""
    dt = p.step_s
    proc_req = np.clip(schedule.slice_bits(p, "processed"), 0.0, None)
    proc_cap = p.processing_bps[:, None, None] * dt * duty * p.mode_processes[:, None, :]
    over = (proc_req - proc_cap).max(axis=2)
    rec.mask("processing_rate", over > _tol(proc_cap.sum(axis=2)), over, "bit")
    col_req = np.clip(schedule.slice_bits(p, "collected"), 0.0, None)
    col_cap = p.collect_stm_bps * dt * duty
    over = (col_req - col_cap).max(axis=2)
    rec.mask("collection_rate", over > _tol(col_cap.sum(axis=2)), over, "bit")
    return np.minimum(proc_req, proc_cap), np.minimum(col_req, col_cap)


def _buffers(p, R0, D0, col_raw, col_dl, proc_slices, bits, rec):
    """Raw and downlink buffers at step ends; what cannot happen is cut and recorded."""
    S, T = col_raw.shape
    proc = proc_slices.sum(axis=2)
    out_bits = bits.sum(axis=(2, 3))
    Rcap, Dcap = p.raw_capacity_bits, p.downlink_capacity_bits
    R = np.concatenate([R0[:, None], R0[:, None] + np.cumsum(col_raw - proc, axis=1)], axis=1)
    D = np.concatenate([D0[:, None], D0[:, None] + np.cumsum(col_dl + proc - out_bits, axis=1)], axis=1)
    neg = lambda a: (a < -ABS_TOL_BITS - REL_TOL * np.abs(a)).any()
    if not (neg(R[:, 1:]) or neg(D[:, 1:]) or (R[:, 1:] - Rcap[:, None] > _tol(Rcap[:, None])).any()
            or (D[:, 1:] - Dcap[:, None] > _tol(Dcap[:, None])).any()):
        return R, D, proc_slices, bits, col_raw, col_dl
    col_raw, col_dl, bits, proc_slices = col_raw.copy(), col_dl.copy(), bits.copy(), proc_slices.copy()
    for s in range(S):
        r, d = float(R0[s]), float(D0[s])
        for t in range(T):
            c = col_raw[s, t]
            if r + c > Rcap[s] + _tol(Rcap[s]):
                rec.items.append(Violation("raw_buffer_full", s, t, r + c - Rcap[s], "bit"))
                c = max(0.0, Rcap[s] - r)
                col_raw[s, t] = c
            pr = proc_slices[s, t].sum()
            if pr > r + c + _tol(r + c):
                rec.items.append(Violation("raw_buffer_empty", s, t, pr - r - c, "bit"))
                proc_slices[s, t] *= (r + c) / pr
                pr = r + c
            inflow = pr + col_dl[s, t]
            ob = bits[s, t].sum()
            if d + inflow - ob > Dcap[s] + _tol(Dcap[s]):
                rec.items.append(Violation("downlink_buffer_full", s, t, d + inflow - ob - Dcap[s], "bit"))
                keep = max(0.0, Dcap[s] - d + ob)
                f = keep / inflow if inflow > 0 else 0.0
                proc_slices[s, t] *= f
                col_dl[s, t] *= f
                pr, inflow = pr * f, keep
            if ob > d + inflow + _tol(d + inflow):
                rec.items.append(Violation("downlink_buffer_empty", s, t, ob - d - inflow, "bit"))
                bits[s, t] *= (d + inflow) / ob
                ob = d + inflow
            r = min(max(r + c - pr, 0.0), Rcap[s])
            d = min(max(d + inflow - ob, 0.0), Dcap[s])
            R[s, t + 1], D[s, t + 1] = r, d
    return R, D, proc_slices, bits, col_raw, col_dl


def _energy(p, schedule, duty, proc_slices, tx_energy, E0, rec):
    """The battery through the plan's slices (the one energy law)."""
    dt = p.step_s
    slice_net = dt * duty * p.net_power_w - p.processing_j_per_bit[:, None, None] * proc_slices
    extra = (np.asarray(schedule.pass_used, bool) * p.setup_energy_j[:, None, None, :]).sum(axis=(2, 3))
    if schedule.link == "shannon":
        keyed = np.einsum("stm,smk,sk->stm", duty, p.mode_radio.astype(float), p.tx_power_w) * dt
        slice_net = slice_net + keyed
        extra = extra + tx_energy.sum(axis=(2, 3))
    draw, gain = slice_changes_j(slice_net, charge_efficiency=p.charge_efficiency[:, None],
                                 discharge_efficiency=p.discharge_efficiency[:, None])
    draw = draw - extra / p.discharge_efficiency[:, None]
    rep = replay_energy(E0, draw, gain, p.battery_capacity_j, 0.0, charge_efficiency=p.charge_efficiency,
                        discharge_efficiency=p.discharge_efficiency)
    tol = (REL_TOL * p.battery_capacity_j + ABS_TOL_J)[:, None]
    unclamped = rep.energy_j[:, :-1] + draw
    below = p.battery_min_j[:, None] - unclamped
    rec.mask("battery_below_min", below > tol, below, "J")
    rec.mask("battery_empty", unclamped < -tol, -unclamped, "J")
    net = slice_net.sum(axis=2) - extra
    return rep, net


def end_energy_need_j(p, schedule, start_j) -> np.ndarray | None:
    """(S,) [J] the plan must end with under its rule: ``schedule.end_energy_j`` (the
    ``sustain`` level, a caller's end energy) and the start energy under ``cyclic`` and
    ``from-start``; None when nothing is required."""
    need = None
    if schedule.perpetual in ("cyclic", "from-start"):
        need = np.asarray(start_j, float).copy()
    if schedule.end_energy_j is not None:
        req = np.minimum(np.broadcast_to(np.asarray(schedule.end_energy_j, float), (p.n_sat,)), p.battery_capacity_j)
        need = req.copy() if need is None else np.maximum(need, req)
    return need


def _perpetuity(p, schedule, E, R, D, rec):
    T = E.shape[1] - 1
    need = end_energy_need_j(p, schedule, E[:, 0])
    if need is not None:
        tol = REL_TOL * p.battery_capacity_j + ABS_TOL_J
        short = need - E[:, -1]
        for s in np.flatnonzero(short > tol):
            rec.items.append(Violation("perpetuity_energy", int(s), T - 1, float(short[s]), "J"))
    if schedule.perpetual == "cyclic":
        for name, buf in (("perpetuity_raw", R), ("perpetuity_downlink", D)):
            short = np.where(p.fix_initial_buffers, 0.0, buf[:, 0] - buf[:, -1])
            for s in np.flatnonzero(short > _tol(buf[:, 0])):
                rec.items.append(Violation(name, int(s), T - 1, float(short[s]), "bit"))


def _utility(p, bits, mode_col, R, D) -> float:
    down = float((bits.sum(axis=(1, 2, 3)) * p.downlink_value).sum())
    col = float((mode_col.sum(axis=1) * p.collect_value).sum())
    onboard = float(((D[:, -1] - D[:, 0]) * p.onboard_value + (R[:, -1] - R[:, 0]) * p.onboard_raw_value).sum())
    return down + col + onboard


def _pass_bits(p, bits, used):
    out = []
    pas = p.link_passes
    per = bits.sum(axis=3)  # (S,T,G)
    for i in range(len(pas)):
        s, g, a, b = int(pas.satellite[i]), int(pas.station[i]), int(pas.start[i]), int(pas.stop[i])
        out.append({"satellite": s, "station": g, "start_step": a, "stop_step": b,
                    "bits": float(per[s, a:b, g].sum()),
                    "used": bool(used[s, a:b, g].any() or per[s, a:b, g].sum() > 0)})
    return out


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
    rec = _Recorder()
    duty = np.clip(np.asarray(schedule.duty, float), 0.0, None)
    _check_modes(p, duty, rec)
    tx = _transmit_time(p, schedule, duty, exclusive, rec)
    bits, tx_energy = _link_bits(p, schedule, tx, rec)
    proc_slices, col_slices = _slice_data(p, schedule, duty, rec)
    E0, R0, D0 = schedule.start_state(p)
    direct = p.collect_to_downlink[:, None]
    col = col_slices.sum(axis=2)
    R, D, proc_slices, bits, col_raw, col_dl = _buffers(p, R0, D0, np.where(direct, 0.0, col),
                                                        np.where(direct, col, 0.0), proc_slices, bits, rec)
    col_exec = col_raw + col_dl
    mode_col = col_slices * np.where(col > 0, col_exec / np.where(col > 0, col, 1.0), 0.0)[..., None]
    rep, net = _energy(p, schedule, duty, proc_slices, tx_energy, E0, rec)
    _perpetuity(p, schedule, rep.energy_j, R, D, rec)
    used = np.asarray(schedule.pass_used, bool)
    return Trace(energy_j=rep.energy_j, soc=rep.energy_j / p.battery_capacity_j[:, None],
                 lowest_energy_j=rep.lowest_j, raw_bits=R, downlink_buffer_bits=D, bits=bits,
                 processed_bits=proc_slices.sum(axis=2), collected_bits=col_exec, mode_collected_bits=mode_col,
                 net_energy_j=net, curtailed_j=rep.curtailed_j, capacity_j=p.battery_capacity_j, utility=_utility(p, bits, mode_col, R, D),
                 violations=rec.items, pass_bits=_pass_bits(p, bits, used))
