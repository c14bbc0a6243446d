"""The 1 s command replay: what a satellite's battery and buffers do when it flies its commands.

One replay for every reader of ``commands.csv`` (``swarmsched check`` and ``solve --keep``):
:func:`replay_commands` takes the parsed commands of one satellite
(:mod:`swarmsched.problem.commands`) and its problem rebuilt at 1 s (:func:`one_second`) and
steps the energy law of :mod:`swarmsched.power.battery` once per second:

* each row's share of every second, at that second's solar power and its mode's load (the
  slices of a second are never netted, as in every other replay);
* a ``slew`` row at the load the model gives (``slew: load_w``), else the higher of its
  neighbouring modes' loads, and the lower of their solar powers (the attitude in between is
  neither), with no payload and no link;
* the processor's work: each row's ``processed_bits`` over its seconds at
  ``processing_j_per_bit``; a file without that column (:func:`~swarmsched.problem.commands.is_legacy`)
  takes the plan's bits per step when the caller has them, else processing modes process at
  their rate while raw data wait (data collected in collecting modes at the 1 s rate);
* the radio's set-up energy once per keyed block (:func:`keyed_blocks`), at its start; a block
  that begins the horizon with data was set up before it.  A file without ``processed_bits``
  was written before keyed blocks had set-up rows: set-up is drawn once per used pass, at the
  pass's start (AOS or the first command of the pass that keys the radio).

The battery is replayed with no lower limit; every second below ``battery_min_j`` is part of
a ``battery_below_min`` violation, named with the command flown at its worst second.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from datetime import timedelta

import numpy as np

from swarmsched.geometry.timegrid import iso_utc
from swarmsched.power.battery import replay_energy, slice_changes_j
from swarmsched.judge.tolerances import FILE_TIME_S, energy_tol_j
from swarmsched.problem.build import BuildOptions, fine_build
from swarmsched.problem.commands import Command, Transitions, is_legacy
from swarmsched.problem.fidelity import at_fidelity

__all__ = ["neighbours", "OneSecond", "one_second", "CommandReplay", "replay_commands", "keyed_blocks", "KeyedBlock",
           "keyed_radios", "violation", "REPLAY_STEP_S"]

#: Grid of the command replay [s].
REPLAY_STEP_S = 1.0


@dataclass
class OneSecond:
    """One satellite at 1 s: its problem at the plan's fidelity and its access windows."""

    problem: object
    windows: list          # (station, aos_s, los_s)
    cap_bps: np.ndarray    # (N, G, K) link cap at each second, link efficiency included [bit/s]
    reach: np.ndarray      # (G, K) bool: the station can receive the radio at some second


def one_second(scenario, horizon_s: float, fidelity: str, options: BuildOptions | None = None) -> dict:
    """satellite name -> :class:`OneSecond` of ``scenario`` over ``horizon_s``: each satellite's
    1 s problem by :func:`swarmsched.problem.build.fine_build` (the fine replay's) with the
    plan's build ``options``."""
    out = {}
    for s in range(len(scenario.spacecraft)):
        fb = fine_build(scenario, s, options or BuildOptions(), horizon_s=horizon_s, step_s=REPLAY_STEP_S)
        start = fb.times_utc[0]
        wins = [(w.station, (w.aos_utc - start).total_seconds(), (w.los_utc - start).total_seconds())
                for w in fb.windows]
        pf = at_fidelity(fb.problem, "topological" if fidelity == "maximum" else fidelity)
        cap = pf.rate_cap_bps(with_eta=True)[0]
        out[fb.problem.satellite_names[0]] = OneSecond(pf, wins, cap, (pf.alpha_bpj[0] > 0).any(axis=0))
    return out


def violation(c: Command | None, rule: str, detail: str, amount: float | None = None, unit: str | None = None,
              satellite: str | None = None, utc: str | None = None) -> dict:
    """One broken rule as data: the command's csv line, the rule's name, what and how much."""
    return {"line": None if c is None else c.line, "satellite": c.satellite if c is not None else satellite,
            "rule": rule, "detail": detail, "utc": utc,
            "amount": None if amount is None else float(amount), "unit": unit}


# ----------------------------------------------------------------------------- keyed blocks
@dataclass(frozen=True)
class KeyedBlock:
    """The maximal run of consecutive rows that key ``radio`` to ``station`` (indices)."""

    radio: int
    station: int
    rows: tuple

    @property
    def start_s(self) -> float:
        return self.rows[0].start_s


def keyed_radios(c: Command, p) -> list[int]:
    """Radio indices the row's mode keys (none for a slew)."""
    if c.is_slew:
        return []
    m = p.mode_names.index(c.mode)
    return [int(k) for k in np.flatnonzero(p.mode_radio[0, m])]


def keyed_blocks(cmds: list[Command], p) -> list[KeyedBlock]:
    """Per (radio, station) named in the rows, the maximal runs of consecutive rows (in time,
    each starting where the last ends) that name both."""
    ordered = sorted(cmds, key=lambda c: (c.start_s, c.end_s))
    out = []
    pairs = {(k, g) for c in ordered for k in c.radios for g in c.stations}
    for k_name, g_name in sorted(pairs):
        if k_name not in p.radio_names or g_name not in p.station_names:
            continue
        run: list[Command] = []
        for c in ordered + [None]:
            keys = c is not None and k_name in c.radios and g_name in c.stations
            if keys and run and abs(c.start_s - run[-1].end_s) <= FILE_TIME_S:
                run.append(c)
                continue
            if run:
                out.append(KeyedBlock(p.radio_names.index(k_name), p.station_names.index(g_name), tuple(run)))
            run = [c] if keys else []
    return sorted(out, key=lambda b: (b.start_s, b.radio, b.station))


def _pass_starts(cmds: list[Command], p, fine: OneSecond) -> dict:
    """(radio, window index) -> when the pass starts: AOS or the first command of the window
    that keys the radio, whichever is later [s]."""
    out: dict = {}
    for c in cmds:
        for k in keyed_radios(c, p):
            for i, (_, aos, los) in enumerate(fine.windows):
                if c.end_s > aos and c.start_s < los:
                    t = max(aos, c.start_s)
                    out[(k, i)] = min(out.get((k, i), t), t)
    return out


def _used_pass_starts(cmds: list[Command], p, fine: OneSecond) -> list[tuple[int, float]]:
    """(radio, start_s) of every pass a command sends in (a file without set-up rows)."""
    starts = _pass_starts(cmds, p, fine)
    used = {}
    for c in cmds:
        if not c.sends or not c.stations:
            continue
        g_list = [p.station_names.index(g) for g in c.stations if g in p.station_names]
        for k in keyed_radios(c, p):
            if not fine.reach[g_list, k].any():
                continue
            for i, (g, aos, los) in enumerate(fine.windows):
                if g in c.stations and (k, i) in starts and aos < c.end_s and los > c.start_s:
                    used[(k, i)] = starts[(k, i)]
    return [(k, t) for (k, _), t in used.items()]


def setup_draws(cmds: list[Command], p, fine: OneSecond) -> list[tuple[int, float]]:
    """(radio, when [s]) of every set-up the commands pay (module docstring)."""
    if is_legacy(cmds):
        return _used_pass_starts(cmds, p, fine)
    out = []
    for b in keyed_blocks(cmds, p):
        if b.start_s <= FILE_TIME_S and b.rows[0].sends:
            continue                           # set up before the horizon
        if any(c.sends for c in b.rows):
            out.append((b.radio, b.start_s))
    return out


# ----------------------------------------------------------------------------- the replay
@dataclass
class CommandReplay:
    """One satellite's commands flown at 1 s.

    energy_j : (N + 1,) stored energy at the second boundaries [J]; lowest_j : (N,) inside them
    violations : ``battery_below_min`` of the commands (:func:`violation` dicts)
    figures : ``initial_soc``, ``min_soc``, ``final_soc``, ``floor_soc`` [fraction]
    collected_bits, processed_bits, downlinked_bits : totals over the replay [bit]
    """

    energy_j: np.ndarray
    lowest_j: np.ndarray
    violations: list = field(default_factory=list)
    figures: dict = field(default_factory=dict)
    collected_bits: float = 0.0
    processed_bits: float = 0.0
    downlinked_bits: float = 0.0


def _cover(a: float, b: float, n: int) -> tuple[int, np.ndarray]:
    """``(first second, coverage)``: the share of each second from ``floor(a)`` that ``[a, b)`` covers."""
    a, b = min(max(a, 0.0), n), min(max(b, 0.0), n)
    ia = int(math.floor(a))
    ib = min(int(math.ceil(b)), n)
    if ib <= ia:
        return ia, np.zeros(0)
    j = np.arange(ia, ib, dtype=float)
    return ia, np.clip(np.minimum(j + 1.0, b) - np.maximum(j, a), 0.0, 1.0)


def neighbours(ordered: list[Command], i: int) -> list[int]:
    """Indices of the rows either side of row ``i`` of ``ordered`` that are not slews."""
    out = []
    for step in (-1, 1):
        j = i + step
        while 0 <= j < len(ordered) and ordered[j].is_slew:
            j += step
        if 0 <= j < len(ordered):
            out.append(j)
    return out


def _slices_j(ordered: list[Command], p, n: int, trans: Transitions, processing_j) -> tuple[np.ndarray, np.ndarray]:
    """``(slices (n, M + 2) [J], shares (n, M))``: per second, each mode's net energy, the slews'
    and the set-up column (filled by the caller), and each mode's share of the second."""
    M = p.n_modes
    solar, load = p.solar_w[0], p.load_stm_w[0]
    slices = np.zeros((n, M + 2))
    shares = np.zeros((n, M))
    for i, c in enumerate(ordered):
        a, cov = _cover(c.start_s, c.end_s, n)
        if not cov.size:
            continue
        sl = slice(a, a + cov.size)
        if c.is_slew:
            nb = [p.mode_names.index(ordered[j].mode) for j in neighbours(ordered, i)]
            if not nb:
                continue
            lw = trans.load_w if trans.load_w is not None else load[sl][:, nb].max(axis=1)
            slices[sl, M] += cov * REPLAY_STEP_S * (solar[sl][:, nb].min(axis=1) - lw)
            continue
        m = p.mode_names.index(c.mode)
        shares[sl, m] += cov
        slices[sl, m] += cov * REPLAY_STEP_S * (solar[sl, m] - load[sl, m])
        if c.processed_bits is not None and c.duration_s > 0:
            slices[sl, m] -= cov * c.processed_bits / c.duration_s * float(p.processing_j_per_bit[0])
    if processing_j is not None:       # a file without processed_bits: the fallback's energy
        total = shares * p.mode_processes[0]
        tot = total.sum(axis=1, keepdims=True)
        slices[:, :M] -= np.where(tot > 0, total / np.where(tot > 0, tot, 1.0), 0.0) * processing_j[:, None]
    return slices, shares


def _fallback_processing_j(p, x: np.ndarray, raw0: float, planned_bits=None) -> np.ndarray:
    """(n,) processing energy per second [J] of a file without ``processed_bits``.

    ``planned_bits`` ((T,) bits processed per plan step of ``n / T`` seconds): each step's bits
    are spread over its seconds in processing modes.  None: processing modes process at their
    rate while raw data wait (collected in collecting modes at the 1 s rate)."""
    proc_share = x @ p.mode_processes[0].astype(float)
    if p.processing_bps[0] <= 0 or p.processing_j_per_bit[0] <= 0 or not proc_share.any():
        return np.zeros(x.shape[0])
    if planned_bits is not None and x.shape[0] % len(planned_bits) == 0:
        per = x.shape[0] // len(planned_bits)
        share = proc_share.reshape(len(planned_bits), per)
        total = share.sum(axis=1, keepdims=True)
        spread = np.where(total > 0, share / np.where(total > 0, total, 1.0), 0.0) * np.asarray(planned_bits)[:, None]
        return np.minimum(spread.ravel(), proc_share * p.processing_bps[0] * REPLAY_STEP_S) * p.processing_j_per_bit[0]
    collected = (x * p.collect_stm_bps[0]).sum(axis=1) * REPLAY_STEP_S
    if p.collect_to_downlink[0]:
        collected = np.zeros_like(collected)
    want = proc_share * p.processing_bps[0] * REPLAY_STEP_S
    cap = float(p.raw_capacity_bits[0])
    done = np.zeros_like(want)
    r = float(raw0)
    for j in np.flatnonzero((want > 0) | (collected > 0)):
        r = min(r + collected[j], cap)
        done[j] = min(want[j], r)
        r -= done[j]
    return done * p.processing_j_per_bit[0]


def _battery_violations(ordered, below: np.ndarray, bad: np.ndarray, start_utc) -> list[dict]:
    out = []
    idx = np.flatnonzero(bad)
    if not idx.size:
        return out
    starts_s = np.array([c.start_s for c in ordered])
    for run in np.split(idx, np.flatnonzero(np.diff(idx) > 1) + 1):
        worst = int(run[np.argmax(below[run])])
        c = ordered[max(int(np.searchsorted(starts_s, worst + 0.5, side="right")) - 1, 0)]
        when = iso_utc(start_utc + timedelta(seconds=int(run[0])))
        out.append(violation(c, "battery_below_min", f"{len(run)} s below the floor from {when}, down to "
                             f"{below[worst]:.2f} J below it", below[worst], "J", utc=when))
    return out


def replay_commands(cmds: list[Command], fine: OneSecond, trans: Transitions, *, e0_j: float, start_utc,
                    raw0_bits: float | None = None, planned_bits=None, seconds: int | None = None) -> CommandReplay:
    """Fly ``cmds`` (one satellite, times from the start of ``fine``) at 1 s (module docstring).

    Parameters
    ----------
    cmds : the satellite's commands (:func:`swarmsched.problem.commands.parse_commands`)
    fine : its problem at 1 s (:func:`one_second`)
    trans : its :class:`~swarmsched.problem.commands.Transitions` (the slew load)
    e0_j : stored energy at the start [J]
    start_utc : the start (for the times of the violations)
    raw0_bits : raw data on board at the start [bit] (None: the problem's)
    planned_bits : a file without ``processed_bits``: (T,) bits processed per plan step
    seconds : replay the first ``seconds`` only (default: the whole 1 s problem)
    """
    p = fine.problem
    n = int(p.n_steps if seconds is None else min(seconds, p.n_steps))
    ordered = sorted(cmds, key=lambda c: (c.start_s, c.end_s))
    raw0 = float(p.raw_initial_bits[0] if raw0_bits is None else raw0_bits)
    fallback = None
    if is_legacy(ordered):
        _, x = _slices_j(ordered, p, n, trans, None)
        fallback = _fallback_processing_j(p, x, raw0, planned_bits)
    slices, x = _slices_j(ordered, p, n, trans, fallback)
    for k, t in setup_draws(ordered, p, fine):
        if t < n:
            slices[min(int(math.floor(t)), n - 1), -1] -= float(p.setup_energy_j[0, k])
    ec, ed = float(p.charge_efficiency[0]), float(p.discharge_efficiency[0])
    draw, gain = slice_changes_j(slices, charge_efficiency=ec, discharge_efficiency=ed)
    cap, floor = float(p.battery_capacity_j[0]), float(p.battery_min_j[0])
    rep = replay_energy(e0_j, draw, gain, cap, 0.0, charge_efficiency=ec, discharge_efficiency=ed)
    energy, lowest = np.ravel(rep.energy_j), np.ravel(rep.lowest_j)
    low = np.minimum(lowest, energy[1:])
    below = floor - low
    bad = below > energy_tol_j(cap)
    figures = {"initial_soc": e0_j / cap, "min_soc": float(low.min(initial=e0_j)) / cap,
               "final_soc": float(energy[-1]) / cap, "floor_soc": floor / cap}
    inside = lambda c: max(0.0, min(c.end_s, n) - max(c.start_s, 0.0)) / c.duration_s if c.duration_s > 0 else 0.0
    processed = (float(fallback.sum()) / float(p.processing_j_per_bit[0]) if fallback is not None and
                 p.processing_j_per_bit[0] > 0 else sum((c.processed_bits or 0.0) * inside(c) for c in ordered))
    collected = float((x * p.collect_stm_bps[0][:n]).sum()) * REPLAY_STEP_S
    return CommandReplay(energy, lowest, _battery_violations(ordered, below, bad, start_utc), figures,
                         collected, processed, sum(c.bits * inside(c) for c in ordered))
