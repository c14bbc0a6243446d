"""The fine replay: a plan judged on a 1 s grid from geometry recomputed at 1 s.

:func:`swarmsched.judge.simulate` replays a plan from the arrays the optimiser used, so it
shares the optimiser's modelling shortcuts: solar power sampled at the start of each step,
the link capacity sampled once per step, and visibility as a share of the step with no
place inside it.  :func:`fine_replay` re-evaluates the same plan on a grid of ``step_s``
(1 s) from geometry, solar power per mode, refined access windows and link budgets
recomputed on that grid: :func:`swarmsched.problem.build.fine_build` at ``step_s``, one
satellite at a time with the plan's build options (the 1 s problem ``swarmsched check``
builds too), so every per-second array comes from the functions the coarse build uses.
The plan's own arrays (loads, battery, processing energy per bit, set-up energy) come
from the coarse problem.

Inside each coarse step of ``n = problem.step_s / step_s`` fine steps:

* **Layout.**  Each mode's duty is ``duty * n`` fine steps.  The modes that transmit in the
  step are laid out first, most requested bits first, each on the seconds its stations
  are most in view (fully in view, then partly in view, then the seconds nearest the
  pass); then the other modes in order of mean net power, the most consuming first, on
  the free seconds in time order (the energy law's "consuming slices first").  A second
  that holds a mode change holds one slice per mode.  Two transmitting modes share the
  in-view seconds of a step: the step model, which sees only shares, lets both use all
  of them.  Duties that do not add up to 1 are scaled to 1 (the step replay reports them).
* **Transmission.**  Radio k is on while a mode that keys it is; it serves one station
  at a time (most requested bits first), for at most the plan's transmit time, on the
  seconds where its mode is on and the station in view (a second partly in view gives its
  in-view share, taken to coincide with the mode's share of it), best rate first.  A
  second carries at most its cap times its transmit time: ``min(alpha * P_tx, max rate)``
  at that second's slant range, or the station's fixed rate, times the pass's link
  efficiency at actualized fidelity (seed 002 Eq. 9, Sec. V-B-4).  Planned bits beyond
  that are the fine replay's **shortfall** (reported, not an error), with the violations
  ``tx_outside_view`` (planned transmit time that found no second with the station in
  view and a mode keying the radio, [s]) and ``link_rate`` (bits planned for the seconds
  transmitted beyond their caps, [bit]).  The downlink buffer caps each step's downlink,
  as in the step replay.  Station exclusivity between satellites (actualized fidelity)
  is left to the step replay.
* **Energy.**  Every fine step is one step of the energy law
  (:func:`swarmsched.power.battery.slice_changes_j` and
  :func:`~swarmsched.power.battery.replay_energy`): per mode present, its share of the
  second times (solar power at that second - load), less the processing energy of the
  slice (``processing_j_per_bit`` per processed bit, spread evenly over the slice's
  seconds); the set-up energy of a pass is a slice of the second its first bit leaves
  (the first second of the step if none does).  The battery is replayed with no lower
  limit and every second below ``battery_min_j`` is a ``battery_below_min`` violation.

**Work.**  ``horizon_s / step_s x satellites x modes`` samples
(:func:`fine_work_samples`), each a few dozen floating-point operations and about
100 bytes of working memory at the peak of one satellite.  Above :data:`MAX_FINE_SAMPLES`
(7 days x 10 satellites x 5 modes at 1 s) :func:`fine_replay` raises
:class:`~swarmsched.errors.InputError` with the numbers, so that a caller can fall back to
the step replay.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from datetime import datetime, timedelta

import numpy as np

from swarmsched.constants import SECONDS_PER_DAY
from swarmsched.errors import InputError
from swarmsched.geometry.timegrid import iso_utc
from swarmsched.judge.simulate import Violation, end_energy_need_j, simulate
from swarmsched.judge.status import fine_verdict, has_plan
from swarmsched.judge.tolerances import ABS_TOL_BITS, ABS_TOL_J, REL_TOL, WINDOW_TOL_S
from swarmsched.power.battery import replay_energy, slice_changes_j
from swarmsched.problem.build import fine_build
from swarmsched.problem.fidelity import at_fidelity
from swarmsched.problem.schedule import Schedule

__all__ = ["FineTrace", "fine_replay", "fine_judge", "fine_applies", "JUDGES", "resolve_judge", "fine_work_samples", "MAX_FINE_SAMPLES", "FINE_STEP_S"]

#: Default fine step [s].
FINE_STEP_S = 1.0

#: Largest fine replay [samples = fine steps x satellites x modes]: 7 days x 10 satellites
#: x 5 modes at 1 s.
MAX_FINE_SAMPLES = 7 * int(SECONDS_PER_DAY) * 10 * 5



@dataclass
class FineTrace:
    """The fine replay of a plan (see the module docstring).

    Attributes
    ----------
    step_s : fine step [s]
    start_utc : start of the horizon
    satellite_names, station_names : labels of the S and G axes
    bits : (S, T, G, K) bits carried per coarse step [bit]
    planned_bits : (S, T, G, K) bits the plan asked for [bit]
    energy_j : (S, N + 1) stored energy at the fine step boundaries [J]
    lowest_j : (S, N) lowest stored energy inside each fine step [J]
    capacity_j, floor_j : (S,) battery capacity and floor ``battery_min_j`` [J]
    solar_j : (S,) array output in the modes flown, before curtailment [J]
    curtailed_j : (S,) surplus that did not fit in the battery [J]
    violations : list of :class:`~swarmsched.judge.simulate.Violation` (``at_s`` the second,
        ``station`` of a link violation)
    problem : the plan's ScheduleProblem (names and start for :meth:`violation_list`)
    step : figures of the step replay ``{bits, bits_per_satellite, min_energy_j,
        final_energy_j, min_soc, final_soc}``
    samples : work of the replay [fine steps x satellites x modes]
    seconds : wall time of the replay, the 1 s geometry included [s]
    """

    step_s: float
    start_utc: datetime
    satellite_names: list
    station_names: list
    bits: np.ndarray
    planned_bits: np.ndarray
    energy_j: np.ndarray
    lowest_j: np.ndarray
    capacity_j: np.ndarray
    floor_j: np.ndarray
    solar_j: np.ndarray
    curtailed_j: np.ndarray
    violations: list = field(default_factory=list)
    step: dict = field(default_factory=dict)
    samples: int = 0
    seconds: float = 0.0
    problem: object = None

    def violation_list(self) -> list[dict]:
        """The violations as dicts (:meth:`Violation.as_dict`)."""
        return [v.as_dict(self.problem) for v in self.violations]

    @property
    def downlinked_bits(self) -> float:
        return float(self.bits.sum())

    @property
    def downlinked_bits_per_satellite(self) -> np.ndarray:
        return self.bits.sum(axis=(1, 2, 3))

    @property
    def bits_per_station(self) -> np.ndarray:
        """(G,) bits downlinked to each station [bit]."""
        return self.bits.sum(axis=(0, 1, 3))

    @property
    def shortfall_bits(self) -> np.ndarray:
        """(S,) planned bits the fine layout could not carry [bit]."""
        return (self.planned_bits - self.bits).sum(axis=(1, 2, 3))

    @property
    def min_energy_j(self) -> np.ndarray:
        return np.minimum(self.lowest_j.min(axis=1), self.energy_j[:, -1])

    @property
    def final_energy_j(self) -> np.ndarray:
        return self.energy_j[:, -1]

    @property
    def min_soc(self) -> np.ndarray:
        return self.min_energy_j / self.capacity_j

    @property
    def final_soc(self) -> np.ndarray:
        return self.final_energy_j / self.capacity_j

    @property
    def lowest_utc(self) -> list:
        """Per satellite, when the stored energy is lowest (inside a fine step: its start)."""
        out = []
        for s in range(self.energy_j.shape[0]):
            i = int(np.argmin(self.lowest_j[s]))
            at_end = self.energy_j[s, -1] < self.lowest_j[s, i]
            k = self.lowest_j.shape[1] if at_end else i
            out.append(self.start_utc + timedelta(seconds=k * self.step_s))
        return out

    @property
    def difference(self) -> dict:
        """Fine minus step: ``{bits, bits_per_satellite, min_energy_j, final_energy_j, min_soc, final_soc}``."""
        st = self.step
        fine = dict(bits=self.downlinked_bits, bits_per_satellite=self.downlinked_bits_per_satellite,
                    min_energy_j=self.min_energy_j, final_energy_j=self.final_energy_j,
                    min_soc=self.min_soc, final_soc=self.final_soc)
        return {k: (float(v - st[k]) if np.ndim(v) == 0 else (np.asarray(v) - np.asarray(st[k])).tolist())
                for k, v in fine.items()}

    def summary(self) -> dict:
        """Plain figures (bits, J, SoC fractions, ISO 8601 UTC) for a report."""
        return {
            "step_s": self.step_s, "samples": self.samples, "seconds": self.seconds,
            "downlinked_bits": self.downlinked_bits,
            "downlinked_bits_per_satellite": dict(zip(self.satellite_names,
                                                      self.downlinked_bits_per_satellite.tolist())),
            "bits_per_station": dict(zip(self.station_names, self.bits_per_station.tolist())),
            "shortfall_bits": float(self.shortfall_bits.sum()),
            "min_energy_j": self.min_energy_j.tolist(), "final_energy_j": self.final_energy_j.tolist(),
            "min_soc": self.min_soc.tolist(), "final_soc": self.final_soc.tolist(),
            "lowest_utc": [iso_utc(t) for t in self.lowest_utc],
            "violations": len(self.violations),
            "violations_by_kind": {k: sum(v.kind == k for v in self.violations)
                                   for k in sorted({v.kind for v in self.violations})},
            "violation_list": self.violation_list(),
            "step": {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in self.step.items()},
            "difference": self.difference,
        }


# ----------------------------------------------------------------------------- work estimate
def _fine_steps_per_step(built, step_s: float) -> int:
    dt = float(built.problem.step_s)
    n = dt / step_s if step_s > 0 else 0.0
    if not (np.isfinite(step_s) and step_s > 0 and n >= 1 and abs(n - round(n)) < 1e-9):
        raise InputError.one("fine replay", "step_s", step_s,
                             f"a step > 0 s that divides the plan's step of {dt:g} s")
    return int(round(n))


def fine_work_samples(built, step_s: float = FINE_STEP_S) -> int:
    """Samples a fine replay of ``built`` costs: fine steps x satellites x modes."""
    p = built.problem
    return p.n_steps * _fine_steps_per_step(built, step_s) * p.n_sat * p.n_modes


#: Judges of a plan: ``auto`` (the default: the fine replay where :func:`fine_applies`,
#: else the step replay), ``step`` (the problem's arrays), ``fine`` (1 s, geometry recomputed).
JUDGES = ("auto", "step", "fine")


def fine_applies(built, schedule: Schedule, step_s: float = FINE_STEP_S,
                 max_samples: int = MAX_FINE_SAMPLES) -> bool:
    """Whether the fine replay can judge ``schedule``: a linear-link plan with geometry
    (topological or actualized fidelity) whose work is within ``max_samples`` (a week of
    ten satellites with five modes at 1 s)."""
    try:
        _fine_steps_per_step(built, step_s)
    except InputError:
        return False
    return (schedule.fidelity != "maximum" and schedule.link == "linear"
            and fine_work_samples(built, step_s) <= max_samples)


def resolve_judge(judge: str, built, schedule: Schedule) -> str:
    """``step`` or ``fine`` for a judge of :data:`JUDGES` (``auto``: :func:`fine_applies`)."""
    if judge not in JUDGES:
        raise ValueError(f"judge: got {judge!r}; expected one of {', '.join(JUDGES)}")
    if judge == "auto":
        return "fine" if has_plan(schedule) and fine_applies(built, schedule) else "step"
    return judge


# ----------------------------------------------------------------------------- primitives
def _fill(free, order, amount):
    """Put ``amount`` (T,) into the capacity ``free`` (T, n), visiting slots in ``order`` (T, n)."""
    f = np.take_along_axis(free, order, axis=-1)
    end = np.cumsum(f, axis=-1)
    got = np.clip(np.minimum(end, np.asarray(amount, float)[:, None]) - (end - f), 0.0, f)
    out = np.empty_like(got)
    np.put_along_axis(out, order, got, axis=-1)
    return out


def _distance_to(mask):
    """(T, n) index distance of every slot to the nearest True slot of its row (0 if none)."""
    n = mask.shape[-1]
    j = np.arange(n, dtype=float)
    last = np.maximum.accumulate(np.where(mask, j, -np.inf), axis=-1)
    nxt = np.minimum.accumulate(np.where(mask, j, np.inf)[:, ::-1], axis=-1)[:, ::-1]
    return np.where(mask.any(axis=-1, keepdims=True), np.minimum(j - last, nxt - j), 0.0)


def _mode_layout(d, tx_first, bits_m, net_w, pref):
    """Share of each fine step spent in each mode, (T, n, M) in [0, 1].

    Parameters
    ----------
    d : (T, M) fine steps of each mode in each coarse step
    tx_first : (T, M) bool, the mode transmits in the step (laid out first)
    bits_m : (T, M) bits the mode's radios are asked for (order among transmitting modes)
    net_w : (T, M) mean net power of the mode's slice [W] (order among the others)
    pref : (T, n, M) in-view share of the stations each transmitting mode serves
    """
    T, n, M = pref.shape
    rank = np.lexsort((np.where(tx_first, 0.0, net_w), np.where(tx_first, -bits_m, 0.0), ~tx_first, d <= 0),
                      axis=-1)
    rows = np.arange(T)
    j = np.broadcast_to(np.arange(n, dtype=float), (T, n))
    free = np.ones((T, n))
    x = np.zeros((T, n, M))
    for r in range(int((d > 0).sum(axis=1).max(initial=0))):
        m = rank[:, r]
        p = np.where(tx_first[rows, m][:, None], pref[rows, :, m], 0.0)
        order = np.lexsort((j, _distance_to(p > 0), -np.round(p, 9)), axis=-1)
        got = _fill(free, order, d[rows, m])
        x[rows, :, m] = got
        free = np.clip(free - got, 0.0, None)
    return x


def _transmit(x, mode_radio, vis, cap_bps, want, bits_req, blocked=None):
    """Transmit time per fine step (T, n, G, K), in fine steps.

    ``want`` (T, G, K) planned transmit time [fine steps]; each radio serves one station at
    a time (most requested bits first), best rate first, where its mode is on and the
    station in view; a station hears one radio at a time (the radios share its in-view
    seconds); ``blocked`` (T, n, G, K) the share of each fine step a pass's set-up takes.
    """
    T, n, G = vis.shape
    K = cap_bps.shape[3]
    rows = np.arange(T)
    j = np.broadcast_to(np.arange(n, dtype=float), (T, n))
    tau = np.zeros((T, n, G, K))
    heard = np.zeros((T, n, G))
    for k in np.argsort(-bits_req.sum(axis=(0, 1)), kind="stable"):
        on = x @ mode_radio[:, k].astype(float)
        stations = np.argsort(-bits_req[:, :, k], axis=1, kind="stable")
        for r in range(G):
            g = stations[:, r]
            c = cap_bps[rows, :, g, k]
            free = vis[rows, :, g] - heard[rows, :, g]
            if blocked is not None:
                free = free - blocked[rows, :, g, k]
            avail = np.where(c > 0, np.clip(np.minimum(on, free), 0.0, None), 0.0)
            got = _fill(avail, np.lexsort((j, -c), axis=-1), want[rows, g, k])
            tau[rows, :, g, k] = got
            heard[rows, :, g] += got
            on = np.clip(on - got, 0.0, None)
    return tau


def _setup_blocked(p, s: int, vis, step_s: float):
    """(T, n, G, K) share of each fine step that set-up takes: the first ``setup_time_s`` of
    in-view seconds of each pass of :attr:`ScheduleProblem.link_passes` (from AOS at 1 s)."""
    T, n, G = vis.shape
    K = p.n_radios
    out = np.zeros((T, n, G, K))
    if not np.any(p.setup_time_s[s] > 0):
        return out
    ps = p.link_passes
    for i in np.flatnonzero(ps.satellite == s):
        g, a, b = ps.station[i], ps.start[i], ps.stop[i]
        v = vis[a:b, :, g].reshape(-1) * step_s
        before = np.concatenate([[0.0], np.cumsum(v)[:-1]])
        for k in np.flatnonzero(p.setup_time_s[s] > 0):
            if a == 0 and p.setup_paid[s, g, k]:
                continue            # set up before the horizon
            out[a:b, :, g, k] = (np.clip(p.setup_time_s[s, k] - before, 0.0, v) / step_s).reshape(b - a, n)
    return out


def _buffer_cap(carried, processed, d0):
    """Scale each step's downlink (T, G, K) to the downlink buffer (``processed`` (T,) the
    planned inflow: processed bits, and collected bits where there is no processing stage)."""
    out = carried.sum(axis=(1, 2))
    D = d0 + np.cumsum(processed - out)
    if (D >= -ABS_TOL_BITS - REL_TOL * np.abs(D)).all():
        return carried
    carried = carried.copy()
    d = float(d0)
    for t in range(out.size):
        have = d + processed[t]
        if out[t] > have + ABS_TOL_BITS:
            carried[t] *= max(have, 0.0) / out[t]
            out[t] = max(have, 0.0)
        d = have - out[t]
    return carried


# ----------------------------------------------------------------------------- one satellite
def _fine_arrays(built, s: int, step_s: float, fidelity: str) -> dict:
    """Per-second solar (N, M), in-view share (N, G) and rate cap (N, G, K) of satellite s."""
    p = built.problem
    fb = fine_build(built.scenario, s, built.options, horizon_s=p.n_steps * p.step_s, step_s=step_s)
    pf = at_fidelity(fb.problem, fidelity)
    cap = np.zeros((pf.n_steps, p.n_stations, p.n_radios))
    fine_cap = pf.rate_cap_bps(with_eta=True)[0]
    for kf, name in enumerate(pf.radio_names):
        cap[:, :, p.radio_names.index(name)] = fine_cap[:, :, kf]
    return {"solar_w": pf.solar_w[0], "visible": pf.visible[0], "cap_bps": cap}


def _step_layout(p, schedule: Schedule, s: int, solar, vis, n: int, step_s: float, blocked=None):
    """Mode layout of satellite s: ``(x (T, n, M), d (T, M) fine steps per mode, processing J (T, M))``.

    A transmitting mode prefers the seconds its stations are in view outside the set-up of
    the radios it sends with (``blocked`` (T, n, G, K))."""
    duty = np.clip(np.asarray(schedule.duty, float)[s], 0.0, None)
    dsum = duty.sum(axis=1, keepdims=True)
    d = np.where(dsum > 0, duty / np.where(dsum > 0, dsum, 1.0), 0.0) * n
    want = np.clip(np.asarray(schedule.tx_time, float)[s], 0.0, None)
    bits_req = np.clip(np.asarray(schedule.bits, float)[s], 0.0, None)
    proc_j = p.processing_j_per_bit[s] * schedule.slice_bits(p, "processed")[s]
    radio = p.mode_radio[s].astype(float)
    with np.errstate(invalid="ignore", divide="ignore"):
        net_w = solar.mean(axis=1) - p.load_stm_w[s] - np.where(d > 0, proc_j / (d * step_s), 0.0)
    tx_first = (d > 0) & ((want.sum(axis=1) > 0) @ radio.T > 0)
    bits_m = bits_req.sum(axis=1) @ radio.T
    serves = np.einsum("tgk,mk->tgm", want, radio) > 0                   # (T, G, M)
    pref = np.zeros(solar.shape)
    for g in range(vis.shape[2]):
        free = vis[:, :, g]
        if blocked is not None:
            free = np.clip(free - (blocked[:, :, g, :] * (want[:, None, g, :] > 0)).max(axis=2, initial=0.0), 0.0, None)
        pref = np.maximum(pref, free[:, :, None] * serves[:, None, g, :])
    return _mode_layout(d, tx_first, bits_m, net_w, pref), d, proc_j


def _slices_j(p, schedule: Schedule, s: int, x, d, proc_j, solar, tau, step_s: float):
    """Net bus energy of every slice of every fine step, (T * n, M + 1) [J]: the modes, then set-up."""
    T, n, M = x.shape
    share = np.where(d[:, None, :] > 0, x / np.where(d > 0, d, 1.0)[:, None, :], 0.0)
    slices = np.zeros((T, n, M + 1))
    slices[..., :M] = x * step_s * (solar - p.load_stm_w[s][:, None, :]) - proc_j[:, None, :] * share
    tt, gg, kk = np.nonzero(np.asarray(schedule.pass_used, bool)[s])
    first = np.argmax(tau[tt, :, gg, kk] > 0, axis=1) if tt.size else np.zeros(0, int)
    np.add.at(slices[..., M], (tt, first), -p.setup_energy_j[s, kk])
    return slices.reshape(T * n, M + 1)


def _replay_satellite(built, schedule: Schedule, s: int, step_s: float, n: int) -> dict:
    """The fine replay of satellite s: bits per step, energy per fine step, solar energy."""
    p = built.problem
    T, M, G, K = p.n_steps, p.n_modes, p.n_stations, p.n_radios
    fine = _fine_arrays(built, s, step_s, schedule.fidelity)
    solar = fine["solar_w"].reshape(T, n, M)
    vis = fine["visible"].reshape(T, n, G)
    cap = fine["cap_bps"].reshape(T, n, G, K)
    relaxed = bool(schedule.info.get("relaxation"))
    blocked = None if relaxed else _setup_blocked(p, s, vis, step_s)
    x, d, proc_j = _step_layout(p, schedule, s, solar, vis, n, step_s, blocked)

    want = np.clip(np.asarray(schedule.tx_time, float)[s], 0.0, None) * n
    bits_req = np.clip(np.asarray(schedule.bits, float)[s], 0.0, None)
    tau = _transmit(x, p.mode_radio[s], vis, cap, want, bits_req, blocked)
    capacity = np.einsum("tjgk,tjgk->tgk", cap, tau) * step_s
    e0, _, dl0 = schedule.start_state(p)
    inflow = np.asarray(schedule.processed_bits, float)[s]
    if p.collect_to_downlink[s]:      # no processing stage: collected bits go straight to the downlink buffer
        inflow = inflow + np.asarray(schedule.collected_bits, float)[s]
    carried = _buffer_cap(np.minimum(bits_req, capacity), inflow, dl0[s])

    draw, gain = slice_changes_j(_slices_j(p, schedule, s, x, d, proc_j, solar, tau, step_s),
                                 charge_efficiency=p.charge_efficiency[s],
                                 discharge_efficiency=p.discharge_efficiency[s])
    rep = replay_energy(float(e0[s]), draw, gain, float(p.battery_capacity_j[s]), 0.0,
                        charge_efficiency=float(p.charge_efficiency[s]),
                        discharge_efficiency=float(p.discharge_efficiency[s]))
    setup_steps = np.zeros(want.shape, bool) if blocked is None else blocked.sum(axis=1) > 0
    cap_max = cap.max(axis=1)
    return {"carried": carried, "bits_req": bits_req, "want": want, "placed": tau.sum(axis=1), "setup": setup_steps, "cap_max": cap_max,
            "capacity": capacity, "energy_j": rep.energy_j, "lowest_j": rep.lowest_j,
            "curtailed_j": float(rep.curtailed_j.sum()), "solar_j": float((x * solar).sum() * step_s)}


def _transmit_violations(res, s: int, n: int, dt: float) -> list[Violation]:
    """``setup_time`` / ``tx_outside_view`` (planned transmit time with no second to go on:
    inside a used pass's set-up, or with the station out of view or the radio off, [s]) and
    ``link_rate`` (bits planned beyond the caps of the seconds transmitted, [bit])."""
    out = []
    step_s = dt / n
    missing_s = (res["want"] - res["placed"]) * step_s
    for t, g, k in np.argwhere(missing_s > WINDOW_TOL_S):
        kind = "setup_time" if res["setup"][t, g, k] else "tx_outside_view"
        out.append(Violation(kind, s, int(t), float(missing_s[t, g, k]), "s", station=int(g), at_s=float(t * dt)))
    with np.errstate(invalid="ignore", divide="ignore"):
        placed_share = np.where(res["want"] > 0, np.minimum(res["placed"] / res["want"], 1.0), 0.0)
    over = res["bits_req"] * placed_share - res["capacity"]
    tol = REL_TOL * res["bits_req"] + ABS_TOL_BITS
    for t, g, k in np.argwhere(over > tol):
        out.append(Violation("link_rate", s, int(t), float(over[t, g, k]), "bit", station=int(g), at_s=float(t * dt)))
    return out


def _battery_violations(lowest_j, floor_j, cap_j, s: int, n: int, step_s: float) -> list[Violation]:
    below = floor_j - lowest_j
    idx = np.flatnonzero(below > REL_TOL * cap_j + ABS_TOL_J)
    return [Violation("battery_below_min", s, int(i // n), float(below[i]), "J", at_s=float(i) * step_s) for i in idx]


def _plan_violations(p, schedule: Schedule, res, s: int, n: int) -> list[Violation]:
    """What the whole horizon of satellite ``s`` owes its plan at 1 s: the downlinked bits
    it claims (``downlink_shortfall`` [bit]) and its perpetuity rule (``perpetuity_energy`` [J])."""
    out = []
    T = p.n_steps
    planned, carried = float(res["bits_req"].sum()), float(res["carried"].sum())
    # the coarse and fine access windows are refined independently (WINDOW_TOL_S, both edges)
    edge = (res["want"] > 0) & (p.visible[s][:, :, None] < 1.0)
    tol = REL_TOL * planned + ABS_TOL_BITS + float((res["cap_max"] * edge).sum()) * WINDOW_TOL_S
    if planned - carried > tol:
        out.append(Violation("downlink_shortfall", s, T - 1, planned - carried, "bit", at_s=float(p.horizon_s)))
    need = end_energy_need_j(p, schedule, schedule.start_state(p)[0])
    if need is not None:
        short = float(need[s] - res["energy_j"][-1])
        if short > REL_TOL * p.battery_capacity_j[s] + ABS_TOL_J:
            out.append(Violation("perpetuity_energy", s, T - 1, short, "J", at_s=float(p.horizon_s)))
    return out


# ----------------------------------------------------------------------------- the judge
def _step_figures(problem, schedule) -> dict:
    """The step replay's figures; ``min_energy_j`` its lowest point inside the steps too
    (like the fine replay's lowest point inside each second)."""
    tr = simulate(problem, schedule)
    e = np.asarray(tr.energy_j, float)
    low = np.minimum(e.min(axis=1), np.asarray(tr.lowest_energy_j, float).min(axis=1, initial=np.inf))
    return {"bits": float(tr.downlinked_bits), "bits_per_satellite": np.asarray(tr.downlinked_bits_per_satellite, float),
            "min_energy_j": low, "final_energy_j": e[:, -1],
            "min_soc": np.asarray(tr.min_soc, float), "final_soc": e[:, -1] / problem.battery_capacity_j}


def _check(built, schedule, step_s, max_samples) -> int:
    n = _fine_steps_per_step(built, step_s)
    work = fine_work_samples(built, step_s)
    if work > max_samples:
        p = built.problem
        raise InputError.one(
            "fine replay", "horizon x satellites x modes",
            f"{p.horizon_s:g} s / {step_s:g} s x {p.n_sat} x {p.n_modes} = {work:.4g} samples",
            f"at most {max_samples:.4g} samples (7 days x 10 satellites x 5 modes at 1 s); use the step judge")
    if schedule.fidelity == "maximum":
        raise InputError.one("fine replay", "schedule.fidelity", schedule.fidelity,
                             "topological or actualized (the maximum model has no geometry to replay)")
    if schedule.link != "linear":
        raise InputError.one("fine replay", "schedule.link", schedule.link,
                             "linear (the fine replay does not model the Shannon link)")
    return n


def fine_replay(built, schedule: Schedule, *, step_s: float = FINE_STEP_S,
                max_samples: int = MAX_FINE_SAMPLES) -> FineTrace:
    """Replay ``schedule`` on a ``step_s`` grid from geometry recomputed on it (module docstring).

    Parameters
    ----------
    built : BuiltProblem, what :func:`swarmsched.problem.build.build` returns; the schedule
        was made for ``built.problem``
    schedule : the plan (linear link, topological or actualized fidelity)
    step_s : fine step [s]; must divide the plan's step
    max_samples : refuse a replay costing more samples (fine steps x satellites x modes)

    Returns
    -------
    FineTrace, with the step replay's figures (:func:`swarmsched.judge.simulate`) in
    ``step`` and fine minus step in ``difference``.

    Raises
    ------
    InputError : the work is above ``max_samples``, ``step_s`` does not divide the plan's
        step, or the schedule is of the maximum model or the Shannon link.
    """
    t0 = time.perf_counter()
    n = _check(built, schedule, step_s, max_samples)
    p = built.problem
    start = built.times_utc[0]
    names = list(p.satellite_names)
    per = [_replay_satellite(built, schedule, s, step_s, n) for s in range(p.n_sat)]
    pf = at_fidelity(p, schedule.fidelity)
    violations = []
    for s, res in enumerate(per):
        violations += _transmit_violations(res, s, n, p.step_s)
        violations += _battery_violations(res["lowest_j"], float(p.battery_min_j[s]),
                                          float(p.battery_capacity_j[s]), s, n, step_s)
        violations += _plan_violations(pf, schedule, res, s, n)
    violations.sort(key=lambda v: (v.at_s, v.satellite, v.kind))
    stack = lambda key: np.stack([res[key] for res in per])
    return FineTrace(
        step_s=float(step_s), start_utc=start, satellite_names=names, station_names=list(p.station_names),
        bits=stack("carried"), planned_bits=stack("bits_req"), energy_j=stack("energy_j"),
        lowest_j=stack("lowest_j"), capacity_j=p.battery_capacity_j.copy(), floor_j=p.battery_min_j.copy(),
        solar_j=np.array([res["solar_j"] for res in per]),
        curtailed_j=np.array([res["curtailed_j"] for res in per]), violations=violations,
        step=_step_figures(p, schedule), samples=fine_work_samples(built, step_s),
        seconds=time.perf_counter() - t0, problem=p)


def fine_judge(built, schedule: Schedule, *, step_s: float = FINE_STEP_S,
               max_samples: int = MAX_FINE_SAMPLES) -> FineTrace:
    """The 1 s judge: :func:`fine_replay`, then its verdict on ``schedule`` (status
    ``violates`` with the reason where it finds violations, :func:`~swarmsched.judge.status.fine_verdict`)
    and its violations added to ``schedule.violations`` (so that every violation counted is
    listed)."""
    ft = fine_replay(built, schedule, step_s=step_s, max_samples=max_samples)
    schedule.violations = list(schedule.violations) + ft.violation_list()
    fine_verdict(schedule, [{"kind": v.kind} for v in ft.violations])
    return ft
