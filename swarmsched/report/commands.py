"""The plan as a command list an operator can fly: ``commands.csv``.

A plan gives each mode a share (duty) of every step.  A spacecraft flies one mode at a time,
so each step is cut into time slices, one per mode with a non-zero duty, of length
``duty x step_s``, in this order (the **slice order rule**):

1. consuming slices first (net power ``solar - load < 0`` in that step), then charging
   slices, each group in the model's mode order;
2. in a step where the satellite transmits, the slices of the modes that key a radio are laid
   over the view of the stations their radios send to in that step (a used pass's first keying
   slice starts at AOS: the radio is keyed for its set-up, ``setup_time_s`` without data, then
   transmits): in order of the end of
   that view (earliest first; a keying mode that sends nothing has the whole step), each from
   its view's start or right after the previous keying slice, whichever is later, but early
   enough that the keying slices still to come fit before the step ends.  The other slices
   fill the gaps left, in rule 1 order; a slice longer than its gap is cut and goes on in the
   next gap.

The energy law (docs/modelling.md, "Energy law") holds the battery floor for any order of a
step's slices, so rule 1 is a convention that makes commands repeatable and mergeable; rule 2
puts each radio where its station can hear it (a keying slice is at least as long as the
transmit time, and so is the view inside the step, so the slice covers the transmit time).
Slice boundaries are rounded to the millisecond along the horizon (no drift), zero-length
slices are dropped, and consecutive slices of the same mode, also across steps, are merged
into one command.  The merged durations per mode equal ``duty x step_s`` summed over the
horizon.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from swarmsched.geometry.timegrid import iso_utc_ms
from swarmsched.report.tables import _seen, clean_rate, listed_rates, whole_bits

__all__ = ["Slice", "order_step", "command_rows", "commands_outside_view", "COMMAND_COLUMNS"]

#: Columns of ``commands.csv``, in order.
COMMAND_COLUMNS = ("satellite", "start_utc", "end_utc", "duration_s", "mode", "attitude", "radios",
                   "stations", "tx_s", "rate_bps", "bits")

#: Duty below this share of a step is solver round-off, not a slice [-].
DUTY_EPS = 1e-9


@dataclass(frozen=True)
class Slice:
    """One mode flown over ``[start_s, end_s)`` (seconds from the horizon start), in step ``step``."""

    mode: int
    start_s: float
    end_s: float
    step: int


def _rule1(duty: np.ndarray, net_w: np.ndarray, modes) -> list[int]:
    """Modes of ``modes`` with duty, consuming (net < 0) first, each group in mode order."""
    on = [m for m in modes if duty[m] > DUTY_EPS]
    return [m for m in on if net_w[m] < 0] + [m for m in on if net_w[m] >= 0]


def order_step(duty: np.ndarray, net_w: np.ndarray, t0_s: float, step_s: float,
               views: dict[int, tuple[float, float]] | None = None, step: int = 0) -> list[Slice]:
    """The slices of one step in the slice order rule (module docstring).

    Parameters
    ----------
    duty : (M,) share of the step per mode [-]
    net_w : (M,) solar minus load per mode in this step [W]
    t0_s, step_s : start and length of the step [s]
    views : keying mode -> (start_s, end_s), the view inside the step of the stations its
        radios send to (the whole step if it sends nothing); None or empty when the satellite
        does not transmit in this step
    step : index of the step (recorded in the slices)

    Returns
    -------
    list of :class:`Slice`, contiguous from ``t0_s`` to ``t0_s + sum(duty) x step_s``.
    """
    M = duty.size
    end_s = t0_s + float(np.clip(duty, 0.0, None).sum()) * step_s
    views = views or {}
    rank = {m: i for i, m in enumerate(_rule1(duty, net_w, range(M)))}
    keying = sorted((m for m in views if m in rank), key=lambda m: (views[m][1], views[m][0], rank[m]))
    placed: list[Slice] = []
    cursor = t0_s
    left = sum(float(duty[m]) * step_s for m in keying)
    for m in keying:
        d = float(duty[m]) * step_s
        left -= d
        start = min(max(cursor, views[m][0]), end_s - left - d)
        placed.append(Slice(m, start, start + d, step))
        cursor = start + d
    rest = [(m, float(duty[m]) * step_s) for m in rank if m not in views]
    out: list[Slice] = []
    t = t0_s
    for sl in placed + [Slice(-1, end_s, end_s, step)]:
        while rest and sl.start_s - t > 1e-12:          # fill the gap before this keying slice
            m, d = rest.pop(0)
            take = min(d, sl.start_s - t)
            out.append(Slice(m, t, t + take, step))
            if d - take > 1e-12:
                rest.insert(0, (m, d - take))
            t += take
        if sl.mode >= 0:
            out.append(sl)
            t = sl.end_s
    return out


def _setup_steps(problem, schedule, s: int) -> np.ndarray:
    """(T, G, K) bool: the steps that hold the set-up of a pass the plan uses (keyed, no data)."""
    out = np.zeros((problem.n_steps, problem.n_stations, problem.n_radios), bool)
    used = np.asarray(schedule.pass_used, bool)[s]
    if not used.any():
        return out
    ps, share = problem.link_passes, problem.setup_share[s]
    for i in np.flatnonzero(ps.satellite == s):
        g, a, b = ps.station[i], ps.start[i], ps.stop[i]
        for k in np.flatnonzero(used[a, g]):
            out[a:b, g, k] = share[a:b, g, k] > 0
    return out


def _step_views(built, problem, tx: np.ndarray, s: int, setup=None) -> list[dict[int, tuple[float, float]]]:
    """Per step: keying mode -> the view inside the step of the stations its radios send to."""
    T, dt = problem.n_steps, problem.step_s
    start = built.times_utc[0]
    name = problem.satellite_names[s]
    windows = [w for w in built.windows if w.satellite == name]
    st_index = {n: g for g, n in enumerate(problem.station_names)}
    sending = tx[s] > 0                                              # (T, G, K)
    if setup is not None:
        sending = sending | setup
    keying = np.flatnonzero(problem.mode_radio[s].any(axis=1))
    out: list[dict] = [{} for _ in range(T)]
    for t in np.flatnonzero(sending.any(axis=(1, 2))):
        t0 = t * dt
        radio_view: dict[int, tuple[float, float]] = {}
        for w in windows:
            aos = (w.aos_utc - start).total_seconds()
            b = min((w.los_utc - start).total_seconds(), t0 + dt)
            a = max(aos, t0)
            if b <= a:
                continue
            for k in np.flatnonzero(sending[t, st_index[w.station]]):
                lo, hi = radio_view.get(int(k), (a, b))
                radio_view[int(k)] = (min(lo, a), max(hi, b))
        for m in keying:
            spans = [radio_view[k] for k in np.flatnonzero(problem.mode_radio[s, m]) if k in radio_view]
            # no window (maximum model: always in view) or a radio that sends nothing: the whole step
            out[t][int(m)] = (min(x[0] for x in spans), max(x[1] for x in spans)) if spans else (t0, t0 + dt)
    return out


def satellite_slices(built, problem, schedule, s: int) -> list[Slice]:
    """Every slice of satellite ``s`` over the horizon, boundaries rounded to the millisecond."""
    dt = problem.step_s
    duty = np.clip(schedule.duty[s], 0.0, None)
    net = problem.net_power_w[s]
    tx = np.minimum(np.clip(schedule.tx_time, 0, None), problem.visible[..., None])
    views = _step_views(built, problem, tx, s, _setup_steps(problem, schedule, s))
    active = duty > DUTY_EPS
    single = np.where(active.sum(axis=1) == 1, np.argmax(active, axis=1), -1)
    out = []
    for t in range(problem.n_steps):
        m = int(single[t])
        if m >= 0 and not views[t]:           # one mode over the whole step: nothing to order
            steps = [Slice(m, t * dt, t * dt + float(duty[t, m]) * dt, t)]
        else:
            steps = order_step(duty[t], net[t], t * dt, dt, views[t], t)
        for sl in steps:
            a, b = round(sl.start_s, 3), round(sl.end_s, 3)
            if b > a:
                out.append(Slice(sl.mode, a, b, t))
    return out


def _attitude(model, mode_name: str) -> str:
    mode = model.mode_by_name(mode_name)
    opts = getattr(mode, "attitude_options", None) or {}
    extra = ",".join(f"{k}={v}" for k, v in sorted(opts.items()))
    return f"{mode.attitude}({extra})" if extra else str(mode.attitude)


def _slice_traffic(problem, schedule, trace, s: int, sl: Slice, tx: np.ndarray, keyed_s: np.ndarray):
    """Bits, transmit seconds and stations of one slice: the step's traffic on each radio the
    slice's mode keys, shared among that radio's slices in proportion to their length.

    The transmit time is the longest of the radios' (radios keyed together send at once)."""
    dt = problem.step_s
    length = sl.end_s - sl.start_s
    bits = tx_s = 0.0
    stations: set[int] = set()
    for k in np.flatnonzero(problem.mode_radio[s, sl.mode]):
        if keyed_s[sl.step, k] <= 0:
            continue
        share = length / keyed_s[sl.step, k]
        bits += float(trace.bits[s, sl.step, :, k].sum()) * share
        tx_s = max(tx_s, float(tx[s, sl.step, :, k].sum()) * dt * share)
        stations.update(int(g) for g in np.flatnonzero(trace.bits[s, sl.step, :, k] > 0))
    return bits, tx_s, stations


def command_rows(built, schedule, trace) -> list[dict]:
    """``commands.csv``: per satellite, one row per command in the slice order rule (module docstring).

    Columns (:data:`COMMAND_COLUMNS`): UTC start and end, duration [s], mode, attitude profile
    (with its options), radios the mode keys, stations that receive bits, transmit time [s]
    (radios keyed together count once), rate over the transmit time, all radios together
    [bit/s], and bits sent (from the replay).
    """
    p = _seen(built, schedule)
    listed = listed_rates(p)
    tx = np.minimum(np.clip(schedule.tx_time, 0, None), p.visible[..., None])
    start = built.times_utc[0]
    rows = []
    for s, sat in enumerate(p.satellite_names):
        model = built.scenario.spacecraft[s].model
        slices = satellite_slices(built, p, schedule, s)
        keyed_s = np.zeros((p.n_steps, p.n_radios))      # seconds each radio is keyed per step
        for sl in slices:
            keyed_s[sl.step] += (sl.end_s - sl.start_s) * p.mode_radio[s, sl.mode]
        merged: list[dict] = []
        for sl in slices:
            bits, tx_s, stations = _slice_traffic(p, schedule, trace, s, sl, tx, keyed_s)
            last = merged[-1] if merged else None
            if last is not None and last["mode"] == sl.mode and abs(last["end_s"] - sl.start_s) < 1e-6:
                last["end_s"] = sl.end_s
                last["bits"] += bits
                last["tx_s"] += tx_s
                last["stations"] |= stations
            else:
                merged.append({"mode": sl.mode, "start_s": sl.start_s, "end_s": sl.end_s, "bits": bits,
                               "tx_s": tx_s, "stations": set(stations)})
        for c in merged:
            name = p.mode_names[c["mode"]]
            rows.append({
                "satellite": sat,
                "start_utc": _iso_ms(start, c["start_s"]), "end_utc": _iso_ms(start, c["end_s"]),
                "duration_s": round(c["end_s"] - c["start_s"], 3), "mode": name,
                "attitude": _attitude(model, name),
                "radios": "+".join(p.radio_names[k] for k in np.flatnonzero(p.mode_radio[s, c["mode"]])),
                "stations": "+".join(p.station_names[g] for g in sorted(c["stations"])),
                "tx_s": round(c["tx_s"], 3),
                "rate_bps": clean_rate(c["bits"] / c["tx_s"], listed) if c["tx_s"] > 0 else 0.0,
                "bits": whole_bits(c["bits"])})
    return rows


def _iso_ms(start, t_s: float) -> str:
    """ISO 8601 UTC with milliseconds and Z (:func:`~swarmsched.geometry.timegrid.iso_utc_ms`)."""
    from datetime import timedelta

    return iso_utc_ms(start + timedelta(seconds=t_s))


def _utc_s(text: str, start) -> float:
    from datetime import datetime, timezone
    when = datetime.strptime(text, "%Y-%m-%dT%H:%M:%S.%fZ").replace(tzinfo=timezone.utc)
    return (when - start).total_seconds()


def commands_outside_view(built, rows: list[dict], tol_s: float = 1e-3) -> list[dict]:
    """Commands that transmit longer than a station they send to is in view during the command.

    Rule 2 of the slice order puts each keying slice over its station's view; a plan can still
    ask for more: two modes that key different radios may each claim the whole view of a step
    in the LP (each radio's transmit time is bounded by the view and by its mode's duty, not
    their sum).  Those commands are not flyable as planned and the report says so.
    """
    start = built.times_utc[0]
    out = []
    for r in rows:
        if r["tx_s"] <= tol_s:
            continue
        a, b = _utc_s(r["start_utc"], start), _utc_s(r["end_utc"], start)
        stations = set(r["stations"].split("+"))
        overlap = 0.0
        for w in built.windows:
            if w.satellite == r["satellite"] and w.station in stations:
                lo, hi = (w.aos_utc - start).total_seconds(), (w.los_utc - start).total_seconds()
                overlap = max(overlap, min(b, hi) - max(a, lo))
        if r["tx_s"] > overlap + tol_s and built.windows:
            out.append(r)
    return out
